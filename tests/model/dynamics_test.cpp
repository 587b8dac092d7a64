// Closed-form checks of the momentum-method dynamics with the bearings switched off.
#include "amcd/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "amcd/model/integrator.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd {
namespace {

PlantParameters free_rim() {
  PlantParameters p;
  p.bearings_enabled = false;
  p.spin_torque = 0.0;
  return p;
}

StateVector<double> integrate_rk4(const PlantParameters& p, StateVector<double> x, double h, int steps) {
  const CurrentVector<double> none{};
  auto f = [&](const StateVector<double>& s, StateVector<double>& out) {
    out = plant_derivatives(p, s, none);
    return true;
  };
  for (int i = 0; i < steps; ++i) runge_kutta4_step(x, plant_derivatives(p, x, none), h, f);
  return x;
}

// Free rim spinning at OMG3 with transverse momentum A: H1 + iH2 = A exp(i wn t), wn = H3/INA1
// = (INA3/INA1) OMG3, the nutation; its magnitude is constant.
TEST(Dynamics, FreeRimNutatesAtInertiaRatioTimesSpinAndKeepsTransverseMomentum) {
  const PlantParameters p = free_rim();
  const double spin = 2 * M_PI * 300.0 / 60.0;  // 300 rpm
  StateVector<double> x{};
  x[kH3] = p.rim.inertia_polar * spin;
  x[kH1] = 0.01;
  const double wn = p.rim.inertia_polar / p.rim.inertia_transverse * spin;
  const double t = 0.5;
  const int steps = 20000;
  const StateVector<double> y = integrate_rk4(p, x, t / steps, steps);
  EXPECT_NEAR(y[kH1], 0.01 * std::cos(wn * t), 1e-10);
  EXPECT_NEAR(y[kH2], 0.01 * std::sin(wn * t), 1e-10);
  EXPECT_NEAR(std::hypot(y[kH1], y[kH2]), 0.01, 1e-12);
  EXPECT_NEAR(y[kH3], x[kH3], 1e-12 * x[kH3]);
  // Tilt: TH1 = A/(INA1 wn) sin(wn t), TH2 = A/(INA1 wn) (1 - cos(wn t)).
  const double a = 0.01 / (p.rim.inertia_transverse * wn);
  EXPECT_NEAR(y[kTH1], a * std::sin(wn * t), 1e-12);
  EXPECT_NEAR(y[kTH2], a * (1 - std::cos(wn * t)), 1e-12);
}

TEST(Dynamics, FreeRimFallsUnderGravity) {
  const PlantParameters p = free_rim();
  StateVector<double> x{};
  x[kX3] = 0.001;
  const double t = 0.02;
  const StateVector<double> y = integrate_rk4(p, x, t / 100, 100);  // RK4 is exact on a quadratic
  EXPECT_NEAR(y[kX3], 0.001 - 0.5 * p.rim.gravity * t * t, 1e-15);
  EXPECT_NEAR(y[kP3], -p.rim.weight() * t, 1e-13);
}

// The listing's simulator with the bearings off: the rim falls until the lower pole face.
TEST(Dynamics, SimulatorTouchesDownWhenTheRimFallsFreely) {
  SimulationCase c;
  c.plant.bearings_enabled = false;
  c.plant.warp.axial_amplitude = 0.0;
  c.run.time_step = 1e-5;
  c.run.print_interval = 0.01;
  const SimulationResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::kTouchdown);
  EXPECT_LT(r.touchdown.gap, 0.0);  // the lower face
  const double x30 = r.equilibrium_gap[0];
  const double expected = std::sqrt(2.0 * (x30 + c.plant.bearing.nominal_gap) / c.plant.rim.gravity);
  EXPECT_NEAR(r.touchdown.time, expected, 1e-3 * expected);
}

}  // namespace
}  // namespace amcd
