// Bounded derivative-free minimization on the unit box with NLopt, in parallel:
// the global stage splits the box along its first coordinate into one slab per thread and
// runs the global algorithm (DIRECT-L, CRS2, ISRES, ...) on each; the local stage polishes
// each slab's best over the whole box (BOBYQA, COBYLA, Sbplx, ...). Every thread has a
// fixed share of the evaluation budget and its own seed (seed + thread), so the result
// depends only on the seed and the thread count (and on the clock when --max-time stops it).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace amcd::optimize {

struct MinimizerOptions {
  std::string global = "direct-l";  // direct-l, direct, crs2, isres, esch, none
  std::string local = "bobyqa";     // bobyqa, cobyla, sbplx, neldermead, none
  int max_evaluations = 200;        // all threads, both stages
  double max_time = 0.0;            // s; 0: no limit
  unsigned seed = 1;
  int threads = 0;                  // 0: all hardware threads
  double global_fraction = 0.6;     // share of the budget for the global stage
  double local_initial_step = 0.05; // in unit-box coordinates
};

/// Parses "direct-l+bobyqa", "crs2", "bobyqa", "none+sbplx" into options.global/local.
/// Throws std::invalid_argument naming the known algorithms.
void parse_algorithm(const std::string& spec, MinimizerOptions& options);
std::string known_algorithms();

struct Evaluation {
  std::vector<double> unit;  // the point, unit box
  double value = 0.0;
  int thread = 0;
  int index = 0;             // the thread's own count, from 0
  const char* stage = "";    // "global" or "local"
};

struct MinimizerResult {
  std::vector<double> best_unit;
  double best_value = 0.0;
  int evaluations = 0;
  bool stopped_by_time = false;
  int threads = 1;
};

/// f(unit point, thread, stage) must be thread-safe; stage is "global" or "local". on_evaluation is called under a lock after
/// every evaluation, in whatever order threads finish.
MinimizerResult minimize_box(int dimension, const std::function<double(const std::vector<double>&, int, const char*)>& f,
                             const std::vector<double>& start_unit, const MinimizerOptions& options,
                             const std::function<void(const Evaluation&)>& on_evaluation = {});

}  // namespace amcd::optimize
