// Frequency response: ISO zones, margins checked by closing the loop at the margin, warp
// transmissibility and a set-point step against the nonlinear simulator.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "amcd/linearize/frequency.hpp"
#include "amcd/linearize/modes.hpp"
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

// L(s) = K / (s + 1)^3 in controllable canonical form: a loop whose margins have closed forms.
LoopModel third_order_lag(double gain) {
  LoopModel l;
  l.loop = "test";
  l.A = Eigen::MatrixXd::Zero(3, 3);
  l.A(0, 1) = l.A(1, 2) = 1.0;
  l.A.row(2) << -1.0, -3.0, -3.0;  // (s + 1)^3 = s^3 + 3 s^2 + 3 s + 1
  l.B = Eigen::MatrixXd::Zero(3, 1);
  l.B(2, 0) = 1.0;
  l.C = Eigen::MatrixXd::Zero(1, 3);
  l.C(0, 0) = gain;
  return l;
}

TEST(Frequency, MarginsOfAThirdOrderLagHaveTheirClosedForms) {
  // arg L = -3 atan(w) = -180 deg at w = sqrt(3), where |L| = K / 8: GM = 8 / K.
  // |L| = 1 at w = sqrt(K^(2/3) - 1); PM = 180 - 3 atan(w) deg.
  const double pi = std::acos(-1.0);
  const double K = 2.0;
  const LoopModel l = third_order_lag(K);
  const std::vector<double> grid = frequency_grid(10.0, 400);
  std::vector<double> search{0.0};
  search.insert(search.end(), grid.begin(), grid.end());
  std::vector<std::complex<double>> L;
  for (double f : search) L.push_back(l.evaluate(f));
  EXPECT_NEAR(std::abs(L[0] - K), 0.0, 1e-12);  // L(0) = K
  const LoopMargins m = loop_margins(l, search, L);
  ASSERT_TRUE(m.gain_margin_db && m.phase_crossover_hz && m.phase_margin_deg && m.gain_crossover_hz);
  EXPECT_NEAR(*m.gain_margin_db, 20.0 * std::log10(8.0 / K), 1e-9);
  EXPECT_NEAR(*m.phase_crossover_hz, std::sqrt(3.0) / (2.0 * pi), 1e-9);
  ASSERT_TRUE(m.gain_margin_upper_db);
  EXPECT_EQ(*m.gain_margin_upper_db, *m.gain_margin_db);
  EXPECT_FALSE(m.gain_margin_lower_db);  // a stable open loop: lowering the gain never destabilizes it
  const double wc = std::sqrt(std::pow(K, 2.0 / 3.0) - 1.0);
  EXPECT_NEAR(*m.gain_crossover_hz, wc / (2.0 * pi), 1e-9);
  EXPECT_NEAR(*m.phase_margin_deg, 180.0 - 3.0 * std::atan(wc) * 180.0 / pi, 1e-7);
  // K = 0.5: |L| < 1 everywhere, so no gain crossover and no phase margin (a '-' in the report).
  const LoopModel small = third_order_lag(0.5);
  std::vector<std::complex<double>> Ls;
  for (double f : search) Ls.push_back(small.evaluate(f));
  const LoopMargins ms = loop_margins(small, search, Ls);
  EXPECT_FALSE(ms.phase_margin_deg);
  EXPECT_FALSE(ms.gain_crossover_hz);
  ASSERT_TRUE(ms.gain_margin_db);
  EXPECT_NEAR(*ms.gain_margin_db, 20.0 * std::log10(16.0), 1e-9);
}

TEST(Frequency, TheGridIsLogSpacedFromAHundredthOfAHertzToTheNyquistFrequency) {
  const std::vector<double> g = frequency_grid(1000.0, 501);
  ASSERT_EQ(g.size(), 501u);
  EXPECT_DOUBLE_EQ(g.front(), kLowestFrequencyHz);
  EXPECT_EQ(g.back(), 1000.0);
  for (std::size_t i = 2; i < g.size(); ++i) EXPECT_NEAR(g[i] / g[i - 1], g[1] / g[0], 1e-9);
  SimulationCase c;
  c.run.time_step = 0.0005;
  const LinearModels m = linearize(c, 500.0);
  const auto loops = loop_responses(m, ModelKind::kContinuous, 300);
  ASSERT_EQ(loops[0].frequency_hz.size(), 300u);
  EXPECT_EQ(loops[0].frequency_hz.back(), 1000.0);
  EXPECT_EQ(loops[0].loop_response.size(), 300u);
  for (std::size_t i = 0; i < 300; i += 37) {
    const std::complex<double> L = loops[0].loop_response[i];
    EXPECT_NEAR(std::abs(loops[0].sensitivity_response[i] - 1.0 / (1.0 + L)), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(loops[0].loop_gain[i], std::abs(L));
  }
}

// Eigenvalues of a loop closed by unit negative feedback: A - B C / (1 + D).
Eigen::VectorXcd closed_poles(const LoopModel& l) {
  return Eigen::MatrixXd(l.A - l.B * l.C / (1.0 + l.D)).eigenvalues();
}

double distance_to_nearest(const Eigen::VectorXcd& set, std::complex<double> v) {
  double best = INFINITY;
  for (int i = 0; i < set.size(); ++i) best = std::min(best, std::abs(set[i] - v));
  return best;
}

TEST(Frequency, EachLoopClosedAgainIsTheWholeClosedLoop) {
  SimulationCase c;
  c.run.time_step = 0.001;
  const LinearModels m = linearize(c, 700.0);
  const ReducedPlant plant = reduced_plant(m);
  const Eigen::VectorXcd continuous = plant.A_closed.eigenvalues();
  const Eigen::VectorXcd sampled = model_matrix(m, ModelKind::kSampled).matrix.eigenvalues();
  for (int j = 0; j < 6; ++j) {
    const LoopModel lc = loop_model(m, ModelKind::kContinuous, j), ls = loop_model(m, ModelKind::kSampled, j);
    EXPECT_EQ(lc.loop, loop_names()[j]);
    EXPECT_EQ(lc.state_names.size(), static_cast<std::size_t>(lc.A.rows()));
    EXPECT_EQ(ls.state_names.size(), static_cast<std::size_t>(ls.A.rows()));
    EXPECT_TRUE(ls.discrete);
    EXPECT_EQ(ls.dt, 0.001);
    const Eigen::VectorXcd pc = closed_poles(lc), ps = closed_poles(ls);
    ASSERT_EQ(pc.size(), continuous.size());
    ASSERT_EQ(ps.size(), sampled.size());
    for (int i = 0; i < pc.size(); ++i)
      EXPECT_LT(distance_to_nearest(continuous, pc[i]), 1e-6 * std::max(1.0, std::abs(pc[i]))) << lc.loop;
    for (int i = 0; i < ps.size(); ++i) EXPECT_LT(distance_to_nearest(sampled, ps[i]), 1e-8) << ls.loop;
  }
}

TEST(Frequency, AtTheMarginsCrossoversTheLoopPassesThroughMinusOne) {
  SimulationCase c;
  c.run.time_step = 0.001;
  const LinearModels m = linearize(c, 600.0);
  const double pi = std::acos(-1.0);
  int without_phase_crossover = 0;
  for (ModelKind kind : {ModelKind::kContinuous, ModelKind::kSampled}) {
    const auto loops = loop_responses(m, kind, 800);
    for (int j = 0; j < 6; ++j) {
      const LoopResponse& r = loops[j];
      const LoopModel l = loop_model(m, kind, j);
      const LoopMargins& g = r.margins;
      if (!g.gain_margin_db) {
        // No phase crossover (a '-'): by Nyquist, no positive gain factor destabilizes the loop.
        EXPECT_FALSE(g.phase_crossover_hz || g.gain_margin_upper_db || g.gain_margin_lower_db) << r.loop;
        for (double factor : {0.02, 0.1, 0.5, 2.0, 10.0, 50.0}) {
          const Eigen::VectorXcd poles = Eigen::MatrixXd(l.A - factor * l.B * l.C).eigenvalues();
          for (int i = 0; i < poles.size(); ++i) {
            if (l.discrete) EXPECT_LT(std::abs(poles[i]), 1.0) << r.loop << " x" << factor;
            else EXPECT_LT(poles[i].real(), 0.0) << r.loop << " x" << factor;
          }
        }
        ++without_phase_crossover;
      } else {
      // Gain scaled by the margin at the phase crossover: L = -1 there.
      const std::complex<double> at_pc = std::pow(10.0, *g.gain_margin_db / 20.0) * l.evaluate(*g.phase_crossover_hz);
      EXPECT_NEAR(std::abs(at_pc + 1.0), 0.0, 1e-7) << r.loop;
      // The nearest of the gain margins to 0 dB, of either sign.
      for (const auto& other : {g.gain_margin_upper_db, g.gain_margin_lower_db})
        if (other) {
          EXPECT_LE(std::abs(*g.gain_margin_db), std::abs(*other)) << r.loop;
        }
      EXPECT_TRUE(g.gain_margin_db == g.gain_margin_upper_db || g.gain_margin_db == g.gain_margin_lower_db);
      }
      // Phase lag PM at the gain crossover: L e^{-j PM} = -1.
      ASSERT_TRUE(g.phase_margin_deg && g.gain_crossover_hz) << r.loop;
      const std::complex<double> at_gc =
          l.evaluate(*g.gain_crossover_hz) * std::polar(1.0, -*g.phase_margin_deg * pi / 180.0);
      EXPECT_NEAR(std::abs(at_gc + 1.0), 0.0, 1e-7) << r.loop;
      // The |S|-peak circle touches the curve: min over the grid of |1 + L| is not below its radius.
      double nearest = INFINITY;
      for (const auto& L : r.loop_response) nearest = std::min(nearest, std::abs(1.0 + L));
      EXPECT_GE(nearest, r.stability_margin * (1.0 - 1e-9)) << r.loop;
      EXPECT_NEAR(nearest, r.stability_margin, 0.02 * r.stability_margin) << r.loop;
      EXPECT_EQ(r.gain_margin_upper_db, g.gain_margin_upper_db);
      EXPECT_EQ(r.phase_margin_deg, g.phase_margin_deg);
    }
  }
  EXPECT_LT(without_phase_crossover, 12);  // the gain-margin checks ran on some loops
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

// The largest difference between station A's gap in the nonlinear simulator and in the linear
// (sampled) model after a set-point step of `step_in` on station A, as a fraction of the step:
// 600 rpm, no warp, constant speed, 0.3 s, the simulator with RK4 and 8 substeps (near the
// exact hold the sampled model assumes).
double set_point_step_difference(double step_in) {
  SimulationCase c;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = 600.0;
  c.run.duration = 0.3;
  c.run.print_interval = 0.1;
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 8;
  const double step = step_in / kInchesPerFoot;  // ft on station A's set point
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
  // A real response, not a null one: station A's gap moved by more than the step.
  double moved = 0.0;
  for (double g : recorder.gap) moved = std::max(moved, std::abs(g - recorder.gap.front()));
  EXPECT_GT(moved, step_in) << step_in << " in";
  return worst / step_in;
}

// docs/guide/linearize.md, Set-point steps: the linear (sampled) model's response to a 0.0002 in
// step matches the nonlinear simulator's within 0.3% of the step (measured 0.295%), and the
// difference grows in proportion to the step (the force law's curvature): 1.5% at 0.001 in
// (measured 1.48%).
TEST(Frequency, SetPointStepMatchesTheNonlinearSimulatorWithinAFewTenthsOfAPercentOfTheStep) {
  EXPECT_LT(set_point_step_difference(0.0002), 0.004);
  const double large = set_point_step_difference(0.001);
  EXPECT_LT(large, 0.02);
  EXPECT_GT(large, 0.01);  // it does grow with the step
}

// docs/validation.md, Known limits ("The listing's radial loops sit in ISO 14839-3 zone D"): with
// the listing's gains and radial force resolution, radial C's sampled-loop sensitivity peaks at
// 5.38 (14.6 dB), zone D, the largest of the six loops, at every spin rate from 0 rpm: the radial
// loops do not depend on the spin (checked at 0, 560 and 1000 rpm; 300 grid points find the same
// peak as the default 1200, refined between them).
TEST(Frequency, ListingsRadialCLoopIsInIsoZoneDAtEverySpinRate) {
  SimulationCase c;
  std::array<double, 3> at_rest{};  // radial A, B, C peaks at 0 rpm
  for (double rpm : {0.0, 560.0, 1000.0}) {
    const std::vector<LoopResponse> loops = loop_responses(linearize(c, rpm), ModelKind::kSampled, 300);
    ASSERT_EQ(loops.size(), 6u);
    for (int j = 3; j < 6; ++j) {
      if (rpm == 0.0) at_rest[j - 3] = loops[j].peak;
      EXPECT_NEAR(loops[j].peak, at_rest[j - 3], 1e-9 * at_rest[j - 3]) << loops[j].loop << " at " << rpm << " rpm";
    }
    const LoopResponse& radial_c = loops[5];
    ASSERT_EQ(radial_c.loop, "radial C");
    EXPECT_NEAR(radial_c.peak, 5.38, 0.01) << rpm << " rpm";
    EXPECT_NEAR(20.0 * std::log10(radial_c.peak), 14.6, 0.05) << rpm << " rpm";
    EXPECT_EQ(radial_c.zone, 'D') << rpm << " rpm";
    for (int j = 0; j < 5; ++j) {
      EXPECT_LT(loops[j].peak, radial_c.peak) << loops[j].loop << " at " << rpm << " rpm";
      EXPECT_NE(loops[j].zone, 'D') << loops[j].loop << " at " << rpm << " rpm";
    }
  }
}

}  // namespace
}  // namespace amcd::linearize
