#include "amcd/model/controller.hpp"

#include <gtest/gtest.h>

namespace amcd {
namespace {

Gaps<double> gaps_with(double axial, double radial) {
  Gaps<double> g{};
  g.axial = {axial, axial, axial};
  g.radial = {radial, radial, radial};
  return g;
}

TEST(Controller, DiscretePdUsesThePreviousSampleDifference) {
  ControllerParameters c;
  ControllerMemory memory;
  memory.previous_error = {0.0001, 0.0001, 0.0001, 0.0, 0.0, 0.0};
  const double dt = 0.001;
  const Gaps<double> g = gaps_with(c.set_point[0] + 0.0002, 0.00001);
  const ControllerOutput u = controller_sample(c, dt, g, memory);
  EXPECT_NEAR(u.current[kIAA], -c.axial_position_gain * 0.0002 - c.axial_rate_gain * 0.0001 / dt, 1e-9);
  EXPECT_NEAR(u.current[kIRA], -c.radial_position_gain * 0.00001 - c.radial_rate_gain * 0.00001 / dt, 1e-9);
  EXPECT_NEAR(memory.previous_error[0], 0.0002, 1e-15);
  EXPECT_NEAR(memory.previous_error[3], 0.00001, 1e-18);
}

TEST(Controller, PowerDriverClipsAndCountsStationA) {
  ControllerParameters c;
  ControllerMemory memory;
  const Gaps<double> low = gaps_with(c.set_point[0] - 0.01, 0.0);  // large positive command
  memory.previous_error = {-0.01, -0.01, -0.01, 0, 0, 0};
  ControllerOutput u = controller_sample(c, 0.001, low, memory);
  EXPECT_TRUE(u.station_a_positive_limit);
  EXPECT_FALSE(u.station_a_negative_limit);
  // Three axial at PILIM sum to 40 A > CRLIM: all six scaled to CRLIM.
  EXPECT_DOUBLE_EQ(u.supply_current, c.supply_current_limit);
  EXPECT_NEAR(u.current[kIAA], c.positive_current_limit * c.supply_current_limit / (3 * c.positive_current_limit),
              1e-12);
  const Gaps<double> high = gaps_with(c.set_point[0] + 0.01, 0.0);
  memory.previous_error = {0.01, 0.01, 0.01, 0, 0, 0};
  u = controller_sample(c, 0.001, high, memory);
  EXPECT_TRUE(u.station_a_negative_limit);
  EXPECT_FALSE(u.station_a_positive_limit);
}

TEST(Controller, SupplyCurrentIsTheSumOfMagnitudesBelowTheLimit) {
  ControllerParameters c;
  ControllerMemory memory;
  memory.previous_error = {0.0001, 0.0001, 0.0001, 0.00001, 0.00001, 0.00001};
  const ControllerOutput u = controller_sample(c, 0.001, gaps_with(c.set_point[0] + 0.0001, 0.00001), memory);
  double sum = 0;
  for (double i : u.current) sum += std::abs(i);
  EXPECT_DOUBLE_EQ(u.supply_current, sum);
  EXPECT_LT(sum, c.supply_current_limit);
}

}  // namespace
}  // namespace amcd
