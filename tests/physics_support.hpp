// Independent computations of physical figures the tests check the model against (not the
// model's own code paths).
#pragma once

#include "amcd/model/parameters.hpp"

namespace amcd::testing {

/// The zero-power gap (ft): where the permanent magnets alone hold a station's third of the
/// weight, by bisection on the force balance at zero current (listing eq. 42 at I = 0, four
/// segments per station).
inline double zero_power_gap(const PlantParameters& p) {
  const double weight_per_station = p.rim.weight() / 3.0;
  auto magnet_force = [&](double gap) {
    const BasicBearingParameters<double>& b = p.bearing;
    const double upper = b.nominal_gap - gap, lower = b.nominal_gap + gap;
    return 4.0 * b.axial_force_constant * b.bias_current * b.bias_current * (1.0 / (upper * upper) - 1.0 / (lower * lower));
  };
  double lo = 0.0, hi = 0.9 * p.bearing.nominal_gap;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (magnet_force(mid) < weight_per_station ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace amcd::testing
