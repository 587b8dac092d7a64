// Rigid rim dynamics by the momentum method (listing block 5000), in the
// non-spinning frame of the axisymmetric rim (cross terms the listing drops are absent):
//   OMGi = Hi/INAi;  XiDT = Pi/M
//   H1DT = T1 - OMG2*H3;  H2DT = T2 + OMG1*H3;  H3DT = T3 - OMG1*H2 + OMG2*H1
//   P1DT = F1;  P2DT = F2;  P3DT = F3 - WEIGHT
#pragma once

#include "amcd/model/bearings.hpp"

namespace amcd {

template <class T>
StateVector<T> momentum_derivatives(const PlantParameters& plant, const StateVector<T>& x,
                                    const BearingLoads<T>& loads) {
  const RimParameters& rim = plant.rim;
  StateVector<T> d;
  d[kTH1] = x[kH1] / rim.inertia_transverse;  // OMG1
  d[kTH2] = x[kH2] / rim.inertia_transverse;  // OMG2
  d[kTH3] = x[kH3] / rim.inertia_polar;       // OMG3
  d[kX1] = x[kP1] / rim.mass;
  d[kX2] = x[kP2] / rim.mass;
  d[kX3] = x[kP3] / rim.mass;
  d[kH1] = loads.torque_x - d[kTH2] * x[kH3];
  d[kH2] = loads.torque_y + d[kTH1] * x[kH3];
  d[kH3] = plant.spin_torque - d[kTH1] * x[kH2] + d[kTH2] * x[kH1];
  d[kP1] = loads.force_x;
  d[kP2] = loads.force_y;
  d[kP3] = loads.force_z - rim.weight();
  return d;
}

/// The plant's derivative with the currents held: gaps -> forces -> momentum derivatives.
template <class T, class C>
StateVector<T> plant_derivatives(const PlantParameters& plant, const StateVector<T>& x,
                                 const CurrentVector<C>& current) {
  const Gaps<T> gaps = bearing_gaps(plant, x);
  return momentum_derivatives(plant, x, bearing_loads(plant, gaps, current));
}

}  // namespace amcd
