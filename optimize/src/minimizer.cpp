#include "amcd/optimize/minimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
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
  const std::function<double(const std::vector<double>&, int, const char*)>* f;
  const std::function<void(const Evaluation&)>* on_evaluation;
  std::mutex* lock;
  int thread = 0;
  int count = 0;
  int stage_count = 0, stage_budget = 0;  // some algorithms (CRS2) overshoot maxeval: enforced here
  const char* stage = "";
  std::vector<double> best;
  double best_value = std::numeric_limits<double>::infinity();
};

double trampoline(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* s = static_cast<ThreadState*>(data);
  if (s->stage_count >= s->stage_budget) throw nlopt::forced_stop();
  ++s->stage_count;
  const double v = (*s->f)(x, s->thread, s->stage);
  const double value = std::isfinite(v) ? v : std::numeric_limits<double>::max();
  if (value < s->best_value || s->best.empty()) s->best_value = value, s->best = x;
  if (*s->on_evaluation) {
    std::lock_guard<std::mutex> guard(*s->lock);
    (*s->on_evaluation)(Evaluation{x, value, s->thread, s->count, s->stage});
  }
  ++s->count;
  return value;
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

}  // namespace

std::string known_algorithms() {
  std::string g, l;
  for (const auto& [name, a] : global_algorithms()) g += (g.empty() ? "" : ", ") + name;
  for (const auto& [name, a] : local_algorithms()) l += (l.empty() ? "" : ", ") + name;
  return "global: " + g + ", none; local: " + l + ", none; as GLOBAL+LOCAL, GLOBAL or LOCAL";
}

void parse_algorithm(const std::string& spec, MinimizerOptions& o) {
  const auto plus = spec.find('+');
  std::string a = spec.substr(0, plus), b = plus == std::string::npos ? "" : spec.substr(plus + 1);
  auto is_global = [](const std::string& s) { return s == "none" || global_algorithms().count(s); };
  auto is_local = [](const std::string& s) { return s == "none" || local_algorithms().count(s); };
  if (plus != std::string::npos) {
    if (!is_global(a) || !is_local(b) || (a == "none" && b == "none"))
      throw std::invalid_argument("algorithm '" + spec + "' is not known (" + known_algorithms() + ")");
    o.global = a, o.local = b;
  } else if (global_algorithms().count(a)) {
    o.global = a, o.local = "none";
  } else if (local_algorithms().count(a)) {
    o.global = "none", o.local = a;
  } else {
    throw std::invalid_argument("algorithm '" + spec + "' is not known (" + known_algorithms() + ")");
  }
}

MinimizerResult minimize_box(int dimension, const std::function<double(const std::vector<double>&, int, const char*)>& f,
                             const std::vector<double>& start_unit, const MinimizerOptions& o,
                             const std::function<void(const Evaluation&)>& on_evaluation) {
  if (dimension < 1) throw std::invalid_argument("minimize_box: no variables");
  if (o.max_evaluations < 1) throw std::invalid_argument("max_evaluations must be >= 1");
  const bool has_global = o.global != "none", has_local = o.local != "none";
  if (!has_global && !has_local) throw std::invalid_argument("algorithm: no stage to run");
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
      run_stage(global_algorithms().at(o.global), slab_lower, slab_upper, x, global_share, seconds_left(), 0.0, s);
      if (!s.best.empty()) x = s.best;
    } else if (t > 0) {
      // Local only: thread 0 starts at the given point, the others at points of a seeded
      // low-discrepancy (golden-ratio) sequence.
      for (int i = 0; i < dimension; ++i) x[i] = std::fmod(0.5 + t * (0.6180339887498949 + 0.1 * i), 1.0);
    }
    if (has_local && (o.max_time <= 0 || seconds_left() > 1e-3)) {
      s.stage = "local";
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
