#include "amcd/optimize/warp_fit.hpp"

#include "amcd/model/errors.hpp"

#include "amcd/model/batch_simulator.hpp"

#include "amcd/model/case_parameters.hpp"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include <ceres/ceres.h>
#include <sys/stat.h>
#include <unistd.h>

#include "amcd/linearize/frequency.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::optimize {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// ---------------------------------------------------------------- parameters

enum class ParameterKind { kAxial, kAxialPhase, kRadial, kRadialPhase, kHarmonic, kHarmonicPhase };

struct ParameterSpec {
  ParameterKind kind;
  int harmonic = -1;  // index into the case's harmonics
  std::string name, unit;
  bool phase() const { return kind == ParameterKind::kAxialPhase || kind == ParameterKind::kRadialPhase || kind == ParameterKind::kHarmonicPhase; }
};

std::vector<ParameterSpec> parameter_specs(const WarpFitOptions& o) {
  std::vector<ParameterSpec> p;
  if (o.fit_axial) {
    p.push_back({ParameterKind::kAxial, -1, "axial_warp", "in"});
    if (o.fit_phase) p.push_back({ParameterKind::kAxialPhase, -1, "axial_warp_phase", "deg"});
  }
  if (o.fit_radial) {
    p.push_back({ParameterKind::kRadial, -1, "radial_warp", "in"});
    if (o.fit_phase) p.push_back({ParameterKind::kRadialPhase, -1, "radial_warp_phase", "deg"});
  }
  for (std::size_t h = 0; h < o.harmonics.size(); ++h) {
    const std::string n = "axial_warp_h" + std::to_string(o.harmonics[h]);
    p.push_back({ParameterKind::kHarmonic, static_cast<int>(h), n, "in"});
    p.push_back({ParameterKind::kHarmonicPhase, static_cast<int>(h), n + "_phase", "deg"});
  }
  return p;
}

// The warp amplitudes and phases go through the case's parameter table (model/case_parameters);
// the extra harmonics, which the table does not hold by name, are set here.
const CaseParameter* case_parameter(const std::string& key) {
  const CaseParameter* p = find_case_parameter(key);
  assert(p);  // axial_warp, axial_warp_phase, radial_warp, radial_warp_phase are table keys
  return p;
}

double get_parameter(const SimulationCase& c, const ParameterSpec& s) {
  const WarpParameters& w = c.plant.warp;
  switch (s.kind) {
    case ParameterKind::kAxial:
    case ParameterKind::kAxialPhase:
    case ParameterKind::kRadial:
    case ParameterKind::kRadialPhase: return get_case_parameter(c, s.name);
    case ParameterKind::kHarmonic: return w.harmonics[s.harmonic].amplitude * kInchesPerFoot;
    case ParameterKind::kHarmonicPhase: return w.harmonics[s.harmonic].phase / kDegree;
  }
  return 0.0;
}

void set_parameter(SimulationCase& c, const ParameterSpec& s, double v) {
  WarpParameters& w = c.plant.warp;
  switch (s.kind) {
    case ParameterKind::kAxial:
    case ParameterKind::kAxialPhase:
    case ParameterKind::kRadial:
    case ParameterKind::kRadialPhase: case_parameter(s.name)->set(c, v); break;
    case ParameterKind::kHarmonic: w.harmonics[s.harmonic].amplitude = v / kInchesPerFoot; break;
    case ParameterKind::kHarmonicPhase: w.harmonics[s.harmonic].phase = v * kDegree; break;
  }
}

// An amplitude whose phase is also free is fitted as its two Cartesian components
// (x, y) = a*(cos phase, sin phase), in: no local minimum at a = 0 and no phase wrap, whatever
// the starting phase. Amplitudes alone are fitted as they are (bounded below by 0).
bool paired(const std::vector<ParameterSpec>& specs, std::size_t j) {
  return j + 1 < specs.size() && !specs[j].phase() && specs[j + 1].phase();
}

std::vector<double> to_internal(const std::vector<ParameterSpec>& specs, const std::vector<double>& theta) {
  std::vector<double> z = theta;
  for (std::size_t j = 0; j < specs.size(); ++j)
    if (paired(specs, j)) {
      z[j] = theta[j] * std::cos(theta[j + 1] * kDegree);
      z[j + 1] = theta[j] * std::sin(theta[j + 1] * kDegree);
      ++j;
    }
  return z;
}

std::vector<double> to_report(const std::vector<ParameterSpec>& specs, const double* z) {
  std::vector<double> theta(z, z + specs.size());
  for (std::size_t j = 0; j < specs.size(); ++j)
    if (paired(specs, j)) {
      theta[j] = std::hypot(z[j], z[j + 1]);
      theta[j + 1] = std::atan2(z[j + 1], z[j]) / kDegree;
      ++j;
    }
  return theta;
}

/// d(report)/d(internal), for the covariance.
Eigen::MatrixXd report_jacobian(const std::vector<ParameterSpec>& specs, const std::vector<double>& z) {
  const int k = static_cast<int>(specs.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(k, k);
  for (int j = 0; j < k; ++j)
    if (paired(specs, j)) {
      const double x = z[j], y = z[j + 1], a2 = std::max(x * x + y * y, 1e-300), a = std::sqrt(a2);
      J(j, j) = x / a, J(j, j + 1) = y / a;
      J(j + 1, j) = -y / a2 / kDegree, J(j + 1, j + 1) = x / a2 / kDegree;
      ++j;
    }
  return J;
}

double step_for(const std::vector<ParameterSpec>& specs, std::size_t j, const double* z) {
  if (paired(specs, j)) return std::max(1e-4 * std::hypot(z[j], z[j + 1]), 1e-7);        // in
  if (j > 0 && paired(specs, j - 1)) return std::max(1e-4 * std::hypot(z[j - 1], z[j]), 1e-7);
  if (specs[j].phase()) return 0.01;                                                      // deg
  return std::max(1e-4 * std::abs(z[j]), 1e-7);                                          // in
}

// ---------------------------------------------------------------- one run's model

struct RunModel {
  const MeasuredRun* data = nullptr;
  SimulationCase c;                 // the run's conditions
  std::vector<long> sample_index;   // history: controller sample of each row
  std::vector<std::vector<double>> sigma;  // [column][row]
};

struct Prediction {
  bool ok = false;
  std::size_t rows_reached = 0;  // rows the model's run reached (all of them when ok)
  std::vector<std::vector<double>> values;  // [column][row]
  std::vector<double> rpm;                  // per row
};

class Collector : public SimulationObserver {
 public:
  explicit Collector(const RunModel& m) : m_(m) {
    const std::size_t rows = m.data->time.size();
    p_.values.assign(m.data->columns.size(), std::vector<double>(rows, 0.0));
    p_.rpm.assign(rows, 0.0);
  }
  void on_interval(const IntervalRow& r) override {
    if (m_.data->kind != DataKind::kIntervals || next_ >= p_.rpm.size()) return;
    for (std::size_t k = 0; k < m_.data->columns.size(); ++k) {
      const std::string& col = m_.data->columns[k];
      p_.values[k][next_] = col == "GPPP" ? r.gppp : col == "GPRMS" ? r.gprms : col == "GPBAR" ? r.gpbar
                          : col == "GPL" ? r.gpl : col == "GPU" ? r.gpu : r.crbar;
    }
    p_.rpm[next_++] = r.rpm;
  }
  long history_every() const override { return m_.data->kind == DataKind::kHistory ? 1 : 0; }
  void on_sample(const SampleRecord& s) override {
    if (next_ >= p_.rpm.size() || sample_ != m_.sample_index[next_]) {
      ++sample_;
      return;
    }
    for (std::size_t k = 0; k < m_.data->columns.size(); ++k) {
      const std::string& col = m_.data->columns[k];
      const int i = static_cast<int>(std::find(history_columns().begin(), history_columns().end(), col) - history_columns().begin());
      p_.values[k][next_] = i < 3 ? s.axial_gap[i] : s.radial_gap[i - 3];
    }
    p_.rpm[next_++] = s.rpm;
    ++sample_;
  }
  Prediction take(bool completed) {
    p_.ok = completed && next_ == p_.rpm.size();
    p_.rows_reached = next_;
    return std::move(p_);
  }

 private:
  const RunModel& m_;
  Prediction p_;
  std::size_t next_ = 0;
  long sample_ = 0;
};

Prediction predict(const RunModel& m, const SimulationCase& c) {
  Collector collector(m);
  try {
    const SimulationResult r = simulate(c, &collector);
    return collector.take(r.status == RunStatus::kCompleted);
  } catch (const std::exception&) {
    return collector.take(false);
  }
}

/// Predictions for several cases (case i of the run model[i]) on `threads` threads. The cases
/// of per-interval tables run in lock-step batches (simulate_batch: the same rows, bit for bit,
/// as simulate(); cases of different runs share a batch when their step and print interval
/// agree), one batch per thread of about (cases)/(threads) cases; a time history's cases need
/// every sample, which only simulate() reports, so they run one by one after them.
std::vector<Prediction> predict_all(const std::vector<const RunModel*>& model, const std::vector<SimulationCase>& cases,
                                    int threads) {
  std::vector<Prediction> out(cases.size());
  std::vector<std::size_t> batched, single;  // indices of interval-table cases, history cases
  for (std::size_t i = 0; i < cases.size(); ++i)
    (model[i]->data->kind == DataKind::kIntervals ? batched : single).push_back(i);
  threads = std::max(1, std::min<int>(threads, static_cast<int>(cases.size())));
  const std::size_t chunk = (batched.size() + threads - 1) / threads;
  std::atomic<std::size_t> next_single{0};
  auto work = [&](int t) {
    const std::size_t first = std::min(batched.size(), t * chunk), last = std::min(batched.size(), first + chunk);
    if (last - first == 1) {  // one case: simulate(), faster than a batch of one lane
      out[batched[first]] = predict(*model[batched[first]], cases[batched[first]]);
    } else if (last > first) {
      std::vector<SimulationCase> mine;
      for (std::size_t k = first; k < last; ++k) mine.push_back(cases[batched[k]]);
      const std::vector<BatchCaseResult> results = simulate_batch(mine);  // lanes: the natural width or fewer
      for (std::size_t k = first; k < last; ++k) {
        const std::size_t i = batched[k];
        Collector collector(*model[i]);
        const BatchCaseResult& r = results[k - first];
        if (!r.error)
          for (const IntervalRow& row : r.result.rows) collector.on_interval(row);
        out[i] = collector.take(!r.error && r.result.status == RunStatus::kCompleted);
      }
    }
    for (std::size_t k; (k = next_single.fetch_add(1)) < single.size();) out[single[k]] = predict(*model[single[k]], cases[single[k]]);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  return out;
}

std::string at_line(const MeasuredRun& d, std::size_t row) { return d.path + ":" + std::to_string(d.line[row]) + ": "; }

RunModel build_run(const SimulationCase& base, const MeasuredRun& d, const WarpFitOptions& o) {
  RunModel m;
  m.data = &d;
  m.c = base;
  const double dt = base.run.time_step;
  const double t0 = d.time.front(), span = d.time.back() - t0;
  if (!d.rpm.empty() && !o.rpm_initial_given) m.c.run.rpm_initial = d.rpm.front();
  if (d.kind == DataKind::kIntervals) {
    const double interval = d.time[1] - d.time[0];
    for (std::size_t i = 1; i < d.time.size(); ++i) {
      const double expected = t0 + interval * static_cast<double>(i);
      if (std::abs(d.time[i] - expected) > 1e-6 * interval + 0.5 * dt)
        throw DataError(at_line(d, i) + "TIME " + std::to_string(d.time[i]) + " breaks the print interval " +
                        std::to_string(interval) + " s of the first two rows (expected " + std::to_string(expected) + ")");
    }
    if (interval < dt) throw DataError(at_line(d, 1) + "the print interval (TIME step) is shorter than dt");
    m.c.run.print_interval = interval;
    m.c.run.duration = span;  // the run ends at the data's last row (its last RPM under the spin torque)
  } else {
    for (std::size_t i = 0; i < d.time.size(); ++i) {
      const double k = std::round((d.time[i] - t0) / dt);
      if (std::abs(d.time[i] - t0 - k * dt) > 1e-6 * dt + 1e-9)
        throw DataError(at_line(d, i) + "TIME " + std::to_string(d.time[i]) + " is not a whole number of dt " +
                        std::to_string(dt) + " s after the first row");
      m.sample_index.push_back(static_cast<long>(k));
    }
    m.c.run.print_interval = std::max(span, dt);
    m.c.run.duration = std::max(span, dt);
  }
  if (std::string problem = validate_case(m.c); !problem.empty())
    throw DataError(d.path + ": the run's conditions cannot be simulated: " + problem);
  return m;
}

// ---------------------------------------------------------------- the cost of one run

struct FitContext {
  std::vector<ParameterSpec> specs;
  std::vector<RunModel> runs;
  SimulationCase base;
  int threads = 1;
  std::atomic<int> evaluations{0};
  // Each run's predictions at the points already simulated (internal parameters z, bit for
  // bit): the schedule check's run is the first cost evaluation's, and the final residuals are
  // the last one's, so neither is simulated twice. (Ceres evaluates one cost at a time.)
  std::vector<std::map<std::vector<double>, Prediction>> known;  // [run], sized with runs

  /// Run r's prediction at z, simulated only if not known yet.
  const Prediction& prediction(std::size_t r, const std::vector<double>& z);

  // The cost evaluations' runs at the last point, every run's at once: Ceres evaluates all the
  // runs' costs at one point in turn, and the first of them simulates them all, in batches.
  std::vector<double> point;                   // z
  bool with_perturbed = false;                 // the perturbed runs are in `at_point` too
  std::vector<double> steps;                   // central-difference step of each parameter
  std::vector<std::vector<Prediction>> at_point;  // [run]: the point's, then +h, -h per parameter
  /// Fills point, steps and at_point for z (the perturbed runs too when asked).
  void evaluate_runs(const std::vector<double>& z, bool perturbed);
};

/// The run's case with the fit's internal parameters z.
SimulationCase with_parameters(const SimulationCase& c, const FitContext& f, const double* z) {
  SimulationCase out = c;
  const std::vector<double> theta = to_report(f.specs, z);
  for (std::size_t j = 0; j < f.specs.size(); ++j) set_parameter(out, f.specs[j], theta[j]);
  return out;
}

void FitContext::evaluate_runs(const std::vector<double>& z, bool perturbed) {
  const std::size_t k = specs.size();
  steps.assign(k, 0.0);
  if (perturbed)
    for (std::size_t j = 0; j < k; ++j) steps[j] = step_for(specs, j, z.data());
  // Cases to simulate: per run, the point (unless known), then +h and -h along each parameter.
  std::vector<const RunModel*> model;
  std::vector<SimulationCase> cases;
  std::vector<std::pair<std::size_t, std::size_t>> slot;  // (run, place in at_point[run])
  at_point.assign(runs.size(), {});
  for (std::size_t r = 0; r < runs.size(); ++r) {
    at_point[r].resize(perturbed ? 1 + 2 * k : 1);
    if (const auto it = known[r].find(z); it != known[r].end()) {
      at_point[r][0] = it->second;
    } else {
      model.push_back(&runs[r]), cases.push_back(with_parameters(runs[r].c, *this, z.data())), slot.emplace_back(r, 0);
    }
    if (!perturbed) continue;
    for (std::size_t j = 0; j < k; ++j)
      for (int side = 0; side < 2; ++side) {
        std::vector<double> shifted = z;
        shifted[j] += side == 0 ? steps[j] : -steps[j];
        model.push_back(&runs[r]), cases.push_back(with_parameters(runs[r].c, *this, shifted.data()));
        slot.emplace_back(r, 1 + 2 * j + side);
      }
  }
  std::vector<Prediction> out = predict_all(model, cases, threads);
  evaluations += static_cast<int>(cases.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto [r, place] = slot[i];
    if (place == 0) known[r].emplace(z, out[i]);
    at_point[r][place] = std::move(out[i]);
  }
  point = z;
  with_perturbed = perturbed;
}

const Prediction& FitContext::prediction(std::size_t r, const std::vector<double>& z) {
  auto it = known[r].find(z);
  if (it == known[r].end()) {
    it = known[r].emplace(z, predict(runs[r], with_parameters(runs[r].c, *this, z.data()))).first;
    ++evaluations;
  }
  return it->second;
}

class RunCost : public ceres::CostFunction {
 public:
  RunCost(FitContext& f, int run, bool offsets) : f_(f), run_(run), offsets_(offsets) {
    const MeasuredRun& d = *f.runs[run].data;
    set_num_residuals(static_cast<int>(d.columns.size() * d.time.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(f.specs.size()));
    if (offsets) mutable_parameter_block_sizes()->push_back(static_cast<int>(d.columns.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const RunModel& m = f_.runs[run_];
    const MeasuredRun& d = *m.data;
    const int k = static_cast<int>(f_.specs.size());
    const std::size_t rows = d.time.size(), cols = d.columns.size();
    const bool want_shared = jacobians && jacobians[0];
    const std::vector<double> point(parameters[0], parameters[0] + k);
    // Residuals alone (Ceres trying a step) are computed with the Jacobian's perturbed runs
    // beside them in the same batches when every run is a per-interval table: if Ceres takes
    // the step, it asks for the Jacobian at this very point next, and gets these (same bits).
    if (!(f_.point == point && f_.with_perturbed >= want_shared)) {  // point: empty before the first
      bool all_intervals = true;
      for (const RunModel& run : f_.runs) all_intervals = all_intervals && run.data->kind == DataKind::kIntervals;
      f_.evaluate_runs(point, want_shared || all_intervals);
    }
    const std::vector<Prediction>& out = f_.at_point[run_];
    const std::vector<double>& steps = f_.steps;
    if (!out[0].ok) return false;  // touchdown or divergence: Ceres shrinks its step
    if (want_shared)
      for (const auto& p : out)
        if (!p.ok) return false;
    const double* offset = offsets_ ? parameters[1] : nullptr;
    for (std::size_t c = 0; c < cols; ++c)
      for (std::size_t r = 0; r < rows; ++r) {
        const std::size_t i = c * rows + r;
        const double s = m.sigma[c][r];
        residuals[i] = (out[0].values[c][r] + (offset ? offset[c] : 0.0) - d.values[c][r]) / s;
        if (want_shared)
          for (int j = 0; j < k; ++j)
            jacobians[0][i * k + j] = (out[1 + 2 * j].values[c][r] - out[2 + 2 * j].values[c][r]) / (2.0 * steps[j] * s);
        if (offsets_ && jacobians && jacobians[1])
          for (std::size_t q = 0; q < cols; ++q) jacobians[1][i * cols + q] = q == c ? 1.0 / s : 0.0;
      }
    return true;
  }

 private:
  FitContext& f_;
  int run_;
  bool offsets_;
};

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

// The starting guess: the axial amplitude from the linear transmissibility at each row's rpm
// (least squares of the data on 2|T| WAL, or |T| WAL/sqrt2 for RMS columns); the radial
// amplitude from the radial sensors' spread. Falls back to the case's values.
void starting_guess(FitContext& f, std::vector<double>& theta) {
  double axial_num = 0.0, axial_den = 0.0, radial_num = 0.0, radial_den = 0.0;
  for (const RunModel& m : f.runs) {
    const MeasuredRun& d = *m.data;
    SimulationCase c = m.c;
    auto gain_at = [&](double rpm) {
      try {
        return linearize::transmissibility(linearize::linearize(c, rpm), c);
      } catch (const std::exception&) {
        return linearize::Transmissibility{};
      }
    };
    if (d.kind == DataKind::kIntervals) {
      for (std::size_t r = 1; r < d.time.size(); ++r) {  // rows after the one-sample first row
        const double t = gain_at(d.rpm[r]).axial_sampled[0];
        for (std::size_t k = 0; k < d.columns.size(); ++k) {
          double per_unit = 0.0;
          if (d.columns[k] == "GPPP") per_unit = 2.0 * t;
          if (d.columns[k] == "GPRMS") per_unit = t / std::sqrt(2.0);
          axial_num += per_unit * d.values[k][r];
          axial_den += per_unit * per_unit;
        }
      }
    } else {
      const linearize::Transmissibility t = gain_at(c.run.rpm_initial);
      for (std::size_t k = 0; k < d.columns.size(); ++k) {
        std::vector<double> v = d.values[k];
        double mean = 0.0;
        for (double x : v) mean += x / v.size();
        for (double& x : v) x -= mean;
        const double amplitude = std::sqrt(2.0) * rms(v);
        const int i = static_cast<int>(std::find(history_columns().begin(), history_columns().end(), d.columns[k]) - history_columns().begin());
        if (i < 3) axial_num += t.axial_sampled[i] * amplitude, axial_den += t.axial_sampled[i] * t.axial_sampled[i];
        else radial_num += t.radial_sampled[i - 3] * amplitude, radial_den += t.radial_sampled[i - 3] * t.radial_sampled[i - 3];
      }
    }
  }
  for (std::size_t j = 0; j < f.specs.size(); ++j) {
    const ParameterSpec& s = f.specs[j];
    if (s.kind == ParameterKind::kAxial && axial_den > 0 && axial_num > 0) theta[j] = axial_num / axial_den;
    if (s.kind == ParameterKind::kRadial && radial_den > 0 && radial_num > 0) theta[j] = radial_num / radial_den;
  }
  double axial = 0.0;
  for (std::size_t j = 0; j < f.specs.size(); ++j)
    if (f.specs[j].kind == ParameterKind::kAxial) axial = theta[j];
  for (std::size_t j = 0; j < f.specs.size(); ++j)
    if (f.specs[j].kind == ParameterKind::kHarmonic && theta[j] == 0.0) theta[j] = 0.1 * std::max(axial, 1e-4);
}

// ---------------------------------------------------------------- the fit's stages

/// The fit's parameters and runs: the case with the extra harmonics, one run model per data file.
void set_up_fit(FitContext& f, const SimulationCase& base_in, const std::vector<MeasuredRun>& data,
                const WarpFitOptions& o) {
  f.base = base_in;
  f.specs = parameter_specs(o);
  if (f.specs.empty()) throw DataError("fit: nothing to fit");
  // Extra harmonics join the case's warp (their orders checked by IsValid).
  if (!o.harmonics.empty()) {
    f.base.plant.warp.harmonic_count = static_cast<int>(o.harmonics.size());
    for (std::size_t h = 0; h < o.harmonics.size(); ++h) f.base.plant.warp.harmonics[h] = {o.harmonics[h], 0.0, 0.0};
  }
  f.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (const MeasuredRun& d : data) {
    if (o.fit_offsets && d.kind != DataKind::kHistory)
      throw DataError(d.path + ": fit offsets applies to time histories (sensor offsets), not per-interval tables");
    f.runs.push_back(build_run(f.base, d, o));
  }
  f.known.resize(f.runs.size());
}

// Noise: given (absolute, current, relative) or estimated per column from the residuals.
bool noise_given(const WarpFitOptions& o) { return o.noise || o.noise_relative || o.noise_current; }

// residuals: [run][column] -> the raw residuals of the rows in the fit.
using ResidualsByColumn = std::vector<std::vector<std::vector<double>>>;

/// A row's given noise: absolute (noise in, noise_current A) plus relative, floored at 1e-3 of
/// the column's RMS so near-zero values keep a sane weight. Relative to the model's value when
/// `model` points at a finite one, else to the measured value.
double given_sigma(const WarpFitOptions& o, bool current, double measured, const double* model, double column_scale) {
  double s = 0.0;
  if (current) s = o.noise_current.value_or(0.0);
  else s = o.noise.value_or(0.0);
  const double reference = model && std::isfinite(*model) ? *model : measured;
  if (o.noise_relative) s += *o.noise_relative * std::max(std::abs(reference), 1e-3 * column_scale);
  if (!(s > 0.0)) s = 1e-12 + 1e-6 * std::abs(measured);  // an exact column: weight it heavily
  return s;
}

/// Every run's sigma, [column][row]: given, or estimated per column (from `residuals`, else 1%
/// of the data's RMS). Relative noise is relative to the true value: the first pass takes the
/// measured values, the second (relative_to_model) the fitted model's in `fits` (measured values
/// would weight the ones that happened to read low more heavily and bias the fit low by about 2 r^2).
void set_sigma(FitContext& f, const WarpFitOptions& o, const std::vector<RunFit>& fits, bool relative_to_model,
               const ResidualsByColumn* residuals) {
  const bool given = noise_given(o);
  for (std::size_t r = 0; r < f.runs.size(); ++r) {
    RunModel& m = f.runs[r];
    const MeasuredRun& d = *m.data;
    m.sigma.assign(d.columns.size(), std::vector<double>(d.time.size(), 1.0));
    for (std::size_t c = 0; c < d.columns.size(); ++c) {
      const bool current = d.columns[c] == "CRBAR";
      double estimated = 0.0;
      if (!given) {
        const std::vector<double>& v = residuals ? (*residuals)[r][c] : d.values[c];
        estimated = std::max(rms(v) * (residuals ? 1.0 : 0.01), 1e-12);
      }
      const double column_scale = rms(d.values[c]);
      for (std::size_t i = 0; i < d.time.size(); ++i) {
        if (d.kind == DataKind::kIntervals && i == 0) {
          // The listing's first print (TIME = 0) is a one-sample statistic: GPPP, GPRMS are
          // zero to rounding, and it says nothing of the warp. Left out (zero weight).
          m.sigma[c][i] = std::numeric_limits<double>::infinity();
          continue;
        }
        // NaN where the model's run did not reach
        const double* model = relative_to_model ? &fits[r].fitted[c][i] : nullptr;
        m.sigma[c][i] = given ? given_sigma(o, current, d.values[c][i], model, column_scale) : estimated;
      }
    }
  }
}

/// Check the schedule: the model must reproduce the data's RPM (else the spin torque is wrong).
void check_schedule(FitContext& f, const std::vector<double>& start) {
  for (const RunModel& m : f.runs) {
    const Prediction& p = f.prediction(static_cast<std::size_t>(&m - f.runs.data()), start);
    if (!p.ok)
      throw DataError(m.data->path + ": the run cannot be simulated over the data's span with the starting warp "
                      "(touchdown or divergence); check dt, the gains and the data's rpm range");
    if (m.data->rpm.empty()) continue;
    double worst = 0.0;
    std::size_t row = 0;
    double scale = 0.0;
    for (double r : m.data->rpm) scale = std::max(scale, std::abs(r));
    for (std::size_t i = 0; i < p.rpm.size(); ++i)
      if (std::abs(p.rpm[i] - m.data->rpm[i]) > worst) worst = std::abs(p.rpm[i] - m.data->rpm[i]), row = i;
    if (worst > 0.005 * scale + 0.5)
      throw DataError(at_line(*m.data, row) + "measured RPM " + std::to_string(m.data->rpm[row]) +
                      " but the simulation from RPM " + std::to_string(m.c.run.rpm_initial) + " with spin torque " +
                      std::to_string(m.c.plant.spin_torque) + " lb ft gives " + std::to_string(p.rpm[row]) +
                      ": the fit cannot reproduce this spin schedule; set spin_torque (or rpm_initial)");
  }
}

/// Covariances at a solve's end: of the internal shared parameters (k x k, row-major) and of
/// each run's offsets ([run], row-major).
struct Covariances {
  std::vector<double> shared;
  std::vector<std::vector<double>> offsets;
};

/// The problem: one residual block per run, on z (and the run's offsets, in); amplitudes fitted
/// alone bounded below by 0.
void add_run_costs(ceres::Problem& problem, FitContext& f, const WarpFitOptions& o, std::vector<double>& z,
                   std::vector<std::vector<double>>& offsets) {
  for (std::size_t r = 0; r < f.runs.size(); ++r) {
    offsets[r].resize(f.runs[r].data->columns.size(), 0.0);
    auto* cost = new RunCost(f, static_cast<int>(r), o.fit_offsets);
    if (o.fit_offsets) problem.AddResidualBlock(cost, nullptr, z.data(), offsets[r].data());
    else problem.AddResidualBlock(cost, nullptr, z.data());
  }
  for (int j = 0; j < static_cast<int>(f.specs.size()); ++j)
    if (!f.specs[j].phase() && !paired(f.specs, j)) problem.SetParameterLowerBound(z.data(), j, 0.0);
}

ceres::Solver::Options solver_options(bool sparse, int iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = sparse && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                   ? ceres::SPARSE_NORMAL_CHOLESKY
                                   : ceres::DENSE_QR;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.max_num_iterations = iterations;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-10;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;  // the first cost at a point runs every run's simulations in parallel itself
  return options;
}

// Guard: Eigen's SVD under the covariance can crash on non-finite or overflowing entries
// (one measured value of 1e300); such a Jacobian gets a note instead of a covariance.
bool jacobian_scaled(ceres::Problem& problem) {
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  bool scaled = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, &jacobian) &&
                std::isfinite(cost);
  constexpr double kLargest = 1e100;  // squares and products stay far from overflow
  for (double v : residuals) scaled = scaled && std::isfinite(v) && std::abs(v) <= kLargest;
  for (double v : jacobian.values) scaled = scaled && std::isfinite(v) && std::abs(v) <= kLargest;
  return scaled;
}

/// Covariance of the shared parameters (and of the offsets); `ok` false when the Jacobian is not
/// scaled or Ceres cannot compute it.
Covariances covariances_at(ceres::Problem& problem, bool sparse, bool scaled, const std::vector<double>& z,
                           const std::vector<std::vector<double>>& offsets, bool fit_offsets, bool& ok) {
  ceres::Covariance::Options copt;
  copt.algorithm_type = sparse ? ceres::SPARSE_QR : ceres::DENSE_SVD;
  copt.null_space_rank = sparse ? 0 : -1;
  copt.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{z.data(), z.data()}};
  if (fit_offsets)
    for (auto& off : offsets) blocks.emplace_back(off.data(), off.data());
  Covariances out{std::vector<double>(z.size() * z.size()), std::vector<std::vector<double>>(offsets.size())};
  ok = scaled && covariance.Compute(blocks, &problem) && covariance.GetCovarianceBlock(z.data(), z.data(), out.shared.data());
  if (ok && fit_offsets)
    for (std::size_t r = 0; r < offsets.size(); ++r) {
      out.offsets[r].resize(offsets[r].size() * offsets[r].size());
      covariance.GetCovarianceBlock(offsets[r].data(), offsets[r].data(), out.offsets[r].data());
    }
  return out;
}

/// One solve from z (and the offsets), at most `iterations` Ceres iterations; the solver's figures
/// and covariance_ok into result, covariance_scaled: the Jacobian at the end was fit for the covariance.
Covariances solve(FitContext& f, const WarpFitOptions& o, int iterations, std::vector<double>& z,
                  std::vector<std::vector<double>>& offsets, WarpFitResult& result, bool& covariance_scaled) {
  const bool sparse = f.runs.size() > 1 || o.fit_offsets;
  ceres::Problem problem;
  add_run_costs(problem, f, o, z, offsets);
  const ceres::Solver::Options options = solver_options(sparse, iterations);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations += static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.message;
  result.linear_solver = options.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY ? "SPARSE_NORMAL_CHOLESKY (SuiteSparse)" : "DENSE_QR";
  covariance_scaled = jacobian_scaled(problem);
  return covariances_at(problem, sparse, covariance_scaled, z, offsets, o.fit_offsets, result.covariance_ok);
}

/// A run's fit at prediction p: the model's rpm and values; rows the model's run did not reach
/// have no fitted value (NaN: an empty cell), not 0.
RunFit run_fit(const RunModel& m, const Prediction& p) {
  const MeasuredRun& d = *m.data;
  RunFit fit;
  fit.path = d.path;
  fit.kind = d.kind;
  fit.columns = d.columns;
  fit.rpm_initial = m.c.run.rpm_initial;
  fit.rpm_final = p.rpm.empty() ? 0.0 : p.rpm.back();
  fit.model_rpm = p.rpm;
  fit.fitted = p.values;
  for (std::size_t i = p.rows_reached; i < fit.model_rpm.size(); ++i) {
    fit.model_rpm[i] = std::numeric_limits<double>::quiet_NaN();
    for (auto& column : fit.fitted) column[i] = std::numeric_limits<double>::quiet_NaN();
  }
  return fit;
}

/// Every run's fit at z (fitted values with their offsets, in) into `fits`; returns the raw
/// residuals of the rows in the fit, [run][column].
ResidualsByColumn fit_runs(FitContext& f, const WarpFitOptions& o, const std::vector<double>& z,
                           const std::vector<std::vector<double>>& offsets, std::vector<RunFit>& fits) {
  ResidualsByColumn out(f.runs.size());
  fits.clear();
  for (std::size_t r = 0; r < f.runs.size(); ++r) {
    const RunModel& m = f.runs[r];
    const MeasuredRun& d = *m.data;
    const Prediction p = f.prediction(r, z);
    RunFit fit = run_fit(m, p);
    std::vector<double> all;
    out[r].resize(d.columns.size());
    for (std::size_t c = 0; c < d.columns.size(); ++c) {
      for (std::size_t i = 0; i < d.time.size(); ++i) {
        const double off = o.fit_offsets ? offsets[r][c] : 0.0;
        if (p.ok) fit.fitted[c][i] += off;
        const double e = p.ok ? fit.fitted[c][i] - d.values[c][i] : 0.0;
        if (!std::isfinite(m.sigma[c][i])) continue;  // a row left out of the fit
        out[r][c].push_back(e);
        all.push_back(e);
      }
    }
    fit.residual_rms = rms(all);
    fits.push_back(std::move(fit));
  }
  return out;
}

/// The solve, then with noise not given (weights from the first pass's residuals, per column)
/// or relative (on the fitted model's values) a second; result.runs: the fit at the end.
Covariances solve_in_passes(FitContext& f, const WarpFitOptions& o, std::vector<double>& z,
                            std::vector<std::vector<double>>& offsets, WarpFitResult& result, bool& covariance_scaled) {
  Covariances covariances = solve(f, o, o.max_iterations, z, offsets, result, covariance_scaled);
  if (!noise_given(o)) {
    const ResidualsByColumn residuals = fit_runs(f, o, z, offsets, result.runs);
    set_sigma(f, o, result.runs, false, &residuals);
    covariances = solve(f, o, o.max_iterations, z, offsets, result, covariance_scaled);
  } else if (o.noise_relative) {
    fit_runs(f, o, z, offsets, result.runs);
    set_sigma(f, o, result.runs, true, nullptr);
    covariances = solve(f, o, o.max_iterations, z, offsets, result, covariance_scaled);
  }
  fit_runs(f, o, z, offsets, result.runs);
  return covariances;
}

/// Normalized and raw residual RMS into result; returns the variance scale: chi2 per degree of
/// freedom when the noise is estimated, else 1.
double report_residual_rms(const FitContext& f, const WarpFitOptions& o,
                           const std::vector<std::vector<double>>& offsets, WarpFitResult& result) {
  double chi2 = 0.0, raw2 = 0.0;
  std::size_t n = 0;
  for (std::size_t r = 0; r < f.runs.size(); ++r) {
    const MeasuredRun& d = *f.runs[r].data;
    for (std::size_t c = 0; c < d.columns.size(); ++c)
      for (std::size_t i = 0; i < d.time.size(); ++i) {
        if (!std::isfinite(f.runs[r].sigma[c][i])) continue;
        const double e = result.runs[r].fitted[c][i] - d.values[c][i];
        if (!std::isfinite(e)) continue;  // a row the model's run did not reach
        chi2 += std::pow(e / f.runs[r].sigma[c][i], 2);
        raw2 += e * e;
        ++n;
      }
  }
  std::size_t free = f.specs.size();
  if (o.fit_offsets)
    for (const auto& off : offsets) free += off.size();
  result.residual_rms = std::sqrt(chi2 / n);
  result.residual_rms_raw = std::sqrt(raw2 / n);
  return noise_given(o) ? 1.0 : (n > free ? chi2 / (n - free) : 1.0);
}

/// The shared parameters back in amplitude and phase: theta = to_report(z), cov = J cov_z J^T;
/// their standard deviations (cov scaled by `scale`) and correlation, or why there are none.
void report_parameters(const std::vector<ParameterSpec>& specs, const std::vector<double>& z,
                       const std::vector<double>& cov_internal, double scale, bool covariance_scaled,
                       WarpFitResult& result) {
  const int k = static_cast<int>(specs.size());
  const std::vector<double> theta = to_report(specs, z.data());
  std::vector<double> cov(k * k, 0.0);
  if (result.covariance_ok) {
    const Eigen::MatrixXd J = report_jacobian(specs, z);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> cz(cov_internal.data(), k, k);
    const Eigen::MatrixXd c = J * cz * J.transpose();
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) cov[a * k + b] = c(a, b);
  }
  for (int j = 0; j < k; ++j) {
    result.parameters[j].value = theta[j];
    if (result.covariance_ok && cov[j * k + j] >= 0) result.parameters[j].stddev = std::sqrt(cov[j * k + j] * scale);
  }
  if (result.covariance_ok) {
    result.correlation.resize(k, k);
    for (int a = 0; a < k; ++a) {
      result.correlation_names.push_back(specs[a].name);
      for (int b = 0; b < k; ++b) {
        const double d = std::sqrt(cov[a * k + a] * cov[b * k + b]);
        result.correlation(a, b) = d > 0 ? cov[a * k + b] / d : (a == b ? 1.0 : 0.0);
      }
    }
  } else if (!covariance_scaled) {
    result.covariance_note = "no covariance: the residuals or their Jacobian are not finite or beyond 1e100 at the fit's end (check the data's magnitudes and units)";
  } else {
    result.covariance_note = "the covariance is rank deficient: the data do not determine every free parameter (try fewer fitted parameters or more data)";
  }
}

/// Each run's fitted sensor offsets (in) with their standard deviations (cov scaled by `scale`).
void report_offsets(const FitContext& f, const std::vector<std::vector<double>>& offsets,
                    const std::vector<std::vector<double>>& cov_off, double scale, WarpFitResult& result) {
  for (std::size_t r = 0; r < f.runs.size(); ++r)
    for (std::size_t c = 0; c < offsets[r].size(); ++c) {
      FittedParameter p{"offset_" + f.runs[r].data->columns[c], "in", 0.0, offsets[r][c], {}};
      if (result.covariance_ok) {
        const std::size_t m = offsets[r].size();
        p.stddev = std::sqrt(std::max(0.0, cov_off[r][c * m + c] * scale));
      }
      result.runs[r].offsets.push_back(p);
    }
}

/// Noise as used: per run and column, the relative noise or the last row's sigma.
void report_noise(const FitContext& f, const WarpFitOptions& o, WarpFitResult& result) {
  for (std::size_t r = 0; r < f.runs.size(); ++r)
    for (std::size_t c = 0; c < f.runs[r].data->columns.size(); ++c)
      result.noise.emplace_back(f.runs[r].data->path + ":" + f.runs[r].data->columns[c],
                                o.noise_relative ? *o.noise_relative : f.runs[r].sigma[c].back());
}

}  // namespace

bool WarpFitOptions::IsValid(std::string* why) const {
  std::string problem;
  auto noise_ok = [](const std::optional<double>& v) { return !v || (std::isfinite(*v) && *v > 0.0); };
  if (fit_phase && !fit_axial && !fit_radial) problem = "fit phase frees the phases of the fitted amplitudes: add axial or radial";
  else if (!fit_axial && !fit_radial && harmonics.empty()) problem = "fit: nothing to fit";
  else if (harmonics.size() > static_cast<std::size_t>(WarpParameters::kMaxHarmonics))
    problem = "harmonics: at most 4 extra harmonics";
  for (int order : harmonics)
    if (problem.empty() && (order < 1 || order > kMaxWarpOrder || order == 2))
      problem = "harmonics: '" + std::to_string(order) + "' must be an order 1..8 other than 2 (2/rev is axial_warp)";
  if (!problem.empty()) {
  } else if (!noise_ok(noise)) {
    problem = "noise (in) must be finite and > 0";
  } else if (!noise_ok(noise_current)) {
    problem = "noise_current (A) must be finite and > 0";
  } else if (!noise_ok(noise_relative)) {
    problem = "noise_relative must be finite and > 0";
  } else if (threads < 0 || threads > 1024) {
    problem = "threads must be in 0..1024 (0: all cores)";
  } else if (max_iterations < 1 || max_iterations > 10000) {
    problem = "max_iterations must be in 1..10000";
  }
  if (why && !problem.empty()) *why = problem;
  return problem.empty();
}

WarpFitResult fit_warp(const SimulationCase& base_in, const std::vector<MeasuredRun>& data, const WarpFitOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw InputError(why);
  if (data.empty()) throw DataError("give at least one data file");
  FitContext f;
  set_up_fit(f, base_in, data, o);
  const int k = static_cast<int>(f.specs.size());
  std::vector<double> theta(k);
  for (int j = 0; j < k; ++j) theta[j] = get_parameter(f.base, f.specs[j]);
  starting_guess(f, theta);
  WarpFitResult result;
  for (int j = 0; j < k; ++j) result.parameters.push_back({f.specs[j].name, f.specs[j].unit, theta[j], theta[j], {}});
  std::vector<double> z = to_internal(f.specs, theta);  // what Ceres moves
  std::vector<std::vector<double>> offsets(f.runs.size());  // [run][column], in: Ceres moves them with fit offsets

  result.noise_estimated = !noise_given(o);
  set_sigma(f, o, result.runs, false, nullptr);
  check_schedule(f, z);
  bool covariance_scaled = true;  // the last solve's Jacobian was fit for the covariance
  const Covariances covariances = solve_in_passes(f, o, z, offsets, result, covariance_scaled);
  const double scale = report_residual_rms(f, o, offsets, result);
  report_parameters(f.specs, z, covariances.shared, scale, covariance_scaled, result);
  if (o.fit_offsets) report_offsets(f, offsets, covariances.offsets, scale, result);
  report_noise(f, o, result);
  result.evaluations = f.evaluations;
  return result;
}

// ---------------------------------------------------------------- synthetic data

namespace {
std::string number(double v) {
  if (v == 0.0) v = 0.0;
  char b[32];
  std::snprintf(b, sizeof b, "%.16E", v);
  return b;
}

class SynthWriter : public SimulationObserver {
 public:
  SynthWriter(std::FILE* f, const SynthOptions& o) : f_(f), o_(o), random_(o.seed) {}
  double gap(double v) { return checked(v + noise(o_.noise + o_.noise_relative * std::abs(v))); }
  double current(double v) { return checked(v + noise(o_.noise_current + o_.noise_relative * std::abs(v))); }
  // A value the data reader takes (finite, within kMaxDataMagnitude), or the run stops here.
  static double checked(double v) {
    if (!(std::abs(v) <= kMaxDataMagnitude))
      throw DataError("a synthetic value is not finite or beyond +-1e6 (the measured-data limit): the run diverged");
    return v;
  }
  void on_interval(const IntervalRow& r) override {
    if (o_.kind != DataKind::kIntervals) return;
    const double v[] = {r.time, r.rpm, gap(r.gpbar), gap(r.gprms), gap(r.gpl), gap(r.gpu), gap(r.gppp), current(r.crbar),
                        current(r.crl), current(r.cru), r.cng, r.cps, gap(r.rbl), gap(r.rbu), gap(r.rbbar)};
    for (double x : v) std::fprintf(f_, "%s,", number(x).c_str());
    std::fprintf(f_, "%ld\n", r.samples);
    ++rows;
  }
  long history_every() const override { return o_.kind == DataKind::kHistory ? o_.history_every : 0; }
  void on_sample(const SampleRecord& s) override {
    std::fprintf(f_, "%s,%s", number(s.time).c_str(), number(s.rpm).c_str());
    for (double g : s.axial_gap) std::fprintf(f_, ",%s", number(gap(g)).c_str());
    for (double g : s.radial_gap) std::fprintf(f_, ",%s", number(gap(g)).c_str());
    std::fprintf(f_, "\n");
    ++rows;
  }
  int rows = 0;

 private:
  double noise(double sigma) { return sigma > 0 ? sigma * normal_(random_) : 0.0; }
  std::FILE* f_;
  SynthOptions o_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};
}  // namespace

bool IsValid(const SynthOptions& o, std::string* why) {
  auto check = [&](double v, const char* name, double most, const char* unit) {
    if (std::isfinite(v) && v >= 0.0 && v <= most) return true;
    if (why) {
      char b[200];
      std::snprintf(b, sizeof b, "%s = %.6g must be a finite number in 0..%g%s", name, v, most, unit);
      *why = b;
    }
    return false;
  };
  if (!check(o.noise, "noise", 1.0, " in") || !check(o.noise_relative, "noise_relative", 10.0, "") ||
      !check(o.noise_current, "noise_current", 100.0, " A"))
    return false;
  if (o.history_every < 1) {
    if (why) *why = "history_every must be a whole number >= 1";
    return false;
  }
  return true;
}

int write_synthetic_data(const SimulationCase& c, const SynthOptions& o, std::FILE* f) {
  if (std::string why; !IsValid(o, &why)) throw InputError(why);
  std::fprintf(f, "# amcd synth-data: simulated %s, axial warp %.9g in, radial warp %.9g in, phases %.9g/%.9g deg; "
                  "noise %g in + %g*|value|, currents %g A, seed %lu\n",
               o.kind == DataKind::kIntervals ? "per-interval table" : "time history", c.plant.warp.axial_amplitude * 12,
               c.plant.warp.radial_amplitude * 12, c.plant.warp.axial_phase / kDegree, c.plant.warp.radial_phase / kDegree,
               o.noise, o.noise_relative, o.noise_current, o.seed);
  if (o.kind == DataKind::kIntervals)
    std::fprintf(f, "TIME,RPM,GPBAR,GPRMS,GPL,GPU,GPPP,CRBAR,CRL,CRU,CNG,CPS,RBL,RBU,RBBAR,NP\n");
  else
    std::fprintf(f, "TIME,RPM,GAA,GAB,GAC,GRA,GRB,GRC\n");
  SynthWriter w(f, o);
  const SimulationResult r = simulate(c, &w);
  if (r.status != RunStatus::kCompleted) throw DataError("the synthetic run touched down or diverged: no data written beyond it");
  return w.rows;
}

int write_synthetic_data(const SimulationCase& c, const SynthOptions& o, const std::string& path) {
  // A temporary file beside `path`, renamed into place once written and checked: a failed
  // write (a full disk) leaves the previous file as it was.
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  struct stat st {};
  const bool in_place = ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);  // a device, a FIFO: written directly
  const std::string tmp =
      in_place ? path : (dir / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw DataError(path + ": cannot write the file (" + std::strerror(errno) + ")");
  auto finish = [&]() {  // flush, sync, close and rename; throws DataError naming the file
    int error = 0;
    if (std::fflush(f) != 0 || std::ferror(f)) error = errno ? errno : EIO;
    if (!error && !in_place && ::fsync(::fileno(f)) != 0) error = errno;
    if (std::fclose(f) != 0 && !error) error = errno ? errno : EIO;
    if (!error && !in_place && std::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
    if (error) {
      if (!in_place) std::remove(tmp.c_str());
      throw DataError(path + ": write failed (" + std::strerror(error) + "); the previous file, if any, is left as it was");
    }
  };
  int rows = 0;
  try {
    rows = write_synthetic_data(c, o, f);
  } catch (const DataError&) {
    finish();  // a touchdown: what was written up to it is kept, as before
    throw;
  } catch (...) {
    std::fclose(f);
    if (!in_place) std::remove(tmp.c_str());
    throw;
  }
  finish();
  return rows;
}

}  // namespace amcd::optimize
