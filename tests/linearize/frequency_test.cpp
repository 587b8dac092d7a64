// Frequency response: ISO zones, margins checked by closing the loop at the margin, warp
// transmissibility and a set-point step against the nonlinear simulator.
#include <gtest/gtest.h>

#include <cmath>

#include "amcd/linearize/frequency.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::linearize {
namespace {

TEST(Frequency, IsoZonesFollowTheNamedLimits) {
  EXPECT_EQ(iso_zone(1.2), 'A');
  EXPECT_EQ(iso_zone(2.999), 'A');
  EXPECT_EQ(iso_zone(3.0), 'B');
  EXPECT_EQ(iso_zone(3.999), 'B');
  EXPECT_EQ(iso_zone(4.5), 'C');
  EXPECT_EQ(iso_zone(5.0), 'D');
  EXPECT_NEAR(20 * std::log10(IsoZoneLimits{}.ab), 9.54, 0.01);
  EXPECT_NEAR(20 * std::log10(IsoZoneLimits{}.bc), 12.04, 0.01);
  EXPECT_NEAR(20 * std::log10(IsoZoneLimits{}.cd), 13.98, 0.01);
  EXPECT_EQ(iso_zone(2.0, IsoZoneLimits{1.5, 2.5, 3.5}), 'B');
}

// Max |z| of the sampled loop with channel j's command scaled by `factor`.
double sampled_growth_with_gain(const LinearModels& m, int j, double factor) {
  const ReducedPlant plant = reduced_plant(m);
  const Eigen::MatrixXd &Ad = plant.Ad, &Bd = plant.Bd, &C = plant.C;
  const int n = static_cast<int>(Ad.rows());
  Eigen::MatrixXd gain_gap = m.control_gain_gap, gain_memory = m.control_gain_memory;
  gain_gap.row(j) *= factor;
  gain_memory.row(j) *= factor;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n + 6, n + 6);
  P.topLeftCorner(n, n) = Ad + Bd * gain_gap * C;
  P.topRightCorner(n, 6) = Bd * gain_memory;
  P.bottomLeftCorner(6, n) = C;
  return P.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Frequency, GainMarginsAreWhereTheLoopGoesUnstable) {
  SimulationCase c;
  c.run.time_step = 0.001;
  const LinearModels m = linearize(c, 600.0);
  const auto loops = loop_responses(m, ModelKind::kSampled);
  ASSERT_EQ(loops.size(), 6u);
  ASSERT_LT(sampled_growth_with_gain(m, 0, 1.0), 1.0);
  for (int j : {0, 3, 5}) {  // axial A, radial A, radial C
    const LoopResponse& l = loops[j];
    ASSERT_TRUE(l.gain_margin_upper_db) << l.loop;
    const double up = std::pow(10.0, *l.gain_margin_upper_db / 20.0);
    EXPECT_LT(sampled_growth_with_gain(m, j, 0.99 * up), 1.0) << l.loop;
    EXPECT_GT(sampled_growth_with_gain(m, j, 1.01 * up), 1.0) << l.loop;
    if (l.gain_margin_lower_db) {
      const double down = std::pow(10.0, *l.gain_margin_lower_db / 20.0);
      EXPECT_LT(sampled_growth_with_gain(m, j, 1.01 * down), 1.0) << l.loop;
      EXPECT_GT(sampled_growth_with_gain(m, j, 0.99 * down), 1.0) << l.loop;
    }
    ASSERT_TRUE(l.phase_margin_deg) << l.loop;
    EXPECT_GT(*l.phase_margin_deg, 0.0);
    EXPECT_GE(l.peak, 1.0);  // |S| reaches at least 1 somewhere (Bode's integral)
    EXPECT_EQ(l.zone, iso_zone(l.peak));
  }
  // The three axial loops are alike by symmetry of the operating point.
  EXPECT_NEAR(loops[1].peak, loops[0].peak, 1e-6 * loops[0].peak);
}

// Per-sample recorder of the simulator's station-A gap (in).
struct GapRecorder : SimulationObserver {
  std::vector<double> gap;
  long history_every() const override { return 1; }
  void on_sample(const SampleRecord& s) override { gap.push_back(s.axial_gap[0]); }
};

TEST(Frequency, WarpTransmissibilityPredictsTheSimulatorsPeakToPeakGap) {
  for (double rpm : {300.0, 560.0, 800.0}) {
    SimulationCase c;
    c.plant.spin_torque = 0.0;  // constant speed
    c.run.rpm_initial = rpm;
    c.run.duration = 4.0;
    c.run.print_interval = 1.0;
    c.run.integrator = Integrator::kRungeKutta4;  // close to the exact hold the sampled model assumes
    c.run.substeps = 4;
    const SimulationResult run = simulate(c);
    const double simulated = run.rows.back().gppp / kInchesPerFoot;  // ft, the last (settled) interval
    const Transmissibility t = transmissibility(linearize(c, rpm), c);
    EXPECT_NEAR(t.gppp_sampled, simulated, 0.015 * simulated) << rpm << " rpm";
  }
}

TEST(Frequency, SetPointStepMatchesTheNonlinearSimulatorWithinOnePercentOfTheStep) {
  SimulationCase c;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = 600.0;
  c.run.duration = 0.3;
  c.run.print_interval = 0.1;
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 8;
  // ft on station A's set point. The linear model's error grows in proportion to the step (the
  // force law's curvature): 0.3% of the step at 0.0002 in, 0.7% at 0.0005 in, 1.5% at 0.001 in.
  const double step = 0.0002 / kInchesPerFoot;
  c.run.set_point_step = {step, 0.0, 0.0};
  GapRecorder recorder;
  simulate(c, &recorder);

  // Linear: z = (x, e_prev) deviations; e = C x - step; u = Ky e + Ke e_prev.
  const LinearModels m = linearize(c, 600.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12), memory = Eigen::VectorXd::Zero(6), shift = Eigen::VectorXd::Zero(6);
  shift[0] = step;
  double worst = 0.0;
  for (std::size_t k = 0; k < recorder.gap.size(); ++k) {
    const Eigen::VectorXd y = m.C * x;
    const double predicted = (m.point.equilibrium_gap[0] + y[0]) * kInchesPerFoot;
    worst = std::max(worst, std::abs(predicted - recorder.gap[k]));
    const Eigen::VectorXd e = y - shift;
    const Eigen::VectorXd u = m.control_gain_gap * e + m.control_gain_memory * memory;
    memory = e;
    x = m.Ad * x + m.Bd * u;
  }
  EXPECT_LT(worst, 0.01 * step * kInchesPerFoot) << "worst difference " << worst << " in";
  // A real response, not a null one: station A's gap moved by more than the step.
  double moved = 0.0;
  for (double g : recorder.gap) moved = std::max(moved, std::abs(g - recorder.gap.front()));
  EXPECT_GT(moved, step * kInchesPerFoot);
}

}  // namespace
}  // namespace amcd::linearize
