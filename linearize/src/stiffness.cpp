#include "amcd/linearize/stiffness.hpp"

#include <ceres/jet.h>

#include "amcd/model/bearings.hpp"
#include "amcd/model/controller.hpp"

namespace amcd::linearize {

BearingStiffness bearing_stiffness(const SimulationCase& c_in, const OperatingPoint& p) {
  SimulationCase c = c_in;
  c.plant.warp.axial_amplitude = c.plant.warp.radial_amplitude = 0.0;
  c.plant.warp.harmonic_count = 0;
  const PlantParameters& plant = c.plant;
  const ControllerParameters& k = c.controller;
  BearingStiffness out;
  const Gaps<double> gaps = bearing_gaps(plant, p.state);

  // Segments: d/dgap and d/dI of eq. 42 by dual numbers.
  using J2 = ceres::Jet<double, 2>;
  for (int i = 0; i < 12; ++i) {
    const int st = i / 4;
    const J2 f = axial_segment_force(plant.bearing, J2(gaps.segment[i], 0), J2(p.current[st], 1));
    SegmentStiffness& s = out.segments[i];
    s.gap = gaps.segment[i];
    s.current = p.current[st];
    s.position_stiffness = f.v[0];
    s.current_gain = f.v[1];
  }
  for (int st = 0; st < 3; ++st) {
    StationStiffness& a = out.axial[st];
    for (int j = 0; j < 4; ++j) {
      a.position_stiffness += out.segments[4 * st + j].position_stiffness;
      a.current_gain += out.segments[4 * st + j].current_gain;
    }
    a.closed_loop_stiffness = a.current_gain * k.axial_position_gain - a.position_stiffness;
    a.closed_loop_damping = a.current_gain * k.axial_rate_gain;
    StationStiffness& r = out.radial[st];
    r.position_stiffness = plant.bearing.radial_stiffness;
    r.current_gain = plant.bearing.radial_current_gain;
    r.closed_loop_stiffness = r.current_gain * k.radial_position_gain - r.position_stiffness;
    r.closed_loop_damping = r.current_gain * k.radial_rate_gain;
  }

  // Rigid rim: loads as functions of X1, X2, X3, TH1, TH2.
  using J5 = ceres::Jet<double, 5>;
  const int variable[5] = {kX1, kX2, kX3, kTH1, kTH2};
  for (int closed = 0; closed < 2; ++closed) {
    StateVector<J5> x;
    for (int i = 0; i < 12; ++i) x[i] = J5(p.state[i]);
    for (int j = 0; j < 5; ++j) x[variable[j]] = J5(p.state[variable[j]], j);
    const Gaps<J5> g = bearing_gaps(plant, x);
    CurrentVector<J5> u;
    if (closed) {
      u = currents_at_rest(k, c.run.time_step, g);
    } else {
      for (int i = 0; i < 6; ++i) u[i] = J5(p.current[i]);
    }
    const BearingLoads<J5> loads = bearing_loads(plant, g, u);
    Eigen::Matrix3d& t = closed ? out.translational_closed : out.translational_open;
    Eigen::Matrix2d& r = closed ? out.tilt_closed : out.tilt_open;
    const J5 force[3] = {loads.force_x, loads.force_y, loads.force_z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t(i, j) = -force[i].v[j];
    const J5 torque[2] = {loads.torque_x, loads.torque_y};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) r(i, j) = -torque[i].v[3 + j];
  }
  return out;
}

}  // namespace amcd::linearize
