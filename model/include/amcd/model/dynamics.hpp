/// \file
/// Rigid rim dynamics by the momentum method (listing block 5000), in the
/// non-spinning frame of the axisymmetric rim (cross terms the listing drops are absent):
///  - OMGi = Hi/INAi;  XiDT = Pi/M
///  - H1DT = T1 - OMG2*H3;  H2DT = T2 + OMG1*H3;  H3DT = T3 - OMG1*H2 + OMG2*H1
///  - P1DT = F1;  P2DT = F2;  P3DT = F3 - WEIGHT
#pragma once

#include "amcd/model/bearings.hpp"

namespace amcd {

/// The state's derivative (H1DT..H3DT, P1DT..P3DT, OMG1..OMG3, X1DT..X3DT; listing units) at
/// state x under the bearing loads and the plant's spin torque T3, by the equations above.
template <class T, class S>
AMCD_PHYSICS StateVector<T> momentum_derivatives(const BasicPlantParameters<S>& plant, const StateVector<T>& x,
                                    const BearingLoads<T>& loads) {
  const BasicRimParameters<S>& rim = plant.rim;
  StateVector<T> d;
  // OMG1..3 = H1..3/INA1..3 and X1DT..X3DT = P1..3/M: the state's first six entries
  // over these, into the derivative's last six (one vector loop).
  const S denominator[6] = {rim.inertia_transverse, rim.inertia_transverse, rim.inertia_polar,
                                 rim.mass, rim.mass, rim.mass};
  for (int i = 0; i < 6; ++i) d[kTH1 + i] = x[kH1 + i] / denominator[i];
  d[kH1] = loads.torque_x - d[kTH2] * x[kH3];
  d[kH2] = loads.torque_y + d[kTH1] * x[kH3];
  d[kH3] = plant.spin_torque - d[kTH1] * x[kH2] + d[kTH2] * x[kH1];
  d[kP1] = loads.force_x;
  d[kP2] = loads.force_y;
  d[kP3] = loads.force_z - rim.weight();
  return d;
}

/// The plant's derivative at state x with the six coil currents (A) held: gaps -> forces ->
/// momentum derivatives.
template <class T, class C, class S>
AMCD_PHYSICS StateVector<T> plant_derivatives(const BasicPlantParameters<S>& plant, const StateVector<T>& x,
                                 const CurrentVector<C>& current) {
  const Gaps<T> gaps = bearing_gaps(plant, x);
  return momentum_derivatives(plant, x, bearing_loads(plant, gaps, current));
}

}  // namespace amcd
