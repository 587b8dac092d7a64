#include "amcd/model/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace amcd {
namespace {

TEST(Statistics, IntervalValuesMatchTwoPassFormulas) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0014, 2e-6);
  IntervalStatistics s;
  s.reset(0.0014, 12.0, 0.0014);
  std::vector<double> gaps;
  int negatives = 0, positives = 0;
  for (int i = 0; i < 1000; ++i) {
    const double g = noise(rng);
    gaps.push_back(g);
    const bool neg = i % 10 == 0, pos = i % 25 == 0;
    negatives += neg;
    positives += pos;
    s.collect(g, 12.0 + i * 1e-3, g, g, neg, pos);
  }
  const IntervalRow r = s.print_and_restart(1.0, 10.0);
  double mean = 0;
  for (double g : gaps) mean += g;
  mean /= gaps.size();
  double var = 0;
  for (double g : gaps) var += (g - mean) * (g - mean);
  const double rms = std::sqrt(var / (gaps.size() - 1));
  EXPECT_NEAR(r.gpbar, 12 * mean, 1e-15);
  EXPECT_NEAR(r.gprms, 12 * rms, 1e-6 * 12 * rms);  // the one-pass form loses a few digits
  EXPECT_NEAR(r.gppp, 12 * (*std::max_element(gaps.begin(), gaps.end()) - *std::min_element(gaps.begin(), gaps.end())), 1e-15);
  EXPECT_NEAR(r.crbar, 12.0 + 0.4995, 1e-12);
  EXPECT_DOUBLE_EQ(r.cng, 100.0 * negatives / 1000);
  EXPECT_DOUBLE_EQ(r.cps, 100.0 * positives / 1000);
  EXPECT_EQ(r.samples, 1000);
  // The next interval's extremes restart from this one's means.
  s.collect(12 * mean / 12, r.crbar, mean, mean, false, false);
  const IntervalRow next = s.print_and_restart(2.0, 11.0);
  EXPECT_NEAR(next.gpl, r.gpbar, 1e-15);
  EXPECT_NEAR(next.gpu, r.gpbar, 1e-15);
  EXPECT_EQ(next.gprms, 0.0);  // one sample: the listing's DIV2 = 0
}

TEST(Statistics, NearlyConstantGapNeverGivesNaN) {
  IntervalStatistics s;
  s.reset(0.1, 1.0, 0.1);
  for (int i = 0; i < 10; ++i) s.collect(0.1 + 1e-17 * (i % 2), 1.0, 0.1, 0.1, false, false);
  const IntervalRow r = s.print_and_restart(1.0, 0.0);
  EXPECT_TRUE(std::isfinite(r.gprms));
  EXPECT_GE(r.gprms, 0.0);
}

}  // namespace
}  // namespace amcd
