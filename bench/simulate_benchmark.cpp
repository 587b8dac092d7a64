// Speed of the listing's simulation: golden case g2 (dt 0.0005 s, 0 -> 1000 rpm, 2,040,001
// controller samples), single thread. Reported: samples (steps) per second.
//   build/bench/amcd_benchmarks --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "amcd/model/case_parameters.hpp"
#include "amcd/model/simulator.hpp"

namespace {

amcd::SimulationCase g2_case() {
  amcd::SimulationCase c;  // listing defaults
  c.run.time_step = 0.0005;
  c.run.print_interval = 10;
  c.run.rpm_initial = 0;
  c.run.rpm_final = 1000;
  c.plant.warp.axial_amplitude = 0.005 / 12;
  return c;
}

// state.range(0): 0 AB2 (the listing), 1 RK4.
void BM_ListingCaseG2(benchmark::State& state) {
  amcd::SimulationCase c = g2_case();
  if (state.range(0) == 1) c.run.integrator = amcd::Integrator::kRungeKutta4;
  // The default case's sin/cos (the polynomial); the label says which.
  state.SetLabel(std::string(amcd::integrator_name(c.run.integrator)) + ", " +
                 amcd::trigonometry_name(c.plant.warp.trigonometry) + " sin/cos");
  long samples = 0;
  for (auto _ : state) {
    const amcd::SimulationResult r = amcd::simulate(c);
    benchmark::DoNotOptimize(r.rows.back().gppp);
    samples += r.samples;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ListingCaseG2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
