// The polynomial sin and cos (trig.hpp) against long double sinl/cosl: within 1 ulp on the
// arguments a run meets (and beyond), the same bits in every lane of a pack as for a double,
// the library's values outside the reduction's range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "amcd/model/trig.hpp"

namespace amcd {
namespace {

/// |value - reference| in units of the last place of the reference rounded to double.
double ulps(double value, long double reference) {
  const double rounded = static_cast<double>(reference);
  const double ulp = std::nextafter(std::abs(rounded), std::numeric_limits<double>::infinity()) - std::abs(rounded);
  return static_cast<double>(std::abs(static_cast<long double>(value) - reference) / ulp);
}

TEST(PolynomialTrig, WithinOneUlpOfLongDoubleOverTheReductionRange) {
  std::mt19937_64 random(12);
  for (double range : {0.7853981633974483, 10.0, 1e3, 1e5, kPolynomialTrigMaxArgument}) {
    std::uniform_real_distribution<double> argument(-range, range);
    double worst_sine = 0.0, worst_cosine = 0.0;
    for (int i = 0; i < 200000; ++i) {
      const double x = argument(random);
      double s, c;
      polynomial_sin_cos(x, s, c);
      worst_sine = std::max(worst_sine, ulps(s, sinl(static_cast<long double>(x))));
      worst_cosine = std::max(worst_cosine, ulps(c, cosl(static_cast<long double>(x))));
    }
    EXPECT_LT(worst_sine, 1.0) << "|x| <= " << range;
    EXPECT_LT(worst_cosine, 1.0) << "|x| <= " << range;
  }
}

TEST(PolynomialTrig, ExactAtZeroAndAccurateNearTheMultiplesOfHalfPi) {
  double s, c;
  polynomial_sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  // Near k*pi/2 one of the two is tiny: its relative accuracy rests on the reduction's 118 bits.
  for (int k = -40000; k <= 40000; k += 997) {
    const double x = k * 1.5707963267948966;
    for (double y : {std::nextafter(x, -1e9), x, std::nextafter(x, 1e9)}) {
      polynomial_sin_cos(y, s, c);
      EXPECT_LT(ulps(s, sinl(static_cast<long double>(y))), 1.0) << y;
      EXPECT_LT(ulps(c, cosl(static_cast<long double>(y))), 1.0) << y;
    }
  }
}

TEST(PolynomialTrig, EveryLaneOfAPackHasTheDoubleBits) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> argument(-2e5, 2e5);
  for (int trial = 0; trial < 2000; ++trial) {
    Pack<8> x;
    for (int i = 0; i < 8; ++i) x.set(i, argument(random));
    Pack<8> s, c;
    polynomial_sin_cos(x, s, c);
    for (int i = 0; i < 8; ++i) {
      double sd, cd;
      polynomial_sin_cos(x[i], sd, cd);
      ASSERT_EQ(std::memcmp(&sd, &s.v[i], sizeof sd), 0) << x[i];
      ASSERT_EQ(std::memcmp(&cd, &c.v[i], sizeof cd), 0) << x[i];
    }
  }
}

TEST(PolynomialTrig, BeyondTheRangeAndNonFiniteTakeTheLibrary) {
  Pack<4> x;
  x.set(0, 1.0);
  x.set(1, 1e7);
  x.set(2, std::numeric_limits<double>::quiet_NaN());
  x.set(3, -std::numeric_limits<double>::infinity());
  Pack<4> s, c;
  polynomial_sin_cos(x, s, c);
  double s0, c0;
  polynomial_sin_cos(1.0, s0, c0);
  EXPECT_EQ(s[0], s0);
  EXPECT_EQ(s[1], std::sin(1e7));
  EXPECT_EQ(c[1], std::cos(1e7));
  EXPECT_TRUE(std::isnan(s[2]) && std::isnan(c[2]));
  EXPECT_TRUE(std::isnan(s[3]) && std::isnan(c[3]));
}

}  // namespace
}  // namespace amcd
