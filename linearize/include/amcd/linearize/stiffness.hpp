/// \file
/// Bearing stiffnesses at the operating point (listing units; reports convert to inches).
///  - axial segment (eq. 42): position stiffness kx = dF/dgap (the destabilizing bias-flux
///    stiffness, lb/ft) and current gain ki = dF/dI (lb/A), at the segment's gap and current;
///  - station: the sums over its four segments; closed-loop stiffness ki*KAA - kx (lb/ft) and
///    damping ki*KAR (lb s/ft) of the station's PD loop;
///  - radial station (eq. 43): KRM and KRB; closed loop KRB*KRA - KRM and KRB*KRR;
///  - rigid rim: stiffness matrices K = -d(loads)/d(displacements), translational
///    -d(F1,F2,F3)/d(X1,X2,X3) (lb/ft) and tilt -d(T1,T2)/d(TH1,TH2) (lb ft/rad),
///    open loop (currents held) and closed loop (PD position term at rest).
#pragma once

#include <array>

#include <Eigen/Dense>

#include "amcd/linearize/linear_model.hpp"

namespace amcd::linearize {

/// One axial segment's stiffness at its operating gap and current.
struct SegmentStiffness {
  double gap = 0.0;                 ///< the segment's gap, ft
  double current = 0.0;             ///< its coil current, A
  double position_stiffness = 0.0;  ///< dF/dgap, lb/ft
  double current_gain = 0.0;        ///< dF/dI, lb/A
};

/// One station's stiffness: its actuator's and its closed loop's.
struct StationStiffness {
  double position_stiffness = 0.0;     ///< kx (axial: the four segments' sum; radial: KRM), lb/ft
  double current_gain = 0.0;           ///< ki (axial: the four segments' sum; radial: KRB), lb/A
  double closed_loop_stiffness = 0.0;  ///< ki*KAA - kx (axial) or KRB*KRA - KRM (radial), lb/ft
  double closed_loop_damping = 0.0;    ///< ki*KAR or KRB*KRR, lb s/ft
};

/// The bearing stiffnesses of a case at an operating point (see the top of this file).
struct BearingStiffness {
  std::array<SegmentStiffness, 12> segments;  ///< FA1..FA4, FB1..FB4, FC1..FC4
  std::array<StationStiffness, 3> axial;      ///< stations A, B, C
  std::array<StationStiffness, 3> radial;     ///< stations A, B, C (KRM, KRB)
  /// The rim's translational stiffness -d(F1,F2,F3)/d(X1,X2,X3), 3x3, lb/ft: open loop
  /// (currents held) and closed loop (PD position term).
  ///@{
  Eigen::Matrix3d translational_open, translational_closed;
  ///@}
  /// The rim's tilt stiffness -d(T1,T2)/d(TH1,TH2), 2x2, lb ft/rad: open and closed loop.
  ///@{
  Eigen::Matrix2d tilt_open, tilt_closed;
  ///@}
};

/// The bearing stiffnesses of case `c` (warp left out) at operating point `p`.
BearingStiffness bearing_stiffness(const SimulationCase& c, const OperatingPoint& p);

}  // namespace amcd::linearize
