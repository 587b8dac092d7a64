// Speed of the Campbell sweep: 601 spin rates (0 to 3000 rpm by 5) of all three models
// (continuous, sampled, simulation), eigenvectors, mode tracking, boundary bisection and
// warp transmissibility included, as `amcd campbell` does. Arg: worker threads (0 = all).
//   build/bench/amcd_benchmarks --benchmark_filter=Campbell --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "amcd/linearize/campbell.hpp"

namespace {

void BM_Campbell601(benchmark::State& state) {
  amcd::SimulationCase c;
  c.run.time_step = 0.002;  // the golden g4 sample period: both discrete boundaries inside the sweep
  amcd::linearize::CampbellOptions o;
  o.rpm_min = 0, o.rpm_max = 3000, o.rpm_step = 5;
  o.threads = static_cast<int>(state.range(0));
  o.keep_points = false;
  for (auto _ : state) {
    const auto r = amcd::linearize::campbell(c, o);
    benchmark::DoNotOptimize(r.boundary_rpm[2]);
  }
  state.SetLabel(o.threads == 0 ? "all cores" : std::to_string(o.threads) + " thread(s)");
}
BENCHMARK(BM_Campbell601)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// One linearization (all models' matrices) and its eigen-analysis at one rpm.
void BM_LinearizeOnePoint(benchmark::State& state) {
  amcd::SimulationCase c;
  for (auto _ : state) {
    const auto m = amcd::linearize::linearize(c, 1000.0);
    for (auto kind : amcd::linearize::kAllModels)
      benchmark::DoNotOptimize(amcd::linearize::analyse(amcd::linearize::model_matrix(m, kind), c).growth);
  }
}
BENCHMARK(BM_LinearizeOnePoint)->Unit(benchmark::kMicrosecond);

}  // namespace
