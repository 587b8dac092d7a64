// Modal axial control, its cross feedback and speed-scheduled fields in the simulation: the
// modal controller with the listing's PD on every mode is the listing bit for bit (simulate and
// the batch's lanes); the modal map's round trip; a schedule constant over rpm is the fixed field
// bit for bit; batches of modal and scheduled cases equal their single runs; fields by name.
#include "amcd/model/block_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "amcd/model/batch_simulator.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/model/columns.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd {
namespace {

using blocks::BlockDescription;
using blocks::BlockKind;
using blocks::ControllerDescription;

SimulationCase spin_up_case(double duration = 2.0) {
  SimulationCase c;
  c.run.duration = duration;
  c.run.print_interval = 0.5;
  c.plant.spin_torque = 20.0;  // spins up over the run: the cross feedback and the schedules act
  return c;
}

ControllerDescription listing_blocks(const SimulationCase& c) {
  const ControllerParameters& k = c.controller;
  return ControllerDescription::listing(k.axial_position_gain, k.axial_rate_gain, k.radial_position_gain,
                                        k.radial_rate_gain);
}

// The listing's PD on every loop, its axial loops as the three modal chains.
ControllerDescription modal_listing(const SimulationCase& c) {
  ControllerDescription d = listing_blocks(c);
  d.axial_modal = true;
  return d;
}

void expect_same_rows(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.samples, b.samples);
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    EXPECT_EQ(interval_values(a.rows[i]), interval_values(b.rows[i])) << "row " << i;
}

double max_relative_difference(const SimulationResult& a, const SimulationResult& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
    const auto va = interval_values(a.rows[i]), vb = interval_values(b.rows[i]);
    for (std::size_t j = 0; j < va.size(); ++j)
      worst = std::max(worst, std::abs(va[j] - vb[j]) / std::max(std::abs(vb[j]), 1e-300));
  }
  return worst;
}

TEST(ModalController, ListingPdOnEveryModeIsTheListingBitForBit) {
  for (Integrator integrator : {Integrator::kAdamsBashforth2, Integrator::kRungeKutta4}) {
    SimulationCase listing = spin_up_case();
    listing.run.integrator = integrator;
    SimulationCase modal = listing;
    modal.controller_blocks = modal_listing(listing);
    ASSERT_TRUE(modal.controller_blocks->modes_identical());
    expect_same_rows(simulate(listing), simulate(modal));
  }
}

TEST(ModalController, TheModalMapRoundTripsAndIdenticalChainsRunModalGiveTheStationPd) {
  const std::array<double, 3> e{1.0e-3, -2.5e-4, 7.0e-4};
  const std::array<double, 3> q = blocks::modal_errors(e, geometry().sqrt3);
  const blocks::DiscreteController bc = blocks::discretize(modal_listing(SimulationCase{}), 0.0005);
  for (int st = 0; st < kStations; ++st) {
    const double back = q[0] * bc.to_station[st][0] + q[1] * bc.to_station[st][1] + q[2] * bc.to_station[st][2];
    EXPECT_NEAR(back, e[st], 1e-18) << st;
  }
  // The same PD on every mode, the tilt chains' blocks named apart: the chains run on the modal
  // coordinates, and the run is the station PD's to rounding.
  const SimulationCase listing = spin_up_case();
  SimulationCase modal = listing;
  modal.controller_blocks = modal_listing(listing);
  modal.controller_blocks->loops[1].blocks[0].name = "pd_x";
  modal.controller_blocks->loops[2].blocks[0].name = "pd_y";
  ASSERT_TRUE(modal.controller_blocks->runs_modal());
  const SimulationResult a = simulate(modal), b = simulate(listing);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_LT(max_relative_difference(a, b), 1e-7);
  EXPECT_GT(max_relative_difference(a, b), 0.0);  // another arithmetic: not the same bits
}

TEST(ModalController, AModesGainAndTheCrossFeedbackChangeTheRun) {
  const SimulationCase listing = spin_up_case();
  SimulationCase tilt = listing;
  tilt.controller_blocks = modal_listing(listing);
  set_case_parameter(tilt, "axial.modal.tilt_x.pd.kp", 8000.0);
  ASSERT_TRUE(tilt.controller_blocks->runs_modal());
  EXPECT_GT(max_relative_difference(simulate(tilt), simulate(listing)), 1e-6);
  SimulationCase cross = listing;
  cross.controller_blocks = modal_listing(listing);
  cross.controller_blocks->cross_feedback = blocks::CrossFeedbackParameters{0.05, 1.0};
  EXPECT_GT(max_relative_difference(simulate(cross), simulate(listing)), 1e-6);
  // Gain 0: nothing added (the identical chains still run per station).
  cross.controller_blocks->cross_feedback->gain = 0.0;
  expect_same_rows(simulate(cross), simulate(listing));
}

TEST(ModalController, FieldsByNameReachTheModalChainsAndTheCrossFeedback) {
  SimulationCase c = spin_up_case();
  c.controller_blocks = modal_listing(c);
  c.controller_blocks->cross_feedback = blocks::CrossFeedbackParameters{0.05, 1.0};
  set_case_parameter(c, "axial.modal.tilt_y.pd.kd", 31.5);
  set_case_parameter(c, "axial.modal.cross_feedback.gain", 0.125);
  EXPECT_EQ(c.controller_blocks->loops[2].blocks[0].pd.kd, 31.5);
  EXPECT_EQ(c.controller_blocks->loops[1].blocks[0].pd.kd, c.controller.axial_rate_gain);
  EXPECT_EQ(c.controller_blocks->get("axial.modal.tilt_y.pd.kd"), 31.5);
  EXPECT_EQ(c.controller_blocks->cross_feedback->gain, 0.125);
  EXPECT_EQ(c.controller_blocks->get("axial.modal.cross_feedback.gain"), 0.125);
  std::string why;
  EXPECT_FALSE(c.controller_blocks->set("axial.A.pd.kp", 1.0, &why));  // no station loops now
  EXPECT_FALSE(c.controller_blocks->set("axial.modal.wobble.pd.kp", 1.0, &why));
  const std::vector<std::string> names = c.controller_blocks->parameter_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "axial.modal.translation.pd.kp"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "axial.modal.cross_feedback.sign"), names.end());
}

BlockDescription scheduled_pd(double kp_low, double kp_high) {
  BlockDescription b;
  b.kind = BlockKind::kPd;
  b.pd = {kp_low, 20.2};
  b.schedules.push_back({"kp", {{0.0, kp_low}, {500.0, 0.5 * (kp_low + kp_high)}, {2000.0, kp_high}}});
  return b;
}

TEST(ScheduledFields, AConstantScheduleIsTheFixedFieldBitForBit) {
  SimulationCase fixed = spin_up_case();
  fixed.controller_blocks = listing_blocks(fixed);
  BlockDescription pd;
  pd.kind = BlockKind::kPd;
  pd.pd = {6500.0, 20.2};  // given, so fixed (not the case's KAA)
  for (int k = 0; k < 3; ++k) fixed.controller_blocks->loops[k].blocks = {pd};
  SimulationCase scheduled = fixed;
  for (int k = 0; k < 3; ++k) scheduled.controller_blocks->loops[k].blocks = {scheduled_pd(6500.0, 6500.0)};
  expect_same_rows(simulate(fixed), simulate(scheduled));
  // A rising schedule moves the run once the rim spins.
  for (int k = 0; k < 3; ++k) scheduled.controller_blocks->loops[k].blocks = {scheduled_pd(6500.0, 9000.0)};
  EXPECT_GT(max_relative_difference(simulate(fixed), simulate(scheduled)), 1e-6);
}

TEST(ScheduledFields, ScheduleInterpolatesAndHoldsItsEnds) {
  const blocks::FieldSchedule q{"kp", {{100.0, 1.0}, {300.0, 5.0}}};
  EXPECT_EQ(q.at(0.0), 1.0);
  EXPECT_EQ(q.at(200.0), 3.0);
  EXPECT_EQ(q.at(300.0), 5.0);
  EXPECT_EQ(q.at(900.0), 5.0);
  // Setting a scheduled field by name fixes it (the schedule goes).
  SimulationCase c = spin_up_case();
  c.controller_blocks = listing_blocks(c);
  c.controller_blocks->loops[0].blocks = {scheduled_pd(6000.0, 8000.0)};
  set_case_parameter(c, "axial.A.pd.kp", 7000.0);
  EXPECT_TRUE(c.controller_blocks->loops[0].blocks[0].schedules.empty());
  EXPECT_EQ(c.controller_blocks->loops[0].blocks[0].pd.kp, 7000.0);
}

TEST(ModalController, BatchOfModalAndScheduledCasesEqualsTheirSingleRunsBitForBit) {
  std::vector<SimulationCase> cases;
  const SimulationCase base = spin_up_case();
  cases.push_back(base);  // the listing's PD
  SimulationCase modal = base;
  modal.controller_blocks = modal_listing(base);
  cases.push_back(modal);  // identical chains
  SimulationCase tilt = modal;
  set_case_parameter(tilt, "axial.modal.tilt_x.pd.kp", 7500.0);
  cases.push_back(tilt);  // modal coordinates
  SimulationCase cross = tilt;
  cross.controller_blocks->cross_feedback = blocks::CrossFeedbackParameters{0.08, 1.0};
  cases.push_back(cross);
  SimulationCase scheduled = base;
  scheduled.controller_blocks = listing_blocks(base);
  for (int k = 0; k < 3; ++k) scheduled.controller_blocks->loops[k].blocks = {scheduled_pd(6000.0, 9000.0)};
  cases.push_back(scheduled);
  SimulationCase modal_scheduled = tilt;
  modal_scheduled.controller_blocks->loops[2].blocks = {scheduled_pd(5000.0, 8000.0)};
  modal_scheduled.run.duration = 1.5;  // another length in the same stream
  cases.push_back(modal_scheduled);
  for (int lanes : {1, 4}) {
    BatchOptions options;
    options.lanes = lanes;
    const std::vector<BatchCaseResult> batch = simulate_batch(cases, options);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      ASSERT_FALSE(batch[i].error) << i;
      expect_same_rows(batch[i].result, simulate(cases[i]));
    }
  }
}

}  // namespace
}  // namespace amcd
