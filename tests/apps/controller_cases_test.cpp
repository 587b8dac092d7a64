// The controller study's case files (experiments/controllers) through the command line, as the
// issue's checks run them: zero-power control settles at the zero-power gap with the supply
// current near zero; the zero-power and synchronous spin-ups run through the critical speed; the
// synchronous compensation's peak GPPP against the tuned PD's; bad tables exit 2 naming the
// file, line and key; tune takes a block field by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "test_support.hpp"

namespace amcd {
namespace {

using testing::read_csv;
using testing::run_amcd;
using testing::temp_path;

std::string study(const std::string& file) { return std::string(AMCD_EXPERIMENTS_DIR) + "/controllers/" + file; }

struct Peaks {
  double gppp = 0.0, cru = 0.0, last_rpm = 0.0, last_gpbar = 0.0, last_crbar = 0.0;
};
Peaks peaks(const std::string& csv) {
  const auto t = read_csv(csv);
  Peaks p;
  for (std::size_t i = 1; i < t.rows.size(); ++i) {  // row 0: TIME = 0, the start
    p.gppp = std::max(p.gppp, t.rows[i][t.column("GPPP")]);
    p.cru = std::max(p.cru, t.rows[i][t.column("CRU")]);
  }
  p.last_rpm = t.rows.back()[t.column("RPM")];
  p.last_gpbar = t.rows.back()[t.column("GPBAR")];
  p.last_crbar = t.rows.back()[t.column("CRBAR")];
  return p;
}

TEST(ControllerCases, ZeroPowerAtRestSettlesAtTheZeroPowerGap) {
  const std::string csv = temp_path("zero_power_rest.csv");
  const auto r = run_amcd("simulate --config " + study("zero_power.toml") + " --spin-torque 0 --duration 60 --csv " +
                          csv + " --report none");
  ASSERT_EQ(r.status, 0) << r.err;
  const Peaks p = peaks(csv);
  EXPECT_NEAR(p.last_gpbar, 0.0465, 0.02 * 0.0465);  // in
  EXPECT_LT(p.last_crbar, 1.0);                        // A
  const auto t = read_csv(csv);
  EXPECT_NEAR(t.rows[0][t.column("CRBAR")], 12.4, 0.5);  // the start (TIME = 0): the listing's ~12.4 A
  std::remove(csv.c_str());
}

TEST(ControllerCases, ZeroPowerAndSynchronousSpinUpsRunThroughTheCriticalSpeed) {
  const std::string zp = temp_path("zero_power.csv"), sync = temp_path("sync.csv"), tuned = temp_path("tuned.csv");
  for (const auto& [file, csv] : {std::pair{"zero_power.toml", zp}, {"synchronous.toml", sync}, {"tuned_pd.toml", tuned}}) {
    const auto r = run_amcd("simulate --config " + study(file) + " --csv " + csv + " --report none");
    ASSERT_EQ(r.status, 0) << file << ": " << r.err;  // exit 3 would be a touchdown
    EXPECT_GE(peaks(csv).last_rpm, 1000.0) << file;
  }
  // The target: synchronous compensation's peak GPPP at most half the tuned PD's.
  EXPECT_LT(peaks(sync).gppp, 0.5 * peaks(tuned).gppp);
  for (const std::string& f : {zp, sync, tuned}) std::remove(f.c_str());
}

TEST(ControllerCases, SynchronousLoopsAreStableOnTheLinearCheckFromZeroTo1000Rpm) {
  // The condition on the synchronous design: every loop stable on the linear models
  // (continuous, sampled, simulation; the controller's own states included) over 0..1000 rpm.
  const std::string csv = temp_path("sync_campbell.csv");
  const auto r = run_amcd("campbell --config " + study("synchronous.toml") +
                          " --rpm-min 0 --rpm-max 1000 --rpm-step 25 --quiet --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = testing::read_csv_lenient(csv);  // the model and label columns are words
  ASSERT_GT(t.rows.size(), 41u * 3u);
  int unstable = 0;
  for (const auto& row : t.rows) unstable += row[t.column("unstable")] != 0.0;
  EXPECT_EQ(unstable, 0);
  // The control: a fixed 120 deg phase (no schedule) leaves the 2/rev adaptation unstable above
  // about 800 rpm on the same check, so the check can fail.
  const std::string fixed = temp_path("sync_fixed_phase.toml");
  {
    std::ifstream in(study("synchronous.toml"));
    std::ofstream out(fixed);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("phase = ", 0) == 0) line = "phase = 120.0";
      if (line.rfind("phase_slope = ", 0) == 0) line = "phase_slope = 0.0";
      out << line << "\n";
    }
  }
  const auto f = run_amcd("campbell --config " + fixed + " --rpm-min 850 --rpm-max 1000 --rpm-step 50 --quiet --csv " + csv);
  ASSERT_EQ(f.status, 0) << f.err;
  const auto u = testing::read_csv_lenient(csv);
  int fixed_unstable = 0;
  for (const auto& row : u.rows) fixed_unstable += row[u.column("unstable")] != 0.0;
  EXPECT_GT(fixed_unstable, 0);
  std::remove(csv.c_str());
  std::remove(fixed.c_str());
}

TEST(ControllerCases, BadTablesExitTwoNamingFileLineAndKey) {
  struct Bad {
    const char* table;
    const char* expected;  // in the message
  } cases[] = {
      {"[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[[controller.axial.block]]\ntype = \"wobble\"\n",
       "unknown block"},
      {"[controller.axial]\n[[controller.axial.block]]\ntype = \"notch\"\nfrequency = 1500.0\n[[controller.axial.block]]\ntype = \"pd\"\n",
       "Nyquist"},
      {"[controller.axial]\n[[controller.axial.block]]\ntype = \"low_pass\"\nfrequency = 50.0\ndamping = -0.5\n"
       "[[controller.axial.block]]\ntype = \"pd\"\n",
       "unstable"},
      {"bias_current = 0.0\n[controller.axial]\n[[controller.axial.block]]\ntype = \"pd\"\n[[controller.axial.block]]\n"
       "type = \"zero_power\"\n",
       "bias"},
  };
  for (const Bad& b : cases) {
    const std::string path = temp_path("bad_controller.toml");
    std::ofstream(path) << "dt = 0.0005\n" << b.table;
    const auto r = run_amcd("simulate --config " + path + " --duration 1 --report none");
    EXPECT_EQ(r.status, 2) << b.table << r.err;
    EXPECT_NE(r.err.find(path + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("controller"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.expected), std::string::npos) << r.err;
    std::remove(path.c_str());
  }
}

TEST(ControllerCases, CommandLineOverridesReachBlocksThatLeaveTheirGainsOut) {
  // listing_pd.toml's pd block leaves kp, kd out: --kar must reach it, as it reaches the listing's PD.
  const std::string a = temp_path("pd_table.csv"), b = temp_path("pd_plain.csv");
  ASSERT_EQ(run_amcd("simulate --config " + study("listing_pd.toml") + " --kar 60 --rpm-final 200 --csv " + a +
                     " --report none").status, 0);
  ASSERT_EQ(run_amcd("simulate --kar 60 --rpm-final 200 --print-interval 10 --axial-warp 0.005 --csv " + b +
                     " --report none").status, 0);
  const auto ta = read_csv(a), tb = read_csv(b);
  ASSERT_EQ(ta.rows.size(), tb.rows.size());
  for (std::size_t i = 0; i < ta.rows.size(); ++i) EXPECT_EQ(ta.rows[i], tb.rows[i]) << "row " << i;
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(ControllerCases, SweepGridTakesABlockFieldByName) {
  const std::string study_file = temp_path("block_study.toml"), out = temp_path("block_study.csv");
  std::ofstream(study_file) << "[case]\ndt = 0.0005\nprint_interval = 5.0\nrpm_final = 100.0\n"
                               "[case.controller.axial]\n[[case.controller.axial.block]]\ntype = \"notch\"\n"
                               "frequency = 80.0\n[[case.controller.axial.block]]\ntype = \"pd\"\n"
                               "[grid]\n\"axial.notch.frequency\" = [60.0, 100.0]\nkar = [20.0, 40.0]\n";
  const auto r = run_amcd("sweep --study " + study_file + " --out " + out + " --threads 2 --no-plot --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = testing::read_csv_lenient(out);
  ASSERT_EQ(t.rows.size(), 4u);
  const int f = t.column("axial.notch.frequency"), g = t.column("gprms");
  std::set<double> frequencies, gprms;
  for (const auto& row : t.rows) frequencies.insert(row[f]), gprms.insert(row[g]);
  EXPECT_EQ(frequencies, (std::set<double>{60.0, 100.0}));
  EXPECT_EQ(gprms.size(), 4u);  // each case ran its own notch and gain
  // A block field the [case] has no block for is refused, naming the known ones.
  std::ofstream(study_file) << "[case]\n[[case.controller.axial.block]]\ntype = \"pd\"\n"
                               "[grid]\n\"axial.notch.frequency\" = [60.0]\n";
  const auto bad = run_amcd("sweep --study " + study_file + " --out " + out + " --no-plot");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("axial.pd.kp"), std::string::npos) << bad.err;
  std::remove(study_file.c_str());
  std::remove(out.c_str());
}

TEST(ControllerCases, TuneTakesABlockFieldByName) {
  const std::string json = temp_path("tune_block.json");
  const auto r = run_amcd("tune --config " + study("pd_notch.toml") +
                          " --tune axial.notch.frequency,axial.pd.kar --objective gppp --rpm-final 300 "
                          "--max-evaluations 12 --threads 1 --quiet --json " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = testing::slurp(json);
  EXPECT_NE(text.find("\"axial.notch.frequency\""), std::string::npos) << text;
  EXPECT_NE(r.out.find("axial.notch.frequency"), std::string::npos) << r.out;  // the report's table
  EXPECT_NE(r.out.find("axial.pd.kar"), std::string::npos) << r.out;
  const auto bad = run_amcd("tune --config " + study("pd_notch.toml") + " --tune axial.lead_lag.zero --max-evaluations 4");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("axial.notch.frequency"), std::string::npos) << bad.err;  // the known names listed
  std::remove(json.c_str());
}

}  // namespace
}  // namespace amcd
