// Rim warp (listing block 2000): axial 2/rev sinusoid at the 15 axial points,
// radial 3/rev sinusoid at the station centres (in phase at all three).
//   axial:  WA(point) = WAL*(sin(2 TH3 + phase)*cos(w) + cos(2 TH3 + phase)*sin(w))   [ft]
//   radial: WR        = WRL*sin(3 TH3 + phase)                                        [ft]
#pragma once

#include <cmath>

#include "amcd/model/geometry.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd {

template <class T>
struct Warp {
  std::array<std::array<T, kPointsPerStation>, kStations> axial;  // ft
  T radial;                                                       // ft
};

template <class T>
Warp<T> rim_warp(const WarpParameters& warp, const T& spin_angle) {
  using std::cos;
  using std::sin;
  const Geometry& g = geometry();
  T two_theta = 2.0 * spin_angle;
  T three_theta = 3.0 * spin_angle;
  if (warp.axial_phase != 0.0) two_theta += warp.axial_phase;
  if (warp.radial_phase != 0.0) three_theta += warp.radial_phase;
  const T s2 = sin(two_theta);
  const T c2 = cos(two_theta);
  Warp<T> out;
  for (int st = 0; st < kStations; ++st)
    for (int p = 0; p < kPointsPerStation; ++p)
      out.axial[st][p] = warp.axial_amplitude * (s2 * g.warp_cos[st][p] + c2 * g.warp_sin[st][p]);
  out.radial = warp.radial_amplitude * sin(three_theta);
  return out;
}

}  // namespace amcd
