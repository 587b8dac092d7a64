// Rim warp (listing block 2000): axial 2/rev sinusoid at the 15 axial points,
// radial 3/rev sinusoid at the station centres (in phase at all three).
//   axial:  WA(point) = WAL*(sin(2 TH3 + phase)*cos(w) + cos(2 TH3 + phase)*sin(w))   [ft]
//   radial: WR        = WRL*sin(3 TH3 + phase)                                        [ft]
#pragma once

#include <cmath>

#include "amcd/model/geometry.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd {

/// The 2/rev harmonic's sin and cos at spin angle TH3, and the 3/rev radial warp.
template <class T>
struct WarpPhase {
  T sin2, cos2;  // sin(2 TH3 + phase), cos(2 TH3 + phase)
  T radial;      // WR, ft
};

template <class T>
AMCD_PHYSICS WarpPhase<T> warp_phase(const WarpParameters& warp, const T& spin_angle) {
  using std::cos;
  using std::sin;
  T two_theta = 2.0 * spin_angle;
  T three_theta = 3.0 * spin_angle;
  if (warp.axial_phase != 0.0) two_theta += warp.axial_phase;
  if (warp.radial_phase != 0.0) three_theta += warp.radial_phase;
  return {sin(two_theta), cos(two_theta), warp.radial_amplitude * sin(three_theta)};
}

/// Axial warp at points with phases w: WAL*(sin2*cos(w) + cos2*sin(w)), ft.
template <class T, int N>
AMCD_PHYSICS std::array<T, N> axial_warp(const WarpParameters& warp, const WarpPhase<T>& phase,
                            const AxialPoints<N>& points) {
  std::array<T, N> out;
  for (int i = 0; i < N; ++i)
    out[i] = warp.axial_amplitude * (phase.sin2 * points.warp_cos[i] + phase.cos2 * points.warp_sin[i]);
  return out;
}

}  // namespace amcd
