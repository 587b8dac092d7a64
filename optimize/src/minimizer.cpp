#include "amcd/optimize/minimizer.hpp"

#include "amcd/model/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include <nlopt.hpp>

namespace amcd::optimize {

namespace {

const std::map<std::string, nlopt::algorithm>& global_algorithms() {
  static const std::map<std::string, nlopt::algorithm> m{{"direct-l", nlopt::GN_DIRECT_L},
                                                         {"direct", nlopt::GN_DIRECT},
                                                         {"crs2", nlopt::GN_CRS2_LM},
                                                         {"isres", nlopt::GN_ISRES},
                                                         {"esch", nlopt::GN_ESCH}};
  return m;
}
const std::map<std::string, nlopt::algorithm>& local_algorithms() {
  static const std::map<std::string, nlopt::algorithm> m{{"bobyqa", nlopt::LN_BOBYQA},
                                                         {"cobyla", nlopt::LN_COBYLA},
                                                         {"sbplx", nlopt::LN_SBPLX},
                                                         {"neldermead", nlopt::LN_NELDERMEAD}};
  return m;
}

struct ThreadState {
  const BatchObjective* f;
  const std::function<void(const Evaluation&)>* on_evaluation;
  std::mutex* lock;
  int thread = 0;
  int count = 0;
  int stage_count = 0, stage_budget = 0;  // some algorithms (CRS2) overshoot maxeval: enforced here
  const char* stage = "";
  std::vector<double> best;
  double best_value = std::numeric_limits<double>::infinity();

  int budget_left() const { return stage_budget - stage_count; }

  /// Evaluates points (at most the stage's budget left); non-finite values count as the worst.
  std::vector<double> evaluate(std::vector<std::vector<double>> points) {
    if (static_cast<int>(points.size()) > budget_left()) points.resize(std::max(0, budget_left()));
    if (points.empty()) return {};
    stage_count += static_cast<int>(points.size());
    std::vector<double> values = (*f)(points, thread, stage);
    if (values.size() != points.size()) throw std::logic_error("minimize_box: the objective returned a wrong count");
    for (std::size_t i = 0; i < points.size(); ++i) {
      double& value = values[i];
      if (!std::isfinite(value)) value = std::numeric_limits<double>::max();
      if (value < best_value || best.empty()) best_value = value, best = points[i];
      if (*on_evaluation) {
        std::lock_guard<std::mutex> guard(*lock);
        (*on_evaluation)(Evaluation{points[i], value, thread, count, stage});
      }
      ++count;
    }
    return values;
  }
};

double trampoline(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* s = static_cast<ThreadState*>(data);
  if (s->budget_left() <= 0) throw nlopt::forced_stop();
  return s->evaluate({x}).front();
}

// Runs one NLopt stage; keeps the thread's best whatever NLopt returns or throws.
void run_stage(nlopt::algorithm algorithm, const std::vector<double>& lower, const std::vector<double>& upper,
               std::vector<double> x, int budget, double seconds, double step, ThreadState& state) {
  if (budget <= 0) return;
  state.stage_count = 0;
  state.stage_budget = budget;
  const unsigned n = static_cast<unsigned>(x.size());
  if (algorithm == nlopt::LN_BOBYQA && n < 2) algorithm = nlopt::LN_SBPLX;  // BOBYQA needs two or more variables
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(trampoline, &state);
  opt.set_maxeval(budget);
  if (seconds > 0) opt.set_maxtime(seconds);
  if (step > 0) opt.set_initial_step(step);
  opt.set_xtol_rel(1e-7);
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  } catch (const std::runtime_error&) {  // NLopt's generic failure: keep what was found
  }
}

/// The radical inverse of i in base b: i's digits mirrored about the point, in [0, 1).
double radical_inverse(unsigned long i, unsigned b) {
  double inverse = 0.0, scale = 1.0 / b;
  for (; i > 0; i /= b, scale /= b) inverse += static_cast<double>(i % b) * scale;
  return inverse;
}

// "halton": the slab's points of a Halton sequence shifted by a seeded random vector (mod 1), in
// batches of up to kHaltonBatch points (the clock is checked between them).
constexpr int kHaltonBatch = 64;
void halton_stage(const std::vector<double>& lower, const std::vector<double>& upper, int budget, unsigned long seed,
                  const std::function<double()>& seconds_left, ThreadState& state) {
  if (budget <= 0) return;
  state.stage_count = 0;
  state.stage_budget = budget;
  // One base per variable (past 20 variables the bases repeat, their shifts still differ).
  static constexpr unsigned kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71};
  const int n = static_cast<int>(lower.size());
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> shift(n);
  for (double& u : shift) u = uniform(random);
  std::vector<std::vector<double>> points;
  for (int i = 1; i <= budget; ++i) {
    std::vector<double> x(n);
    for (int d = 0; d < n; ++d) {
      const double y = std::fmod(radical_inverse(static_cast<unsigned long>(i), kPrimes[d % 20]) + shift[d], 1.0);
      x[d] = lower[d] + (upper[d] - lower[d]) * y;
    }
    points.push_back(std::move(x));
    if (static_cast<int>(points.size()) == kHaltonBatch || i == budget) {
      state.evaluate(std::move(points));
      points.clear();
      if (seconds_left() <= 0) return;
    }
  }
}

// "pattern": the batched compass search with per-axis parabola steps (see the header).
void pattern_stage(std::vector<double> x, int budget, double step, int lanes, const std::function<double()>& seconds_left,
                   ThreadState& state) {
  if (budget <= 0) return;
  state.stage_count = 0;
  state.stage_budget = budget;
  const int n = static_cast<int>(x.size());
  for (double& xi : x) xi = std::clamp(xi, 0.0, 1.0);
  double fx;
  if (!state.best.empty() && state.best == x) {
    fx = state.best_value;
  } else {
    const std::vector<double> v = state.evaluate({x});
    if (v.empty()) return;
    fx = v.front();
  }
  double h = step > 0 ? step : 0.05;
  std::vector<double> model;  // the parabolas' minimum from the last round (empty: none)
  while (state.budget_left() > 0 && h >= 1e-6 && seconds_left() > 0) {
    std::vector<std::vector<double>> points;
    std::vector<int> axis, side;  // each stencil point's axis and side (-1, +1)
    std::vector<bool> full_step;  // at x +- h exactly (not clamped to the box)
    for (int i = 0; i < n; ++i)
      for (int sign : {-1, 1}) {
        std::vector<double> p = x;
        const double target = x[i] + sign * h;
        p[i] = std::clamp(target, 0.0, 1.0);
        if (p[i] == x[i]) continue;  // on the bound
        full_step.push_back(p[i] == target);
        points.push_back(std::move(p));
        axis.push_back(i), side.push_back(sign);
      }
    const std::size_t stencil = points.size();
    if (!model.empty() && model != x && static_cast<int>(stencil) < lanes &&
        std::find(points.begin(), points.end(), model) == points.end())
      points.push_back(model);
    if (points.empty()) break;
    const std::vector<double> values = state.evaluate(points);
    if (values.empty()) break;
    // Parabola through (x - h, x, x + h) per axis with both sides inside the box.
    model = x;
    bool moved_model = false;
    for (int i = 0; i < n; ++i) {
      double minus = 0, plus = 0;
      bool has_minus = false, has_plus = false;
      for (std::size_t k = 0; k < std::min(stencil, values.size()); ++k) {
        if (axis[k] != i) continue;
        if (side[k] < 0) minus = values[k], has_minus = full_step[k];
        else plus = values[k], has_plus = full_step[k];
      }
      const double curvature = plus + minus - 2.0 * fx;
      if (has_minus && has_plus && curvature > 0.0) {
        const double shift = std::clamp(h * (minus - plus) / (2.0 * curvature), -2.0 * h, 2.0 * h);
        model[i] = std::clamp(x[i] + shift, 0.0, 1.0);
        moved_model = moved_model || model[i] != x[i];
      }
    }
    if (!moved_model) model.clear();
    std::size_t best = 0;
    for (std::size_t k = 1; k < values.size(); ++k)
      if (values[k] < values[best]) best = k;
    if (values[best] < fx) {
      if (best >= stencil) h *= 0.5;  // the parabolas' minimum won: look closer around it
      x = points[best];
      fx = values[best];
    } else {
      h *= 0.5;
    }
  }
}

bool batched_global(const std::string& name) { return name == "halton"; }
bool batched_local(const std::string& name) { return name == "pattern"; }

}  // namespace

std::string known_algorithms() {
  std::string g = "halton", l = "pattern";
  for (const auto& [name, a] : global_algorithms()) g += ", " + name;
  for (const auto& [name, a] : local_algorithms()) l += ", " + name;
  return "global: " + g + ", none; local: " + l + ", none; as GLOBAL+LOCAL, GLOBAL or LOCAL";
}

void parse_algorithm(const std::string& spec, MinimizerOptions& o) {
  const auto plus = spec.find('+');
  std::string a = spec.substr(0, plus), b = plus == std::string::npos ? "" : spec.substr(plus + 1);
  auto is_global = [](const std::string& s) { return s == "none" || batched_global(s) || global_algorithms().count(s); };
  auto is_local = [](const std::string& s) { return s == "none" || batched_local(s) || local_algorithms().count(s); };
  if (plus != std::string::npos) {
    if (!is_global(a) || !is_local(b) || (a == "none" && b == "none"))
      throw InputError("algorithm '" + spec + "' is not known (" + known_algorithms() + ")");
    o.global = a, o.local = b;
  } else if (a != "none" && is_global(a)) {
    o.global = a, o.local = "none";
  } else if (a != "none" && is_local(a)) {
    o.global = "none", o.local = a;
  } else {
    throw InputError("algorithm '" + spec + "' is not known (" + known_algorithms() + ")");
  }
}

MinimizerResult minimize_box(int dimension, const std::function<double(const std::vector<double>&, int, const char*)>& f,
                             const std::vector<double>& start_unit, const MinimizerOptions& o,
                             const std::function<void(const Evaluation&)>& on_evaluation) {
  const BatchObjective batch = [&f](const std::vector<std::vector<double>>& points, int thread, const char* stage) {
    std::vector<double> values;
    for (const auto& p : points) values.push_back(f(p, thread, stage));
    return values;
  };
  return minimize_box(dimension, batch, start_unit, o, on_evaluation);
}

bool MinimizerOptions::IsValid(std::string* why) const {
  std::string problem;
  const bool both = global != "none" && local != "none";
  if (global == "none" && local == "none") problem = "algorithm: no stage to run";
  else if (max_evaluations < 1 || max_evaluations > 1000000)
    problem = "max_evaluations " + std::to_string(max_evaluations) + " is out of range: 1..1000000";
  else if (!(std::isfinite(max_time) && max_time >= 0.0)) problem = "max_time must be finite and >= 0 (0: no limit)";
  else if (threads < 0 || threads > 1024) problem = "threads must be in 0..1024 (0: all cores)";
  else if (both && !(global_fraction > 0.0 && global_fraction < 1.0)) problem = "global_fraction must be in (0, 1)";
  else if (!(std::isfinite(local_initial_step) && local_initial_step > 0.0)) problem = "local_initial_step must be finite and > 0";
  else if (lanes < 1) problem = "lanes must be >= 1";
  if (why && !problem.empty()) *why = problem;
  return problem.empty();
}

MinimizerResult minimize_box(int dimension, const BatchObjective& f, const std::vector<double>& start_unit,
                             const MinimizerOptions& o, const std::function<void(const Evaluation&)>& on_evaluation) {
  if (dimension < 1) throw InputError("minimize_box: no variables");
  if (std::string why; !o.IsValid(&why)) throw InputError(why);
  const bool has_global = o.global != "none", has_local = o.local != "none";
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, o.max_evaluations));
  const int global_share = has_global ? static_cast<int>(std::floor(o.max_evaluations * (has_local ? o.global_fraction : 1.0) / threads)) : 0;
  const int local_share = has_local ? (o.max_evaluations - global_share * threads) / threads : 0;
  const auto start = std::chrono::steady_clock::now();
  auto seconds_left = [&]() {
    if (o.max_time <= 0) return 0.0;
    const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::max(1e-3, o.max_time - used);
  };
  // > 0 while the batched stages may go on (always without --max-time).
  const std::function<double()> clock_left = [&]() { return o.max_time > 0 ? seconds_left() - 1e-3 : 1.0; };
  std::mutex lock;
  std::vector<ThreadState> states(threads);
  auto work = [&](int t) {
    ThreadState& s = states[t];
    s.f = &f, s.on_evaluation = &on_evaluation, s.lock = &lock, s.thread = t;
    nlopt::srand(o.seed + static_cast<unsigned long>(t));  // NLopt's generator is thread-local
    std::vector<double> lower(dimension, 0.0), upper(dimension, 1.0);
    std::vector<double> x = start_unit;
    if (has_global) {
      std::vector<double> slab_lower = lower, slab_upper = upper;
      slab_lower[0] = double(t) / threads;
      slab_upper[0] = double(t + 1) / threads;
      for (int i = 0; i < dimension; ++i) x[i] = std::clamp(x[i], slab_lower[i], slab_upper[i]);
      s.stage = "global";
      if (batched_global(o.global))
        halton_stage(slab_lower, slab_upper, global_share, o.seed + static_cast<unsigned long>(t), clock_left, s);
      else
        run_stage(global_algorithms().at(o.global), slab_lower, slab_upper, x, global_share, seconds_left(), 0.0, s);
      if (!s.best.empty()) x = s.best;
    } else if (t > 0) {
      // Local only: thread 0 starts at the given point, the others at points of a seeded
      // low-discrepancy (golden-ratio) sequence.
      for (int i = 0; i < dimension; ++i) x[i] = std::fmod(0.5 + t * (0.6180339887498949 + 0.1 * i), 1.0);
    }
    if (has_local && (o.max_time <= 0 || seconds_left() > 1e-3)) {
      s.stage = "local";
      if (batched_local(o.local))
        pattern_stage(x, local_share, o.local_initial_step, std::max(1, o.lanes), clock_left, s);
      else
        run_stage(local_algorithms().at(o.local), lower, upper, x, local_share, seconds_left(), o.local_initial_step, s);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();

  MinimizerResult r;
  r.threads = threads;
  r.best_value = std::numeric_limits<double>::infinity();
  for (const ThreadState& s : states) {
    r.evaluations += s.count;
    if (!s.best.empty() && s.best_value < r.best_value) r.best_value = s.best_value, r.best_unit = s.best;
  }
  if (r.best_unit.empty()) r.best_unit = start_unit;
  r.stopped_by_time = o.max_time > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.max_time;
  return r;
}

}  // namespace amcd::optimize
