// Modes: closed-form checks (free-rim nutation, gyroscopic split of a tilt stiffness),
// the assignment behind mode tracking, and tracking across a sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "amcd/linearize/campbell.hpp"
#include "amcd/linearize/modes.hpp"
#include "amcd/linearize/stiffness.hpp"
#include "amcd/model/geometry.hpp"

namespace amcd::linearize {
namespace {

TEST(Modes, FreeRimNutatesAtInertiaRatioTimesSpinAndWhirlsForward) {
  SimulationCase c;
  c.plant.bearings_enabled = false;
  const double omega = 2.0 * geometry().pi * 900.0 / 60.0;  // rad/s
  StateVector<double> x{};
  x[kH3] = c.plant.rim.inertia_polar * omega;
  const PlantJacobians j = plant_jacobians(c, x, CurrentVector<double>{});
  ModelMatrix tilt;
  tilt.names = {"H1", "H2", "TH1", "TH2"};
  const int index[4] = {kH1, kH2, kTH1, kTH2};
  tilt.matrix.resize(4, 4);
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) tilt.matrix(r, k) = j.A(index[r], index[k]);
  const ModalAnalysis a = analyse(tilt, c);
  const double nutation = c.plant.rim.inertia_polar / c.plant.rim.inertia_transverse * omega;  // (I3/I1)*OMG3
  int found = 0;
  for (const Mode& m : a.modes) {
    if (std::abs(m.s) < 1e-9 * nutation) continue;  // the two rigid tilt angles
    EXPECT_NEAR(m.s.real(), 0.0, 1e-12 * nutation);
    EXPECT_NEAR(std::abs(m.s.imag()), nutation, 1e-12 * nutation);
    EXPECT_EQ(m.label, "tilt nutation");
    ++found;
  }
  EXPECT_EQ(found, 2);
}

TEST(Modes, StationStiffnessesAreTheClosedFormDerivativesOfEquation42) {
  SimulationCase c;
  const OperatingPoint p = operating_point(c, 0.0);
  const BearingStiffness s = bearing_stiffness(c, p);
  const BearingParameters& b = c.plant.bearing;
  const double g = p.equilibrium_gap[0], i = p.current[0];
  // F = K1[((IB+I)/(X0-g))^2 - ((IB-I)/(X0+g))^2]:
  const double kx = 2 * b.axial_force_constant *
                    (std::pow(b.bias_current + i, 2) / std::pow(b.nominal_gap - g, 3) +
                     std::pow(b.bias_current - i, 2) / std::pow(b.nominal_gap + g, 3));
  const double ki = 2 * b.axial_force_constant *
                    ((b.bias_current + i) / std::pow(b.nominal_gap - g, 2) + (b.bias_current - i) / std::pow(b.nominal_gap + g, 2));
  for (int st = 0; st < 3; ++st) {
    EXPECT_NEAR(s.axial[st].position_stiffness, 4 * kx, 1e-12 * 4 * kx);
    EXPECT_NEAR(s.axial[st].current_gain, 4 * ki, 1e-12 * 4 * ki);
    EXPECT_NEAR(s.axial[st].closed_loop_stiffness, 4 * ki * c.controller.axial_position_gain - 4 * kx, 1e-9 * 4 * kx);
    EXPECT_NEAR(s.axial[st].closed_loop_damping, 4 * ki * c.controller.axial_rate_gain, 1e-12 * 4 * ki * 20);
  }
  // The rim's axial stiffness: three stations in parallel, open (-12 kx) and closed.
  EXPECT_NEAR(s.translational_open(2, 2), -12 * kx, 1e-9 * 12 * kx);
  EXPECT_NEAR(s.translational_closed(2, 2), 12 * (ki * c.controller.axial_position_gain - kx), 1e-9 * 12 * kx);
  EXPECT_NEAR(s.radial[0].closed_loop_stiffness, b.radial_current_gain * c.controller.radial_position_gain - b.radial_stiffness, 1e-9);
}

// docs/guide/linearize.md, Stiffnesses: at the listing's operating point (its equilibrium gap
// 0.0167 in, at rest and spinning) kx = 387.9 lb/in, ki = 2.927 lb/A and the closed-loop
// stiffness ki*KAA - kx = 1066.8 lb/in per station (measured 387.93, 2.9265, 1066.80).
TEST(Modes, StationStiffnessesAtTheListingsOperatingPointAreTheGuidesFigures) {
  SimulationCase c;
  for (double rpm : {0.0, 500.0}) {
    const LinearModels m = linearize(c, rpm);
    EXPECT_NEAR(m.point.equilibrium_gap[0] * kInchesPerFoot, 0.0167, 0.00005) << rpm << " rpm";
    const BearingStiffness s = bearing_stiffness(c, m.point);
    for (int st = 0; st < 3; ++st) {
      EXPECT_NEAR(s.axial[st].position_stiffness / kInchesPerFoot, 387.9, 0.1) << "station " << st << ", " << rpm << " rpm";
      EXPECT_NEAR(s.axial[st].current_gain, 2.927, 0.001) << "station " << st << ", " << rpm << " rpm";
      EXPECT_NEAR(s.axial[st].closed_loop_stiffness / kInchesPerFoot, 1066.8, 0.1) << "station " << st << ", " << rpm << " rpm";
    }
  }
}

TEST(Modes, GyroscopicSplitOfTheTiltModeMatchesTheClosedForm) {
  SimulationCase c;
  c.controller.axial_rate_gain = 0.0;  // undamped tilt: I1 w^2 -+ I3 OMG3 w - k = 0
  for (double rpm : {0.0, 400.0, 1500.0}) {
    const LinearModels m = linearize(c, rpm);
    const BearingStiffness s = bearing_stiffness(c, m.point);
    const Eigen::Matrix2d& k = s.tilt_closed;
    ASSERT_NEAR(k(0, 1), 0.0, 1e-9 * k(0, 0));
    ASSERT_NEAR(k(1, 0), 0.0, 1e-9 * k(0, 0));
    ASSERT_NEAR(k(0, 0), k(1, 1), 1e-9 * k(0, 0));  // isotropic: the split is the only effect
    const double i1 = c.plant.rim.inertia_transverse, i3 = c.plant.rim.inertia_polar;
    const double w3 = m.point.spin_rate;
    const double root = std::sqrt(i3 * i3 * w3 * w3 + 4 * i1 * k(0, 0));
    const double nutation = (i3 * w3 + root) / (2 * i1), precession = (root - i3 * w3) / (2 * i1);
    const ModalAnalysis a = analyse(model_matrix(m, ModelKind::kContinuous), c);
    std::vector<double> tilt;
    for (const Mode& mode : a.modes)
      if (mode.label.rfind("tilt", 0) == 0 && mode.s.imag() > 0) tilt.push_back(mode.s.imag());
    ASSERT_EQ(tilt.size(), 2u) << rpm;
    std::sort(tilt.begin(), tilt.end());
    EXPECT_NEAR(tilt[1], nutation, 1e-9 * nutation) << rpm;
    EXPECT_NEAR(tilt[0], precession, 1e-9 * nutation) << rpm;
    if (rpm > 0) {
      for (const Mode& mode : a.modes) {
        if (mode.s.imag() <= 0 || mode.label.rfind("tilt", 0) != 0) continue;
        EXPECT_EQ(mode.label, std::abs(mode.s.imag() - nutation) < 1e-6 * nutation ? "tilt nutation" : "tilt precession");
      }
    }
  }
}

TEST(Modes, StatesNoRimStateDrivesAreLeftOutOfTheLoop) {
  // X3 and a PD memory state driven by it; two weights that only turn (a rotation by 0.1 rad per
  // sample, |z| = 1) but drive X3; a third weight driven by the memory state.
  ModelMatrix m;
  m.discrete = true;
  m.names = {"X3", "axial.A.pd.x0", "axial.A.synchronous.x0", "axial.A.synchronous.x1", "axial.A.notch.x0"};
  m.units = {"ft", "ft", "A", "A", "A"};
  const double c = std::cos(0.1), s = std::sin(0.1);
  m.matrix = Eigen::MatrixXd::Zero(5, 5);
  m.matrix << 0.9, 0.01, 0.02, 0.03, 0.0,  //
      0.5, 0.0, 0.0, 0.0, 0.0,             //
      0.0, 0.0, c, s, 0.0,                 //
      0.0, 0.0, -s, c, 0.0,                //
      0.0, 0.3, 0.0, 0.0, 0.5;
  std::vector<std::string> held;
  double held_growth = 0.0;
  const ModelMatrix loop = moving_states(m, &held, &held_growth);
  EXPECT_EQ(held, (std::vector<std::string>{"axial.A.synchronous.x0", "axial.A.synchronous.x1"}));
  EXPECT_NEAR(held_growth, 1.0, 1e-15);
  EXPECT_EQ(loop.names, (std::vector<std::string>{"X3", "axial.A.pd.x0", "axial.A.notch.x0"}));
  // Block triangular: the loop's eigenvalues and the weights' together are the whole matrix's.
  Eigen::VectorXcd all = Eigen::EigenSolver<Eigen::MatrixXd>(m.matrix, false).eigenvalues();
  Eigen::VectorXcd kept = Eigen::EigenSolver<Eigen::MatrixXd>(loop.matrix, false).eigenvalues();
  int matched = 0;
  for (Eigen::Index i = 0; i < kept.size(); ++i)
    for (Eigen::Index j = 0; j < all.size(); ++j)
      if (std::abs(kept[i] - all[j]) < 1e-12) {
        ++matched;
        break;
      }
  EXPECT_EQ(matched, 3);
  // Once X3 drives the weights they are the loop's.
  m.matrix(2, 0) = 1e-6;
  held.clear();
  EXPECT_EQ(moving_states(m, &held).names.size(), 5u);
  EXPECT_TRUE(held.empty());
}

TEST(Modes, AssignmentIsTheMinimumCostPermutation) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 7;
    Eigen::MatrixXd cost(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) cost(i, j) = uniform(random);
    const std::vector<int> a = assign(cost);
    double mine = 0.0;
    std::vector<int> used(n, 0);
    for (int i = 0; i < n; ++i) mine += cost(i, a[i]), used[a[i]]++;
    for (int u : used) ASSERT_EQ(u, 1);
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    double best = 1e300;
    do {
      double total = 0.0;
      for (int i = 0; i < n; ++i) total += cost(i, p[i]);
      best = std::min(best, total);
    } while (std::next_permutation(p.begin(), p.end()));
    EXPECT_NEAR(mine, best, 1e-12) << "n = " << n;
  }
}

TEST(Modes, TrackingKeepsEachModeAcrossTheSweep) {
  SimulationCase c;
  CampbellOptions o;
  o.rpm_min = 0, o.rpm_max = 3000, o.rpm_step = 25;
  o.transmissibility = false;
  const CampbellResult r = campbell(c, o);
  // The solver's order is not an identity; the tracked id is. Follow the id that is the
  // forward nutation at the top speed back down: its frequency must fall smoothly to 0 rpm
  // and its label stay "tilt nutation" above 100 rpm.
  const auto& top = r.points.back().models[0].modes;
  int id = -1;
  double best = 0.0;
  for (const Mode& m : top)
    if (m.label == "tilt nutation" && m.s.imag() > best) best = m.s.imag(), id = m.id;
  ASSERT_GE(id, 0);
  double previous = 1e300;
  for (std::size_t i = r.points.size(); i-- > 0;) {
    const Mode* m = nullptr;
    for (const Mode& candidate : r.points[i].models[0].modes)
      if (candidate.id == id) m = &candidate;
    ASSERT_NE(m, nullptr);
    EXPECT_GT(m->s.imag(), 0.0) << r.rpms[i];
    EXPECT_LE(m->s.imag(), previous * (1 + 1e-9)) << r.rpms[i];  // nutation stiffens with spin
    if (r.rpms[i] > 100) {
      EXPECT_EQ(m->label, "tilt nutation") << r.rpms[i];
    }
    previous = m->s.imag();
  }
  // Ids are a permutation at every rpm.
  for (const CampbellPoint& p : r.points)
    for (const ModalAnalysis& a : p.models) {
      std::vector<int> ids;
      for (const Mode& m : a.modes) ids.push_back(m.id);
      std::sort(ids.begin(), ids.end());
      for (std::size_t k = 0; k < ids.size(); ++k) ASSERT_EQ(ids[k], static_cast<int>(k));
    }
}

}  // namespace
}  // namespace amcd::linearize
