// The batch simulator against simulate(), case by case and bit for bit: a grid whose lanes
// finish, touch down and diverge at different samples, in streams of several lane widths that
// do not divide the case count, with invalid cases and cases that need their own stream.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "amcd/model/batch_simulator.hpp"
#include "amcd/model/equilibrium.hpp"

namespace amcd {
namespace {

SimulationCase short_case() {
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.print_interval = 0.25;
  c.run.rpm_initial = 0;
  c.run.rpm_final = 300;
  c.plant.spin_torque = 40;  // about 8 s to 300 rpm
  return c;
}

// 17 cases: spin-ups of different lengths, constant-speed runs, touchdowns and divergences at
// different samples, an invalid case, one without equilibrium, one with a warp harmonic and an
// RK4 one (each of these two in a stream of its own).
std::vector<SimulationCase> mixed_cases() {
  std::vector<SimulationCase> cases;
  auto add = [&](auto change) {
    SimulationCase c = short_case();
    change(c);
    cases.push_back(c);
  };
  add([](SimulationCase&) {});
  add([](SimulationCase& c) { c.plant.spin_torque = 80; });
  add([](SimulationCase& c) { c.run.duration = 1.3, c.run.rpm_initial = 200; });
  add([](SimulationCase& c) { c.run.set_point_step = {0.06 / 12, 0, 0}; });  // touchdown, early
  add([](SimulationCase& c) { c.controller.axial_rate_gain = 2.0; });       // too little damping
  add([](SimulationCase& c) { c.plant.spin_torque = 1e300; });             // diverges
  add([](SimulationCase& c) { c.run.time_step = -1; });                    // invalid
  add([](SimulationCase& c) { c.controller.axial_position_gain = 8000, c.plant.warp.axial_amplitude = 0.02 / 12; });
  add([](SimulationCase& c) { c.plant.rim.mass = 200; });  // no equilibrium: too heavy to hold
  add([](SimulationCase& c) { c.plant.spin_torque = 20, c.controller.supply_current_limit = 6.0; });
  add([](SimulationCase& c) { c.plant.warp.harmonic_count = 1, c.plant.warp.harmonics[0] = {3, 0.003 / 12, 0.4}; });
  add([](SimulationCase& c) { c.run.integrator = Integrator::kRungeKutta4, c.run.substeps = 2; });
  add([](SimulationCase& c) { c.plant.warp.axial_phase = 0.7, c.plant.warp.radial_phase = -0.3; });
  add([](SimulationCase& c) { c.run.touchdown_gap = 0.05 / 12, c.plant.warp.axial_amplitude = 0.04 / 12; });
  add([](SimulationCase& c) { c.plant.spin_torque = 1e200; });
  add([](SimulationCase& c) { c.run.duration = 0.6, c.run.rpm_initial = 500, c.controller.set_point[1] = 0.03 / 12; });
  add([](SimulationCase& c) { c.plant.spin_torque = 60, c.controller.positive_current_limit = 3.0; });
  return cases;
}

void expect_same_bits(const SimulationResult& single, const SimulationResult& batched, const std::string& what) {
  ASSERT_EQ(single.rows.size(), batched.rows.size()) << what;
  for (std::size_t i = 0; i < single.rows.size(); ++i)
    EXPECT_EQ(std::memcmp(&single.rows[i], &batched.rows[i], sizeof(IntervalRow)), 0) << what << ", row " << i;
  EXPECT_EQ(single.status, batched.status) << what;
  EXPECT_EQ(single.samples, batched.samples) << what;
  EXPECT_EQ(single.last_row_partial, batched.last_row_partial) << what;
  EXPECT_EQ(std::memcmp(&single.equilibrium_gap, &batched.equilibrium_gap, sizeof single.equilibrium_gap), 0) << what;
  EXPECT_EQ(single.touchdown.station, batched.touchdown.station) << what;
  EXPECT_EQ(single.touchdown.point, batched.touchdown.point) << what;
  EXPECT_EQ(std::memcmp(&single.touchdown.time, &batched.touchdown.time, 3 * sizeof(double)), 0) << what;
}

TEST(BatchSimulator, EveryCaseEqualsItsSingleRunBitForBitAtEveryLaneWidth) {
  const std::vector<SimulationCase> cases = mixed_cases();
  std::vector<SimulationResult> single(cases.size());
  std::vector<std::string> single_error(cases.size());
  std::map<RunStatus, int> statuses;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      single[i] = simulate(cases[i]);
      ++statuses[single[i].status];
    } catch (const std::exception& e) {
      single_error[i] = e.what();
    }
  }
  // The grid mixes what it should: ends by rpm and by duration, touchdowns, divergences, errors.
  EXPECT_GE(statuses[RunStatus::kCompleted], 8);
  EXPECT_GE(statuses[RunStatus::kTouchdown], 2);
  EXPECT_GE(statuses[RunStatus::kDiverged], 2);
  EXPECT_FALSE(single_error[6].empty());
  EXPECT_FALSE(single_error[8].empty());
  std::map<long, int> lengths;  // distinct run lengths: lanes end at different samples
  for (const SimulationResult& r : single) ++lengths[r.samples];
  EXPECT_GE(lengths.size(), 8u);

  for (int lanes : {1, 2, 4, 8, 16}) {
    BatchOptions options;
    options.lanes = lanes;
    const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
    ASSERT_EQ(batched.size(), cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const std::string what = "case " + std::to_string(i) + ", " + std::to_string(lanes) + " lanes";
      if (!single_error[i].empty()) {
        ASSERT_TRUE(batched[i].error) << what;
        try {
          std::rethrow_exception(batched[i].error);
        } catch (const std::exception& e) {
          EXPECT_EQ(single_error[i], e.what()) << what;
        }
        continue;
      }
      ASSERT_FALSE(batched[i].error) << what;
      EXPECT_FALSE(batched[i].stopped) << what;
      expect_same_bits(single[i], batched[i].result, what);
    }
  }
}

// With the polynomial sin/cos (trig.hpp) the lanes compute the warp in vector registers, and
// every case still equals its single polynomial run bit for bit; a library case beside them
// goes to a stream of its own.
TEST(BatchSimulator, PolynomialTrigonometryCasesEqualTheirSingleRunsBitForBit) {
  std::vector<SimulationCase> cases = mixed_cases();
  for (auto& c : cases) c.plant.warp.trigonometry = Trigonometry::kPolynomial;
  cases.push_back(short_case());
  cases.back().plant.warp.trigonometry = Trigonometry::kLibrary;
  EXPECT_FALSE(batch_compatible(cases.front(), cases.back()));
  for (int lanes : {4, 8}) {
    BatchOptions options;
    options.lanes = lanes;
    const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const std::string what = "case " + std::to_string(i) + ", " + std::to_string(lanes) + " lanes";
      SimulationResult single;
      try {
        single = simulate(cases[i]);
      } catch (const std::exception&) {
        EXPECT_TRUE(batched[i].error) << what;
        continue;
      }
      ASSERT_FALSE(batched[i].error) << what;
      expect_same_bits(single, batched[i].result, what);
    }
  }
  // The two trigonometries differ (by rounding) on a run with warp.
  SimulationCase library = short_case(), polynomial = short_case();
  library.plant.warp.trigonometry = Trigonometry::kLibrary;
  polynomial.plant.warp.trigonometry = Trigonometry::kPolynomial;
  const SimulationResult a = simulate(library), b = simulate(polynomial);
  bool differ = false;
  for (std::size_t k = 0; k < a.rows.size(); ++k) differ = differ || a.rows[k].gppp != b.rows[k].gppp;
  EXPECT_TRUE(differ);
}

// On several threads the cases go out in blocks to whichever thread is free: every result is
// still its single run's, and the callbacks see the cases' own indices.
TEST(BatchSimulator, SeveralThreadsGiveEveryCaseItsSingleRun) {
  std::vector<SimulationCase> cases;
  for (int copy = 0; copy < 3; ++copy)
    for (SimulationCase c : mixed_cases()) {
      c.controller.axial_rate_gain *= 1.0 + 0.01 * copy;
      cases.push_back(c);
    }
  BatchOptions options;
  options.lanes = 2;  // blocks of 16: 51 cases in 4 blocks
  options.threads = 3;
  std::mutex lock;
  std::vector<int> done(cases.size(), 0);
  options.on_case_done = [&](std::size_t i, const BatchCaseResult&) {
    std::lock_guard<std::mutex> guard(lock);
    ++done.at(i);
  };
  const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
  ASSERT_EQ(batched.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(done[i], 1) << i;
    SimulationResult single;
    try {
      single = simulate(cases[i]);
    } catch (const std::exception&) {
      EXPECT_TRUE(batched[i].error) << i;
      continue;
    }
    ASSERT_FALSE(batched[i].error) << i;
    expect_same_bits(single, batched[i].result, "case " + std::to_string(i) + ", 3 threads");
  }
  options.threads = -1;
  EXPECT_THROW(simulate_batch(cases, options), std::invalid_argument);
}

TEST(BatchSimulator, ManyMoreCasesThanLanesKeepTheirOwnResults) {
  // 37 spin-ups of different lengths through 8 lanes: lanes are refilled many times.
  std::vector<SimulationCase> cases;
  for (int i = 0; i < 37; ++i) {
    SimulationCase c = short_case();
    c.run.rpm_final = 60 + 7 * i;
    c.controller.axial_position_gain = 5000 + 50 * i;
    cases.push_back(c);
  }
  BatchOptions options;
  options.lanes = 8;
  const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ASSERT_FALSE(batched[i].error);
    expect_same_bits(simulate(cases[i]), batched[i].result, "case " + std::to_string(i));
  }
}

TEST(BatchSimulator, KeepRunningStopsOneCaseAtItsRowAndTheOthersRunOn) {
  std::vector<SimulationCase> cases(5, short_case());
  for (int i = 0; i < 5; ++i) cases[i].controller.axial_rate_gain = 18 + i;
  BatchOptions options;
  options.lanes = 4;
  options.keep_running = [](std::size_t index, const IntervalRow& row) { return !(index == 2 && row.time >= 1.0); };
  const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const SimulationResult full = simulate(cases[i]);
    const SimulationResult& r = batched[i].result;
    EXPECT_EQ(batched[i].stopped, i == 2);
    if (i != 2) {
      expect_same_bits(full, r, "case " + std::to_string(i));
      continue;
    }
    ASSERT_EQ(r.rows.size(), 5u);  // rows at 0, 0.25, .., 1.0 s
    EXPECT_LT(r.rows.size(), full.rows.size());
    for (std::size_t k = 0; k < r.rows.size(); ++k)
      EXPECT_EQ(std::memcmp(&full.rows[k], &r.rows[k], sizeof(IntervalRow)), 0) << "row " << k;
    EXPECT_EQ(r.samples, 1001);
  }
}

TEST(BatchSimulator, RefusesALaneCountItDoesNotHave) {
  BatchOptions options;
  options.lanes = 3;
  const std::vector<SimulationCase> cases(1, short_case());
  EXPECT_THROW(simulate_batch(cases, options), std::invalid_argument);
}

TEST(BatchSimulator, CompatibilityIsTheSharedStepAndStructure) {
  const SimulationCase a = short_case();
  SimulationCase b = a;
  b.controller.axial_position_gain = 1;
  b.plant.warp.axial_amplitude = 0;
  b.run.rpm_final = 5;
  EXPECT_TRUE(batch_compatible(a, b));
  b.run.print_interval = 0.5;
  EXPECT_FALSE(batch_compatible(a, b));
  b = a;
  b.plant.warp.harmonic_count = 1;
  EXPECT_FALSE(batch_compatible(a, b));
  const std::string set = batch_instruction_set();
  EXPECT_TRUE(set == "avx512f" || set == "avx2" || set == "baseline") << set;
}

}  // namespace
}  // namespace amcd
