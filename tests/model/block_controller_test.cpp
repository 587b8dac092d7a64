// The controller blocks wired into the simulation: the listing's PD as a block table
// gives the listing's numbers bit for bit; a PID's integral removes the set-point error; a
// zero-power loop finds the permanent magnets' zero-power gap; the batch simulator runs a case
// with blocks as simulate() does; block fields by name through the case-parameter table.
#include "amcd/model/block_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <utility>

#include "amcd/model/batch_simulator.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/model/columns.hpp"
#include "amcd/model/simulator.hpp"
#include "physics_support.hpp"

namespace amcd {
namespace {

using blocks::BlockDescription;
using blocks::BlockKind;
using blocks::ControllerDescription;

SimulationCase short_case(double duration = 2.0) {
  SimulationCase c;
  c.run.duration = duration;
  c.run.print_interval = 0.5;
  c.plant.spin_torque = 20.0;  // spins up over the run: the warp and the scheduled blocks act
  return c;
}

ControllerDescription listing_blocks(const SimulationCase& c) {
  const ControllerParameters& k = c.controller;
  return ControllerDescription::listing(k.axial_position_gain, k.axial_rate_gain, k.radial_position_gain,
                                        k.radial_rate_gain);
}

void expect_same_rows(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.samples, b.samples);
  for (std::size_t i = 0; i < a.rows.size(); ++i)  // every column of the interval table, NP included
    EXPECT_EQ(interval_values(a.rows[i]), interval_values(b.rows[i])) << "row " << i;
}

TEST(BlockController, ListingPdTableGivesTheListingsNumbersBitForBit) {
  for (Integrator integrator : {Integrator::kAdamsBashforth2, Integrator::kRungeKutta4}) {
    SimulationCase listing = short_case();
    listing.run.integrator = integrator;
    listing.controller.set_point = {0.02 / 12, 0.025 / 12, 0.03 / 12};  // three equilibria
    SimulationCase with_blocks = listing;
    with_blocks.controller_blocks = listing_blocks(listing);
    expect_same_rows(simulate(listing), simulate(with_blocks));
  }
}

TEST(BlockController, ChangingABlockChangesTheRun) {
  // The control: the test above cannot pass by ignoring the blocks.
  SimulationCase listing = short_case();
  SimulationCase with_blocks = listing;
  with_blocks.controller_blocks = listing_blocks(listing);
  set_case_parameter(with_blocks, "axial.pd.kar", 30.0);
  const SimulationResult a = simulate(listing), b = simulate(with_blocks);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_NE(a.rows.back().gprms, b.rows.back().gprms);
  EXPECT_DOUBLE_EQ(get_case_parameter(with_blocks, "axial.pd.kar"), 30.0);
  EXPECT_DOUBLE_EQ(get_case_parameter(with_blocks, "axial.B.pd.kd"), 30.0);
  EXPECT_THROW(set_case_parameter(listing, "axial.pd.kar", 30.0), ParameterError);  // no table
  EXPECT_THROW(set_case_parameter(with_blocks, "axial.notch.frequency", 30.0), ParameterError);  // no such block
}

TEST(BlockController, GainsLeftOutFollowTheCaseAndGivenOnesStay) {
  SimulationCase c = short_case();
  c.controller_blocks = listing_blocks(c);  // the listing's PD: its gains follow KAA, KAR, KRA, KRR
  set_case_parameter(c, "kar", 40.0);
  EXPECT_EQ(get_case_parameter(c, "axial.pd.kd"), 40.0);
  EXPECT_EQ(get_case_parameter(c, "axial.B.pd.kar"), 40.0);
  SimulationCase plain = short_case();
  set_case_parameter(plain, "kar", 40.0);
  expect_same_rows(simulate(plain), simulate(c));  // the table runs the new gain
  set_case_parameter(c, "axial.pd.kp", 7000.0);  // given: no longer follows KAA
  set_case_parameter(c, "kaa", 5000.0);
  EXPECT_EQ(get_case_parameter(c, "axial.pd.kp"), 7000.0);
  EXPECT_EQ(get_case_parameter(c, "radial.pd.kp"), c.controller.radial_position_gain);
  // A direct edit of the case's gains reaches the run too (start_run follows them).
  SimulationCase direct = short_case();
  direct.controller_blocks = listing_blocks(direct);
  direct.controller.axial_rate_gain = 40.0;
  expect_same_rows(simulate(plain), simulate(direct));
}

TEST(BlockController, PidIntegralRemovesTheSetPointError) {
  // At rest with the PD alone the gap sits off the set point by the error that makes the
  // holding current (e = -I/KAA); the integral drives that error to zero.
  SimulationCase c = short_case(6.0);
  c.plant.spin_torque = 0.0;
  c.run.print_interval = 1.0;
  c.plant.warp.axial_amplitude = 0.0;
  c.plant.warp.radial_amplitude = 0.0;
  c.controller.set_point = {0.04 / 12, 0.04 / 12, 0.04 / 12};  // away from the zero-power gap: a holding current
  SimulationCase pd = c;
  c.controller_blocks = listing_blocks(c);
  for (int st = 0; st < 3; ++st) {
    BlockDescription& b = c.controller_blocks->loops[st].blocks[0];
    b.kind = BlockKind::kPid;
    b.pid.kp = c.controller.axial_position_gain;
    b.pid.kd = c.controller.axial_rate_gain;
    b.pid.ki = 2.0e4;  // A/(ft s): a few-second integral against KAA = 5965 A/ft
  }
  const SimulationResult with_pd = simulate(pd), with_pid = simulate(c);
  ASSERT_EQ(with_pid.status, RunStatus::kCompleted);
  const double sp_in = 0.04;
  const double pd_error = std::abs(with_pd.rows.back().gpbar - sp_in);
  const double pid_error = std::abs(with_pid.rows.back().gpbar - sp_in);
  EXPECT_GT(pd_error, 1e-4);              // the PD's static error, in
  EXPECT_LT(pid_error, 0.02 * pd_error);  // the PID's, after 6 s
}

TEST(BlockController, ZeroPowerFindsTheZeroPowerGap) {
  // The listing's set point (0.025 in); zero_power on every axial loop; no spin, no warp.
  SimulationCase c = short_case(60.0);
  c.plant.spin_torque = 0.0;
  c.run.print_interval = 5.0;
  c.controller_blocks = listing_blocks(c);
  for (int st = 0; st < 3; ++st) {
    BlockDescription z;
    z.kind = BlockKind::kZeroPower;
    z.zero_power.gain = 0.012 / 12.0;  // ft/(A s)
    z.zero_power.set_point_min = 0.0;
    z.zero_power.set_point_max = 0.1 / 12.0;
    c.controller_blocks->loops[st].blocks.push_back(z);
  }
  const SimulationResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const IntervalRow& last = r.rows.back();
  // The zero-power gap, where the permanent magnets alone hold the weight, found independently.
  const double zero_power_gap_in = testing::zero_power_gap(c.plant) * 12.0;
  EXPECT_NEAR(zero_power_gap_in, 0.0465, 0.0465 * 0.02);  // the set-point study's figure
  EXPECT_NEAR(last.gpbar, zero_power_gap_in, 0.02 * zero_power_gap_in);
  EXPECT_LT(last.crbar, 1.0);              // A, from ~12.4 A at the listing's set point
  EXPECT_GT(r.rows.front().crbar, 10.0);
}

TEST(BlockController, BatchRunsACaseWithBlocksAsSimulateDoes) {
  std::vector<SimulationCase> cases(3, short_case());
  cases[1].controller_blocks = listing_blocks(cases[1]);
  set_case_parameter(cases[1], "axial.pd.kp", 7000.0);
  BatchOptions options;
  options.lanes = 4;
  const std::vector<BatchCaseResult> batch = simulate_batch(cases, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ASSERT_FALSE(batch[i].error) << i;
    expect_same_rows(batch[i].result, simulate(cases[i]));
  }
}

// Cases with controller blocks share the batch's lanes: every block kind, several structures
// and parameters in one stream, PD cases beside them, runs of different lengths, touchdowns,
// divergence and a refused case among them; each case equals its simulate() run bit for bit, for every
// lane count and on two threads.
TEST(BlockController, BlockCasesShareTheLanesAndEachEqualsItsSingleRunBitForBit) {
  auto with = [](SimulationCase c, std::initializer_list<BlockDescription> axial, std::initializer_list<BlockDescription> radial = {}) {
    c.controller_blocks = listing_blocks(c);
    for (int st = 0; st < kStations; ++st) {
      for (const BlockDescription& b : axial) c.controller_blocks->loops[st].blocks.push_back(b);
      for (const BlockDescription& b : radial) c.controller_blocks->loops[kStations + st].blocks.push_back(b);
    }
    return c;
  };
  BlockDescription pid;
  pid.kind = BlockKind::kPid;
  pid.pid.kp = 6000.0;
  pid.pid.ki = 2.0e4;
  pid.pid.kd = 25.0;
  BlockDescription notch;
  notch.kind = BlockKind::kNotch;
  notch.notch.frequency = 120.0;
  BlockDescription scheduled_notch = notch;
  scheduled_notch.name = "notch2";
  scheduled_notch.notch.centre = blocks::NotchCentre::kSpinHarmonic;
  scheduled_notch.notch.harmonic = 3.0;
  BlockDescription lead_lag;
  lead_lag.kind = BlockKind::kLeadLag;
  lead_lag.lead_lag.zero = 60.0;
  lead_lag.lead_lag.pole = 120.0;
  BlockDescription low_pass;
  low_pass.kind = BlockKind::kLowPass;
  low_pass.low_pass.frequency = 400.0;
  BlockDescription synchronous;
  synchronous.kind = BlockKind::kSynchronous;
  synchronous.parallel = true;
  synchronous.synchronous.gain = 3000.0;
  synchronous.synchronous.phase = 115.0 * blocks::kPi / 180.0;
  synchronous.synchronous.phase_slope = -1.0 * blocks::kPi / 180.0;
  synchronous.synchronous.min_frequency = 0.2;
  synchronous.synchronous.max_amplitude = 10.0;
  BlockDescription notch_sync = synchronous;
  notch_sync.parallel = false;
  notch_sync.synchronous.target = blocks::SynchronousTarget::kCurrent;
  notch_sync.synchronous.harmonic = 3.0;
  notch_sync.synchronous.gain = 50.0;
  notch_sync.synchronous.max_amplitude = 1e-3;
  BlockDescription zero_power;
  zero_power.kind = BlockKind::kZeroPower;
  zero_power.zero_power.gain = 0.012 / 12.0;

  std::vector<SimulationCase> cases;
  cases.push_back(with(short_case(), {}));  // the listing's PD as a table
  cases.push_back(with(short_case(1.5), {synchronous}));
  cases.push_back(short_case(1.0));  // no blocks: its own stream
  cases.push_back(with(short_case(), {zero_power, synchronous}));
  cases.push_back(with(short_case(2.5), {notch, low_pass}, {lead_lag}));
  cases.push_back(with(short_case(), {scheduled_notch}, {notch_sync}));
  SimulationCase falls = with(short_case(), {});
  set_case_parameter(falls, "axial.pd.kp", 1500.0);  // below the magnets' negative stiffness: touches down
  cases.push_back(falls);
  SimulationCase refused = with(short_case(), {});
  refused.controller_blocks->loops[2].blocks[0].kind = BlockKind::kNotch;  // a loop without pd or pid
  cases.push_back(refused);
  SimulationCase with_pid = short_case(1.75);
  with_pid.controller_blocks = listing_blocks(with_pid);
  for (int st = 0; st < kStations; ++st) with_pid.controller_blocks->loops[st].blocks[0] = pid;
  cases.push_back(with_pid);
  cases.push_back(with(short_case(0.75), {lead_lag, zero_power}));
  SimulationCase falls_late = cases[1];
  set_case_parameter(falls_late, "axial.pd.kp", 2500.0);
  cases.push_back(falls_late);
  SimulationCase diverges = with(short_case(), {synchronous});
  diverges.plant.spin_torque = 1e300;  // the spin overflows: the state turns non-finite
  cases.push_back(diverges);

  std::vector<SimulationResult> single(cases.size());
  std::vector<bool> throws(cases.size(), false);
  std::set<RunStatus> statuses;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      single[i] = simulate(cases[i]);
      statuses.insert(single[i].status);
    } catch (const std::exception&) {
      throws[i] = true;
    }
  }
  EXPECT_TRUE(throws[7]);
  EXPECT_TRUE(statuses.count(RunStatus::kCompleted) && statuses.count(RunStatus::kTouchdown) &&
              statuses.count(RunStatus::kDiverged))
      << "the cases should complete, touch down and diverge";
  for (const auto& [lanes, threads] : {std::pair{1, 1}, std::pair{2, 1}, std::pair{4, 1}, std::pair{8, 1}, std::pair{4, 2}}) {
    BatchOptions options;
    options.lanes = lanes;
    options.threads = threads;
    const std::vector<BatchCaseResult> batch = simulate_batch(cases, options);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      SCOPED_TRACE("case " + std::to_string(i) + ", " + std::to_string(lanes) + " lanes, " + std::to_string(threads) +
                   " thread(s)");
      if (throws[i]) {
        EXPECT_TRUE(batch[i].error);
        continue;
      }
      ASSERT_FALSE(batch[i].error);
      const SimulationResult& b = batch[i].result;
      ASSERT_EQ(b.rows.size(), single[i].rows.size());
      EXPECT_EQ(b.status, single[i].status);
      EXPECT_EQ(b.samples, single[i].samples);
      for (std::size_t k = 0; k < b.rows.size(); ++k) {  // bit for bit, a diverged run's NaN included
        const auto x = interval_values(b.rows[k]), y = interval_values(single[i].rows[k]);
        ASSERT_EQ(x.size(), y.size());
        EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << "row " << k;
      }
      EXPECT_EQ(batch[i].result.equilibrium_gap, single[i].equilibrium_gap);
      EXPECT_EQ(batch[i].result.touchdown.time, single[i].touchdown.time);
      EXPECT_EQ(batch[i].result.touchdown.station, single[i].touchdown.station);
      EXPECT_EQ(batch[i].result.last_row_partial, single[i].last_row_partial);
    }
  }
}

TEST(BlockController, InvalidTablesAreRefusedWithTheLoopAndField) {
  SimulationCase c = short_case();
  c.controller_blocks = listing_blocks(c);
  BlockDescription n;
  n.kind = BlockKind::kNotch;
  n.notch.frequency = 5000.0;  // above Nyquist at dt 0.5 ms
  c.controller_blocks->loops[1].blocks.insert(c.controller_blocks->loops[1].blocks.begin(), n);
  const std::string why = validate_case(c);
  EXPECT_NE(why.find("controller.axial.B"), std::string::npos) << why;
  EXPECT_NE(why.find("frequency"), std::string::npos) << why;
  EXPECT_THROW(simulate(c), std::invalid_argument);

  SimulationCase z = short_case();
  z.controller_blocks = listing_blocks(z);
  BlockDescription zp;
  zp.kind = BlockKind::kZeroPower;
  z.controller_blocks->loops[0].blocks.push_back(zp);
  z.plant.bearing.bias_current = 0.0;
  EXPECT_NE(validate_case(z).find("bias"), std::string::npos) << validate_case(z);
}

}  // namespace
}  // namespace amcd
