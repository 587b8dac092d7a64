// Convergence order of the integrators on the free rim's nutation (closed form known).
#include "amcd/model/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "amcd/model/dynamics.hpp"

namespace amcd {
namespace {

struct Nutation {
  PlantParameters plant;
  double spin = 2 * M_PI * 600.0 / 60.0;
  double amplitude = 0.02;  // slug ft^2/s
  Nutation() {
    plant.bearings_enabled = false;
    plant.spin_torque = 0.0;
    plant.rim.gravity = 0.0;
  }
  double rate() const { return plant.rim.inertia_polar / plant.rim.inertia_transverse * spin; }
  StateVector<double> exact(double t) const {
    StateVector<double> x{};
    const double wn = rate();
    const double a = amplitude / (plant.rim.inertia_transverse * wn);
    x[kH1] = amplitude * std::cos(wn * t);
    x[kH2] = amplitude * std::sin(wn * t);
    x[kH3] = plant.rim.inertia_polar * spin;
    x[kTH1] = a * std::sin(wn * t);
    x[kTH2] = a * (1 - std::cos(wn * t));
    x[kTH3] = spin * t;
    return x;
  }
  double error(const StateVector<double>& x, double t) const {
    const StateVector<double> e = exact(t);
    return std::hypot(x[kH1] - e[kH1], x[kH2] - e[kH2]);
  }
};

double ab2_error(const Nutation& n, int steps, double t) {
  const double h = t / steps;
  const CurrentVector<double> none{};
  StateVector<double> x = n.exact(0.0);
  StateVector<double> previous = plant_derivatives(n.plant, n.exact(-h), none);  // exact start
  for (int i = 0; i < steps; ++i) {
    const StateVector<double> d = plant_derivatives(n.plant, x, none);
    adams_bashforth2_step(x, d, previous, h);
    previous = d;
  }
  return n.error(x, t);
}

double rk4_error(const Nutation& n, int steps, double t) {
  const double h = t / steps;
  const CurrentVector<double> none{};
  auto f = [&](const StateVector<double>& s, StateVector<double>& out) {
    out = plant_derivatives(n.plant, s, none);
    return true;
  };
  StateVector<double> x = n.exact(0.0);
  for (int i = 0; i < steps; ++i) runge_kutta4_step(x, plant_derivatives(n.plant, x, none), h, f);
  return n.error(x, t);
}

TEST(Integrator, AdamsBashforth2IsSecondOrder) {
  const Nutation n;
  const double t = 0.2;
  const double e1 = ab2_error(n, 2000, t), e2 = ab2_error(n, 4000, t), e3 = ab2_error(n, 8000, t);
  EXPECT_NEAR(e1 / e2, 4.0, 0.3);
  EXPECT_NEAR(e2 / e3, 4.0, 0.3);
}

TEST(Integrator, RungeKutta4IsFourthOrder) {
  const Nutation n;
  const double t = 0.2;
  const double e1 = rk4_error(n, 100, t), e2 = rk4_error(n, 200, t), e3 = rk4_error(n, 400, t);
  EXPECT_NEAR(e1 / e2, 16.0, 1.5);
  EXPECT_NEAR(e2 / e3, 16.0, 1.5);
}

}  // namespace
}  // namespace amcd
