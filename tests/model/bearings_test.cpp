#include "amcd/model/bearings.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "amcd/model/controller.hpp"

namespace amcd {
namespace {

TEST(Bearings, AxialSegmentForceIsEquation42AndOddInGapAndCurrent) {
  const BearingParameters b;
  EXPECT_EQ(axial_segment_force(b, 0.0, 0.0), 0.0);
  const double g = 0.001, i = 2.0;
  const double expected = b.axial_force_constant * (std::pow((b.bias_current + i) / (b.nominal_gap - g), 2) -
                                                    std::pow((b.bias_current - i) / (b.nominal_gap + g), 2));
  EXPECT_NEAR(axial_segment_force(b, g, i), expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(axial_segment_force(b, -g, -i), -expected, 1e-12 * std::abs(expected));
  // Bias-flux stiffness is destabilizing: force grows along +gap at zero current.
  EXPECT_GT(axial_segment_force(b, g, 0.0), 0.0);
}


struct Matrix2 {
  double a11, a12, a21, a22;
};

Matrix2 stiffness(RadialResolution resolution) {
  PlantParameters plant;
  plant.radial_resolution = resolution;
  plant.warp.radial_amplitude = 0.0;
  const ControllerParameters c;
  auto forces = [&](double x1, double x2) {
    StateVector<double> x{};
    x[kX1] = x1;
    x[kX2] = x2;
    x[kX3] = c.set_point[0];  // axial currents zero: the supply limit stays out of the way
    const Gaps<double> gaps = bearing_gaps(plant, x);
    ControllerMemory memory;  // previous radial gaps equal to these: no rate term
    for (int st = 0; st < 3; ++st) memory.previous_error[3 + st] = gaps.radial[st];
    for (int st = 0; st < 3; ++st) memory.previous_error[st] = gaps.axial[st] - c.set_point[st];
    const ControllerOutput u = controller_sample(c, 0.001, gaps, memory);
    CurrentVector<double> current = u.current;
    const BearingLoads<double> loads = bearing_loads(plant, gaps, current);
    return std::pair{loads.force_x, loads.force_y};
  };
  const double h = 1e-6;
  auto [f1p, f2p] = forces(h, 0);
  auto [f1m, f2m] = forces(-h, 0);
  auto [g1p, g2p] = forces(0, h);
  auto [g1m, g2m] = forces(0, -h);
  return {(f1p - f1m) / (2 * h), (g1p - g1m) / (2 * h), (f2p - f2m) / (2 * h), (g2p - g2m) / (2 * h)};
}

TEST(Bearings, FixedRadialResolutionGivesASymmetricIsotropicStiffness) {
  const Matrix2 k = stiffness(RadialResolution::kConsistent);
  const BearingParameters b;
  const ControllerParameters c;
  const double station = b.radial_stiffness - b.radial_current_gain * c.radial_position_gain;
  EXPECT_NEAR(k.a12, k.a21, 1e-6 * std::abs(k.a11));
  EXPECT_NEAR(k.a11, 1.5 * station, 1e-6 * std::abs(station));
  EXPECT_NEAR(k.a22, 1.5 * station, 1e-6 * std::abs(station));
}

TEST(Bearings, ListingRadialResolutionIsNotSymmetric) {
  const Matrix2 k = stiffness(RadialResolution::kListing);
  const BearingParameters b;
  const ControllerParameters c;
  const double station = b.radial_stiffness - b.radial_current_gain * c.radial_position_gain;
  EXPECT_NEAR(k.a12, std::sin(M_PI / 3) * station, 1e-6 * std::abs(station));  // dF1/dX2 = k sin60
  EXPECT_NEAR(k.a21, 0.0, 1e-6 * std::abs(station));
  EXPECT_NEAR(k.a11, station, 1e-6 * std::abs(station));  // (FRA-FRB) sin30 cancels X1
}

TEST(Bearings, EqualSegmentForcesGiveNoTorque) {
  PlantParameters plant;
  Gaps<double> gaps{};
  CurrentVector<double> current{};
  for (auto& g : gaps.segment) g = 0.001;
  const BearingLoads<double> loads = bearing_loads(plant, gaps, current);
  EXPECT_NEAR(loads.torque_x, 0.0, 1e-13);
  EXPECT_NEAR(loads.torque_y, 0.0, 1e-12);
  EXPECT_NEAR(loads.force_z, 12 * axial_segment_force(plant.bearing, 0.001, 0.0), 1e-12);
}

}  // namespace
}  // namespace amcd
