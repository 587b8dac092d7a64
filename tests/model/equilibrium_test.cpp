#include "amcd/model/equilibrium.hpp"

#include <gtest/gtest.h>

#include "amcd/model/controller.hpp"
#include "amcd/model/dynamics.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd {
namespace {

TEST(Equilibrium, SecantResidualIsWithinTheListingsTolerance) {
  const SimulationCase c;
  const EquilibriumSolution e = solve_equilibrium_gap(c.plant, c.controller, c.controller.set_point[0]);
  EXPECT_LE(std::abs(e.residual), 1e-10);
  EXPECT_GT(e.gap, 0.0);
  EXPECT_LT(e.gap, c.plant.bearing.nominal_gap);
  EXPECT_LE(std::abs(equilibrium_residual(c.plant, c.controller, c.controller.set_point[0], e.gap)), 1e-9);
}

// At X30 with the rim level, no warp and the PD's position term, the twelve segment forces
// carry the weight and the torques vanish (sin(30+x) + sin(30-x) = cos x).
TEST(Equilibrium, BearingForcesBalanceTheWeight) {
  SimulationCase c;
  c.plant.warp.axial_amplitude = 0.0;
  c.plant.warp.radial_amplitude = 0.0;
  const EquilibriumSolution e = solve_equilibrium_gap(c.plant, c.controller, c.controller.set_point[0]);
  const StateVector<double> x = initial_state(c, {e.gap, e.gap, e.gap}, {e.gap_low, e.gap_low, e.gap_low});
  const Gaps<double> gaps = bearing_gaps(c.plant, x);
  for (double g : gaps.segment) EXPECT_NEAR(g, e.gap, 1e-15);
  ControllerMemory memory;
  for (int st = 0; st < 3; ++st) memory.previous_error[st] = gaps.axial[st] - c.controller.set_point[st];
  const ControllerOutput command = controller_sample(c.controller, c.run.time_step, gaps, memory);
  const BearingLoads<double> loads = bearing_loads(c.plant, gaps, command.current);
  EXPECT_NEAR(loads.force_z, c.plant.rim.weight(), 1e-9);
  EXPECT_NEAR(loads.torque_x, 0.0, 1e-12);
  EXPECT_NEAR(loads.torque_y, 0.0, 1e-10);
  const StateVector<double> d = momentum_derivatives(c.plant, x, loads);
  EXPECT_NEAR(d[kP3], 0.0, 1e-9);  // P3DT = F3 - WEIGHT
}

TEST(Equilibrium, PerStationSetPointsGiveEachStationItsOwnGap) {
  SimulationCase c;
  const double low = solve_equilibrium_gap(c.plant, c.controller, 0.02 / 12).gap;
  const double high = solve_equilibrium_gap(c.plant, c.controller, 0.03 / 12).gap;
  EXPECT_LT(low, high);
}

TEST(Equilibrium, NoLevitatingForceIsReportedNotLoopedOn) {
  SimulationCase c;
  c.controller.axial_position_gain = 0.0;
  c.plant.bearing.bias_current = 0.0;  // no force at all: FCNY = -WEIGHT everywhere
  EXPECT_THROW(solve_equilibrium_gap(c.plant, c.controller, c.controller.set_point[0]), EquilibriumError);
  EXPECT_THROW(simulate(c), EquilibriumError);
}

}  // namespace
}  // namespace amcd
