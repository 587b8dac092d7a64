/// \file
/// Bearing gaps from rigid-body state plus warp (listing block 2000), small angles.
///  - axial:  G = RM*(TH1*a + TH2*b) + X3 + WA          (a, b from Geometry)      [ft]
///  - radial: GRA = X1 sin30 + X2 cos30 + WR,
///            GRB = X1 sin30 - X2 cos30 + WR,
///            GRC = -X1 + WR                                                      [ft]
#pragma once

#include "amcd/model/geometry.hpp"
#include "amcd/model/state.hpp"
#include "amcd/model/warp.hpp"

namespace amcd {

/// The bearing gaps at one state, ft.
template <class T>
struct Gaps {
  std::array<T, kSegments> segment;  ///< GAA1..GAA4, GAB1..GAB4, GAC1..GAC4, ft
  std::array<T, kStations> axial;    ///< GAA, GAB, GAC (the sensors at the station centres), ft
  std::array<T, kStations> radial;   ///< GRA, GRB, GRC, ft
};

/// The axial gaps (ft) at N points (Geometry's segments or centres) at state x, with the warp
/// harmonics evaluated at x's spin angle in `phase`: RM*(TH1*a + TH2*b) + X3 + warp.
template <class T, int N, class S>
AMCD_PHYSICS std::array<T, N> axial_gaps(const BasicPlantParameters<S>& plant, const StateVector<T>& x,
                            const WarpPhase<T>& phase, const AxialPoints<N>& points) {
  const std::array<T, N> warp = axial_warp(plant.warp, phase, points);
  const S rm = plant.rim.radius;
  std::array<T, N> out;
  for (int i = 0; i < N; ++i)
    out[i] = rm * (x[kTH1] * points.tilt_a[i] + x[kTH2] * points.tilt_b[i]) + x[kX3] + warp[i];
  return out;
}

/// Gaps at state x, with the warp harmonics already evaluated at x's spin angle TH3.
template <class T, class S>
AMCD_PHYSICS Gaps<T> bearing_gaps(const BasicPlantParameters<S>& plant, const StateVector<T>& x,
                     const WarpPhase<T>& phase) {
  const Geometry& g = geometry();
  Gaps<T> out;
  out.segment = axial_gaps(plant, x, phase, g.segments);
  out.axial = axial_gaps(plant, x, phase, g.centres);
  out.radial[0] = x[kX1] * g.sin30 + x[kX2] * g.cos30 + phase.radial;
  out.radial[1] = x[kX1] * g.sin30 - x[kX2] * g.cos30 + phase.radial;
  out.radial[2] = -x[kX1] + phase.radial;
  return out;
}

}  // namespace amcd

namespace amcd {
/// Gaps at state x, the warp evaluated at x's spin angle TH3.
template <class T, class S>
AMCD_PHYSICS Gaps<T> bearing_gaps(const BasicPlantParameters<S>& plant, const StateVector<T>& x) {
  return bearing_gaps(plant, x, warp_phase(plant.warp, x[kTH3]));
}
}  // namespace amcd
