/// \file
/// Bounded derivative-free minimization on the unit box, in parallel: the global stage splits
/// the box along its first coordinate into one slab per thread and searches each; the local
/// stage polishes each slab's best over the whole box. Every thread has a fixed share of the
/// evaluation budget and its own seed (seed + thread), so the result depends only on the seed
/// and the thread count (and on the clock when --max-time stops it).
///
/// Two kinds of algorithm:
///  - NLopt's, one point at a time: global DIRECT-L, DIRECT, CRS2, ISRES, ESCH; local BOBYQA,
///    COBYLA, Sbplx, Nelder-Mead;
///  - batched, many points per call of the objective (so a batch of simulations can run in
///    lock-step): global "halton", the slab's share of a randomly shifted Halton sequence
///    (bases 2, 3, 5, ...; the shift drawn from the thread's seed), in batches of 64; local
///    "pattern", a compass search: each round evaluates x +- h e_i along every axis (clamped to
///    the box) together with, when a lane is free, the minimum of the per-axis parabolas
///    through the last round's points; it moves to the best point found, halves h when none is
///    better or when the parabolas' minimum was the best, and ends when h < 1e-6 or the budget
///    is spent.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace amcd::optimize {

/// The minimizer's algorithms, budget and parallelism.
struct MinimizerOptions {
  std::string global = "halton";    ///< halton (batched), direct-l, direct, crs2, isres, esch, none
  std::string local = "pattern";    ///< pattern (batched), bobyqa, cobyla, sbplx, neldermead, none
  int lanes = 4;                    ///< points a batched stage can evaluate at no extra wall time
  int max_evaluations = 200;        ///< all threads, both stages
  double max_time = 0.0;            ///< s; 0: no limit
  unsigned seed = 1;                ///< thread t draws from seed + t
  int threads = 0;                  ///< 0: all hardware threads
  double global_fraction = 0.6;     ///< share of the budget for the global stage
  double local_initial_step = 0.05; ///< in unit-box coordinates
  /// True if the options can be run; else false and *why (if given) names the field and its
  /// valid range: not both stages none; max_evaluations 1..1e6; max_time finite >= 0; threads
  /// 0..1024; global_fraction in (0, 1) when both stages run; local_initial_step > 0; lanes >= 1.
  bool IsValid(std::string* why) const;
};

/// Parses "direct-l+bobyqa", "crs2", "bobyqa", "none+sbplx" into options.global/local.
/// Throws std::invalid_argument naming the known algorithms.
void parse_algorithm(const std::string& spec, MinimizerOptions& options);
/// The algorithms by name, for messages: "global: halton, ..., none; local: pattern, ..., none; ...".
std::string known_algorithms();

/// One evaluation of the objective, as on_evaluation sees it.
struct Evaluation {
  std::vector<double> unit;  ///< the point, unit box (one coordinate per dimension)
  double value = 0.0;        ///< the objective's value there
  int thread = 0;            ///< the thread that evaluated it
  int index = 0;             ///< the thread's own count, from 0
  const char* stage = "";    ///< "global" or "local"
};

/// The best point a minimization found.
struct MinimizerResult {
  std::vector<double> best_unit;  ///< the best point, unit box (the start when nothing was evaluated)
  double best_value = 0.0;        ///< the objective there
  int evaluations = 0;            ///< evaluations made, all threads
  bool stopped_by_time = false;   ///< max_time ended the search
  int threads = 1;                ///< threads used
};

/// The objective on several points at once (unit box): one value per point, in order.
using BatchObjective =
    std::function<std::vector<double>(const std::vector<std::vector<double>>& points, int thread, const char* stage)>;

/// Minimizes f over the unit box of `dimension` coordinates from `start_unit`.
/// f(points, thread, stage) must be thread-safe; stage is "global" or "local"; NLopt's
/// algorithms pass one point per call. on_evaluation is called under a lock after every
/// evaluation (in a batch's order), in whatever order threads finish.
MinimizerResult minimize_box(int dimension, const BatchObjective& f, const std::vector<double>& start_unit,
                             const MinimizerOptions& options, const std::function<void(const Evaluation&)>& on_evaluation = {});
/// The same for a one-point objective f(unit point, thread, stage).
MinimizerResult minimize_box(int dimension, const std::function<double(const std::vector<double>&, int, const char*)>& f,
                             const std::vector<double>& start_unit, const MinimizerOptions& options,
                             const std::function<void(const Evaluation&)>& on_evaluation = {});

}  // namespace amcd::optimize
