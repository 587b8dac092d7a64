// The Campbell sweep: the simulation model's stability boundary against the nonlinear
// simulator run at constant speed just below and just above it, for three sample periods.
#include <gtest/gtest.h>

#include <cmath>

#include "amcd/linearize/campbell.hpp"
#include "amcd/model/simulator.hpp"
#include "test_support.hpp"

namespace amcd::linearize {
namespace {

struct TiltRecorder : SimulationObserver {
  std::vector<double> time, tilt;
  long history_every() const override { return 1; }
  void on_sample(const SampleRecord& s) override {
    time.push_back(s.time);
    tilt.push_back(s.tilt_x);
  }
  double peak_to_peak(double from, double to) const {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] >= from && time[i] < to) lo = std::min(lo, tilt[i]), hi = std::max(hi, tilt[i]);
    return hi - lo;
  }
};

// Growth of the tilt oscillation a small set-point step excites, at constant speed with no
// warp: peak-to-peak TH1 over the last second over that in the first quarter second.
double nonlinear_growth(double dt, double rpm) {
  SimulationCase c;
  c.run.time_step = dt;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = rpm;
  c.run.duration = 8.0;
  c.run.print_interval = 1.0;
  c.run.set_point_step = {0.00001 / kInchesPerFoot, 0.0, 0.0};
  TiltRecorder r;
  const SimulationResult result = simulate(c, &r);
  EXPECT_EQ(result.status, RunStatus::kCompleted);
  return r.peak_to_peak(7.0, 8.0) / r.peak_to_peak(0.0, 0.25);
}

class SimulationBoundary : public ::testing::TestWithParam<double> {};

TEST_P(SimulationBoundary, MatchesTheNonlinearSimulatorWithinOnePercent) {
  const double dt = GetParam();
  SimulationCase c;
  c.run.time_step = dt;
  CampbellOptions o;
  o.rpm_min = 0, o.rpm_max = 3000, o.rpm_step = 25;
  o.transmissibility = false;
  o.keep_points = false;
  const CampbellResult r = campbell(c, o);
  const auto& boundary = r.boundary_rpm[static_cast<int>(ModelKind::kSimulation)];
  ASSERT_TRUE(boundary.has_value());
  EXPECT_EQ(r.first_unstable_mode[2], "tilt nutation");
  // 1% below: the excited oscillation dies away; 1% above: it grows.
  EXPECT_LT(nonlinear_growth(dt, 0.99 * *boundary), 0.5) << "dt " << dt << " boundary " << *boundary;
  EXPECT_GT(nonlinear_growth(dt, 1.01 * *boundary), 2.0) << "dt " << dt << " boundary " << *boundary;
}

INSTANTIATE_TEST_SUITE_P(SamplePeriods, SimulationBoundary, ::testing::Values(0.0015, 0.002, 0.0025),
                         [](const auto& info) {  // dt_1_5ms, dt_2_0ms, dt_2_5ms
                           char ms[32];
                           std::snprintf(ms, sizeof ms, "%.1f", info.param * 1000.0);
                           return "dt_" + amcd::testing::test_name(ms) + "ms";
                         });

TEST(Campbell, GoldenG4LosesStabilityNear1015Rpm) {
  // The golden case g4 (dt 0.002): the listing's run turns unstable near 1015 rpm.
  SimulationCase c;
  c.run.time_step = 0.002;
  CampbellOptions o;
  o.rpm_min = 900, o.rpm_max = 1100, o.rpm_step = 5;
  o.transmissibility = false;
  const CampbellResult r = campbell(c, o);
  ASSERT_TRUE(r.boundary_rpm[2].has_value());
  EXPECT_NEAR(*r.boundary_rpm[2], 1015.0, 0.01 * 1015.0);
  EXPECT_GT(*r.first_unstable_rpm[2], *r.boundary_rpm[2]);
  EXPECT_LE(*r.first_unstable_rpm[2] - *r.boundary_rpm[2], o.rpm_step);
  // The real sampled loop is stable there: the instability is the integration's.
  EXPECT_FALSE(r.first_unstable_rpm[1].has_value());
  EXPECT_FALSE(r.first_unstable_rpm[0].has_value());
}

TEST(Campbell, SweepStartingUnstableHasNoBoundaryBelowIt) {
  SimulationCase c;
  c.run.time_step = 0.002;
  CampbellOptions o;
  o.rpm_min = 1100, o.rpm_max = 1200, o.rpm_step = 50;
  const CampbellResult r = campbell(c, o);
  ASSERT_TRUE(r.first_unstable_rpm[2].has_value());
  EXPECT_EQ(*r.first_unstable_rpm[2], 1100.0);
  EXPECT_FALSE(r.boundary_rpm[2].has_value());
}

TEST(Campbell, ResultsDoNotDependOnTheThreadCount) {
  SimulationCase c;
  CampbellOptions o;
  o.rpm_min = 0, o.rpm_max = 2000, o.rpm_step = 40;
  o.threads = 1;
  const CampbellResult one = campbell(c, o);
  o.threads = 3;
  const CampbellResult three = campbell(c, o);
  ASSERT_EQ(one.points.size(), three.points.size());
  for (std::size_t i = 0; i < one.points.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto& a = one.points[i].models[k].modes;
      const auto& b = three.points[i].models[k].modes;
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t j = 0; j < a.size(); ++j) {
        EXPECT_EQ(a[j].s, b[j].s);
        EXPECT_EQ(a[j].id, b[j].id);
      }
    }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(one.boundary_rpm[k], three.boundary_rpm[k]);
}

TEST(Campbell, RpmGridIncludesTheEnds) {
  CampbellOptions o;
  o.rpm_min = 0, o.rpm_max = 3000, o.rpm_step = 5;
  const auto g = rpm_grid(o);
  EXPECT_EQ(g.size(), 601u);
  EXPECT_EQ(g.front(), 0.0);
  EXPECT_EQ(g.back(), 3000.0);
  o.rpm_min = 10, o.rpm_max = 10, o.rpm_step = 1;
  EXPECT_EQ(rpm_grid(o).size(), 1u);
}

}  // namespace
}  // namespace amcd::linearize
