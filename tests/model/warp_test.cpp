// Extra axial warp harmonics: order 2 reproduces the listing's 2/rev warp; order n has n
// waves around the rim.
#include <gtest/gtest.h>

#include <cmath>

#include "amcd/model/gaps.hpp"

namespace amcd {
namespace {

TEST(Warp, SecondOrderHarmonicIsTheListingsTwoPerRevWarp) {
  PlantParameters listing, harmonic;
  listing.warp.axial_amplitude = 0.004 / 12;
  listing.warp.radial_amplitude = harmonic.warp.radial_amplitude = 0.0;
  harmonic.warp.axial_amplitude = 0.0;
  harmonic.warp.harmonic_count = 1;
  harmonic.warp.harmonics[0] = {2, 0.004 / 12, 0.0};
  StateVector<double> x{};
  for (double th3 : {0.0, 0.3, 1.7, 4.0}) {
    x[kTH3] = th3;
    const Gaps<double> a = bearing_gaps(listing, x), b = bearing_gaps(harmonic, x);
    for (int i = 0; i < kSegments; ++i) EXPECT_NEAR(a.segment[i], b.segment[i], 1e-18) << i;
    for (int i = 0; i < kStations; ++i) EXPECT_NEAR(a.axial[i], b.axial[i], 1e-18) << i;
  }
}

TEST(Warp, HarmonicOfOrderNHasNWavesAroundTheRim) {
  // At TH3 = 0 station B (120 deg) sees sin(n*120 deg + phase) times the amplitude.
  for (int n = 1; n <= kMaxWarpOrder; ++n) {
    PlantParameters p;
    p.warp.axial_amplitude = p.warp.radial_amplitude = 0.0;
    p.warp.harmonic_count = 1;
    p.warp.harmonics[0] = {n, 1e-3, 0.25};
    const Gaps<double> g = bearing_gaps(p, StateVector<double>{});
    const double pi = geometry().pi;
    EXPECT_NEAR(g.axial[0], 1e-3 * std::sin(0.25), 1e-15) << n;
    EXPECT_NEAR(g.axial[1], 1e-3 * std::sin(n * 2 * pi / 3 + 0.25), 1e-15) << n;
    EXPECT_NEAR(g.axial[2], 1e-3 * std::sin(n * 4 * pi / 3 + 0.25), 1e-15) << n;
  }
}

}  // namespace
}  // namespace amcd
