#include "amcd/linearize/linear_model.hpp"

#include <cmath>
#include <sstream>

#include <ceres/jet.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "amcd/model/controller.hpp"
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

StateLayout layout(std::vector<std::string> names, std::vector<int> neutral) {
  StateLayout l;
  l.names = std::move(names);
  l.neutral = std::move(neutral);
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

OperatingPoint operating_point(const SimulationCase& c_in, double rpm) {
  if (std::string problem = validate_case(c_in); !problem.empty()) throw std::invalid_argument(problem);
  if (!std::isfinite(rpm)) throw std::invalid_argument("rpm must be finite");
  const SimulationCase c = unwarped(c_in);
  OperatingPoint p;
  p.rpm = rpm;
  p.spin_rate = rpm * 2.0 * geometry().pi / 60.0;  // OMG3 = RPM*2*PI/60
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
  const Gaps<double> gaps = bearing_gaps(c.plant, x);
  for (int st = 0; st < 3; ++st)
    if (!(std::abs(gaps.axial[st]) < c.plant.bearing.nominal_gap))
      throw LinearizationError("the equilibrium puts station " + std::string(1, char('A' + st)) +
                               "'s gap at or beyond the pole face");
  p.current = currents_at_rest(c.controller, c.run.time_step, gaps);
  const BearingLoads<double> loads = bearing_loads(c.plant, gaps, p.current);
  p.derivative = momentum_derivatives(c.plant, x, loads);
  p.max_force_residual = std::max({std::abs(loads.force_x), std::abs(loads.force_y), std::abs(loads.force_z - weight)});
  p.max_torque_residual = std::max(std::abs(loads.torque_x), std::abs(loads.torque_y));
  double supply = 0.0;
  for (int i = 0; i < 6; ++i) supply += std::abs(p.current[i]);
  for (int st = 0; st < 3; ++st)
    p.current_limits_active = p.current_limits_active || !(p.current[st] < c.controller.positive_current_limit) ||
                              !(p.current[st] > c.controller.negative_current_limit);
  p.current_limits_active = p.current_limits_active || !(supply < c.controller.supply_current_limit);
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

Eigen::VectorXd simulation_step(const SimulationCase& c_in, const Eigen::VectorXd& z) {
  const SimulationCase c = unwarped(c_in);
  const int n = step_size(c.run);
  if (z.size() != n) throw std::invalid_argument("simulation_step: state size mismatch");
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

  // Ideal analog PD: u = -Kp y - Kd y', y' = C x' (C B = 0: gaps do not depend on momenta).
  const ControllerParameters& k = c.controller;
  m.position_gain = Eigen::MatrixXd::Zero(6, 6);
  m.rate_gain = Eigen::MatrixXd::Zero(6, 6);
  for (int st = 0; st < 3; ++st) {
    m.position_gain(st, st) = k.axial_position_gain;
    m.position_gain(3 + st, 3 + st) = k.radial_position_gain;
    m.rate_gain(st, st) = k.axial_rate_gain;
    m.rate_gain(3 + st, 3 + st) = k.radial_rate_gain;
  }
  m.A_closed = m.A - m.B * (m.position_gain * m.C + m.rate_gain * m.C * m.A);

  // Sampled: zero-order hold over dt, exp([[A B],[0 0]] dt) = [[Ad Bd],[0 I]].
  {
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(18, 18);
    augmented.topLeftCorner(12, 12) = m.A * m.dt;
    augmented.topRightCorner(12, 6) = m.B * m.dt;
    const Eigen::MatrixXd transition = augmented.exp();
    m.Ad = transition.topLeftCorner(12, 12);
    m.Bd = transition.topRightCorner(12, 6);
    // The listing's control law (with its limits, as they stand at u0): u = Ky y + Ke e_prev.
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
  }
  std::vector<std::string> sampled_names = plant_state_names();
  for (const auto& n : output_names()) sampled_names.push_back(n + "_prev");
  m.sampled_layout = layout(sampled_names, {kH3, kTH3});

  // Simulation: Jacobian of one step of the simulator's own arithmetic.
  {
    using J = Jet<kStepVariables>;
    const int n = step_size(c.run);
    std::vector<double> z0(n);
    {
      StateVector<double> f_prev = p.derivative;  // at the fixed point f_prev = f(x0)
      const std::array<double, 6> e_prev = memory_at_rest(k, bearing_gaps(c.plant, p.state)).previous_error;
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
  return "";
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
    s.state_units.push_back(state_unit(layout.names[i]));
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
