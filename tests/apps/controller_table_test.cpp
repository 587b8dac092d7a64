// The case file's controller tables: the schema read into a ControllerDescription, and bad
// tables refused with the file, line and key.
#include "amcd/files/controller_table.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

namespace amcd::apps {
namespace {

using blocks::BlockKind;

std::optional<blocks::ControllerDescription> read(const std::string& text, const SimulationCase& c = {}) {
  const toml::table t = toml::parse(std::string_view(text), std::string_view("case.toml"));
  return files::read_controller_table(t, "case.toml", c);
}

// The message of the InputError the text raises ("" if none).
std::string error_of(const std::string& text, const SimulationCase& c = {}) {
  try {
    read(text, c);
  } catch (const amcd::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerTable, NoTableNoController) {
  EXPECT_FALSE(read("dt = 0.0005\n").has_value());
}

TEST(ControllerTable, GroupAndStationTables) {
  const std::string text = R"(
[controller.axial]
[[controller.axial.block]]
type = "notch"
frequency = 30.0
width = 4.0
depth = 35.0
[[controller.axial.block]]
type = "pd"
[[controller.axial.block]]
type = "synchronous"
parallel = true
gain = 2.0e4
phase = 10.0
[[controller.axial.block]]
type = "notch"
harmonic = 2
width = 2.0
[[controller.axial.block]]
type = "zero_power"
gain = 0.01
set_point_min = 0.02
set_point_max = 0.06

[controller.axial.B]
notch = { frequency = 32.0 }

[controller.radial]
[[controller.radial.block]]
type = "pid"
ki = 1500.0
anti_windup = "back_calculation"
tracking_time = 0.02
[[controller.radial.block]]
type = "low_pass"
frequency = 300.0
order = 1

[controller.radial.C]
[[controller.radial.C.block]]
type = "lead_lag"
zero = 20.0
pole = 200.0
gain = 1.0
[[controller.radial.C.block]]
type = "pd"
kp = 4000.0
kd = 14.0
)";
  const SimulationCase c;
  const auto d = read(text, c);
  ASSERT_TRUE(d.has_value());
  const auto& a = d->loops[0].blocks;
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a[0].kind, BlockKind::kNotch);
  EXPECT_EQ(a[0].notch.centre, blocks::NotchCentre::kFixed);
  EXPECT_EQ(a[0].notch.frequency, 30.0);
  EXPECT_EQ(a[1].kind, BlockKind::kPd);
  EXPECT_EQ(a[1].pd.kp, c.controller.axial_position_gain);  // left out: the case's KAA, KAR
  EXPECT_EQ(a[1].pd.kd, c.controller.axial_rate_gain);
  EXPECT_TRUE(a[2].parallel);
  EXPECT_EQ(a[2].synchronous.harmonic, 2.0);  // axial default: 2 x rev
  EXPECT_NEAR(a[2].synchronous.phase, 10.0 * blocks::kPi / 180.0, 1e-15);
  EXPECT_EQ(a[3].notch.centre, blocks::NotchCentre::kSpinHarmonic);
  EXPECT_EQ(a[3].display_name(), "notch2");
  EXPECT_EQ(a[4].kind, BlockKind::kZeroPower);
  EXPECT_DOUBLE_EQ(a[4].zero_power.gain, 0.01 / 12.0);  // in/(A*s) in the file, ft/(A*s) inside
  EXPECT_DOUBLE_EQ(a[4].zero_power.set_point_max, 0.06 / 12.0);
  // Station B overrides one field; A and C keep the group's.
  EXPECT_EQ(d->loops[1].blocks[0].notch.frequency, 32.0);
  EXPECT_EQ(d->loops[2].blocks[0].notch.frequency, 30.0);
  const auto& r = d->loops[3].blocks;
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].pid.ki, 1500.0);
  EXPECT_EQ(r[0].pid.kp, c.controller.radial_position_gain);
  EXPECT_EQ(r[0].pid.anti_windup, blocks::AntiWindup::kBackCalculation);
  EXPECT_EQ(r[1].low_pass.order, 1);
  ASSERT_EQ(d->loops[5].blocks.size(), 2u);
  EXPECT_EQ(d->loops[5].blocks[0].kind, BlockKind::kLeadLag);
  EXPECT_EQ(d->loops[5].blocks[1].pd.kp, 4000.0);
  // The by-name design variables see the file's values, in the file's units.
  EXPECT_EQ(d->get("axial.notch.frequency").value(), 30.0);
  EXPECT_EQ(d->get("axial.B.notch.frequency").value(), 32.0);
  EXPECT_EQ(d->get("radial.pid.ki").value(), 1500.0);
  EXPECT_DOUBLE_EQ(d->get("axial.zero_power.set_point_min").value(), 0.02);
  EXPECT_DOUBLE_EQ(d->get("axial.synchronous.phase").value(), 10.0);
}

TEST(ControllerTable, ReadsTheFile) {
  const std::string path = testing::temp_path("controller_table.toml");
  std::ofstream(path) << "[controller.axial]\n[[controller.axial.block]]\ntype = \"pid\"\nki = 100.0\n";
  const auto d = files::read_controller_file(path, SimulationCase{});
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->loops[2].blocks[0].pid.ki, 100.0);
  EXPECT_EQ(d->loops[3].blocks[0].kind, BlockKind::kPd);  // radial untouched: the listing's PD
}

void expect_error(const std::string& text, const std::string& line_and_key, const std::string& words,
                  const SimulationCase& c = {}) {
  const std::string message = error_of(text, c);
  EXPECT_NE(message.find("case.toml:" + line_and_key), std::string::npos) << message;
  EXPECT_NE(message.find(words), std::string::npos) << message;
}

TEST(ControllerTable, UnknownBlock) {
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"kalman\"\n",
               "3: key 'controller.axial.block[1].type'", "unknown block 'kalman'");
}

TEST(ControllerTable, UnstableFilter) {
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[[controller.axial.block]]\n"
               "type = \"lead_lag\"\nzero = 10.0\npole = -5.0\n",
               "7: key 'controller.axial.block[2].pole'", "unstable filter");
  expect_error("[controller.radial]\n[[controller.radial.block]]\ntype = \"pd\"\n[[controller.radial.block]]\n"
               "type = \"low_pass\"\nfrequency = 100.0\ndamping = -0.3\n",
               "7: key 'controller.radial.block[2].damping'", "unstable filter");
}

TEST(ControllerTable, NotchAboveNyquist) {
  // dt = 0.0005 s: Nyquist 1000 Hz.
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[[controller.axial.block]]\n"
               "type = \"notch\"\nfrequency = 1500.0\n",
               "6: key 'controller.axial.block[2].frequency'", "Nyquist");
  // An n x rev notch at the run's fastest spin (rpm_final 1000: 16.7 rev/s).
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[[controller.axial.block]]\n"
               "type = \"notch\"\nharmonic = 80\n",
               "6: key 'controller.axial.block[2].harmonic'", "Nyquist");
}

TEST(ControllerTable, ZeroPowerNeedsPermanentMagnetBias) {
  const std::string text = "[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n"
                           "[[controller.axial.block]]\ntype = \"zero_power\"\n";
  SimulationCase no_bias;
  no_bias.plant.bearing.bias_current = 0.0;
  expect_error(text, "5: key 'controller.axial.block[2].type'", "permanent magnets' bias", no_bias);
  EXPECT_TRUE(read(text).has_value());  // the listing's magnets carry a bias
  expect_error("[controller.radial]\n[[controller.radial.block]]\ntype = \"pd\"\n"
               "[[controller.radial.block]]\ntype = \"zero_power\"\n",
               "5: key 'controller.radial.block[2].type'", "axial");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n"
               "[[controller.axial.block]]\ntype = \"zero_power\"\nset_point_max = 0.2\n",
               "6: key 'controller.axial.block[2].set_point_max'", "inside the nominal gap");
}

TEST(ControllerTable, BadKeysAndTypes) {
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\nki = 3.0\n",
               "4: key 'controller.axial.block[1].ki'", "unknown key for a pd block");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\nkp = \"big\"\n",
               "4: key 'controller.axial.block[1].kp'", "must be a number");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pid\"\nki = -3.0\n",
               "4: key 'controller.axial.block[1].ki'", ">= 0");
  expect_error("[controller.sideways]\nx = 1\n", "1: key 'controller.sideways'", "unknown key");
  expect_error("[controller.axial.D]\nx = 1\n", "1: key 'controller.axial.D'", "unknown key");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"notch\"\nfrequency = 30.0\nharmonic = 2\n",
               "2: key 'controller.axial.block[1]'", "not both");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\nparallel = true\n",
               "4: key 'controller.axial.block[1].parallel'", "first block");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[controller.axial.A]\n"
               "notch = { frequency = 3.0 }\n",
               "5: key 'controller.axial.A.notch'", "no block of that name");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"notch\"\nfrequency = 30.0\n",
               "1: key 'controller.axial'", "needs a pd or pid block");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"synchronous\"\n",
               "2: key 'controller.axial.block[1]'", "adaptation gain");
}


TEST(ControllerTable, ModalChainsAndCrossFeedback) {
  const std::string text = R"(
[controller.axial.modal]
[[controller.axial.modal.block]]
type = "pd"
[[controller.axial.modal.tilt_x.block]]
type = "pd"
kp = 7000.0
[[controller.axial.modal.tilt_x.block]]
type = "low_pass"
frequency = 300.0
[controller.axial.modal.tilt_y]
pd = { kd = 25.0 }
[controller.axial.modal.cross_feedback]
gain = 0.08
sign = -1
)";
  const std::optional<blocks::ControllerDescription> d = read(text);
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->axial_modal);
  EXPECT_TRUE(d->runs_modal());
  ASSERT_EQ(d->loops[0].blocks.size(), 1u);  // translation: the modal block list
  EXPECT_EQ(d->loops[0].blocks[0].pd.kp, SimulationCase{}.controller.axial_position_gain);
  ASSERT_EQ(d->loops[1].blocks.size(), 2u);
  EXPECT_EQ(d->loops[1].blocks[0].pd.kp, 7000.0);
  EXPECT_EQ(d->loops[2].blocks[0].pd.kd, 25.0);
  ASSERT_TRUE(d->cross_feedback.has_value());
  EXPECT_EQ(d->cross_feedback->gain, 0.08);
  EXPECT_EQ(d->cross_feedback->sign, -1.0);
  EXPECT_EQ(d->get("axial.modal.tilt_x.low_pass.frequency"), 300.0);
}

TEST(ControllerTable, ModalErrors) {
  expect_error("[controller.axial.modal.wobble]\nx = 1\n", "1: key 'controller.axial.modal.wobble'", "unknown key");
  expect_error("[controller.radial.modal]\n", "1: key 'controller.radial.modal'", "axial");
  expect_error("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[controller.axial.modal]\n",
               "4: key 'controller.axial.modal'", "not both");
  expect_error("[controller.axial.modal]\n[controller.axial.A]\npd = { kp = 1.0 }\n", "2: key 'controller.axial.A'",
               "no station loops");
  expect_error("[controller.axial.modal.cross_feedback]\ngain = 0.1\nsign = 2\n",
               "3: key 'controller.axial.modal.cross_feedback.sign'", "+1 or -1");
  expect_error("[controller.axial.modal.cross_feedback]\ngain = -0.1\n",
               "2: key 'controller.axial.modal.cross_feedback.gain'", ">= 0");
  expect_error("[controller.axial.modal.cross_feedback]\nsign = 1\n", "1: key 'controller.axial.modal.cross_feedback'",
               "needs gain");
  expect_error("[controller.axial.modal]\n[[controller.axial.modal.tilt_y.block]]\ntype = \"pd\"\n"
               "[[controller.axial.modal.tilt_y.block]]\ntype = \"zero_power\"\n",
               "", "axial.modal.tilt_y.zero_power: a modal chain has no station set point");
}

TEST(ControllerTable, SpeedSchedules) {
  const std::optional<blocks::ControllerDescription> d =
      read("[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n"
           "kp = { schedule = [[0, 5965.0], [500, 7000.0], [1000, 8000.0]] }\n");
  ASSERT_TRUE(d.has_value());
  const blocks::BlockDescription& b = d->loops[0].blocks[0];
  ASSERT_EQ(b.schedules.size(), 1u);
  EXPECT_EQ(b.schedules[0].field, "kp");
  EXPECT_EQ(b.pd.kp, 5965.0);  // the value at rpm_initial (0)
  EXPECT_EQ(b.schedules[0].at(750.0), 7500.0);
  EXPECT_EQ(d->at_speed(250.0).loops[1].blocks[0].pd.kp, 0.5 * (5965.0 + 7000.0));
}

TEST(ControllerTable, SpeedScheduleErrors) {
  const std::string head = "[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n";
  expect_error(head + "kp = { schedule = [[0, 1.0], [600, 2.0]] }\n",
               "4: key 'controller.axial.block[1].kp.schedule'", "not the run's speeds 0 to 1000 rpm");
  expect_error(head + "kp = { schedule = [[0, 1.0], [1200, 2.0], [1100, 3.0]] }\n",
               "4: key 'controller.axial.block[1].kp.schedule[3]'", "rise strictly");
  expect_error(head + "kp = { schedule = [[0, 1.0], [1000, nan]] }\n",
               "4: key 'controller.axial.block[1].kp.schedule[2]'", "finite");
  expect_error(head + "kp = { schedule = [[0, 1.0, 3.0]] }\n",
               "4: key 'controller.axial.block[1].kp.schedule[1]'", "pair");
  expect_error(head + "kp = { schedule = 3 }\n", "4: key 'controller.axial.block[1].kp.schedule'", "array");
  expect_error(head + "kp = { table = [[0, 1.0]] }\n", "4: key 'controller.axial.block[1].kp'", "speed schedule");
  expect_error(head + "kp = { schedule = [[0, 1.0], [1000, -5.0]] }\n", "4: key 'controller.axial.block[1].kp'", ">= 0");
  expect_error(head + "[[controller.axial.block]]\ntype = \"notch\"\n"
                      "frequency = { schedule = [[0, 100.0], [1000, 1500.0]] }\n",
               "6: key 'controller.axial.block[2].frequency'", "Nyquist");
}

}  // namespace
}  // namespace amcd::apps
