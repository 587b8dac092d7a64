#include "amcd/model/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace amcd {
namespace {

SimulationCase short_case() {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.print_interval = 1.0;
  c.run.rpm_final = 5.0;
  return c;
}

TEST(Simulator, FirstPrintIsAtTimeZeroAndTheRunEndsWhenPrintedRpmReachesFinal) {
  const SimulationResult r = simulate(short_case());
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_EQ(r.rows.front().time, 0.0);
  EXPECT_EQ(r.rows.front().samples, 1);
  EXPECT_GE(r.rows.back().rpm, 5.0);
  EXPECT_LT(r.rows[r.rows.size() - 2].rpm, 5.0);
  for (std::size_t i = 1; i < r.rows.size(); ++i) EXPECT_NEAR(r.rows[i].time - r.rows[i - 1].time, 1.0, 1e-9);
}

// A 0.05 in warp drives the rim into a pole face near 250 rpm.
SimulationCase touchdown_case() {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.print_interval = 1.0;
  c.run.rpm_final = 400;
  c.plant.warp.axial_amplitude = 0.05 / 12;
  return c;
}

TEST(Simulator, TouchdownStopsTheRunAndKeepsThePartialInterval) {
  const SimulationCase c = touchdown_case();
  const SimulationResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::kTouchdown);
  EXPECT_TRUE(r.last_row_partial);
  EXPECT_GE(std::abs(r.touchdown.gap), c.run.touchdown_gap);
  EXPECT_GT(r.touchdown.time, r.rows[r.rows.size() - 2].time);
  EXPECT_NEAR(r.rows.back().time, r.touchdown.time, 1e-12);
  for (const IntervalRow& row : r.rows) {
    EXPECT_TRUE(std::isfinite(row.gpu) && std::isfinite(row.gprms) && std::isfinite(row.cru));
    EXPECT_LT(std::abs(row.gpu), 0.14);
  }
  EXPECT_NE(r.touchdown.describe().find("station"), std::string::npos);
}

TEST(Simulator, ClearanceOptionMovesTheTouchdown) {
  SimulationCase c = touchdown_case();
  const double full = simulate(c).touchdown.time;
  c.run.touchdown_gap = 0.10 / 12;
  const SimulationResult early = simulate(c);
  ASSERT_EQ(early.status, RunStatus::kTouchdown);
  EXPECT_LT(early.touchdown.time, full);
}

TEST(Simulator, ConstantSpeedRunEndsAfterItsDuration) {
  SimulationCase c = short_case();
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = 300.0;
  c.run.duration = 5.0;
  const SimulationResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  ASSERT_EQ(r.rows.size(), 6u);  // TIME = 0, 1, .., 5
  EXPECT_NEAR(r.rows.back().time, 5.0, 1e-9);
  for (const IntervalRow& row : r.rows) EXPECT_NEAR(row.rpm, 300.0, 1e-6);
}

TEST(Simulator, SpinDownWithNegativeTorqueEndsAtFinalRpm) {
  SimulationCase c = short_case();
  c.plant.spin_torque = -1.1;
  c.run.rpm_initial = 10.0;
  c.run.rpm_final = 5.0;
  const SimulationResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_LE(r.rows.back().rpm, 5.0);
  EXPECT_GT(r.rows[r.rows.size() - 2].rpm, 5.0);
}

TEST(Simulator, UnreachableFinalRpmIsRejectedNotLoopedOn) {
  SimulationCase c = short_case();
  c.plant.spin_torque = 0.0;
  EXPECT_THROW(simulate(c), std::invalid_argument);
  EXPECT_NE(validate_case(c).find("--duration"), std::string::npos);
}

TEST(Simulator, InvalidParametersNameTheParameter) {
  SimulationCase c;
  c.run.time_step = 0.0;
  EXPECT_NE(validate_case(c).find("dt"), std::string::npos);
  c = SimulationCase{};
  c.run.print_interval = -1;
  EXPECT_NE(validate_case(c).find("print-interval"), std::string::npos);
  c = SimulationCase{};
  c.controller.set_point[1] = 0.2 / 12;
  EXPECT_NE(validate_case(c).find("set-point-b"), std::string::npos);
  c = SimulationCase{};
  c.controller.axial_rate_gain = -1;
  EXPECT_NE(validate_case(c).find("kar"), std::string::npos);
  c = SimulationCase{};
  c.plant.warp.axial_amplitude = NAN;
  EXPECT_NE(validate_case(c).find("axial-warp"), std::string::npos);
  EXPECT_EQ(validate_case(SimulationCase{}), "");
}

// Collects station A's gap at every sample.
class GapRecorder : public SimulationObserver {
 public:
  long history_every() const override { return 1; }
  void on_sample(const SampleRecord& s) override { gap.push_back(s.axial_gap[0]); }
  std::vector<double> gap;
};

std::vector<double> record(const SimulationCase& c) {
  GapRecorder r;
  simulate(c, &r);
  return r.gap;
}

// With the currents held between samples the plant between samples is smooth, so RK4
// substeps converge at fourth order to the exact sampled-data response.
TEST(Simulator, RungeKutta4SubstepsConvergeAtFourthOrder) {
  SimulationCase c;
  c.run.time_step = 0.002;
  c.run.print_interval = 0.5;
  c.run.rpm_initial = 300;
  c.run.duration = 0.5;
  c.plant.spin_torque = 0.0;
  c.run.integrator = Integrator::kRungeKutta4;
  auto at = [&](int substeps) {
    c.run.substeps = substeps;
    return record(c);
  };
  const auto g1 = at(1), g2 = at(2), g4 = at(4), ref = at(32);
  ASSERT_EQ(g1.size(), ref.size());
  auto err = [&](const std::vector<double>& g) {
    double e = 0;
    for (std::size_t i = 0; i < g.size(); ++i) e = std::max(e, std::abs(g[i] - ref[i]));
    return e;
  };
  EXPECT_NEAR(err(g1) / err(g2), 16.0, 3.0);
  EXPECT_NEAR(err(g2) / err(g4), 16.0, 3.0);
}

// At the listing's dt the two integrators describe the same sampled-data rim.
TEST(Simulator, AdamsBashforthAndRungeKuttaAgreeAtSmallSteps) {
  SimulationCase c;
  c.run.time_step = 0.0005;
  c.run.print_interval = 5;
  c.run.rpm_initial = 200;
  c.run.rpm_final = 230;
  const SimulationResult ab2 = simulate(c);
  c.run.integrator = Integrator::kRungeKutta4;
  const SimulationResult rk4 = simulate(c);
  ASSERT_EQ(ab2.rows.size(), rk4.rows.size());
  for (std::size_t i = 1; i < ab2.rows.size(); ++i) {
    EXPECT_NEAR(ab2.rows[i].gppp, rk4.rows[i].gppp, 0.02 * rk4.rows[i].gppp);
    EXPECT_NEAR(ab2.rows[i].gpbar, rk4.rows[i].gpbar, 1e-3 * rk4.rows[i].gpbar);
  }
}

}  // namespace
}  // namespace amcd
