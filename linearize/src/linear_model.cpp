#include "amcd/linearize/linear_model.hpp"

#include "amcd/model/errors.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <ceres/jet.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "amcd/model/block_controller.hpp"
#include "amcd/model/controller.hpp"
#include "amcd/model/controller_blocks.hpp"
#include "amcd/model/dynamics.hpp"
#include "amcd/model/equilibrium.hpp"
#include "amcd/model/step.hpp"
#include "amcd/model/simulator.hpp"
#include "amcd/linearize/modes.hpp"

namespace amcd::linearize {

namespace {

template <int N>
using Jet = ceres::Jet<double, N>;

constexpr int kDisturbances = 3;  // WAL*sin2, WAL*cos2, WR

/// The case with the warp removed: the operating point is the rim's mean shape.
SimulationCase unwarped(const SimulationCase& c) {
  SimulationCase u = c;
  follow_case_gains(u);  // the controller blocks as the simulator runs them
  u.plant.warp.axial_amplitude = 0.0;
  u.plant.warp.radial_amplitude = 0.0;
  u.plant.warp.harmonic_count = 0;
  return u;
}

/// The plant with a unit axial warp amplitude: with the warp phase given as
/// (d0, d1, WR), the axial warp at a point of phase w is d0*cos(w) + d1*sin(w), ft.
PlantParameters unit_warp_plant(const PlantParameters& p) {
  PlantParameters u = p;
  u.warp.axial_amplitude = 1.0;
  u.warp.harmonic_count = 0;  // extra harmonics are not among the linear model's inputs
  return u;
}

template <class T>
StateVector<T> derivative_with_warp(const PlantParameters& unit_plant, const StateVector<T>& x,
                                    const CurrentVector<T>& u, const std::array<T, 3>& d) {
  const WarpPhase<T> phase{d[0], d[1], d[2]};
  const Gaps<T> gaps = bearing_gaps(unit_plant, x, phase);
  return momentum_derivatives(unit_plant, x, bearing_loads(unit_plant, gaps, u));
}

template <class T>
std::array<T, 6> sensor_gaps(const PlantParameters& unit_plant, const StateVector<T>& x, const std::array<T, 3>& d) {
  const WarpPhase<T> phase{d[0], d[1], d[2]};
  const Gaps<T> g = bearing_gaps(unit_plant, x, phase);
  return {g.axial[0], g.axial[1], g.axial[2], g.radial[0], g.radial[1], g.radial[2]};
}

/// One controller sample of the simulator (model/step.hpp, the same function simulate() loops
/// over), warp off (the unwarped case), set points as in the case (no set-point step: the
/// linear model is of the loop, the step is an input of a run).
template <class T>
void step(const SimulationCase& c, StateVector<T>& x, StateVector<T>& f_prev, std::array<T, 6>& e_prev) {
  StepState<T> s{x, f_prev, {e_prev}};
  controller_step(c.plant, c.controller, c.run, s);
  x = s.state;
  f_prev = s.previous_derivative;
  e_prev = s.memory.previous_error;
}

StateLayout layout(std::vector<std::string> names, std::vector<int> neutral, std::vector<std::string> units = {}) {
  StateLayout l;
  l.names = std::move(names);
  l.neutral = std::move(neutral);
  for (std::size_t i = units.size(); i < l.names.size(); ++i) units.push_back(state_unit(l.names[i]));
  l.units = std::move(units);
  for (int i = 0; i < static_cast<int>(l.names.size()); ++i) {
    bool is_neutral = false;
    for (int n : l.neutral) is_neutral = is_neutral || n == i;
    if (!is_neutral) l.kept.push_back(i);
  }
  return l;
}

}  // namespace

const std::vector<std::string>& plant_state_names() {
  static const std::vector<std::string> n{"H1", "H2", "H3", "P1", "P2", "P3", "TH1", "TH2", "TH3", "X1", "X2", "X3"};
  return n;
}
const std::vector<std::string>& input_names() {
  static const std::vector<std::string> n{"IAA", "IAB", "IAC", "IRA", "IRB", "IRC"};
  return n;
}
const std::vector<std::string>& output_names() {
  static const std::vector<std::string> n{"GAA", "GAB", "GAC", "GRA", "GRB", "GRC"};
  return n;
}
const std::vector<std::string>& disturbance_names() {
  static const std::vector<std::string> n{"WAL_sin2", "WAL_cos2", "WR"};
  return n;
}

// ---------------------------------------------------------------------------------------------
// Controller blocks (a case with [controller] tables)
// ---------------------------------------------------------------------------------------------
namespace {

using blocks::BlockDescription;
using blocks::BlockKind;
using blocks::SisoStateSpace;

std::string loop_prefix(int k) { return std::string(k < kStations ? "axial." : "radial.") + "ABC"[k % 3] + "."; }
/// The states' prefix of loop k: its station's, or its modal chain's when the axial loops run modal.
std::string loop_prefix(const blocks::ControllerDescription& d, int k) {
  return d.runs_modal() && k < kStations ? d.loop_name(k) + "." : loop_prefix(k);
}

std::vector<const BlockDescription*> path_blocks(const blocks::LoopDescription& loop) {
  std::vector<const BlockDescription*> out;
  for (const BlockDescription& b : loop.blocks)
    if (b.kind != BlockKind::kZeroPower) out.push_back(&b);
  return out;
}

const BlockDescription* zero_power_block(const blocks::LoopDescription& loop) {
  for (const BlockDescription& b : loop.blocks)
    if (b.kind == BlockKind::kZeroPower) return &b;
  return nullptr;
}

/// The synchronous block's step in its rotating frame v = Rot(-n TH3) w at a constant spin
/// (rad/s): v+ = Rot(-a)(v + m Rot(phase) e1 s), a = n*OMG3*dt, m = gain*dt; gap_error: s = e,
/// y = v0; current: y = e - v0, s = y.
SisoStateSpace synchronous_rotating_form(const blocks::SynchronousParameters& q, double dt, double spin_rate) {
  // The phase schedule and the min_frequency gate at this spin, as synchronous_step applies them.
  const double phase = q.phase_at(spin_rate);
  const double a = q.harmonic * spin_rate * dt, m = (q.adapts_at(spin_rate) ? q.gain : 0.0) * dt;
  const double ca = std::cos(a), sa = std::sin(a), cp = std::cos(phase), sp = std::sin(phase);
  SisoStateSpace g;
  g.states = 2;
  g.sample_period = dt;
  g.b = {m * std::cos(phase - a), m * std::sin(phase - a)};  // m Rot(-a) Rot(phase) e1
  if (q.target == blocks::SynchronousTarget::kGapError) {
    g.a = {ca, sa, -sa, ca};  // Rot(-a), row major
    g.c = {1.0, 0.0};
    g.d = 0.0;
  } else {
    // Rot(-a) (I - m Rot(phase) e1 e1^T): M = [[1 - m cp, 0], [-m sp, 1]].
    const double m00 = 1.0 - m * cp, m10 = -m * sp;
    g.a = {ca * m00 + sa * m10, sa, -sa * m00 + ca * m10, ca};
    g.c = {-1.0, 0.0};
    g.d = 1.0;
  }
  return g;
}

/// A block at dt in the step's coordinates (synchronous: rotating frame), frozen at the spin rate.
SisoStateSpace step_block_form(const BlockDescription& b, double dt, double spin_rate) {
  if (b.kind == BlockKind::kSynchronous) return synchronous_rotating_form(b.synchronous, dt, spin_rate);
  return blocks::discrete_state_space(blocks::discretize(b, dt), spin_rate);
}

/// A loop's path composed as blocks::loop_state_space composes it: discrete at dt > 0 in the
/// step's coordinates, or the continuous prototypes (dt = 0).
SisoStateSpace loop_form(const blocks::LoopDescription& loop, double dt, double spin_rate) {
  SisoStateSpace upstream;  // error -> the current group's input: a unit gain
  upstream.d = 1.0;
  upstream.sample_period = dt;
  std::optional<SisoStateSpace> group;
  for (const BlockDescription* b : path_blocks(loop)) {
    const SisoStateSpace g = dt > 0.0 ? step_block_form(*b, dt, spin_rate) : blocks::continuous_state_space(*b, spin_rate);
    if (b->parallel && group) {
      group = blocks::parallel(*group, g);
    } else {
      if (group) upstream = blocks::series(upstream, *group);
      group = g;
    }
  }
  return group ? blocks::series(upstream, *group) : upstream;
}

struct SisoMatrices {
  Eigen::MatrixXd A, B, C;
  double D = 0.0, E = 0.0;
};
SisoMatrices matrices(const SisoStateSpace& g) {
  const int n = g.states;
  SisoMatrices m;
  m.A.resize(n, n);
  m.B.resize(n, 1);
  m.C.resize(1, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m.A(i, j) = g.a[i * n + j];
    m.B(i, 0) = g.b[i];
    m.C(0, i) = g.c[i];
  }
  m.D = g.d;
  m.E = g.e;
  return m;
}

/// Names and units of the controller states: the step's (discrete) or the prototypes' (continuous).
void controller_states(const blocks::ControllerDescription& d, bool discrete, double dt, double spin_rate,
                       std::vector<std::string>& names, std::vector<std::string>& units) {
  for (int k = 0; k < blocks::kLoops; ++k) {
    const blocks::LoopDescription& loop = d.loops[k];
    std::string signal = "ft", group_input = "ft";
    bool first = true;
    for (const BlockDescription* b : path_blocks(loop)) {
      const std::string in = b->parallel && !first ? group_input : signal;
      const int count = discrete ? blocks::state_count(blocks::discretize(*b, dt))
                                 : blocks::continuous_state_space(*b, spin_rate).states;
      std::string out = in;
      std::vector<std::string> u;
      switch (b->kind) {
        case BlockKind::kPd: out = "A"; u = {in}; break;                 // e_prev
        case BlockKind::kPid: out = "A"; u = discrete ? std::vector<std::string>{in, "A"} : std::vector<std::string>{"A"}; break;
        case BlockKind::kSynchronous:
          out = b->synchronous.target == blocks::SynchronousTarget::kGapError ? "A" : in;
          u = discrete ? std::vector<std::string>{out, out} : std::vector<std::string>{out, out + "/s"};
          break;
        default:  // filters: DF2T states in their signal's unit; a prototype's second state per second
          u = discrete ? std::vector<std::string>{in, in} : std::vector<std::string>{in, in + "/s"};
      }
      for (int i = 0; i < count; ++i) {
        names.push_back(loop_prefix(d, k) + b->display_name() + ".x" + std::to_string(i));
        units.push_back(i < static_cast<int>(u.size()) ? u[i] : in);
      }
      if (!(b->parallel && !first)) group_input = in, signal = out;
      first = false;
    }
    if (const BlockDescription* z = zero_power_block(loop)) {
      names.push_back(loop_prefix(k) + z->display_name() + ".sp");
      units.push_back("ft");
    }
  }
  if (discrete && d.axial_modal && d.cross_feedback)  // the previous tilt errors q_x, q_y (the step's rates)
    for (const char* q : {"qx_prev", "qy_prev"}) {
      names.push_back(std::string("axial.modal.cross_feedback.") + q);
      units.push_back("ft");
    }
}

/// The block controller's memory <-> z's controller part (synchronous weights to and from the
/// rotating frame at the rim angle TH3 of that state).
template <class T>
void unpack_blocks(const blocks::DiscreteController& bc, const T* z, const T& rim_angle, BlockControllerMemory<T>& m) {
  using std::cos;
  using std::sin;
  int i = 0;
  for (int k = 0; k < blocks::kLoops; ++k) {
    const blocks::DiscreteLoop& loop = bc.loops[k];
    blocks::LoopState<T>& s = m.loops.loops[k];
    for (int p = 0; p < loop.path_length; ++p) {
      const int n = blocks::state_count(loop.path[p]);
      for (int j = 0; j < n; ++j) s.block[p].x[j] = z[i++];
      if (loop.path[p].kind == BlockKind::kSynchronous) {  // w = Rot(n TH3) v
        const T angle = loop.path[p].synchronous.harmonic * rim_angle;
        const T c = cos(angle), sn = sin(angle), v0 = s.block[p].x[0], v1 = s.block[p].x[1];
        s.block[p].x[0] = c * v0 - sn * v1;
        s.block[p].x[1] = sn * v0 + c * v1;
      }
    }
    if (loop.has_zero_power) s.zero_power.x[0] = z[i++];
  }
  if (bc.cross_feedback) m.tilt_previous = {z[i], z[i + 1]};
}
template <class T>
void pack_blocks(const blocks::DiscreteController& bc, const BlockControllerMemory<T>& m, const T& rim_angle, T* z) {
  using std::cos;
  using std::sin;
  int i = 0;
  for (int k = 0; k < blocks::kLoops; ++k) {
    const blocks::DiscreteLoop& loop = bc.loops[k];
    const blocks::LoopState<T>& s = m.loops.loops[k];
    for (int p = 0; p < loop.path_length; ++p) {
      const int n = blocks::state_count(loop.path[p]);
      if (loop.path[p].kind == BlockKind::kSynchronous) {  // v = Rot(-n TH3) w
        const T angle = loop.path[p].synchronous.harmonic * rim_angle;
        const T c = cos(angle), sn = sin(angle), w0 = s.block[p].x[0], w1 = s.block[p].x[1];
        z[i++] = c * w0 + sn * w1;
        z[i++] = -sn * w0 + c * w1;
      } else {
        for (int j = 0; j < n; ++j) z[i++] = s.block[p].x[j];
      }
    }
    if (loop.has_zero_power) z[i++] = s.zero_power.x[0];
  }
  if (bc.cross_feedback) z[i] = m.tilt_previous[0], z[i + 1] = m.tilt_previous[1];
}

int controller_state_count(const blocks::DiscreteController& bc) {
  int n = 0;
  for (const blocks::DiscreteLoop& loop : bc.loops) n += blocks::state_count(loop) + (loop.has_zero_power ? 1 : 0);
  return n + (bc.cross_feedback ? 2 : 0);
}

/// One simulator step with the blocks on z = (x, [f_prev], controller states); the PID's supply
/// headroom from `previous_current` (the operating currents).
template <class T>
void block_step(const SimulationCase& c, const blocks::DiscreteController& bc,
                const CurrentVector<double>& previous_current, const T* z, T* out) {
  const bool ab2 = c.run.integrator == Integrator::kAdamsBashforth2;
  StepState<T> s;
  for (int i = 0; i < 12; ++i) s.state[i] = z[i];
  for (int i = 0; i < 12; ++i) s.previous_derivative[i] = ab2 ? z[12 + i] : T(0.0);
  const int offset = ab2 ? 24 : 12;
  unpack_blocks(bc, z + offset, s.state[kTH3], s.block_memory);
  for (int i = 0; i < 6; ++i) s.block_memory.previous_current[i] = T(previous_current[i]);
  controller_step(c.plant, c.controller, c.run, s, AcceptAllGaps{}, IgnoreSample{}, &bc);
  for (int i = 0; i < 12; ++i) out[i] = s.state[i];
  if (ab2)
    for (int i = 0; i < 12; ++i) out[12 + i] = s.previous_derivative[i];
  pack_blocks(bc, s.block_memory, s.state[kTH3], out + offset);
}

enum class Rest { kProportional, kIntegral, kZeroPower };

bool has_integral(const blocks::LoopDescription& loop) {
  for (const BlockDescription* b : path_blocks(loop))
    if (b->kind == BlockKind::kPid && b->pid.ki != 0.0) return true;
  return false;
}
bool frozen_at_spin(const blocks::LoopDescription& loop) {  // states at rest depend on the spin
  for (const BlockDescription* b : path_blocks(loop))
    if (b->kind == BlockKind::kSynchronous ||
        (b->kind == BlockKind::kNotch && b->notch.centre == blocks::NotchCentre::kSpinHarmonic))
      return true;
  return false;
}

/// The gaps of the equilibrium state x; LinearizationError if an axial gap is at or beyond a pole face.
Gaps<double> equilibrium_gaps(const SimulationCase& c, const StateVector<double>& x) {
  const Gaps<double> gaps = bearing_gaps(c.plant, x);
  for (int st = 0; st < 3; ++st)
    if (!(std::abs(gaps.axial[st]) < c.plant.bearing.nominal_gap))
      throw LinearizationError("the equilibrium puts station " + std::string(1, char('A' + st)) +
                               "'s gap at or beyond the pole face");
  return gaps;
}

/// The rest of an operating point once p.state and p.current are set: f(x0, u0), the force and
/// torque residuals, and whether a driver limit binds at `command` (the commands before the
/// limits; the listing's PD passes p.current) or the supply limit at p.current.
void finish_operating_point(const SimulationCase& c, const StateVector<double>& x, const Gaps<double>& gaps,
                            const CurrentVector<double>& command, OperatingPoint& p) {
  const double weight = c.plant.rim.weight();
  const BearingLoads<double> loads = bearing_loads(c.plant, gaps, p.current);
  p.derivative = momentum_derivatives(c.plant, x, loads);
  p.max_force_residual = std::max({std::abs(loads.force_x), std::abs(loads.force_y), std::abs(loads.force_z - weight)});
  p.max_torque_residual = std::max(std::abs(loads.torque_x), std::abs(loads.torque_y));
  double supply = 0.0;
  for (int i = 0; i < 6; ++i) supply += std::abs(p.current[i]);
  for (int st = 0; st < 3; ++st)
    p.current_limits_active = p.current_limits_active || !(command[st] < c.controller.positive_current_limit) ||
                              !(command[st] > c.controller.negative_current_limit);
  p.current_limits_active = p.current_limits_active || !(supply < c.controller.supply_current_limit);
}

using RestJet = Jet<6>;

/// How the six loops stand at rest with the controller blocks.
struct LoopsAtRest {
  std::array<Rest, 6> rest{};
  std::array<double, 6> gain{};  // the starting DC gain, A/ft (the listing's PD: -KAA)
  std::vector<int> integral;     // axial loops whose current is an unknown
  bool modal = false;            // the axial commands are the modal chains' (mode_gain)
  std::array<double, 3> mode_gain{};  // the modal chains' starting DC gains, A/ft
  std::array<std::array<double, 3>, 3> to_station{};  // modal command -> station current
};

LoopsAtRest loops_at_rest(const blocks::ControllerDescription& desc, const blocks::DiscreteController& bc) {
  LoopsAtRest l;
  for (int k = 0; k < 6; ++k) {
    l.gain[k] = blocks::starting_dc_gain(bc.loops[k]);
    l.rest[k] = has_integral(desc.loops[k]) ? Rest::kIntegral : Rest::kProportional;
  }
  l.modal = bc.modal;
  l.to_station = bc.to_station;
  if (!bc.modal) return l;
  for (int m = 0; m < 3; ++m) {
    if (l.rest[m] == Rest::kIntegral)
      throw LinearizationError("the linear models of a modal controller take chains without integral action (" +
                               desc.loop_name(m) + " has a pid with ki > 0)");
    l.mode_gain[m] = l.gain[m];
  }
  for (int st = 0; st < 3; ++st) l.gain[st] = l.mode_gain[0];  // the secant's start: a level rim
  return l;
}

/// Axial station st's equilibrium gap and set point: a zero-power loop's at the magnets' own
/// gap when that is within its set-point range (else held at the bound), the others' by the
/// secant with the starting DC gain; an integral loop at its set point (zero error) with the
/// secant's current as the starting `guess`. `low`: the secant's low part.
void station_at_rest(const SimulationCase& c, const blocks::LoopDescription& loop, int st, LoopsAtRest& l,
                     OperatingPoint& p, double& low, double& guess) {
  p.set_point[st] = c.controller.set_point[st];
  ControllerParameters k = c.controller;
  try {
    if (const BlockDescription* z = zero_power_block(loop)) {
      k.axial_position_gain = 0.0;  // no current: the magnets alone
      const EquilibriumSolution e = solve_equilibrium_gap(c.plant, k, p.set_point[st]);
      const blocks::ZeroPowerParameters& q = z->zero_power;
      if (e.gap >= q.set_point_min && e.gap <= q.set_point_max) {
        l.rest[st] = Rest::kZeroPower;
        p.equilibrium_gap[st] = e.gap, low = e.gap_low, p.set_point[st] = e.gap;
        return;
      }
      p.set_point[st] = std::clamp(e.gap, q.set_point_min, q.set_point_max);  // held at its bound
    }
    k.axial_position_gain = -l.gain[st];
    const EquilibriumSolution e = solve_equilibrium_gap(c.plant, k, p.set_point[st]);
    p.equilibrium_gap[st] = e.gap, low = e.gap_low;
    if (l.rest[st] == Rest::kIntegral) {  // zero error: at the set point, with the secant's current
      guess = l.gain[st] * (e.gap - p.set_point[st]);
      p.equilibrium_gap[st] = p.set_point[st], low = 0.0;
    }
  } catch (const EquilibriumError& e) {
    throw LinearizationError(e.what());
  }
}

/// The loops' commands at rest, A: zero power 0, integral the unknown current i, proportional
/// gain * error (axial error: gap - set point; radial: the gap).
BasicControllerOutput<RestJet> commands_at_rest(const LoopsAtRest& l, const std::array<double, 3>& set_point,
                                                const Gaps<RestJet>& g, const std::array<RestJet, 3>& i) {
  using J = RestJet;
  BasicControllerOutput<J> out;
  for (int st = 0; st < kStations; ++st)
    out.current[st] = l.rest[st] == Rest::kZeroPower ? J(0.0)
                      : l.rest[st] == Rest::kIntegral ? i[st]
                                                      : l.gain[st] * (g.axial[st] - set_point[st]);
  if (l.modal) {  // i = M diag(mode_gain) q, q the modal errors
    const std::array<J, 3> q = blocks::modal_errors<J>(
        {g.axial[0] - set_point[0], g.axial[1] - set_point[1], g.axial[2] - set_point[2]}, geometry().sqrt3);
    for (int st = 0; st < kStations; ++st) {
      out.current[st] = J(0.0);
      for (int m = 0; m < 3; ++m) out.current[st] = out.current[st] + (l.mode_gain[m] * q[m]) * l.to_station[st][m];
    }
  }
  for (int r = 0; r < kStations; ++r)
    out.current[3 + r] = l.rest[3 + r] == Rest::kIntegral ? J(0.0) : l.gain[3 + r] * g.radial[r];
  return out;
}

/// Residual (F3 - WEIGHT, T1, T2, and the integral loops' errors) of (X3, TH1, TH2, their
/// currents), with its Jacobian when `jacobian` is given.
Eigen::VectorXd rest_residual(const SimulationCase& c, const LoopsAtRest& l, const std::array<double, 3>& set_point,
                              const StateVector<double>& state, const std::array<double, 3>& i_now,
                              Eigen::MatrixXd* jacobian) {
  using J = RestJet;
  const double weight = c.plant.rim.weight();
  const int n = 3 + static_cast<int>(l.integral.size());
  StateVector<J> xs;
  for (std::size_t v = 0; v < kStateSize; ++v) xs[v] = J(state[v]);
  xs[kX3] = J(state[kX3], 0);
  xs[kTH1] = J(state[kTH1], 1);
  xs[kTH2] = J(state[kTH2], 2);
  std::array<J, 3> i{J(i_now[0]), J(i_now[1]), J(i_now[2])};
  for (std::size_t v = 0; v < l.integral.size(); ++v)
    i[l.integral[v]] = J(i_now[l.integral[v]], 3 + static_cast<int>(v));
  const Gaps<J> gaps = bearing_gaps(c.plant, xs);
  BasicControllerOutput<J> out = commands_at_rest(l, set_point, gaps, i);
  apply_current_limits(c.controller, out);
  const BearingLoads<J> loads = bearing_loads(c.plant, gaps, out.current);
  std::vector<J> r{loads.force_z - weight, loads.torque_x, loads.torque_y};
  for (int st : l.integral) r.push_back(gaps.axial[st] - set_point[st]);
  Eigen::VectorXd value(n);
  if (jacobian) jacobian->resize(n, n);
  for (int v = 0; v < n; ++v) {
    value[v] = r[v].a;
    if (jacobian) jacobian->row(v) = r[v].v.head(n).transpose();
  }
  return value;
}

/// Forces beyond kEquilibriumTolerance * WEIGHT (torques: * WEIGHT * radius), errors beyond
/// kEquilibriumTolerance * the nominal gap.
bool rest_residual_too_large(const SimulationCase& c, const Eigen::VectorXd& r) {
  const double weight = c.plant.rim.weight();
  bool large = !(std::abs(r[0]) <= kEquilibriumTolerance * weight) ||
               !(std::abs(r[1]) <= kEquilibriumTolerance * weight * c.plant.rim.radius) ||
               !(std::abs(r[2]) <= kEquilibriumTolerance * weight * c.plant.rim.radius);
  for (int v = 3; v < r.size(); ++v)
    large = large || !(std::abs(r[v]) <= kEquilibriumTolerance * c.plant.bearing.nominal_gap);
  return large;
}

/// Newton on (X3, TH1, TH2, the integral loops' currents) until the residual is within the
/// tolerance; LinearizationError after 50 steps or on a non-finite residual.
void solve_rest(const SimulationCase& c, const LoopsAtRest& l, StateVector<double>& x, std::array<double, 3>& current,
                OperatingPoint& p) {
  Eigen::VectorXd r = rest_residual(c, l, p.set_point, x, current, nullptr);
  for (int iteration = 0; rest_residual_too_large(c, r); ++iteration) {
    if (iteration >= 50 || !r.allFinite()) {
      std::ostringstream msg;
      msg << "no levitated equilibrium with the controller blocks: after " << iteration
          << " Newton steps the residual is F3-WEIGHT = " << r[0] << " lb, T1 = " << r[1] << " lb ft, T2 = " << r[2]
          << " lb ft; check the set points and gains";
      throw LinearizationError(msg.str());
    }
    Eigen::MatrixXd jac;
    r = rest_residual(c, l, p.set_point, x, current, &jac);
    const Eigen::VectorXd delta = jac.fullPivLu().solve(-r);
    x[kX3] += delta[0];
    x[kTH1] += delta[1];
    x[kTH2] += delta[2];
    for (std::size_t v = 0; v < l.integral.size(); ++v) current[l.integral[v]] += delta[3 + static_cast<int>(v)];
    r = rest_residual(c, l, p.set_point, x, current, nullptr);
    p.refined = true;
    p.newton_iterations = iteration + 1;
  }
}

/// p.command at the equilibrium gaps (the zero-power set points moved to their gaps: zero
/// error), and p.current: the commands through the current limits.
void commands_at_equilibrium(const SimulationCase& c, const LoopsAtRest& l, const Gaps<double>& gaps,
                             const std::array<double, 3>& current, OperatingPoint& p) {
  using J = RestJet;
  for (int st = 0; st < kStations; ++st)
    if (l.rest[st] == Rest::kZeroPower) p.set_point[st] = gaps.axial[st];
  {
    Gaps<J> g;
    for (int st = 0; st < 3; ++st) g.axial[st] = J(gaps.axial[st]), g.radial[st] = J(gaps.radial[st]);
    const BasicControllerOutput<J> cmd =
        commands_at_rest(l, p.set_point, g, {J(current[0]), J(current[1]), J(current[2])});
    for (int i = 0; i < 6; ++i) p.command[i] = cmd.current[i].a;
  }
  ControllerOutput out;
  out.current = p.command;
  apply_current_limits(c.controller, out);
  p.current = out.current;
}

/// Loop k's states at rest: the steady state for its constant error and its command.
std::vector<double> loop_states_at_rest(const blocks::LoopDescription& loop, const blocks::DiscreteLoop& discrete,
                                        Rest rest, double error, double command, double dt, double spin_rate) {
  std::vector<double> states;
  if (rest == Rest::kIntegral || frozen_at_spin(loop)) {
    // [I - A; C] s = [B e; u - D e], least squares (an integral's state is fixed by the command).
    const SisoMatrices f = matrices(loop_form(loop, dt, spin_rate));
    const int m = static_cast<int>(f.A.rows());
    Eigen::MatrixXd lhs(m + 1, m);
    lhs.topRows(m) = Eigen::MatrixXd::Identity(m, m) - f.A;
    lhs.bottomRows(1) = f.C;
    Eigen::VectorXd rhs(m + 1);
    rhs.head(m) = f.B.col(0) * error;
    rhs[m] = command - f.D * error;
    const Eigen::VectorXd s = lhs.completeOrthogonalDecomposition().solve(rhs);
    states.assign(s.data(), s.data() + m);
  } else {
    blocks::LoopState<double> s;
    blocks::start_at_rest(discrete, s, error, 0.0);
    for (int b = 0; b < discrete.path_length; ++b)
      for (int j = 0; j < blocks::state_count(discrete.path[b]); ++j) states.push_back(s.block[b].x[j]);
  }
  return states;
}

/// The operating point with controller blocks (see the header). `p` has rpm and spin_rate.
OperatingPoint operating_point_with_blocks(const SimulationCase& c, OperatingPoint p) {
  const blocks::ControllerDescription desc = c.controller_blocks->at_speed(p.rpm);  // schedules at this speed
  const double dt = c.run.time_step;
  const blocks::DiscreteController bc = blocks::discretize(desc, dt);
  LoopsAtRest l = loops_at_rest(desc, bc);
  std::array<double, 3> low{}, guess{};  // secant low parts; integral loops' starting currents
  for (int st = 0; st < kStations; ++st) station_at_rest(c, desc.loops[st], st, l, p, low[st], guess[st]);
  StateVector<double> x = initial_state(c, p.equilibrium_gap, low);
  x[kH3] = p.spin_rate * c.plant.rim.inertia_polar;
  for (int st = 0; st < kStations; ++st)
    if (l.rest[st] == Rest::kIntegral) l.integral.push_back(st);
  std::array<double, 3> current = guess;
  solve_rest(c, l, x, current, p);
  p.state = x;
  const Gaps<double> gaps = equilibrium_gaps(c, x);
  commands_at_equilibrium(c, l, gaps, current, p);
  const std::array<double, 3> q = blocks::modal_errors<double>(
      {gaps.axial[0] - p.set_point[0], gaps.axial[1] - p.set_point[1], gaps.axial[2] - p.set_point[2]}, geometry().sqrt3);
  for (int k = 0; k < 6; ++k) {
    double error = k < kStations ? gaps.axial[k] - p.set_point[k] : gaps.radial[k - kStations];
    double command = p.command[k];
    if (l.modal && k < kStations) error = q[k], command = l.mode_gain[k] * q[k];  // the chain's own signals
    const std::vector<double> states =
        loop_states_at_rest(desc.loops[k], bc.loops[k], l.rest[k], error, command, dt, p.spin_rate);
    p.controller_state.insert(p.controller_state.end(), states.begin(), states.end());
    if (bc.loops[k].has_zero_power) p.controller_state.push_back(p.set_point[k]);
  }
  if (bc.cross_feedback) p.controller_state.insert(p.controller_state.end(), {q[1], q[2]});
  finish_operating_point(c, x, gaps, p.command, p);
  return p;
}

}  // namespace

OperatingPoint operating_point(const SimulationCase& c_in, double rpm) {
  if (std::string problem = validate_case(c_in); !problem.empty()) throw InputError(problem);
  if (!std::isfinite(rpm)) throw InputError("rpm must be finite");
  const SimulationCase c = unwarped(c_in);
  OperatingPoint p;
  p.rpm = rpm;
  p.spin_rate = rpm * 2.0 * geometry().pi / 60.0;  // OMG3 = RPM*2*PI/60
  if (c.controller_blocks) return operating_point_with_blocks(c, p);
  std::array<double, 3> low{};
  for (int st = 0; st < 3; ++st) {
    try {
      const EquilibriumSolution e = solve_equilibrium_gap(c.plant, c.controller, c.controller.set_point[st]);
      p.equilibrium_gap[st] = e.gap;
      low[st] = e.gap_low;
    } catch (const EquilibriumError& e) {
      throw LinearizationError(e.what());
    }
  }
  StateVector<double> x = initial_state(c, p.equilibrium_gap, low);
  x[kH3] = p.spin_rate * c.plant.rim.inertia_polar;

  // Residual (F3 - WEIGHT, T1, T2) of the rim at rest as a function of (X3, TH1, TH2).
  const double weight = c.plant.rim.weight();
  auto residual = [&](const StateVector<double>& state, Eigen::Matrix3d* jacobian) {
    using J = Jet<3>;
    StateVector<J> xs;
    for (std::size_t i = 0; i < kStateSize; ++i) xs[i] = J(state[i]);
    xs[kX3] = J(state[kX3], 0);
    xs[kTH1] = J(state[kTH1], 1);
    xs[kTH2] = J(state[kTH2], 2);
    const Gaps<J> gaps = bearing_gaps(c.plant, xs);
    const BearingLoads<J> loads = bearing_loads(c.plant, gaps, currents_at_rest(c.controller, c.run.time_step, gaps));
    const J r[3] = {loads.force_z - weight, loads.torque_x, loads.torque_y};
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      out[i] = r[i].a;
      if (jacobian) jacobian->row(i) = r[i].v.transpose();
    }
    return out;
  };
  auto too_large = [&](const Eigen::Vector3d& r) {
    return !(std::abs(r[0]) <= kEquilibriumTolerance * weight) ||
           !(std::abs(r[1]) <= kEquilibriumTolerance * weight * c.plant.rim.radius) ||
           !(std::abs(r[2]) <= kEquilibriumTolerance * weight * c.plant.rim.radius);
  };
  Eigen::Vector3d r = residual(x, nullptr);
  for (int iteration = 0; too_large(r); ++iteration) {
    if (iteration >= 50 || !r.allFinite()) {
      std::ostringstream msg;
      msg << "no levitated equilibrium: after " << iteration
          << " Newton steps on (X3, TH1, TH2) from the listing's secant gaps the residual is F3-WEIGHT = " << r[0]
          << " lb, T1 = " << r[1] << " lb ft, T2 = " << r[2] << " lb ft (tolerance " << kEquilibriumTolerance
          << " of the weight); check the set points and gains";
      throw LinearizationError(msg.str());
    }
    Eigen::Matrix3d jac;
    r = residual(x, &jac);
    const Eigen::Vector3d delta = jac.fullPivLu().solve(-r);
    x[kX3] += delta[0];
    x[kTH1] += delta[1];
    x[kTH2] += delta[2];
    r = residual(x, nullptr);
    p.refined = true;
    p.newton_iterations = iteration + 1;
  }
  p.state = x;
  const Gaps<double> gaps = equilibrium_gaps(c, x);
  p.current = currents_at_rest(c.controller, c.run.time_step, gaps);
  finish_operating_point(c, x, gaps, p.current, p);
  return p;
}

StateVector<double> plant_derivative(const SimulationCase& c, const StateVector<double>& x,
                                     const CurrentVector<double>& u, const std::array<double, 3>& d) {
  return derivative_with_warp(unit_warp_plant(c.plant), x, u, d);
}

Eigen::MatrixXd reduce(const Eigen::MatrixXd& M, const std::vector<int>& kept) { return M(kept, kept); }

ReducedPlant reduced_plant(const LinearModels& m) {
  const std::vector<int>& kept = m.continuous_layout.kept;
  return {m.A(kept, kept),         m.A_closed(kept, kept),      m.B(kept, Eigen::all), m.E(kept, Eigen::all),
          m.C(Eigen::all, kept),   m.Ad(kept, kept),            m.Bd(kept, Eigen::all)};
}

namespace {
constexpr int kStepVariables = 30;  // x (12), f_prev (12), e_prev (6)

int step_size(const RunParameters& run) { return run.integrator == Integrator::kAdamsBashforth2 ? 30 : 18; }

/// Unpacks z into (x, f_prev, e_prev); for RK4 there is no f_prev.
template <class T>
void unpack(const RunParameters& run, const T* z, StateVector<T>& x, StateVector<T>& f_prev, std::array<T, 6>& e_prev) {
  const bool ab2 = run.integrator == Integrator::kAdamsBashforth2;
  for (int i = 0; i < 12; ++i) x[i] = z[i];
  for (int i = 0; i < 12; ++i) f_prev[i] = ab2 ? z[12 + i] : T(0.0);
  for (int i = 0; i < 6; ++i) e_prev[i] = z[(ab2 ? 24 : 12) + i];
}
template <class T>
void pack(const RunParameters& run, const StateVector<T>& x, const StateVector<T>& f_prev, const std::array<T, 6>& e_prev,
          T* z) {
  const bool ab2 = run.integrator == Integrator::kAdamsBashforth2;
  for (int i = 0; i < 12; ++i) z[i] = x[i];
  if (ab2)
    for (int i = 0; i < 12; ++i) z[12 + i] = f_prev[i];
  for (int i = 0; i < 6; ++i) z[(ab2 ? 24 : 12) + i] = e_prev[i];
}
}  // namespace

namespace {

/// The plant's zero-order hold over dt: exp([[A B],[0 0]] dt) = [[Ad Bd],[0 I]].
void zero_order_hold(LinearModels& m) {
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(18, 18);
  augmented.topLeftCorner(12, 12) = m.A * m.dt;
  augmented.topRightCorner(12, 6) = m.B * m.dt;
  const Eigen::MatrixXd transition = augmented.exp();
  m.Ad = transition.topLeftCorner(12, 12);
  m.Bd = transition.topRightCorner(12, 6);
}

/// The simulation model's z at the operating point, with controller blocks.
std::vector<double> block_step_point(const SimulationCase& c, const OperatingPoint& p) {
  const bool ab2 = c.run.integrator == Integrator::kAdamsBashforth2;
  std::vector<double> z(p.state.begin(), p.state.end());
  if (ab2) z.insert(z.end(), p.derivative.begin(), p.derivative.end());  // f_prev = f(x0)
  z.insert(z.end(), p.controller_state.begin(), p.controller_state.end());
  return z;
}

/// Is loop k's zero_power set point held at a bound of its range at the operating point?
bool set_point_clamped(const BlockDescription& z, double dt, double set_point, double current) {
  const double next = set_point + z.zero_power.gain * dt * current;
  return next < z.zero_power.set_point_min || next > z.zero_power.set_point_max;
}

/// The limits' Jacobian at the commands u0 (identity where no limit binds).
Eigen::MatrixXd current_limit_jacobian(const SimulationCase& c, const CurrentVector<double>& command) {
  Eigen::MatrixXd limits(6, 6);
  using J = Jet<6>;
  BasicControllerOutput<J> out;
  for (int i = 0; i < 6; ++i) out.current[i] = J(command[i], i);
  apply_current_limits(c.controller, out);
  for (int i = 0; i < 6; ++i) limits.row(i) = out.current[i].v.transpose();
  return limits;
}

/// The gaps' rates the continuous loops' derivative terms see: e' = (C A) x + (C B) u + (C E) d + F d'.
struct GapRates {
  Eigen::MatrixXd CA, CB, CE;
};

/// How a chain sees the loops: its error is in*e (e the six loops' errors) and its command adds
/// out*u to the six commands (a station loop k: unit vectors; a modal chain: its row of the
/// modal map and its column of the modal command -> current map).
struct ChainWeights {
  Eigen::RowVectorXd in = Eigen::RowVectorXd::Zero(6);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(6);
};

/// The modal chain k's weights, whether or not the chains run modal (the cross feedback's map).
ChainWeights chain_weights_modal(int k, bool modal = true) {
  ChainWeights w;
  if (!(modal && k < kStations)) {
    w.in[k] = 1.0, w.out[k] = 1.0;
    return w;
  }
  const Geometry& g = geometry();
  const double rows[3][3] = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, {1.0 / g.sqrt3, -1.0 / g.sqrt3, 0.0},
                             {-1.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0}};
  for (int st = 0; st < kStations; ++st) {
    w.in[st] = rows[k][st];
    w.out[st] = k == 0 ? 1.0 : k == 1 ? g.centres.tilt_a[st] : g.centres.tilt_b[st];
  }
  return w;
}

ChainWeights chain_weights(const blocks::ControllerDescription& desc, int k) {
  return chain_weights_modal(k, desc.runs_modal());
}

/// Chain k's rows of f, its nk states at `at` (then its set point sp, with a zero_power block z):
/// e = in*(C x - sp + F d);  states' = A s + B e;  commands += out*(C s + D e (+ E e', continuous)).
void add_loop_rows(const LinearModels& m, const SisoMatrices& g, const BlockDescription* z, int k, int at,
                   bool discrete, const GapRates& rates, const ChainWeights& w, ControllerLoopForm& f) {
  const OperatingPoint& p = m.point;
  const double dt = m.dt;
  const int nk = static_cast<int>(g.A.rows());
  const int sp = z ? at + nk : -1;
  const Eigen::RowVectorXd c_in = w.in * m.C, f_in = w.in * m.F;
  f.F.block(at, 0, nk, 12) = g.B * c_in;
  f.F.block(at, at, nk, nk) = g.A;
  f.Fd.block(at, 0, nk, 3) = g.B * f_in;
  f.H.block(0, 0, 6, 12) += w.out * (g.D * c_in);
  f.H.block(0, at, 6, nk) += w.out * g.C;
  f.Hd += w.out * (g.D * f_in);
  if (!discrete) {  // e' = (C A) x + (C B) u - sp' + (C E) d + F d'
    f.H.block(0, 0, 6, 12) += w.out * (g.E * (w.in * rates.CA));
    f.J += w.out * (g.E * (w.in * rates.CB));
    f.Hd += w.out * (g.E * (w.in * rates.CE));
    f.Hd_rate += w.out * (g.E * f_in);
  }
  if (z) {  // a station loop (no zero_power in a modal chain): k is its station
    f.F.block(at, sp, nk, 1) = -g.B;
    f.H(k, sp) = -g.D;
    if (!set_point_clamped(*z, dt, p.set_point[k], p.current[k])) {
      // sp+ = sp + gain*dt*u (discrete), sp' = gain*u (continuous); e' carries -sp'.
      if (discrete) f.F(sp, sp) = 1.0;
      f.G(sp, k) = z->zero_power.gain * (discrete ? dt : 1.0);
      if (!discrete) f.J(k, k) -= g.E * z->zero_power.gain;
    }
  }
}

/// The cross feedback's rows, its states (q_x, q_y previous, discrete) at `at`:
///   u_x += k*OMG3*q_y',  u_y -= k*OMG3*q_x'  (k = gain*sign; q' = (q - q_prev)/dt discrete,
/// the modal rows of e' = (C A) x + (C B) u + (C E) d + F d' continuous), through the tilt columns.
void add_cross_rows(const blocks::ControllerDescription& desc, const LinearModels& m, int at, bool discrete,
                    const GapRates& rates, ControllerLoopForm& f) {
  const ChainWeights wx = chain_weights_modal(1), wy = chain_weights_modal(2);
  const double k = desc.cross_feedback->gain * desc.cross_feedback->sign * m.point.spin_rate;  // A*s/ft
  // u_x from q_y (+k), u_y from q_x (-k).
  const std::array<std::pair<const ChainWeights*, const ChainWeights*>, 2> pairs{{{&wx, &wy}, {&wy, &wx}}};
  for (int i = 0; i < 2; ++i) {
    const ChainWeights& to = *pairs[i].first;
    const ChainWeights& from = *pairs[i].second;
    const double ki = i == 0 ? k : -k;
    const int prev = at + (i == 0 ? 1 : 0);  // the state of `from`'s previous error
    if (discrete) {
      f.H.block(0, 0, 6, 12) += to.out * ((ki / m.dt) * (from.in * m.C));
      f.H.col(prev) += to.out * (-ki / m.dt);
      f.Hd += to.out * ((ki / m.dt) * (from.in * m.F));
    } else {
      f.H.block(0, 0, 6, 12) += to.out * (ki * (from.in * rates.CA));
      f.J += to.out * (ki * (from.in * rates.CB));
      f.Hd += to.out * (ki * (from.in * rates.CE));
      f.Hd_rate += to.out * (ki * (from.in * m.F));
    }
  }
  if (!discrete) return;
  for (int i = 0; i < 2; ++i) {  // q_prev+ = q = in*(C x + F d)
    const ChainWeights& w = i == 0 ? wx : wy;
    f.F.block(at + i, 0, 1, 12) = w.in * m.C;
    f.Fd.block(at + i, 0, 1, 3) = w.in * m.F;
  }
}

/// The plant closed by the blocks, discrete (the step's coordinates, the plant held over dt) or
/// continuous (the prototypes), on w = (x, each loop's states and set point).
ControllerLoopForm block_loop_form(const blocks::ControllerDescription& desc, const LinearModels& m, bool discrete,
                                   const GapRates& rates) {
  std::vector<SisoMatrices> forms;
  int n = 12;
  for (int k = 0; k < 6; ++k) {
    forms.push_back(matrices(loop_form(desc.loops[k], discrete ? m.dt : 0.0, m.point.spin_rate)));
    n += static_cast<int>(forms.back().A.rows()) + (zero_power_block(desc.loops[k]) ? 1 : 0);
  }
  const bool cross = desc.axial_modal && desc.cross_feedback.has_value();
  if (cross && discrete) n += 2;
  ControllerLoopForm f;
  f.F = Eigen::MatrixXd::Zero(n, n);
  f.G = Eigen::MatrixXd::Zero(n, 6);
  f.H = Eigen::MatrixXd::Zero(6, n);
  f.J = Eigen::MatrixXd::Zero(6, 6);
  f.Fd = Eigen::MatrixXd::Zero(n, 3);
  f.Hd = Eigen::MatrixXd::Zero(6, 3);
  f.Hd_rate = Eigen::MatrixXd::Zero(6, 3);
  f.F.topLeftCorner(12, 12) = discrete ? m.Ad : m.A;
  f.G.topRows(12) = discrete ? m.Bd : m.B;
  if (!discrete) f.Fd.topRows(12) = m.E;
  int at = 12;
  for (int k = 0; k < 6; ++k) {
    const BlockDescription* z = zero_power_block(desc.loops[k]);
    add_loop_rows(m, forms[k], z, k, at, discrete, rates, chain_weights(desc, k), f);
    at += static_cast<int>(forms[k].A.rows()) + (z ? 1 : 0);
  }
  if (cross) add_cross_rows(desc, m, at, discrete, rates, f);
  return f;
}

/// The Jacobian of one simulator step with the blocks, in chunks of 32 dual variables.
Eigen::MatrixXd block_step_jacobian(const SimulationCase& c, const blocks::DiscreteController& bc,
                                    const OperatingPoint& p) {
  const std::vector<double> z0 = block_step_point(c, p);
  const int n = static_cast<int>(z0.size());
  constexpr int kChunk = 32;
  using J = Jet<kChunk>;
  Eigen::MatrixXd jacobian(n, n);
  for (int first = 0; first < n; first += kChunk) {
    std::vector<J> z(n), out(n);
    for (int i = 0; i < n; ++i) z[i] = J(z0[i]);
    for (int i = first; i < std::min(n, first + kChunk); ++i) z[i].v[i - first] = 1.0;
    block_step(c, bc, p.current, z.data(), out.data());
    for (int i = 0; i < n; ++i)
      for (int j = first; j < std::min(n, first + kChunk); ++j) jacobian(i, j) = out[i].v[j - first];
  }
  return jacobian;
}

/// The simulation model's states with the blocks: x, [f_prev,] the controller states.
StateLayout block_simulation_layout(const SimulationCase& c, const blocks::ControllerDescription& desc, double dt,
                                    double spin) {
  std::vector<std::string> names = plant_state_names(), units;
  for (const auto& s : names) units.push_back(state_unit(s));
  std::vector<int> neutral{kH3, kTH3};
  if (c.run.integrator == Integrator::kAdamsBashforth2) {
    for (const auto& s : plant_state_names()) names.push_back(s + "DT_prev"), units.push_back(state_unit(s + "DT_prev"));
    neutral.push_back(12 + kH3);
    neutral.push_back(12 + kTH3);
  }
  controller_states(desc, true, dt, spin, names, units);
  return layout(names, neutral, units);
}

/// The input of the simulation model: a current v added to loop k's command is, as for the
/// listing's PD, a change of e_prev of the pd/pid block that makes the command by dt/kd*v
/// (its output moves by kd/dt per ft of e_prev, and e_prev is overwritten by the next error).
/// That block must be in the loop's last group (its output is the command, no filter after it).
void simulation_command_inputs(const blocks::ControllerDescription& desc, double dt, LinearModels& m) {
  const std::vector<std::string>& names = m.simulation_layout.names;
  for (int k = desc.runs_modal() ? kStations : 0; k < blocks::kLoops; ++k) {  // a modal chain's e_prev is no station's
    const std::vector<const BlockDescription*> path = path_blocks(desc.loops[k]);
    std::size_t group = path.size();
    while (group > 0 && path[group - 1]->parallel) --group;
    if (group > 0) --group;  // the group's first block
    for (std::size_t i = group; i < path.size(); ++i) {
      const BlockDescription& b = *path[i];
      const double kd = b.kind == BlockKind::kPd ? b.pd.kd : b.kind == BlockKind::kPid ? b.pid.kd : 0.0;
      if (!(kd > 0.0)) continue;
      const std::string name = loop_prefix(k) + b.display_name() + ".x0";
      for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == name) {
          m.simulation_command_state[k] = static_cast<int>(j);
          m.simulation_command_gain[k] = kd / dt;
        }
      break;
    }
  }
}

/// The three models with the controller blocks (plant Jacobians already in m).
void block_models(const SimulationCase& c, LinearModels& m) {
  m.controller_blocks = true;
  const OperatingPoint& p = m.point;
  const blocks::ControllerDescription desc = c.controller_blocks->at_speed(p.rpm);  // schedules at this speed
  const double dt = m.dt, spin = p.spin_rate;
  const blocks::DiscreteController bc = blocks::discretize(desc, dt);
  zero_order_hold(m);
  const GapRates rates{m.C * m.A, m.C * m.B, m.C * m.E};
  const Eigen::MatrixXd limits = current_limit_jacobian(c, p.command);

  // Both forms, discrete (the step's coordinates) and continuous (prototypes).
  for (const bool discrete : {true, false}) {
    ControllerLoopForm f = block_loop_form(desc, m, discrete, rates);
    std::vector<std::string> names = plant_state_names(), units;
    for (const auto& s : names) units.push_back(state_unit(s));
    controller_states(desc, discrete, dt, spin, names, units);
    if (discrete) {
      f.H = limits * f.H;  // the applied currents: the limits at u0 act on the commands
      f.Hd = limits * f.Hd;
      m.sampled = f.F + f.G * f.H;
      m.sampled_layout = layout(names, {kH3, kTH3}, units);
      m.sampled_loop = std::move(f);
    } else {
      const Eigen::MatrixXd closing = (Eigen::MatrixXd::Identity(6, 6) - f.J).inverse();
      m.A_closed = f.F + f.G * closing * f.H;
      m.closed_layout = layout(names, {kH3, kTH3}, units);
      m.continuous_loop = std::move(f);
    }
  }

  // Simulation: the Jacobian of one step with the blocks.
  m.simulation = block_step_jacobian(c, bc, p);
  m.simulation_layout = block_simulation_layout(c, desc, dt, spin);
  simulation_command_inputs(desc, dt, m);
}

}  // namespace

Eigen::VectorXd simulation_step(const SimulationCase& c_in, const Eigen::VectorXd& z,
                                const CurrentVector<double>& previous_current) {
  const SimulationCase c = unwarped(c_in);
  if (c.controller_blocks) {
    const blocks::DiscreteController bc = blocks::discretize(*c.controller_blocks, c.run.time_step);
    const int n = (c.run.integrator == Integrator::kAdamsBashforth2 ? 24 : 12) + controller_state_count(bc);
    if (z.size() != n) throw InputError("simulation_step: state size mismatch");
    Eigen::VectorXd out(n);
    block_step(c, bc, previous_current, z.data(), out.data());
    return out;
  }
  const int n = step_size(c.run);
  if (z.size() != n) throw InputError("simulation_step: state size mismatch");
  StateVector<double> x, f_prev;
  std::array<double, 6> e_prev;
  unpack(c.run, z.data(), x, f_prev, e_prev);
  step(c, x, f_prev, e_prev);
  Eigen::VectorXd out(n);
  pack(c.run, x, f_prev, e_prev, out.data());
  return out;
}

PlantJacobians plant_jacobians(const SimulationCase& c, const StateVector<double>& x0, const CurrentVector<double>& u0) {
  // f(x, u, d) and y(x, d) with 12 + 6 + 3 dual variables.
  constexpr int N = 12 + 6 + kDisturbances;
  using J = Jet<N>;
  const PlantParameters unit = unit_warp_plant(c.plant);
  StateVector<J> x;
  CurrentVector<J> u;
  std::array<J, 3> d;
  for (int i = 0; i < 12; ++i) x[i] = J(x0[i], i);
  for (int i = 0; i < 6; ++i) u[i] = J(u0[i], 12 + i);
  for (int i = 0; i < 3; ++i) d[i] = J(0.0, 18 + i);
  const StateVector<J> f = derivative_with_warp(unit, x, u, d);
  const std::array<J, 6> y = sensor_gaps(unit, x, d);
  PlantJacobians m;
  m.A.resize(12, 12);
  m.B.resize(12, 6);
  m.E.resize(12, 3);
  for (int i = 0; i < 12; ++i) {
    m.A.row(i) = f[i].v.segment<12>(0).transpose();
    m.B.row(i) = f[i].v.segment<6>(12).transpose();
    m.E.row(i) = f[i].v.segment<3>(18).transpose();
  }
  m.C.resize(6, 12);
  m.D.resize(6, 6);
  m.F.resize(6, 3);
  for (int i = 0; i < 6; ++i) {
    m.C.row(i) = y[i].v.segment<12>(0).transpose();
    m.D.row(i) = y[i].v.segment<6>(12).transpose();
    m.F.row(i) = y[i].v.segment<3>(18).transpose();
  }
  return m;
}

namespace {

/// The analog PD as gain matrices, A/ft and A s/ft: u = -Kp y - Kd y', y' = C x' (C B = 0: gaps
/// do not depend on momenta), so A_closed = A - B (Kp C + Kd C A).
void analog_pd_model(const ControllerParameters& k, LinearModels& m) {
  m.position_gain = Eigen::MatrixXd::Zero(6, 6);
  m.rate_gain = Eigen::MatrixXd::Zero(6, 6);
  for (int st = 0; st < 3; ++st) {
    m.position_gain(st, st) = k.axial_position_gain;
    m.position_gain(3 + st, 3 + st) = k.radial_position_gain;
    m.rate_gain(st, st) = k.axial_rate_gain;
    m.rate_gain(3 + st, 3 + st) = k.radial_rate_gain;
  }
  m.A_closed = m.A - m.B * (m.position_gain * m.C + m.rate_gain * m.C * m.A);
}

/// Sampled: the plant held over dt (zero-order hold) under the listing's control law, with its
/// limits as they stand at u0: u = Ky y + Ke e_prev; z = (x, e_prev).
void sampled_pd_model(const SimulationCase& c, LinearModels& m) {
  const ControllerParameters& k = c.controller;
  const OperatingPoint& p = m.point;
  zero_order_hold(m);
  using J = Jet<12>;
  const Gaps<double> g0 = bearing_gaps(c.plant, p.state);
  Gaps<J> gaps{};
  for (auto& s : gaps.segment) s = J(0.0);
  BasicControllerMemory<J> memory;
  for (int st = 0; st < 3; ++st) {
    gaps.axial[st] = J(g0.axial[st], st);
    gaps.radial[st] = J(g0.radial[st], 3 + st);
    memory.previous_error[st] = J(g0.axial[st] - k.set_point[st], 6 + st);
    memory.previous_error[3 + st] = J(g0.radial[st], 9 + st);
  }
  const BasicControllerOutput<J> out = controller_sample(k, m.dt, gaps, memory);
  m.control_gain_gap.resize(6, 6);
  m.control_gain_memory.resize(6, 6);
  for (int i = 0; i < 6; ++i) {
    m.control_gain_gap.row(i) = out.current[i].v.segment<6>(0).transpose();
    m.control_gain_memory.row(i) = out.current[i].v.segment<6>(6).transpose();
  }
  m.sampled = Eigen::MatrixXd::Zero(18, 18);
  m.sampled.topLeftCorner(12, 12) = m.Ad + m.Bd * m.control_gain_gap * m.C;
  m.sampled.topRightCorner(12, 6) = m.Bd * m.control_gain_memory;
  m.sampled.bottomLeftCorner(6, 12) = m.C;
  std::vector<std::string> sampled_names = plant_state_names();
  for (const auto& n : output_names()) sampled_names.push_back(n + "_prev");
  m.sampled_layout = layout(sampled_names, {kH3, kTH3});
}

/// Simulation: the Jacobian of one step of the simulator's own arithmetic on z = (x, [f_prev,] e_prev).
void simulation_pd_model(const SimulationCase& c, LinearModels& m) {
  const OperatingPoint& p = m.point;
  using J = Jet<kStepVariables>;
  const int n = step_size(c.run);
  std::vector<double> z0(n);
  {
    StateVector<double> f_prev = p.derivative;  // at the fixed point f_prev = f(x0)
    const std::array<double, 6> e_prev = memory_at_rest(c.controller, bearing_gaps(c.plant, p.state)).previous_error;
    pack(c.run, p.state, f_prev, e_prev, z0.data());
  }
  std::vector<J> z(n);
  for (int i = 0; i < n; ++i) z[i] = J(z0[i], i);
  StateVector<J> x, f_prev;
  std::array<J, 6> e_prev;
  unpack(c.run, z.data(), x, f_prev, e_prev);
  step(c, x, f_prev, e_prev);
  pack(c.run, x, f_prev, e_prev, z.data());
  m.simulation.resize(n, n);
  for (int i = 0; i < n; ++i) m.simulation.row(i) = z[i].v.head(n).transpose();
  std::vector<std::string> names = plant_state_names();
  std::vector<int> neutral{kH3, kTH3};
  if (c.run.integrator == Integrator::kAdamsBashforth2) {
    for (const auto& s : plant_state_names()) names.push_back(s + "DT_prev");
    neutral.push_back(12 + kH3);
    neutral.push_back(12 + kTH3);
  }
  for (const auto& s : output_names()) names.push_back(s + "_prev");
  m.simulation_layout = layout(names, neutral);
}

}  // namespace

LinearModels linearize(const SimulationCase& c_in, double rpm) {
  LinearModels m;
  m.point = operating_point(c_in, rpm);
  const SimulationCase c = unwarped(c_in);
  const OperatingPoint& p = m.point;
  m.dt = c.run.time_step;
  m.integrator = c.run.integrator;
  m.substeps = c.run.substeps;

  {
    PlantJacobians j = plant_jacobians(c, p.state, p.current);
    m.A = std::move(j.A), m.B = std::move(j.B), m.C = std::move(j.C);
    m.D = std::move(j.D), m.E = std::move(j.E), m.F = std::move(j.F);
  }
  m.continuous_layout = layout(plant_state_names(), {kH3, kTH3});
  if (c.controller_blocks) {
    block_models(c, m);
    return m;
  }
  m.closed_layout = m.continuous_layout;
  analog_pd_model(c.controller, m);
  sampled_pd_model(c, m);
  simulation_pd_model(c, m);
  return m;
}

}  // namespace amcd::linearize

namespace amcd::linearize {

std::string state_unit(const std::string& name) {
  std::string base = name;
  std::string per_second;
  if (const auto at = base.find("DT_prev"); at != std::string::npos) base = base.substr(0, at), per_second = "/s";
  if (const auto at = base.find("_prev"); at != std::string::npos) base = base.substr(0, at);
  if (base.rfind("TH", 0) == 0) return per_second.empty() ? "rad" : "rad/s";
  if (base[0] == 'H') return "slug*ft^2/s" + per_second;
  if (base[0] == 'P') return "slug*ft/s" + per_second;
  if (base[0] == 'X' || base[0] == 'G') return "ft" + per_second;
  if (name.find('.') != std::string::npos) {  // a controller block's state
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".sp") == 0) return "ft";
    return "ft or A";
  }
  return "";
}

std::string state_unit(const std::string& name, const SimulationCase& c) {
  if (c.controller_blocks && name.find('.') != std::string::npos) {
    // The step's (sampled, simulation) coordinates; the continuous model's own in its state_units.
    std::vector<std::string> names, units;
    controller_states(*c.controller_blocks, true, c.run.time_step, 0.0, names, units);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return units[i];
  }
  return state_unit(name);
}

namespace {

std::vector<int> all_indices(int n) {
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  return all;
}

/// The model on the states `kept` of `layout`, with names and units.
StateSpaceModel on_states(StateSpaceModel s, const StateLayout& layout, bool keep_neutral_states) {
  const std::vector<int> kept = keep_neutral_states ? all_indices(static_cast<int>(layout.names.size())) : layout.kept;
  s.A = Eigen::MatrixXd(s.A(kept, kept));
  s.B = Eigen::MatrixXd(s.B(kept, Eigen::all));
  s.C = Eigen::MatrixXd(s.C(Eigen::all, kept));
  for (int i : kept) {
    s.state_names.push_back(layout.names[i]);
    s.state_units.push_back(i < static_cast<int>(layout.units.size()) ? layout.units[i] : state_unit(layout.names[i]));
  }
  s.output_names = output_names();
  s.output_units.assign(6, "ft");
  if (s.B.cols() > 0) {
    s.input_names = input_names();
    s.input_units.assign(6, "A");
  }
  return s;
}

}  // namespace

StateSpaceModel plant_model(const LinearModels& m, ModelKind kind, bool keep_neutral_states) {
  StateSpaceModel s;
  s.name = kind == ModelKind::kContinuous ? "continuous" : "sampled";
  s.C = m.C;
  s.D = m.D;
  if (kind == ModelKind::kContinuous) {
    s.A = m.A;
    s.B = m.B;
  } else {
    s.A = m.Ad;
    s.B = m.Bd;
    s.sample_time = m.dt;
  }
  return on_states(std::move(s), m.continuous_layout, keep_neutral_states);
}

StateSpaceModel closed_loop_model(const LinearModels& m, ModelKind kind, bool keep_neutral_states) {
  StateSpaceModel s;
  s.name = model_name(kind);
  s.D = Eigen::MatrixXd::Zero(6, 6);
  if (m.controller_blocks) {
    // w = (x, controller states): v added to the commands (continuous, closed through I - J) or
    // to the applied currents (sampled, as the listing's model takes it).
    const bool continuous = kind == ModelKind::kContinuous;
    s.A = continuous ? m.A_closed : kind == ModelKind::kSampled ? m.sampled : m.simulation;
    const int n = static_cast<int>(s.A.rows());
    s.C = Eigen::MatrixXd::Zero(6, n);
    s.C.leftCols(12) = m.C;
    if (continuous) {
      const ControllerLoopForm& f = m.continuous_loop;
      s.B = f.G * (Eigen::MatrixXd::Identity(6, 6) - f.J).inverse();
    } else if (kind == ModelKind::kSampled) {
      s.B = m.sampled_loop.G;
      s.sample_time = m.dt;
    } else {
      s.sample_time = m.dt;
      bool every_loop = true;
      for (int k = 0; k < 6; ++k) every_loop = every_loop && m.simulation_command_state[k] >= 0;
      if (every_loop) {
        // v into the step through each loop's pd/pid e_prev (see linearize): B = dz+/de_prev dt/kd.
        s.B = Eigen::MatrixXd::Zero(n, 6);
        for (int k = 0; k < 6; ++k) s.B.col(k) = m.simulation.col(m.simulation_command_state[k]) / m.simulation_command_gain[k];
      } else {
        s.B = Eigen::MatrixXd::Zero(n, 0), s.D = Eigen::MatrixXd::Zero(6, 0);  // a loop ends in a filter: no input
      }
    }
    const StateLayout& l = continuous ? m.closed_layout : kind == ModelKind::kSampled ? m.sampled_layout : m.simulation_layout;
    return on_states(std::move(s), l, keep_neutral_states);
  }
  if (kind == ModelKind::kContinuous) {
    s.A = m.A_closed;
    s.B = m.B;
    s.C = m.C;
    return on_states(std::move(s), m.continuous_layout, keep_neutral_states);
  }
  const Eigen::MatrixXd& Phi = kind == ModelKind::kSampled ? m.sampled : m.simulation;
  const int n = static_cast<int>(Phi.rows());
  s.A = Phi;
  s.sample_time = m.dt;
  s.C = Eigen::MatrixXd::Zero(6, n);
  s.C.leftCols(12) = m.C;
  if (kind == ModelKind::kSampled) {
    s.B = Eigen::MatrixXd::Zero(n, 6);
    s.B.topRows(12) = m.Bd;
  } else {
    // e_prev is the last six states (model/step.hpp's packing: x, [f_prev,] e_prev).
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(m.control_gain_memory);
    if (lu.rank() == 6) s.B = Phi.rightCols(6) * lu.inverse();
    else s.B = Eigen::MatrixXd::Zero(n, 0), s.D = Eigen::MatrixXd::Zero(6, 0);
  }
  return on_states(std::move(s), kind == ModelKind::kSampled ? m.sampled_layout : m.simulation_layout,
                   keep_neutral_states);
}

}  // namespace amcd::linearize
