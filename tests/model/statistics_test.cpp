#include "amcd/model/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "amcd/model/columns.hpp"
#include "amcd/model/simulator.hpp"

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


// Every sample of a run and every printed row.
struct Recorder : SimulationObserver {
  std::vector<SampleRecord> samples;
  std::vector<IntervalRow> rows;
  long history_every() const override { return 1; }
  void on_sample(const SampleRecord& s) override { samples.push_back(s); }
  void on_interval(const IntervalRow& r) override { rows.push_back(r); }
};

// The station statistics of every interval against a two-pass computation from the run's own
// time history (each interval's samples: the NP samples after the previous print): means and
// RMS to rounding, extremes, peak to peak and peaks exactly (the same inches).
void expect_station_statistics_match_history(const SimulationCase& c, const char* what) {
  Recorder r;
  simulate(c, &r);
  ASSERT_GE(r.rows.size(), 2u) << what;
  std::size_t first = 0;
  for (std::size_t row = 0; row < r.rows.size(); ++row) {
    const IntervalRow& printed = r.rows[row];
    const std::size_t n = static_cast<std::size_t>(printed.samples);
    ASSERT_LE(first + n, r.samples.size()) << what;
    for (int g = 0; g < 6; ++g) {
      std::vector<double> x;
      for (std::size_t k = first; k < first + n; ++k)
        x.push_back(g < 3 ? r.samples[k].axial_gap[g] : r.samples[k].radial_gap[g - 3]);
      double mean = 0.0;
      for (double v : x) mean += v;
      mean /= static_cast<double>(n);
      double square = 0.0;
      for (double v : x) square += (v - mean) * (v - mean);
      const double rms = n > 1 ? std::sqrt(square / static_cast<double>(n - 1)) : 0.0;
      const GapStatistics& s = g < 3 ? printed.stations.axial_gap[g] : printed.stations.radial_gap[g - 3];
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      // Radial gaps move about zero: the scale of a mean's rounding is the gap's own size.
      const double scale = std::abs(mean) + (*std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()));
      EXPECT_NEAR(s.mean, mean, 1e-13 * scale) << what << " row " << row << " gap " << g;
      EXPECT_NEAR(s.rms, rms, 1e-9 * rms + 1e-16) << what << " row " << row << " gap " << g;
      EXPECT_EQ(s.min, *lo) << what << " row " << row << " gap " << g;
      EXPECT_EQ(s.max, *hi) << what << " row " << row << " gap " << g;
      EXPECT_EQ(s.pp, *hi - *lo) << what << " row " << row << " gap " << g;
    }
    for (int i = 0; i < 7; ++i) {
      double square = 0.0, peak = 0.0;
      for (std::size_t k = first; k < first + n; ++k) {
        const double v = i < 6 ? r.samples[k].current[i] : r.samples[k].supply_current;
        square += v * v;
        peak = std::max(peak, std::abs(v));
      }
      const CurrentStatistics& s = i < 6 ? printed.stations.coil_current[i] : printed.stations.supply_current;
      const double rms = std::sqrt(square / static_cast<double>(n));
      EXPECT_NEAR(s.rms, rms, 1e-13 * rms) << what << " row " << row << " current " << i;
      EXPECT_EQ(s.peak, peak) << what << " row " << row << " current " << i;
    }
    first += n;
  }
  EXPECT_EQ(first, r.samples.size()) << what;
}

TEST(StationStatistics, EveryIntervalOfEveryStationMatchesTheTimeHistory) {
  SimulationCase spin_up;  // through the radial resonance near 170 rpm, printed every 2 s
  spin_up.run.rpm_final = 200.0;
  spin_up.run.print_interval = 2.0;
  spin_up.run.time_step = 0.001;
  spin_up.plant.warp.axial_amplitude = 0.005 / 12;
  expect_station_statistics_match_history(spin_up, "spin-up to 200 rpm");
  SimulationCase limited = spin_up;  // the drivers at their limits, warp phases set, set points apart
  limited.controller.positive_current_limit = 3.0;
  limited.plant.warp.axial_phase = 0.7;
  limited.plant.warp.radial_phase = -0.3;
  limited.controller.set_point[1] = 0.03 / 12;
  expect_station_statistics_match_history(limited, "current limits");
  SimulationCase touchdown = spin_up;  // ends in a partial interval
  touchdown.run.set_point_step = {0.06 / 12, 0, 0};
  touchdown.run.print_interval = 0.01;
  expect_station_statistics_match_history(touchdown, "touchdown");
}

TEST(StationStatistics, TheListingsColumnsComeFirstInTheirOrder) {
  const std::vector<Column>& columns = interval_columns();
  ASSERT_EQ(columns.size(), kIntervalColumnCount);
  const char* listing[] = {"TIME", "RPM", "GPBAR", "GPRMS", "GPL", "GPU", "GPPP", "CRBAR",
                           "CRL",  "CRU", "CNG",   "CPS",   "RBL", "RBU", "RBBAR", "NP"};
  for (std::size_t i = 0; i < 16; ++i) EXPECT_STREQ(columns[i].name, listing[i]);
  EXPECT_STREQ(columns[16].name, "gap.axial.A.mean");
  EXPECT_STREQ(columns.back().name, "current.supply.peak");
  IntervalRow row;
  row.stations.radial_gap[2].pp = 0.0139;
  row.stations.coil_current[4].peak = 2.5;
  const auto values = interval_values(row);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (std::string(columns[i].name) == "gap.radial.C.pp") EXPECT_EQ(values[i], 0.0139);
    else if (std::string(columns[i].name) == "current.radial.B.peak") EXPECT_EQ(values[i], 2.5);
    else EXPECT_EQ(values[i], 0.0) << columns[i].name;
  }
}

}  // namespace
}  // namespace amcd
