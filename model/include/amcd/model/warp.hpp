/// \file
/// Rim warp (listing block 2000): axial 2/rev sinusoid at the 15 axial points,
/// radial 3/rev sinusoid at the station centres (in phase at all three); beyond the
/// listing, up to four extra axial harmonics of any order 1..8.
///  - axial:  WA(point) = WAL*(sin(2 TH3 + phase)*cos(w) + cos(2 TH3 + phase)*sin(w))   [ft]
///  - radial: WR        = WRL*sin(3 TH3 + phase)                                        [ft]
#pragma once

#include <cmath>
#include <type_traits>

#include "amcd/model/geometry.hpp"
#include "amcd/model/pack.hpp"
#include "amcd/model/parameters.hpp"
#include "amcd/model/state.hpp"  // AMCD_PHYSICS
#include "amcd/model/trig.hpp"

namespace amcd {

/// The 2/rev harmonic's sin and cos at spin angle TH3, and the 3/rev radial warp.
template <class T>
struct WarpPhase {
  /// sin(2 TH3 + phase), cos(2 TH3 + phase).
  ///@{
  T sin2, cos2;
  ///@}
  T radial;      ///< WR, ft
  /// Extra harmonics h < harmonic_count: sin and cos of (order*TH3 + phase).
  ///@{
  std::array<T, WarpParameters::kMaxHarmonics> extra_sin{}, extra_cos{};
  ///@}
};

/// sin and cos of x as the warp's trigonometry asks; ceres::Jet (the linearization) always
/// takes the library's, whose derivatives it carries.
template <class T>
AMCD_PHYSICS void warp_sin_cos(Trigonometry trigonometry, const T& x, T& sine, T& cosine) {
  if constexpr (std::is_same_v<T, double> || is_pack_v<T>) {
    if (trigonometry == Trigonometry::kPolynomial) return polynomial_sin_cos(x, sine, cosine);
  }
  sin_cos(x, sine, cosine);
}

/// The warp's harmonics at spin angle `spin_angle` (TH3, rad): the 2/rev sin and cos, the
/// radial warp WR (ft) and the extra harmonics' sin and cos.
/// (S: the parameters' scalar, double or a Pack like T.)
template <class T, class S>
AMCD_PHYSICS WarpPhase<T> warp_phase(const BasicWarpParameters<S>& warp, const T& spin_angle) {
  using std::sin;
  T two_theta = 2.0 * spin_angle;
  T three_theta = 3.0 * spin_angle;
  // A zero phase is not added (x + 0 would turn -0 into +0); per lane for a batch.
  const auto axial_shifted = warp.axial_phase != 0.0;
  const auto radial_shifted = warp.radial_phase != 0.0;
  if (any(axial_shifted)) two_theta = select(axial_shifted, T(two_theta + warp.axial_phase), two_theta);
  if (any(radial_shifted)) three_theta = select(radial_shifted, T(three_theta + warp.radial_phase), three_theta);
  WarpPhase<T> out;
  warp_sin_cos(warp.trigonometry, two_theta, out.sin2, out.cos2);
  if (warp.trigonometry == Trigonometry::kLibrary) {
    out.radial = warp.radial_amplitude * sin(three_theta);
  } else {
    T radial_sine, radial_cosine;  // the cosine is a by-product (the vector kernel gives both)
    warp_sin_cos(warp.trigonometry, three_theta, radial_sine, radial_cosine);
    out.radial = warp.radial_amplitude * radial_sine;
  }
  for (int h = 0; h < warp.harmonic_count; ++h) {
    const T angle = double(warp.harmonics[h].order) * spin_angle + warp.harmonics[h].phase;
    warp_sin_cos(warp.trigonometry, angle, out.extra_sin[h], out.extra_cos[h]);
  }
  return out;
}

/// Axial warp at points with phases w: WAL*(sin2*cos(w) + cos2*sin(w)), ft.
template <class T, int N, class S>
AMCD_PHYSICS std::array<T, N> axial_warp(const BasicWarpParameters<S>& warp, const WarpPhase<T>& phase,
                            const AxialPoints<N>& points) {
  std::array<T, N> out;
  for (int i = 0; i < N; ++i)
    out[i] = warp.axial_amplitude * (phase.sin2 * points.warp_cos[i] + phase.cos2 * points.warp_sin[i]);
  for (int h = 0; h < warp.harmonic_count; ++h) {  // sin(n(TH3 + theta) + phase)
    const auto& harmonic = warp.harmonics[h];
    const auto& c = points.order_cos[harmonic.order];
    const auto& s = points.order_sin[harmonic.order];
    for (int i = 0; i < N; ++i)
      out[i] += harmonic.amplitude * (phase.extra_sin[h] * c[i] + phase.extra_cos[h] * s[i]);
  }
  return out;
}

}  // namespace amcd
