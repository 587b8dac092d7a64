/// \file
/// Many cases at once: the listing's simulation for a batch of cases, advanced in lock-step in
/// one thread, one case per lane of a SIMD pack (pack.hpp) running the one controller step
/// (step.hpp). Each case's rows, status, touchdown and sample count equal its simulate()'s,
/// bit for bit. A lane whose run ends (its end, touchdown, divergence, or an early stop asked
/// by keep_running) takes the next case at once, so the lanes stay busy to the last cases.
///
/// Cases run in one stream when they share the step size, print interval, integrator and
/// substeps (and the warp harmonics' count and orders, the radial resolution and whether the
/// bearings act); other cases go to their own streams, transparently.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <span>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd {

struct BatchCaseResult;

/// How simulate_batch runs: lanes, threads, and its two callbacks.
struct BatchOptions {
  /// Lanes per stream: 1, 2, 4, 8 or 16; 0 picks natural_batch_lanes() for this CPU, or the
  /// fewest lanes that hold a stream of fewer cases at once.
  int lanes = 0;
  /// Threads, each running its own streams: 1 (the calling thread only), 0 all cores, or N. With
  /// more than one, the cases are handed out in blocks of 8 x lanes, in order, to whichever
  /// thread is free, and keep_running and on_case_done are called from the thread running the
  /// case (they must be thread-safe). The results do not depend on it.
  int threads = 1;
  /// Called after every printed row of case `index` (its position in the cases given); false
  /// ends that case's run there (an early stop: its result keeps the rows so far). Empty: all
  /// cases run to their end.
  std::function<bool(std::size_t index, const IntervalRow& row)> keep_running;
  /// Called once per case as soon as its result is final (a lane's run ended, or the case was
  /// refused), in the order the stream finishes them (the same for the same cases and lanes),
  /// before its lane takes the next case: keep_running may use what it learns (an early
  /// stop's bound from the cases finished so far).
  std::function<void(std::size_t index, const BatchCaseResult& result)> on_case_done;
  /// True if the options can be run; else false and *why (if given) names the field and its
  /// valid range (lanes 0, 1, 2, 4, 8 or 16; threads 0..4096).
  bool IsValid(std::string* why) const;
};

/// One case's outcome: its result, or the exception simulate() would have thrown for it
/// (std::invalid_argument for an invalid case, EquilibriumError without an equilibrium).
struct BatchCaseResult {
  SimulationResult result;   ///< as simulate() returns it (empty when error is set)
  std::exception_ptr error;  ///< set: result is empty
  bool stopped = false;      ///< keep_running ended the run early
};

/// Runs every case; the results in the order given. Throws amcd::Interrupted if a stop was
/// requested (checked about every 32768 samples), std::invalid_argument for a lane count not
/// listed in BatchOptions.
std::vector<BatchCaseResult> simulate_batch(std::span<const SimulationCase> cases, const BatchOptions& options = {});

/// True when a and b can share a stream (the same step size, print interval, integrator,
/// substeps, warp harmonic count and orders, radial resolution and bearings flag, and both
/// with controller blocks or both without: any blocks, structures and parameters share one).
bool batch_compatible(const SimulationCase& a, const SimulationCase& b);

/// The instruction set the batch simulator runs with on this CPU: "avx512f", "avx2" or
/// "baseline" (SSE2 on x86-64, the compiler's default elsewhere).
const char* batch_instruction_set();
/// The lanes a stream uses by default: 4, measured the fastest with AVX-512 and AVX2 (docs/validation.md,
/// "Performance").
int natural_batch_lanes();

}  // namespace amcd
