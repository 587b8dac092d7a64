// Bearing stiffnesses at the operating point (listing units; reports convert to inches).
//   axial segment (eq. 42): position stiffness kx = dF/dgap (the destabilizing bias-flux
//     stiffness, lb/ft) and current gain ki = dF/dI (lb/A), at the segment's gap and current;
//   station: the sums over its four segments; closed-loop stiffness ki*KAA - kx (lb/ft) and
//     damping ki*KAR (lb s/ft) of the station's PD loop;
//   radial station (eq. 43): KRM and KRB; closed loop KRB*KRA - KRM and KRB*KRR;
//   rigid rim: stiffness matrices K = -d(loads)/d(displacements), translational
//     -d(F1,F2,F3)/d(X1,X2,X3) (lb/ft) and tilt -d(T1,T2)/d(TH1,TH2) (lb ft/rad),
//     open loop (currents held) and closed loop (PD position term at rest).
#pragma once

#include <array>

#include <Eigen/Dense>

#include "amcd/linearize/linear_model.hpp"

namespace amcd::linearize {

struct SegmentStiffness {
  double gap = 0.0;                 // ft
  double current = 0.0;             // A
  double position_stiffness = 0.0;  // dF/dgap, lb/ft
  double current_gain = 0.0;        // dF/dI, lb/A
};

struct StationStiffness {
  double position_stiffness = 0.0;     // lb/ft
  double current_gain = 0.0;           // lb/A
  double closed_loop_stiffness = 0.0;  // ki*KAA - kx (axial) or KRB*KRA - KRM (radial), lb/ft
  double closed_loop_damping = 0.0;    // ki*KAR or KRB*KRR, lb s/ft
};

struct BearingStiffness {
  std::array<SegmentStiffness, 12> segments;  // FA1..FA4, FB1..FB4, FC1..FC4
  std::array<StationStiffness, 3> axial;      // stations A, B, C
  std::array<StationStiffness, 3> radial;     // stations A, B, C (KRM, KRB)
  Eigen::Matrix3d translational_open, translational_closed;  // lb/ft
  Eigen::Matrix2d tilt_open, tilt_closed;                    // lb ft/rad
};

BearingStiffness bearing_stiffness(const SimulationCase& c, const OperatingPoint& p);

}  // namespace amcd::linearize
