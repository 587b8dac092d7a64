#include "amcd/linearize/modes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "amcd/model/geometry.hpp"

namespace amcd::linearize {

const char* model_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::kContinuous: return "continuous";
    case ModelKind::kSampled: return "sampled";
    case ModelKind::kSimulation: return "simulation";
  }
  return "?";
}

const char* whirl_name(Whirl whirl) {
  switch (whirl) {
    case Whirl::kNone: return "none";
    case Whirl::kForward: return "forward";
    case Whirl::kBackward: return "backward";
  }
  return "?";
}

ModelMatrix model_matrix(const LinearModels& m, ModelKind kind) {
  ModelMatrix out;
  out.kind = kind;
  out.dt = m.dt;
  const StateLayout* l = nullptr;
  const Eigen::MatrixXd* full = nullptr;
  switch (kind) {
    case ModelKind::kContinuous: l = &m.closed_layout; full = &m.A_closed; break;
    case ModelKind::kSampled: l = &m.sampled_layout; full = &m.sampled; out.discrete = true; break;
    case ModelKind::kSimulation: l = &m.simulation_layout; full = &m.simulation; out.discrete = true; break;
  }
  out.matrix = reduce(*full, l->kept);
  for (int i : l->kept) {
    out.names.push_back(l->names[i]);
    out.units.push_back(i < static_cast<int>(l->units.size()) ? l->units[i] : "");
  }
  return out;
}

namespace {

enum class Group { kAxial, kTilt, kRadial, kController, kIntegrator };

struct StateInfo {
  Group group;
  double scale;  // to ft or ft/s (memory states: as their state, times dt for derivatives)
  bool per_second = false;  // a controller prototype's rate state (unit ".../s"): weighed at 1/|s| of the mode
};

StateInfo info(const std::string& name, const std::string& unit, const SimulationCase& c, double dt) {
  const RimParameters& r = c.plant.rim;
  const bool derivative_memory = name.find("DT_prev") != std::string::npos;
  if (!derivative_memory && name.find("_prev") != std::string::npos) return {Group::kController, 1.0};
  if (name.find('.') != std::string::npos) {
    // A controller block's state: in ft as it stands; in A as the gap error (ft) the loop's
    // position gain turns into that current (1 A ~ 1/KAA ft), so an A state does not outweigh
    // the rim's motion by KAA^2 in the mode's label.
    const double kp = name.rfind("axial", 0) == 0 ? c.controller.axial_position_gain : c.controller.radial_position_gain;
    const bool per_second = unit.size() > 2 && unit.compare(unit.size() - 2, 2, "/s") == 0;
    const bool current = unit.rfind("A", 0) == 0;
    return {Group::kController, current && kp > 0.0 ? 1.0 / kp : 1.0, per_second};
  }
  const std::string base = name.substr(0, name.find("DT_prev") == std::string::npos ? name.size() : name.find("DT_prev"));
  double scale = 1.0;
  Group g = Group::kAxial;
  if (base == "H1" || base == "H2") scale = r.radius / r.inertia_transverse, g = Group::kTilt;
  else if (base == "TH1" || base == "TH2") scale = r.radius, g = Group::kTilt;
  else if (base == "P1" || base == "P2") scale = 1.0 / r.mass, g = Group::kRadial;
  else if (base == "X1" || base == "X2") scale = 1.0, g = Group::kRadial;
  else if (base == "P3") scale = 1.0 / r.mass, g = Group::kAxial;
  else if (base == "X3") scale = 1.0, g = Group::kAxial;
  else if (base == "H3") scale = r.radius / r.inertia_polar, g = Group::kTilt;
  else if (base == "TH3") scale = r.radius, g = Group::kTilt;
  if (derivative_memory) return {Group::kIntegrator, scale * dt};
  return {g, scale};
}

std::complex<double> continuous_of(std::complex<double> z, double dt) {
  // s = ln z / dt, with |z| kept >= 1e-300 so a deadbeat root stays finite.
  const double r = std::max(std::abs(z), 1e-300);
  return {std::log(r) / dt, std::arg(z) / dt};
}

void describe(Mode& mode) {
  const double magnitude = std::abs(mode.s);
  mode.frequency_hz = std::abs(mode.s.imag()) / (2.0 * geometry().pi);
  mode.natural_frequency_hz = magnitude / (2.0 * geometry().pi);
  mode.damping_ratio = magnitude > 0.0 ? -mode.s.real() / magnitude : 1.0;
}

/// Indices of the whirl pairs (TH1, TH2) and (X1, X2) among the states, -1 where absent.
struct WhirlPairs {
  int th1 = -1, th2 = -1, x1 = -1, x2 = -1;
};

/// The mode's label and whirl from its unit eigenvector v: the group with the most weight
/// (|v_i|^2, in common units), memory when the controller and integrator states outweigh the rim.
void classify(Mode& mode, const Eigen::VectorXcd& v, const std::vector<StateInfo>& states, const WhirlPairs& pairs) {
  const int n = static_cast<int>(v.size());
  double weight[5] = {0, 0, 0, 0, 0};
  // A rate state X/s of the mode e^(s t) is s times its X: weighed as X.
  const double rate_weight = 1.0 / std::max(std::norm(mode.s), 1e-12);
  for (int i = 0; i < n; ++i)
    weight[static_cast<int>(states[i].group)] += std::norm(v[i]) * (states[i].per_second ? rate_weight : 1.0);
  const double memory = weight[3] + weight[4];
  const double physical = weight[0] + weight[1] + weight[2];
  // Whirl of the (x, y) pair a, b: see the header; +1 forward, -1 backward.
  auto whirl_of = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || mode.s.imag() == 0.0) return 0.0;
    const double size = std::norm(v[ix]) + std::norm(v[iy]);
    if (!(size > 0.0)) return 0.0;
    return -2.0 * std::imag(std::conj(v[ix]) * v[iy]) * (mode.s.imag() > 0 ? 1.0 : -1.0) / size;
  };
  if (memory > physical) {
    mode.label = weight[4] > weight[3] ? "integrator memory" : "controller memory";
  } else if (weight[1] >= weight[0] && weight[1] >= weight[2]) {
    // Nutation whirls forward (with the spin), precession backward.
    mode.whirl_ratio = whirl_of(pairs.th1, pairs.th2);
    mode.label = (mode.s.imag() != 0.0 && mode.whirl_ratio > 0.0) ? "tilt nutation" : "tilt precession";
  } else if (weight[0] >= weight[2]) {
    mode.label = "axial translation";
  } else {
    mode.whirl_ratio = whirl_of(pairs.x1, pairs.x2);
    mode.label = "radial";
  }
  if (mode.s.imag() != 0.0 && mode.whirl_ratio != 0.0)
    mode.whirl = mode.whirl_ratio > 0.0 ? Whirl::kForward : Whirl::kBackward;
}

}  // namespace

ModalAnalysis analyse(const ModelMatrix& m, const SimulationCase& c) {
  const int n = static_cast<int>(m.matrix.rows());
  std::vector<StateInfo> states;
  Eigen::VectorXd scale(n);
  WhirlPairs pairs;
  for (int i = 0; i < n; ++i) {
    states.push_back(info(m.names[i], i < static_cast<int>(m.units.size()) ? m.units[i] : "", c, m.dt));
    scale[i] = states.back().scale;
    if (m.names[i] == "TH1") pairs.th1 = i;
    if (m.names[i] == "TH2") pairs.th2 = i;
    if (m.names[i] == "X1") pairs.x1 = i;
    if (m.names[i] == "X2") pairs.x2 = i;
  }
  // Similarity scaling to common units (ft, ft/s) before the eigen-solve: S M S^-1.
  const Eigen::MatrixXd scaled = scale.asDiagonal() * m.matrix * scale.cwiseInverse().asDiagonal();
  // Bad input, not a fault: absurd gains (--kra 1.8e308) make the matrix overflow.
  const char* gains = "; check the gains KAA, KAR, KRA, KRR (and the bearing constants) are within a physical range";
  if (!scaled.allFinite())
    throw LinearizationError(std::string("the linear model's state matrix is not finite") + gains);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(scaled, true);
  if (solver.info() != Eigen::Success)
    throw LinearizationError(std::string("the eigenvalue solver did not converge on the linear model") + gains);
  ModalAnalysis out;
  out.growth = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    Mode mode;
    const std::complex<double> lambda = solver.eigenvalues()[k];
    if (m.discrete) {
      mode.z = lambda;
      mode.s = continuous_of(lambda, m.dt);
      mode.unstable = std::abs(lambda) > 1.0 + kDiscreteTolerance;
      out.growth = std::max(out.growth, std::abs(lambda));
    } else {
      mode.s = lambda;
      mode.unstable = lambda.real() > kContinuousTolerance;
      out.growth = std::max(out.growth, lambda.real());
    }
    out.unstable = out.unstable || mode.unstable;
    describe(mode);
    Eigen::VectorXcd v = solver.eigenvectors().col(k);
    const double norm = v.norm();
    if (norm > 0.0) v /= norm;
    mode.shape = v;
    classify(mode, v, states, pairs);
    out.modes.push_back(std::move(mode));
  }
  return out;
}

double growth_of(const ModelMatrix& m, const SimulationCase& c) {
  const int n = static_cast<int>(m.matrix.rows());
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale[i] = info(m.names[i], i < static_cast<int>(m.units.size()) ? m.units[i] : "", c, m.dt).scale;
  const Eigen::MatrixXd scaled = scale.asDiagonal() * m.matrix * scale.cwiseInverse().asDiagonal();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(scaled, false);
  double g = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const std::complex<double> lambda = solver.eigenvalues()[k];
    g = std::max(g, m.discrete ? std::abs(lambda) : lambda.real());
  }
  return g;
}

namespace {

bool is_rim_state(const std::string& name) {
  static const char* const names[] = {"H1", "H2", "H3", "P1", "P2", "P3", "TH1", "TH2", "TH3", "X1", "X2", "X3"};
  for (const char* n : names)
    if (name == n) return true;
  return false;
}

Eigen::MatrixXd sub_matrix(const Eigen::MatrixXd& a, const std::vector<int>& index) {
  const auto n = static_cast<Eigen::Index>(index.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) out(i, j) = a(index[i], index[j]);
  return out;
}

}  // namespace

ModelMatrix moving_states(const ModelMatrix& m, std::vector<std::string>* held, double* held_growth) {
  const int n = static_cast<int>(m.matrix.rows());
  // driven[i]: a rim state reaches state i through the nonzero entries of the rows (i <- j).
  std::vector<char> driven(n, 0);
  for (int i = 0; i < n; ++i) driven[i] = is_rim_state(m.names[i]);
  for (bool grew = true; grew;) {
    grew = false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n && !driven[i]; ++j)
        if (j != i && driven[j] && m.matrix(i, j) != 0.0) driven[i] = 1, grew = true;
  }
  std::vector<int> kept, free;
  for (int i = 0; i < n; ++i) (driven[i] ? kept : free).push_back(i);
  if (held_growth) *held_growth = -std::numeric_limits<double>::infinity();
  if (free.empty()) return m;
  if (held)
    for (int i : free) held->push_back(m.names[i]);
  if (held_growth) {
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(sub_matrix(m.matrix, free), false).eigenvalues();
    for (Eigen::Index k = 0; k < lambda.size(); ++k)
      *held_growth = std::max(*held_growth, m.discrete ? std::abs(lambda[k]) : lambda[k].real());
  }
  ModelMatrix out = m;
  out.matrix = sub_matrix(m.matrix, kept);
  out.names.clear(), out.units.clear();
  for (int i : kept) {
    out.names.push_back(m.names[i]);
    out.units.push_back(i < static_cast<int>(m.units.size()) ? m.units[i] : "");
  }
  return out;
}

std::vector<int> assign(const Eigen::MatrixXd& cost) {
  // Hungarian method with potentials, O(n^3); rows and columns 1-based inside.
  const int n = static_cast<int>(cost.rows());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0), way_min(n + 1);
  std::vector<int> column_row(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    column_row[0] = i;
    int j0 = 0;
    std::fill(way_min.begin(), way_min.end(), inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = column_row[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double reduced = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < way_min[j]) way_min[j] = reduced, way[j] = j0;
        if (way_min[j] < delta) delta = way_min[j], j1 = j;
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) u[column_row[j]] += delta, v[j] -= delta;
        else way_min[j] -= delta;
      }
      j0 = j1;
    } while (column_row[j0] != 0);
    do {
      const int j1 = way[j0];
      column_row[j0] = column_row[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> result(n, -1);
  for (int j = 1; j <= n; ++j)
    if (column_row[j] > 0) result[column_row[j] - 1] = j - 1;
  return result;
}

void track(const std::vector<Mode>& previous, std::vector<Mode>& current, bool discrete) {
  const int n = static_cast<int>(current.size());
  if (previous.size() != current.size()) {
    for (int i = 0; i < n; ++i) current[i].id = i;
    return;
  }
  Eigen::MatrixXd cost(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::complex<double> a = discrete ? previous[i].z : previous[i].s;
      const std::complex<double> b = discrete ? current[j].z : current[j].s;
      const double distance = std::abs(a - b) / (std::abs(a) + std::abs(b) + 1e-300);
      const double correlation = std::norm(previous[i].shape.dot(current[j].shape));  // MAC of unit vectors
      cost(i, j) = distance + (1.0 - correlation);
    }
  const std::vector<int> match = assign(cost);
  for (int i = 0; i < n; ++i) current[match[i]].id = previous[i].id;
}

}  // namespace amcd::linearize
