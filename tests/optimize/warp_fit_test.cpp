// The warp fit on synthetic data whose truth is known: per-interval tables of a spin-up not
// starting at zero with 2% noise, six-sensor time histories, several runs with sensor
// offsets; and bad data.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "amcd/model/geometry.hpp"
#include "amcd/optimize/warp_fit.hpp"
#include "test_support.hpp"

namespace amcd::optimize {
namespace {

using amcd::testing::temp_path;

SimulationCase spin_up(double axial_in) {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.print_interval = 2.0;
  c.run.rpm_initial = 300.0;
  c.run.rpm_final = 700.0;
  c.plant.warp.axial_amplitude = axial_in / kInchesPerFoot;
  return c;
}

const FittedParameter& parameter(const WarpFitResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

class IntervalFit : public ::testing::TestWithParam<std::tuple<double, unsigned long>> {};

TEST_P(IntervalFit, AxialAmplitudeWithinThreePercentAndFiveSigma) {
  const auto [truth, seed] = GetParam();
  const std::string path = temp_path("intervals_" + std::to_string(seed) + ".csv");
  SynthOptions s;
  s.noise_relative = 0.02;
  s.seed = seed;
  write_synthetic_data(spin_up(truth), s, path);
  const MeasuredRun data = read_measured(path, {"GPPP", "GPRMS"});  // TIME, RPM, GPPP, GPRMS only
  SimulationCase base = spin_up(0.005);                             // a wrong prior: the fit must move
  base.run.rpm_initial = 0.0;                                       // taken from the data's first row
  WarpFitOptions o;
  o.noise_relative = 0.02;
  const WarpFitResult r = fit_warp(base, {data}, o);
  const FittedParameter& a = parameter(r, "axial_warp");
  ASSERT_TRUE(a.stddev.has_value());
  EXPECT_NEAR(a.value, truth, 0.03 * truth);
  EXPECT_LE(std::abs(a.value - truth), 5.0 * *a.stddev);
  EXPECT_NEAR(r.runs[0].rpm_initial, 300.0, 1e-9);
  EXPECT_NEAR(r.residual_rms, 1.0, 0.3);  // the noise model fits
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Truths, IntervalFit,
                         ::testing::Values(std::make_tuple(0.006, 11ul), std::make_tuple(0.0035, 12ul)),
                         [](const auto& info) {  // axial_0_006_in_seed_11, axial_0_0035_in_seed_12
                           char inches[32];
                           std::snprintf(inches, sizeof inches, "%g", std::get<0>(info.param));
                           return "axial_" + amcd::testing::test_name(inches) + "_in_seed_" +
                                  std::to_string(std::get<1>(info.param));
                         });

// The interval fit's runs go through the batch simulator in batches split over the threads:
// one thread (one batch of the point and its two perturbed runs) and two threads (a batch of
// two beside a single run) give the same fit bit for bit, and the polynomial sin/cos the same
// to rounding.
TEST(WarpFit, IntervalFitIsTheSameOnOneAndTwoThreads) {
  const std::string path = temp_path("intervals_threads.csv");
  SynthOptions s;
  s.noise_relative = 0.02;
  s.seed = 21;
  write_synthetic_data(spin_up(0.0055), s, path);
  const MeasuredRun data = read_measured(path, {"GPPP", "GPRMS"});
  WarpFitOptions o;
  o.noise_relative = 0.02;
  o.threads = 1;
  const WarpFitResult one = fit_warp(spin_up(0.005), {data}, o);
  o.threads = 2;
  const WarpFitResult two = fit_warp(spin_up(0.005), {data}, o);
  const FittedParameter &a1 = parameter(one, "axial_warp"), &a2 = parameter(two, "axial_warp");
  EXPECT_EQ(a1.value, a2.value);
  ASSERT_TRUE(a1.stddev && a2.stddev);
  EXPECT_EQ(*a1.stddev, *a2.stddev);
  EXPECT_EQ(one.residual_rms, two.residual_rms);
  EXPECT_EQ(one.evaluations, two.evaluations);
  SimulationCase polynomial = spin_up(0.005);
  polynomial.plant.warp.trigonometry = Trigonometry::kPolynomial;
  const WarpFitResult three = fit_warp(polynomial, {data}, o);
  EXPECT_NEAR(parameter(three, "axial_warp").value, a1.value, 1e-10 * a1.value);
  std::remove(path.c_str());
}

// Two per-interval tables (two spin-ups) share the warp: at each point the first cost
// evaluation simulates both runs' point and perturbed cases in one set of batches. The fit
// finds the truth and is the same on one and two threads.
TEST(WarpFit, TwoIntervalRunsAreFittedTogetherTheSameOnAnyThreadCount) {
  const std::string a = temp_path("two_runs_a.csv"), b = temp_path("two_runs_b.csv");
  SynthOptions s;
  s.noise_relative = 0.02;
  s.seed = 31;
  write_synthetic_data(spin_up(0.0045), s, a);
  SimulationCase second = spin_up(0.0045);
  second.run.rpm_initial = 450.0, second.run.rpm_final = 650.0, second.run.print_interval = 1.0;
  s.seed = 32;
  write_synthetic_data(second, s, b);
  const std::vector<MeasuredRun> data{read_measured(a, {"GPPP", "GPRMS"}), read_measured(b, {"GPPP"})};
  WarpFitOptions o;
  o.noise_relative = 0.02;
  o.threads = 1;
  const WarpFitResult one = fit_warp(spin_up(0.005), data, o);
  o.threads = 2;
  const WarpFitResult two = fit_warp(spin_up(0.005), data, o);
  const FittedParameter& fitted = parameter(two, "axial_warp");
  ASSERT_TRUE(fitted.stddev.has_value());
  EXPECT_NEAR(fitted.value, 0.0045, 0.03 * 0.0045);
  EXPECT_LE(std::abs(fitted.value - 0.0045), 5.0 * *fitted.stddev);
  EXPECT_EQ(parameter(one, "axial_warp").value, fitted.value);
  EXPECT_EQ(one.evaluations, two.evaluations);
  ASSERT_EQ(two.runs.size(), 2u);
  EXPECT_NEAR(two.runs[1].rpm_initial, 450.0, 1e-9);
  for (const auto& p : {a, b}) std::remove(p.c_str());
}

// docs/validation.md, Known limits ("The warp fit is only as good as the model"), and
// experiments/warp_fit's model-mismatch table: data made with RK4 and fitted with the default
// AB2 give the axial warp about 11% high (measured +11.46%, residual RMS 2.89 against the
// noise model's 1), and fitted with RK4 they give it back (+0.11%, RMS 1.04). The experiment's
// interval case: dt 0.001 s, 300 -> 700 rpm printed every 2 s, axial warp 0.005 in, 2% relative
// noise (seed 1), GPPP and GPRMS fitted with the noise given. About 2 s, most of it the RK4 fit.
TEST(WarpFit, Rk4DataFittedWithAb2GiveTheAxialWarpAboutElevenPercentHigh) {
  const std::string path = temp_path("intervals_rk4.csv");
  SimulationCase truth = spin_up(0.005);
  truth.run.integrator = Integrator::kRungeKutta4;
  SynthOptions s;
  s.noise_relative = 0.02;
  s.seed = 1;
  write_synthetic_data(truth, s, path);
  const MeasuredRun data = read_measured(path, {"GPPP", "GPRMS"});
  WarpFitOptions o;
  o.noise_relative = 0.02;
  const WarpFitResult ab2 = fit_warp(spin_up(0.005), {data}, o);  // the default integrator
  const double ab2_error = parameter(ab2, "axial_warp").value / 0.005 - 1.0;
  EXPECT_GE(ab2_error, 0.08);
  EXPECT_LE(ab2_error, 0.15);
  EXPECT_NEAR(ab2.residual_rms, 2.89, 0.3);  // the mismatch shows in the residuals
  const WarpFitResult rk4 = fit_warp(truth, {data}, o);
  EXPECT_NEAR(parameter(rk4, "axial_warp").value, 0.005, 0.03 * 0.005);
  EXPECT_NEAR(rk4.residual_rms, 1.0, 0.3);
  std::remove(path.c_str());
}

TEST(WarpFit, EstimatedNoiseGivesAnHonestStandardDeviation) {
  const std::string path = temp_path("intervals_estimated.csv");
  SynthOptions s;
  s.noise = 2e-5;  // in, absolute
  s.seed = 5;
  write_synthetic_data(spin_up(0.005), s, path);
  const MeasuredRun data = read_measured(path, {"GPPP"});
  WarpFitOptions o;  // no noise given: estimated from the residuals
  const WarpFitResult r = fit_warp(spin_up(0.004), {data}, o);
  EXPECT_TRUE(r.noise_estimated);
  const FittedParameter& a = parameter(r, "axial_warp");
  ASSERT_TRUE(a.stddev.has_value());
  EXPECT_LE(std::abs(a.value - 0.005), 5.0 * *a.stddev);
  ASSERT_EQ(r.noise.size(), 1u);
  EXPECT_NEAR(r.noise[0].second, 2e-5, 0.3 * 2e-5);  // the estimated sigma is the injected one
  std::remove(path.c_str());
}

SimulationCase constant_speed(double rpm) {
  SimulationCase c;
  c.run.time_step = 0.0005;
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = rpm;
  c.run.duration = 1.5;
  c.run.print_interval = 0.5;
  c.plant.warp.axial_amplitude = 0.004 / kInchesPerFoot;
  c.plant.warp.radial_amplitude = 0.0015 / kInchesPerFoot;
  c.plant.warp.axial_phase = 30.0 * geometry().pi / 180;
  c.plant.warp.radial_phase = -50.0 * geometry().pi / 180;
  return c;
}

TEST(WarpFit, SixSensorHistoryGivesAmplitudesAndPhasesWithinTwoPercent) {
  const std::string path = temp_path("history.csv");
  SynthOptions s;
  s.kind = DataKind::kHistory;
  s.noise = 1e-4;  // in
  s.seed = 2;
  s.history_every = 4;
  write_synthetic_data(constant_speed(700.0), s, path);
  const MeasuredRun data = read_measured(path);
  EXPECT_EQ(data.columns.size(), 6u);
  SimulationCase base = constant_speed(700.0);
  base.plant.warp = WarpParameters{};  // start from the listing's defaults, phases 0
  WarpFitOptions o;
  o.fit_radial = true;
  o.fit_phase = true;
  o.noise = 1e-4;
  const WarpFitResult r = fit_warp(base, {data}, o);
  EXPECT_NEAR(parameter(r, "axial_warp").value, 0.004, 0.02 * 0.004);
  EXPECT_NEAR(parameter(r, "radial_warp").value, 0.0015, 0.02 * 0.0015);
  EXPECT_NEAR(parameter(r, "axial_warp_phase").value, 30.0, 0.02 * 30.0);
  EXPECT_NEAR(parameter(r, "radial_warp_phase").value, -50.0, 0.02 * 50.0);
  for (const auto& p : r.parameters) EXPECT_TRUE(p.stddev.has_value()) << p.name;
  EXPECT_TRUE(r.covariance_ok);
  EXPECT_EQ(r.correlation.rows(), 4);
  std::remove(path.c_str());
}

TEST(WarpFit, PhasesStartingFarOffStillConverge) {
  // Amplitude and phase are fitted as Cartesian components: no local minimum at zero
  // amplitude, whatever the starting phase.
  const std::string path = temp_path("history_far.csv");
  SynthOptions s;
  s.kind = DataKind::kHistory;
  s.noise = 1e-4;
  s.seed = 6;
  s.history_every = 4;
  write_synthetic_data(constant_speed(700.0), s, path);
  const MeasuredRun data = read_measured(path);
  for (const auto& [axial, radial] : {std::pair{-150.0, 120.0}, std::pair{180.0, 90.0}}) {
    SimulationCase base = constant_speed(700.0);
    base.plant.warp.axial_phase = axial * geometry().pi / 180;
    base.plant.warp.radial_phase = radial * geometry().pi / 180;
    WarpFitOptions o;
    o.fit_radial = o.fit_phase = true;
    o.noise = 1e-4;
    const WarpFitResult r = fit_warp(base, {data}, o);
    EXPECT_NEAR(parameter(r, "axial_warp").value, 0.004, 0.02 * 0.004) << axial;
    EXPECT_NEAR(parameter(r, "axial_warp_phase").value, 30.0, 0.6) << axial;
    EXPECT_NEAR(parameter(r, "radial_warp").value, 0.0015, 0.02 * 0.0015) << radial;
    EXPECT_NEAR(parameter(r, "radial_warp_phase").value, -50.0, 1.0) << radial;
  }
  std::remove(path.c_str());
}

TEST(WarpFit, LowNoiseGivesStandardDeviationsOfTheRightSize) {
  // 0.5% relative noise: the one-sample first row (GPPP, GPRMS zero to rounding) must not
  // dominate the weights (it is left out), so the reported sigma stays physical.
  const std::string path = temp_path("intervals_low.csv");
  SynthOptions s;
  s.noise_relative = 0.005;
  s.seed = 1;
  write_synthetic_data(spin_up(0.005), s, path);
  WarpFitOptions o;
  o.noise_relative = 0.005;
  const WarpFitResult r = fit_warp(spin_up(0.004), {read_measured(path, {"GPPP", "GPRMS"})}, o);
  const FittedParameter& a = parameter(r, "axial_warp");
  ASSERT_TRUE(a.stddev.has_value());
  EXPECT_GT(*a.stddev, 1e-7);
  EXPECT_LE(std::abs(a.value - 0.005), 4 * *a.stddev);
  EXPECT_NEAR(r.residual_rms, 1.0, 0.3);
  std::remove(path.c_str());
}

TEST(WarpFit, SeveralRunsShareTheWarpAndEachHasItsSensorOffsets) {
  const std::string a = temp_path("run_a.csv"), b = temp_path("run_b.csv"), shifted = temp_path("run_b_shifted.csv");
  SynthOptions s;
  s.kind = DataKind::kHistory;
  s.noise = 1e-4;
  s.history_every = 4;
  s.seed = 3;
  write_synthetic_data(constant_speed(700.0), s, a);
  s.seed = 4;
  write_synthetic_data(constant_speed(450.0), s, b);
  {  // sensor GAA of run b reads 0.0003 in high, GRB 0.0002 in low
    std::ifstream in(b);
    std::ofstream out(shifted);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line.rfind("TIME", 0) == 0) {
        out << line << "\n";
        continue;
      }
      auto cells = amcd::testing::split(line);
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.17g", std::stod(cells[2]) + 0.0003);
      cells[2] = buffer;
      std::snprintf(buffer, sizeof buffer, "%.17g", std::stod(cells[6]) - 0.0002);
      cells[6] = buffer;
      for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << "\n";
    }
  }
  SimulationCase base = constant_speed(700.0);
  base.plant.warp = WarpParameters{};
  WarpFitOptions o;
  o.fit_radial = o.fit_phase = o.fit_offsets = true;
  o.noise = 1e-4;
  const WarpFitResult r = fit_warp(base, {read_measured(a), read_measured(shifted)}, o);
  EXPECT_NE(r.linear_solver.find("SPARSE"), std::string::npos);
  EXPECT_NEAR(parameter(r, "axial_warp").value, 0.004, 0.02 * 0.004);
  EXPECT_NEAR(parameter(r, "radial_warp").value, 0.0015, 0.02 * 0.0015);
  ASSERT_EQ(r.runs.size(), 2u);
  ASSERT_EQ(r.runs[1].offsets.size(), 6u);
  const auto& gaa = r.runs[1].offsets[0];
  const auto& grb = r.runs[1].offsets[4];
  ASSERT_TRUE(gaa.stddev && grb.stddev);
  EXPECT_LE(std::abs(gaa.value - 0.0003), 4 * *gaa.stddev) << gaa.value;
  EXPECT_LE(std::abs(grb.value + 0.0002), 4 * *grb.stddev) << grb.value;
  EXPECT_LE(std::abs(r.runs[0].offsets[0].value), 4 * *r.runs[0].offsets[0].stddev);
  for (const auto& p : {a, b, shifted}) std::remove(p.c_str());
}

TEST(WarpFit, AnExtraThirdHarmonicIsRecovered) {
  const std::string path = temp_path("history_h3.csv");
  SimulationCase truth = constant_speed(700.0);
  truth.plant.warp.harmonic_count = 1;
  truth.plant.warp.harmonics[0] = {3, 0.001 / kInchesPerFoot, 40.0 * geometry().pi / 180};
  SynthOptions s;
  s.kind = DataKind::kHistory;
  s.noise = 1e-4;
  s.history_every = 4;
  s.seed = 8;
  write_synthetic_data(truth, s, path);
  SimulationCase base = constant_speed(700.0);
  WarpFitOptions o;
  o.fit_radial = true;
  o.harmonics = {3};
  o.noise = 1e-4;
  const WarpFitResult r = fit_warp(base, {read_measured(path)}, o);
  EXPECT_NEAR(parameter(r, "axial_warp_h3").value, 0.001, 0.02 * 0.001);
  EXPECT_NEAR(parameter(r, "axial_warp_h3_phase").value, 40.0, 0.02 * 40.0);
  EXPECT_NEAR(parameter(r, "axial_warp").value, 0.004, 0.02 * 0.004);
  std::remove(path.c_str());
}

TEST(WarpFit, SyntheticDataAreSeeded) {
  const std::string a = temp_path("s1.csv"), b = temp_path("s2.csv"), c = temp_path("s3.csv");
  SynthOptions s;
  s.noise_relative = 0.02;
  SimulationCase k = spin_up(0.005);
  k.run.rpm_final = 320;
  s.seed = 9;
  write_synthetic_data(k, s, a);
  write_synthetic_data(k, s, b);
  s.seed = 10;
  write_synthetic_data(k, s, c);
  EXPECT_EQ(amcd::testing::slurp(a), amcd::testing::slurp(b));
  EXPECT_NE(amcd::testing::slurp(a), amcd::testing::slurp(c));
  for (const auto& p : {a, b, c}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd::optimize
