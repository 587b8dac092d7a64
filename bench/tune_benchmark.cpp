// Throughput of tuning: full candidate evaluations (linear checks + the nonlinear spin-up
// through the critical speed, dt 0.0005 s, 0 to 1000 rpm) per second, serial and parallel.
// Arg: threads. 8 candidates per iteration, spread over KAA and KAR.
//   build/bench/amcd_benchmarks --benchmark_filter=Tune --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>
#include <vector>

#include "amcd/optimize/tuner.hpp"

namespace {

void BM_TuneEvaluations(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  amcd::SimulationCase base;
  amcd::optimize::TuneOptions o;
  o.variables = amcd::optimize::parse_design_variables("kaa,kar");
  o.objective = amcd::optimize::parse_objective("gprms");
  std::vector<std::vector<double>> candidates;
  for (int i = 0; i < 8; ++i) candidates.push_back({4000.0 + 500.0 * i, 20.0 + 10.0 * i});
  long evaluated = 0;
  for (auto _ : state) {
    std::atomic<int> next{0};
    auto work = [&]() {
      for (int i; (i = next.fetch_add(1)) < static_cast<int>(candidates.size());)
        benchmark::DoNotOptimize(amcd::optimize::evaluate_candidate(base, o, candidates[i]).score);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    evaluated += static_cast<long>(candidates.size());
  }
  state.counters["evaluations_per_s"] = benchmark::Counter(static_cast<double>(evaluated), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TuneEvaluations)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
