// Bearing gaps from rigid-body state plus warp (listing block 2000), small angles.
//   axial:  G = RM*(TH1*a + TH2*b) + X3 + WA          (a, b from Geometry)      [ft]
//   radial: GRA = X1 sin30 + X2 cos30 + WR,
//           GRB = X1 sin30 - X2 cos30 + WR,
//           GRC = -X1 + WR                                                      [ft]
#pragma once

#include "amcd/model/geometry.hpp"
#include "amcd/model/state.hpp"
#include "amcd/model/warp.hpp"

namespace amcd {

template <class T>
struct Gaps {
  std::array<std::array<T, kPointsPerStation>, kStations> axial;  // ft, see Geometry for order
  std::array<T, kStations> radial;                                // GRA, GRB, GRC, ft
  const T& centre(int station) const { return axial[station][kCentrePoint]; }  // GAA, GAB, GAC
};

template <class T>
Gaps<T> bearing_gaps(const PlantParameters& plant, const StateVector<T>& x) {
  const Geometry& g = geometry();
  const Warp<T> warp = rim_warp(plant.warp, x[kTH3]);
  const double rm = plant.rim.radius;
  Gaps<T> out;
  for (int st = 0; st < kStations; ++st)
    for (int p = 0; p < kPointsPerStation; ++p)
      out.axial[st][p] =
          rm * (x[kTH1] * g.tilt_a[st][p] + x[kTH2] * g.tilt_b[st][p]) + x[kX3] + warp.axial[st][p];
  out.radial[0] = x[kX1] * g.sin30 + x[kX2] * g.cos30 + warp.radial;
  out.radial[1] = x[kX1] * g.sin30 - x[kX2] * g.cos30 + warp.radial;
  out.radial[2] = -x[kX1] + warp.radial;
  return out;
}

}  // namespace amcd
