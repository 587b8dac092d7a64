// The linear models of the modal controller with its cross feedback: the simulation step's
// Jacobian against central differences of the nonlinear step, the sampled model against the
// step's eigenvalues, and the cross feedback's sign: +1 draws the tilt pair's nutation and
// precession branches together, -1 spreads them.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "amcd/linearize/linear_model.hpp"
#include "amcd/linearize/modes.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::linearize {
namespace {

using blocks::BlockDescription;
using blocks::BlockKind;
using blocks::ControllerDescription;

const double kPlantScale[12] = {1e-2, 1e-2, 10.0, 1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1.0, 1e-4, 1e-4, 1e-3};

// Modal axial control: translation the listing's PD, tilt_x a stiffer PD behind a low pass,
// tilt_y a PD and a lead-lag; the cross feedback on; the radial loops the listing's.
SimulationCase modal_case(double cross_gain, double sign) {
  SimulationCase c;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  const ControllerParameters& k = c.controller;
  ControllerDescription d = ControllerDescription::listing(k.axial_position_gain, k.axial_rate_gain,
                                                           k.radial_position_gain, k.radial_rate_gain);
  d.axial_modal = true;
  BlockDescription low_pass;
  low_pass.kind = BlockKind::kLowPass;
  low_pass.low_pass.frequency = 300.0;
  d.loops[1].blocks[0].pd = {7000.0, 22.0};
  d.loops[1].blocks.insert(d.loops[1].blocks.begin(), low_pass);
  BlockDescription lead;
  lead.kind = BlockKind::kLeadLag;
  lead.lead_lag = {60.0, 240.0, 1.0};
  d.loops[2].blocks[0].pd = {6500.0, 21.0};
  d.loops[2].blocks.insert(d.loops[2].blocks.begin(), lead);
  d.cross_feedback = blocks::CrossFeedbackParameters{cross_gain, sign};
  c.controller_blocks = d;
  c.run.rpm_initial = c.run.rpm_final = 600.0;
  return c;
}

Eigen::VectorXd step_point(const SimulationCase& c, const LinearModels& m) {
  std::vector<double> z(m.point.state.begin(), m.point.state.end());
  if (c.run.integrator == Integrator::kAdamsBashforth2) z.insert(z.end(), m.point.derivative.begin(), m.point.derivative.end());
  z.insert(z.end(), m.point.controller_state.begin(), m.point.controller_state.end());
  return Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
}

TEST(ModalLinear, StepJacobianWithCrossFeedbackAgreesWithCentralDifferences) {
  const SimulationCase c = modal_case(0.08, 1.0);
  ASSERT_TRUE(c.controller_blocks->runs_modal());
  const LinearModels m = linearize(c, 600.0);
  const Eigen::VectorXd z0 = step_point(c, m);
  const int n = static_cast<int>(z0.size());
  ASSERT_EQ(m.simulation.rows(), n);
  ASSERT_EQ(static_cast<int>(m.simulation_layout.names.size()), n);
  EXPECT_EQ(m.simulation_layout.names[n - 1], "axial.modal.cross_feedback.qy_prev");
  EXPECT_EQ(m.simulation_layout.names[24], "axial.modal.translation.pd.x0");
  Eigen::MatrixXd numeric(n, n);
  for (int k = 0; k < n; ++k) {
    double h = k < 12 ? 1e-4 * kPlantScale[k] : k < 24 ? 1e-2 * std::max(1.0, std::abs(z0[k]))
               : m.simulation_layout.units[k] == "A" ? 1e-4 : 1e-8;
    Eigen::VectorXd zp = z0, zm = z0;
    zp[k] += h, zm[k] -= h;
    numeric.col(k) = (simulation_step(c, zp, m.point.current) - simulation_step(c, zm, m.point.current)) / (2 * h);
  }
  for (int j = 0; j < n; ++j) {
    const double scale = std::max(m.simulation.col(j).norm(), 1e-300);
    EXPECT_LE((m.simulation.col(j) - numeric.col(j)).norm(), 1e-6 * scale + 1e-12)
        << "column " << j << " " << m.simulation_layout.names[j];
  }
  // The cross feedback's states enter the step: their columns carry the gain.
  EXPECT_GT(m.simulation.col(n - 1).norm(), 0.0);
  // The operating point is the step's fixed point (spin angle and rate apart).
  const Eigen::VectorXd z1 = simulation_step(c, z0, m.point.current);
  for (int k : m.simulation_layout.kept) {
    const double size = k < 12 ? kPlantScale[k] : (m.simulation_layout.units[k] == "A" ? 1.0 : 1e-4);
    EXPECT_NEAR(z1[k], z0[k], 1e-9 * (std::abs(z0[k]) + size)) << m.simulation_layout.names[k];
  }
}

double eigenvalue_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::VectorXcd ea = a.eigenvalues(), eb = b.eigenvalues();
  EXPECT_EQ(ea.size(), eb.size());
  double worst = 0.0;
  for (int i = 0; i < ea.size(); ++i) {
    double nearest = 1e300;
    for (int j = 0; j < eb.size(); ++j) nearest = std::min(nearest, std::abs(ea[i] - eb[j]));
    worst = std::max(worst, nearest);
  }
  return worst;
}

TEST(ModalLinear, SampledModelHasTheSimulationStepsEigenvalues) {
  SimulationCase c = modal_case(0.08, 1.0);
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 4;
  const LinearModels m = linearize(c, 600.0);
  const ModelMatrix sampled = model_matrix(m, ModelKind::kSampled), simulation = model_matrix(m, ModelKind::kSimulation);
  ASSERT_EQ(sampled.names, simulation.names);
  EXPECT_LT(eigenvalue_distance(sampled.matrix, simulation.matrix), 1e-6);
  EXPECT_FALSE(analyse(sampled, c).unstable);
}

// The spread (Hz) between the tilt pair's two whirl branches: the largest minus the smallest
// frequency of the continuous model's lightly damped modes between 1 and 60 Hz.
double tilt_branch_spread(const SimulationCase& c, double rpm) {
  const LinearModels m = linearize(c, rpm);
  const Eigen::VectorXcd e = model_matrix(m, ModelKind::kContinuous).matrix.eigenvalues();
  double low = 1e300, high = 0.0;
  for (int i = 0; i < e.size(); ++i) {
    const double f = std::abs(e[i].imag()) / (2.0 * blocks::kPi);
    if (f < 1.0 || f > 60.0) continue;
    low = std::min(low, f), high = std::max(high, f);
  }
  return high - low;
}

TEST(ModalLinear, CrossFeedbackSignPlusOneCancelsTheGyroscopicSplit) {
  const double none = tilt_branch_spread(modal_case(0.0, 1.0), 900.0);
  const double cancel = tilt_branch_spread(modal_case(0.08, 1.0), 900.0);
  const double add = tilt_branch_spread(modal_case(0.08, -1.0), 900.0);
  EXPECT_LT(cancel, none);
  EXPECT_GT(add, none);
}

}  // namespace
}  // namespace amcd::linearize
