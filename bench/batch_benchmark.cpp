// Throughput of the batch simulator on golden case g2 (dt 0.0005 s, 0 -> 1000 rpm, 2,040,001
// samples per case): steps x cases per second of CPU time in one thread, for a batch of 1, 2,
// 4, 8, 16 lanes (one case per lane, the gains varied by 1% per lane), against simulate() on
// the same cases one after another (lanes = 0). CPU time, not wall time: on a shared machine
// it is the work one core does.
//   build/bench/amcd_benchmarks --benchmark_filter=BatchG2 --benchmark_repetitions=3
//     (with --benchmark_report_aggregates_only=true)
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "amcd/model/batch_simulator.hpp"
#include "amcd/model/simulator.hpp"

namespace {

std::vector<amcd::SimulationCase> g2_cases(int count) {
  std::vector<amcd::SimulationCase> cases;
  for (int i = 0; i < count; ++i) {
    amcd::SimulationCase c;  // listing defaults: g2
    c.run.time_step = 0.0005;
    c.run.print_interval = 10;
    c.run.rpm_initial = 0;
    c.run.rpm_final = 1000;
    c.plant.warp.axial_amplitude = 0.005 / 12;
    c.controller.axial_position_gain *= 1.0 + 0.01 * i;
    c.controller.axial_rate_gain *= 1.0 + 0.01 * i;
    cases.push_back(c);
  }
  return cases;
}

// state.range(0): lanes (0: simulate() per case, on 8 cases); state.range(1): 0 AB2, 1 RK4;
// state.range(2): the warp's sin/cos, 0 library (the listing's bits), 1 polynomial (trig.hpp).
void BM_BatchG2(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  std::vector<amcd::SimulationCase> cases = g2_cases(lanes == 0 ? 8 : lanes);
  if (state.range(1) == 1)
    for (auto& c : cases) c.run.integrator = amcd::Integrator::kRungeKutta4;
  for (auto& c : cases)
    c.plant.warp.trigonometry = state.range(2) == 1 ? amcd::Trigonometry::kPolynomial : amcd::Trigonometry::kLibrary;
  amcd::BatchOptions options;
  options.lanes = lanes;
  long samples = 0;
  for (auto _ : state) {
    if (lanes == 0) {
      for (const auto& c : cases) {
        const amcd::SimulationResult r = amcd::simulate(c);
        benchmark::DoNotOptimize(r.rows.back().gppp);
        samples += r.samples;
      }
    } else {
      const std::vector<amcd::BatchCaseResult> r = amcd::simulate_batch(cases, options);
      for (const auto& k : r) samples += k.result.samples;
      benchmark::DoNotOptimize(r.back().result.rows.back().gppp);
    }
  }
  state.SetLabel(std::string(lanes == 0 ? "simulate()" : amcd::batch_instruction_set()) + " " +
                 amcd::integrator_name(cases.front().run.integrator) +
                 (state.range(2) == 1 ? " polynomial sin/cos" : " library sin/cos"));
  state.counters["lanes"] = lanes;
  state.counters["steps_cases_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchG2)
    ->ArgsProduct({{0, 1, 2, 4, 8, 16}, {0}, {0, 1}})
    ->Args({0, 1, 0})
    ->Args({8, 1, 0})
    ->Args({0, 1, 1})
    ->Args({8, 1, 1})
    ->Unit(benchmark::kMillisecond);

// The PD + synchronous (2/rev, phase schedule) + zero-power controller of
// experiments/controllers on every axial loop, on the g2 spin-up; the gains varied by 1% per
// case. state.range(0): lanes (0: simulate() per case, on 8 cases).
std::vector<amcd::SimulationCase> block_cases(int count) {
  std::vector<amcd::SimulationCase> cases = g2_cases(count);
  using amcd::blocks::BlockDescription;
  using amcd::blocks::BlockKind;
  BlockDescription synchronous;
  synchronous.kind = BlockKind::kSynchronous;
  synchronous.parallel = true;
  synchronous.synchronous.gain = 3000.0;
  synchronous.synchronous.phase = 115.0 * amcd::blocks::kPi / 180.0;
  synchronous.synchronous.phase_slope = -1.0 * amcd::blocks::kPi / 180.0;
  synchronous.synchronous.min_frequency = 1.0;
  synchronous.synchronous.max_amplitude = 10.0;
  BlockDescription zero_power;
  zero_power.kind = BlockKind::kZeroPower;
  zero_power.zero_power.gain = 0.012 / 12.0;
  zero_power.zero_power.set_point_min = 0.0;
  zero_power.zero_power.set_point_max = 0.1 / 12.0;
  for (amcd::SimulationCase& c : cases) {
    const amcd::ControllerParameters& k = c.controller;
    c.controller_blocks = amcd::blocks::ControllerDescription::listing(k.axial_position_gain, k.axial_rate_gain,
                                                                       k.radial_position_gain, k.radial_rate_gain);
    for (int st = 0; st < 3; ++st) {
      c.controller_blocks->loops[st].blocks.push_back(synchronous);
      c.controller_blocks->loops[st].blocks.push_back(zero_power);
    }
  }
  return cases;
}

void BM_BatchBlocksG2(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  const std::vector<amcd::SimulationCase> cases = block_cases(lanes == 0 ? 8 : lanes);
  amcd::BatchOptions options;
  options.lanes = lanes;
  options.threads = 1;
  long samples = 0;
  for (auto _ : state) {
    if (lanes == 0) {
      for (const auto& c : cases) samples += amcd::simulate(c).samples;
    } else {
      const std::vector<amcd::BatchCaseResult> r = amcd::simulate_batch(cases, options);
      for (const auto& x : r) samples += x.result.samples;
    }
  }
  state.SetLabel(std::string(lanes == 0 ? "simulate()" : amcd::batch_instruction_set()) + " pd+synchronous+zero_power");
  state.counters["lanes"] = lanes;
  state.counters["steps_cases_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchBlocksG2)->Arg(0)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
