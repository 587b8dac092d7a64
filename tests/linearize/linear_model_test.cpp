// The linear models against the nonlinear functions they differentiate: central finite
// differences, the simulator's equilibrium, the matrix exponential, and the neutral states.
#include <gtest/gtest.h>

#include <cmath>

#include "amcd/linearize/linear_model.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::linearize {
namespace {

// Central differences: step h_i = 1e-4 * (typical size of variable i); agreement per column
// within kTolerance of the column's norm (truncation ~h^2, rounding ~eps/h: both far below).
constexpr double kRelativeStep = 1e-4;
constexpr double kTolerance = 1e-6;

// Typical sizes of H1..H3, P1..P3, TH1..TH3, X1..X3 and of the currents (listing units).
const double kStateScale[12] = {1e-2, 1e-2, 10.0, 1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1.0, 1e-4, 1e-4, 1e-3};
constexpr double kCurrentScale = 1.0;    // A
constexpr double kWarpScale = 1e-3;      // ft

void expect_columns_near(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& numeric, const char* what) {
  ASSERT_EQ(exact.rows(), numeric.rows());
  ASSERT_EQ(exact.cols(), numeric.cols());
  for (int j = 0; j < exact.cols(); ++j) {
    const double scale = std::max(exact.col(j).norm(), 1e-300);
    EXPECT_LE((exact.col(j) - numeric.col(j)).norm(), kTolerance * scale + 1e-12)
        << what << " column " << j << "\nexact " << exact.col(j).transpose() << "\nnumeric " << numeric.col(j).transpose();
  }
}

// A generic state off the equilibrium: tilted, displaced, moving, spinning.
StateVector<double> generic_state(const SimulationCase& c) {
  StateVector<double> x{};
  x[kH1] = 0.02, x[kH2] = -0.015, x[kH3] = c.plant.rim.inertia_polar * 80.0;
  x[kP1] = 0.003, x[kP2] = -0.002, x[kP3] = 0.001;
  x[kTH1] = 2e-4, x[kTH2] = -1.5e-4, x[kTH3] = 0.7;
  x[kX1] = 1e-4, x[kX2] = -5e-5, x[kX3] = 0.0016;
  return x;
}

TEST(LinearModel, PlantJacobiansAgreeWithCentralDifferences) {
  SimulationCase c;
  c.plant.radial_resolution = RadialResolution::kListing;
  const StateVector<double> x = generic_state(c);
  const CurrentVector<double> u{3.0, -2.0, 1.5, 0.5, -0.4, 0.3};
  const std::array<double, 3> d{1e-4, -2e-4, 5e-5};
  // Jacobians at d != 0 need the warp inputs too: compare at d = 0 (the linearization's
  // point) for E and F, and at the generic (x, u) for A, B, C.
  const PlantJacobians j = plant_jacobians(c, x, u);
  Eigen::MatrixXd A(12, 12), B(12, 6), E(12, 3), C(6, 12), F(6, 3);
  const std::array<double, 3> zero{};
  auto f = [&](const StateVector<double>& xs, const CurrentVector<double>& us, const std::array<double, 3>& ds) {
    return plant_derivative(c, xs, us, ds);
  };
  for (int k = 0; k < 12; ++k) {
    const double h = kRelativeStep * kStateScale[k];
    StateVector<double> xp = x, xm = x;
    xp[k] += h, xm[k] -= h;
    const auto fp = f(xp, u, zero), fm = f(xm, u, zero);
    for (int i = 0; i < 12; ++i) A(i, k) = (fp[i] - fm[i]) / (2 * h);
  }
  for (int k = 0; k < 6; ++k) {
    const double h = kRelativeStep * kCurrentScale;
    CurrentVector<double> up = u, um = u;
    up[k] += h, um[k] -= h;
    const auto fp = f(x, up, zero), fm = f(x, um, zero);
    for (int i = 0; i < 12; ++i) B(i, k) = (fp[i] - fm[i]) / (2 * h);
  }
  for (int k = 0; k < 3; ++k) {
    const double h = kRelativeStep * kWarpScale;
    std::array<double, 3> dp = zero, dm = zero;
    dp[k] += h, dm[k] -= h;
    const auto fp = f(x, u, dp), fm = f(x, u, dm);
    for (int i = 0; i < 12; ++i) E(i, k) = (fp[i] - fm[i]) / (2 * h);
  }
  expect_columns_near(j.A, A, "A");
  expect_columns_near(j.B, B, "B");
  expect_columns_near(j.E, E, "E");
  (void)d;
  // Gaps are linear in the state and the warp inputs: C and F from differences of the gaps.
  for (int k = 0; k < 12; ++k) {
    const double h = kRelativeStep * kStateScale[k];
    StateVector<double> xp = x, xm = x;
    xp[k] += h, xm[k] -= h;
    SimulationCase flat = c;
    flat.plant.warp.axial_amplitude = flat.plant.warp.radial_amplitude = 0.0;
    const Gaps<double> gp = bearing_gaps(flat.plant, xp), gm = bearing_gaps(flat.plant, xm);
    for (int i = 0; i < 3; ++i) {
      C(i, k) = (gp.axial[i] - gm.axial[i]) / (2 * h);
      C(3 + i, k) = (gp.radial[i] - gm.radial[i]) / (2 * h);
    }
  }
  expect_columns_near(j.C, C, "C");
  EXPECT_EQ(j.D.norm(), 0.0);
  // F: the sensors see the warp at the station centres: cos(w), sin(w) of the centre phases.
  const Geometry& g = geometry();
  for (int st = 0; st < 3; ++st) {
    EXPECT_NEAR(j.F(st, 0), g.centres.warp_cos[st], 1e-15);
    EXPECT_NEAR(j.F(st, 1), g.centres.warp_sin[st], 1e-15);
    EXPECT_EQ(j.F(3 + st, 2), 1.0);
  }
}

// The simulation step's fixed point z0 = (x0, [f_prev = f(x0),] e_prev = e(x0)), with the gaps
// of the rim's mean shape (the warp plays no part in the model).
Eigen::VectorXd step_fixed_point(const SimulationCase& c, const LinearModels& m) {
  const int n = static_cast<int>(m.simulation.rows());
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < 12; ++i) z0[i] = m.point.state[i];
  const bool ab2 = c.run.integrator == Integrator::kAdamsBashforth2;
  if (ab2)
    for (int i = 0; i < 12; ++i) z0[12 + i] = m.point.derivative[i];
  SimulationCase flat = c;
  flat.plant.warp.axial_amplitude = flat.plant.warp.radial_amplitude = 0.0;
  const Gaps<double> gf = bearing_gaps(flat.plant, m.point.state);
  for (int st = 0; st < 3; ++st) {
    z0[(ab2 ? 24 : 12) + st] = gf.axial[st] - c.controller.set_point[st];
    z0[(ab2 ? 27 : 15) + st] = gf.radial[st];
  }
  return z0;
}

void check_step_jacobian(const SimulationCase& c) {
  const LinearModels m = linearize(c, 700.0);
  const int n = static_cast<int>(m.simulation.rows());
  const bool ab2 = c.run.integrator == Integrator::kAdamsBashforth2;
  const Eigen::VectorXd z0 = step_fixed_point(c, m);
  Eigen::MatrixXd numeric(n, n);
  for (int k = 0; k < n; ++k) {
    // The step is linear in f_prev (AB2), so a large step there costs no truncation error.
    const double h = k < 12 ? kRelativeStep * kStateScale[k] : (ab2 && k < 24 ? 1e-2 * std::max(1.0, std::abs(z0[k])) : kRelativeStep * 1e-4);
    Eigen::VectorXd zp = z0, zm = z0;
    zp[k] += h, zm[k] -= h;
    numeric.col(k) = (simulation_step(c, zp) - simulation_step(c, zm)) / (2 * h);
  }
  expect_columns_near(m.simulation, numeric, "simulation step");
  // The step maps the fixed point to itself apart from the spin angle and spin rate.
  const Eigen::VectorXd z1 = simulation_step(c, z0);
  // (to the equilibrium's own residual, ~1e-12 lb, times the step)
  for (int k : m.simulation_layout.kept) EXPECT_NEAR(z1[k], z0[k], 1e-9 * (std::abs(z0[k]) + kStateScale[k % 12])) << k;
}

TEST(LinearModel, SimulationStepJacobianAgreesWithCentralDifferencesAb2) {
  SimulationCase c;
  c.run.time_step = 0.002;
  check_step_jacobian(c);
}

TEST(LinearModel, SimulationStepJacobianAgreesWithCentralDifferencesRk4Substeps) {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 3;
  check_step_jacobian(c);
}

TEST(LinearModel, SimulationStepJacobianAgreesWithCentralDifferencesAb2Substeps) {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.substeps = 2;
  check_step_jacobian(c);
}

// The simulation-step model against simulate() itself: a small set-point step at a constant
// spin rate, propagated by the step Jacobian, z+ = Phi z + Gamma dSP, predicts the simulator's
// own sampled gaps over a second of samples. Gamma is the step's response to the set point
// (a difference of the same step function). Returns the largest mismatch over the peak
// response: if the first-order terms agree, only the O(dSP^2) nonlinearity is left, so this
// ratio is proportional to dSP.
double step_model_mismatch(SimulationCase c, double set_point_step /* ft */) {
  constexpr double rpm = 400.0;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  c.plant.spin_torque = 0.0;
  c.run.rpm_initial = rpm;
  c.run.duration = 1.0;
  c.run.print_interval = 0.5;
  const LinearModels m = linearize(c, rpm);
  const int n = static_cast<int>(m.simulation.rows());
  const Eigen::VectorXd z0 = step_fixed_point(c, m);
  const Gaps<double> g0 = bearing_gaps(c.plant, m.point.state);
  SimulationCase stepped = c;
  stepped.controller.set_point[0] += set_point_step;
  const Eigen::VectorXd gamma = simulation_step(stepped, z0) - simulation_step(c, z0);  // Gamma * dSP

  struct Recorder : SimulationObserver {
    std::vector<std::array<double, 3>> axial_gap;  // in
    long history_every() const override { return 1; }
    void on_sample(const SampleRecord& s) override { axial_gap.push_back(s.axial_gap); }
  } recorder;
  SimulationCase run = c;
  run.run.set_point_step[0] = set_point_step;
  const SimulationResult r = simulate(run, &recorder);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_GE(recorder.axial_gap.size(), static_cast<std::size_t>(0.99 * c.run.duration / c.run.time_step));

  Eigen::VectorXd dz = Eigen::VectorXd::Zero(n);
  double peak = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < recorder.axial_gap.size(); ++k) {
    const Eigen::VectorXd predicted = m.C * dz.head(12);  // gap deviations, ft
    for (int st = 0; st < 3; ++st) {
      const double simulated = recorder.axial_gap[k][st] / kInchesPerFoot - g0.axial[st];
      peak = std::max(peak, std::abs(simulated));
      worst = std::max(worst, std::abs(simulated - predicted[st]));
    }
    Eigen::VectorXd next = m.simulation * dz + gamma;
    for (int i : m.simulation_layout.neutral) next[i] = 0.0;  // spin angle and rate: decoupled
    dz = next;
  }
  EXPECT_GT(peak, 0.3 * set_point_step);  // the step moved the rim
  return worst / peak;
}

void check_step_model_predicts_the_simulator(const SimulationCase& c) {
  const double small = step_model_mismatch(c, 1e-8), larger = step_model_mismatch(c, 1e-7);
  EXPECT_LT(small, 1e-4);
  // Ten times the step, ten times the relative mismatch: nothing of first order is left.
  EXPECT_GT(larger / small, 7.0);
  EXPECT_LT(larger / small, 13.0);
}

TEST(LinearModel, SimulationStepModelPredictsTheSimulatorsResponseAb2) {
  SimulationCase c;
  check_step_model_predicts_the_simulator(c);
}

TEST(LinearModel, SimulationStepModelPredictsTheSimulatorsResponseRk4Substeps) {
  SimulationCase c;
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 2;
  c.run.time_step = 0.001;
  check_step_model_predicts_the_simulator(c);
}

TEST(LinearModel, OperatingPointIsTheSimulatorsEquilibrium) {
  SimulationCase c;
  c.run.rpm_final = 1.0;
  c.run.print_interval = 0.5;
  const SimulationResult run = simulate(c);
  const OperatingPoint p = operating_point(c, 500.0);
  for (int st = 0; st < 3; ++st) EXPECT_EQ(p.equilibrium_gap[st], run.equilibrium_gap[st]);
  EXPECT_FALSE(p.refined);
  EXPECT_LE(p.max_force_residual, kEquilibriumTolerance * c.plant.rim.weight());
  EXPECT_DOUBLE_EQ(p.state[kH3], c.plant.rim.inertia_polar * 500.0 * 2.0 * geometry().pi / 60.0);
  EXPECT_EQ(p.state[kX3], p.equilibrium_gap[0]);  // level rim, X3 = X30
  // The derivative vanishes except the spin: H3DT = spin torque, TH3DT = OMG3.
  for (int i = 0; i < 12; ++i) {
    if (i == kH3 || i == kTH3) continue;
    EXPECT_LE(std::abs(p.derivative[i]), 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(p.derivative[kH3], c.plant.spin_torque);
  EXPECT_NEAR(p.derivative[kTH3], p.spin_rate, 1e-12 * p.spin_rate);
}

TEST(LinearModel, PerStationSetPointsArePolishedToATrueEquilibrium) {
  SimulationCase c;
  c.controller.set_point = {0.020 / 12, 0.030 / 12, 0.025 / 12};
  const OperatingPoint p = operating_point(c, 300.0);
  EXPECT_TRUE(p.refined);
  EXPECT_LE(p.max_force_residual, kEquilibriumTolerance * c.plant.rim.weight());
  EXPECT_LE(p.max_torque_residual, kEquilibriumTolerance * c.plant.rim.weight() * c.plant.rim.radius);
  EXPECT_NE(p.state[kTH1], 0.0);  // unequal set points tilt the rim
  // Evaluated afresh from the nonlinear loads with the PD currents at rest: force and torques balance.
  SimulationCase flat = c;
  flat.plant.warp.axial_amplitude = flat.plant.warp.radial_amplitude = 0.0;
  const Gaps<double> g = bearing_gaps(flat.plant, p.state);
  for (int st = 0; st < 3; ++st)
    EXPECT_NEAR(p.current[st], -c.controller.axial_position_gain * (g.axial[st] - c.controller.set_point[st]), 1e-12);
  const BearingLoads<double> loads = bearing_loads(flat.plant, g, p.current);
  const double w = c.plant.rim.weight();
  EXPECT_NEAR(loads.force_z, w, kEquilibriumTolerance * w);
  EXPECT_NEAR(loads.torque_x, 0.0, kEquilibriumTolerance * w * c.plant.rim.radius);
  EXPECT_NEAR(loads.torque_y, 0.0, kEquilibriumTolerance * w * c.plant.rim.radius);
}

TEST(LinearModel, NoEquilibriumIsAClearError) {
  SimulationCase c;
  c.plant.rim.mass = 500.0;  // far beyond what the bearings can lift
  try {
    operating_point(c, 0.0);
    FAIL() << "expected LinearizationError";
  } catch (const LinearizationError& e) {
    EXPECT_NE(std::string(e.what()).find("equilibrium"), std::string::npos) << e.what();
  }
}

TEST(LinearModel, SampledModelIsTheExactZeroOrderHold) {
  SimulationCase c;
  c.run.time_step = 0.001;
  const LinearModels m = linearize(c, 800.0);
  // Integrate x' = A x + B u with u held, by RK4 with 2000 substeps, for unit initial states and inputs.
  auto integrate = [&](Eigen::VectorXd x, const Eigen::VectorXd& u) {
    const int n = 2000;
    const double h = m.dt / n;
    auto f = [&](const Eigen::VectorXd& s) { return Eigen::VectorXd(m.A * s + m.B * u); };
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  };
  Eigen::MatrixXd Ad(12, 12), Bd(12, 6);
  for (int k = 0; k < 12; ++k) Ad.col(k) = integrate(Eigen::VectorXd::Unit(12, k), Eigen::VectorXd::Zero(6));
  for (int k = 0; k < 6; ++k) Bd.col(k) = integrate(Eigen::VectorXd::Zero(12), Eigen::VectorXd::Unit(6, k));
  expect_columns_near(m.Ad, Ad, "Ad");
  expect_columns_near(m.Bd, Bd, "Bd");
  // The listing's PD law: u = -(Kp + Kd/dt) e + (Kd/dt) e_prev.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(m.control_gain_gap(i, i), -(m.position_gain(i, i) + m.rate_gain(i, i) / m.dt), 1e-9 * m.control_gain_gap.norm());
    EXPECT_NEAR(m.control_gain_memory(i, i), m.rate_gain(i, i) / m.dt, 1e-9 * m.control_gain_memory.norm());
  }
}

TEST(LinearModel, NeutralSpinStatesAreDecoupledSoLeavingThemOutKeepsTheEigenvalues) {
  SimulationCase c;
  const LinearModels m = linearize(c, 1200.0);
  for (const auto* pair : {&m.continuous_layout, &m.sampled_layout, &m.simulation_layout}) {
    const Eigen::MatrixXd& M = pair == &m.continuous_layout ? m.A_closed : pair == &m.sampled_layout ? m.sampled : m.simulation;
    for (int i : pair->kept)
      for (int j : pair->neutral) EXPECT_EQ(M(i, j), 0.0) << pair->names[i] << " <- " << pair->names[j];
  }
}

}  // namespace
}  // namespace amcd::linearize
