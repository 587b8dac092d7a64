// `amcd simulate` end to end: the contract's options, outputs and exit statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "amcd/apps/plot.hpp"
#include "amcd/apps/simulate_plot.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using testing::read_csv;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

TEST(SimulateCommand, ReproducesGoldenG5ThroughTheCommandLine) {
  const std::string csv = temp_path("g5.csv");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 5 --rpm-initial 100 --rpm-final 400 "
                          "--axial-warp 0.004 --kaa 8000 --kar 40 --kra 4500 --krr 20 --set-point 0.03 "
                          "--radial-warp 0.001 --fix-radial --report none --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto golden = read_csv(testing::data_path("g5_overrides_fixed_radial.csv"));
  const auto mine = read_csv(csv);
  ASSERT_EQ(mine.rows.size(), golden.rows.size());
  for (std::size_t j = 0; j < golden.header.size(); ++j) ASSERT_EQ(mine.header[j], golden.header[j]);
  for (std::size_t i = 0; i < golden.rows.size(); ++i)
    for (std::size_t j = 0; j < golden.header.size(); ++j)
      EXPECT_NEAR(mine.rows[i][j], golden.rows[i][j], 1e-9 * std::abs(golden.rows[i][j]) + 1e-18)
          << "row " << i << " " << golden.header[j];
  std::remove(csv.c_str());
}

TEST(SimulateCommand, ReportShowsTheEquilibriumFirstThenTheListingsPrintout) {
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 1 --rpm-final 2 --axial-warp 0.005");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto eq = r.out.find("equilibrium axial gap X30 = 1.671501E-02 in");
  ASSERT_NE(eq, std::string::npos) << r.out;
  const auto first = r.out.find("TIME  =      0.000  RPM  =      0.000");
  ASSERT_NE(first, std::string::npos);
  EXPECT_LT(eq, first);
  EXPECT_NE(r.out.find("GPPP"), std::string::npos);
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
}

TEST(SimulateCommand, HistoryHasTheDocumentedColumnsEveryNSamples) {
  const std::string hist = temp_path("hist.csv");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 1 --rpm-final 1 --report none --history " + hist +
                          " --history-every 10");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = read_csv(hist);
  const std::vector<std::string> expected = {"TIME", "RPM", "GAA", "GAB", "GAC", "GRA", "GRB", "GRC", "IAA",
                                             "IAB",  "IAC", "IRA", "IRB", "IRC", "CR",  "X3",  "TH1", "TH2"};
  EXPECT_EQ(t.header, expected);
  ASSERT_GT(t.rows.size(), 10u);
  EXPECT_NEAR(t.rows[1][0] - t.rows[0][0], 0.01, 1e-12);
  EXPECT_NEAR(t.rows[0][t.column("GAA")], 0.016715, 1e-5);  // inches
  std::remove(hist.c_str());
}

TEST(SimulateCommand, TouchdownExitsThreeAndKeepsEveryCompletedIntervalAndThePartialOne) {
  const std::string csv = temp_path("td.csv");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 1 --rpm-final 400 --axial-warp 0.05 --report none "
                          "--csv " + csv);
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("touchdown at TIME ="), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("station"), std::string::npos);
  EXPECT_NE(r.err.find("RPM ="), std::string::npos);
  const std::string text = testing::slurp(csv);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  const auto t = read_csv(csv);
  ASSERT_GT(t.rows.size(), 100u);
  const auto& last = t.rows.back();
  const auto& before = t.rows[t.rows.size() - 2];
  EXPECT_LT(last[t.column("NP")], before[t.column("NP")]);  // the partial interval
  std::remove(csv.c_str());
}

struct BadInput {
  const char* name;      // the test instance's name: what is wrong
  const char* args;
  const char* fragment;  // the message names the option or file
};

// GoogleTest prints the parameter in failure messages and --gtest_list_tests: its options, not its bytes.
void PrintTo(const BadInput& b, std::ostream* os) { *os << b.args; }

class SimulateBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(SimulateBadInput, ExitsTwoWithAMessageNamingTheOption) {
  const auto r = run_amcd(std::string("simulate --report none ") + GetParam().args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().fragment), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("nan\n"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Classes, SimulateBadInput,
    ::testing::Values(BadInput{"dt_not_a_number", "--dt abc", "--dt"}, BadInput{"dt_zero", "--dt 0", "--dt"},
                      BadInput{"dt_negative", "--dt -0.001", "--dt"},
                      BadInput{"print_interval_zero", "--print-interval 0", "--print-interval"},
                      BadInput{"print_interval_negative", "--print-interval -5", "--print-interval"},
                      BadInput{"kaa_infinite", "--kaa inf", "--kaa"},
                      BadInput{"axial_warp_nan", "--axial-warp nan", "--axial-warp"},
                      BadInput{"kar_negative", "--kar -1", "--kar"}, BadInput{"krr_negative", "--krr -2", "--krr"},
                      BadInput{"set_point_beyond_gap", "--set-point 0.2", "set-point"},
                      BadInput{"set_point_c_beyond_gap", "--set-point-c -0.15", "set-point-c"},
                      BadInput{"substeps_zero", "--substeps 0", "--substeps"},
                      BadInput{"integrator_unknown", "--integrator euler", "--integrator"},
                      BadInput{"history_every_zero", "--history-every 0", "--history-every"},
                      BadInput{"config_missing", "--config /nonexistent/case.toml", "/nonexistent/case.toml"},
                      BadInput{"csv_directory_missing", "--csv /nonexistent/dir/out.csv", "--csv /nonexistent/dir/out.csv"},
                      BadInput{"history_directory_missing", "--history /nonexistent/dir/h.csv", "--history"},
                      BadInput{"spin_torque_zero_without_duration", "--spin-torque 0", "--duration"},
                      BadInput{"equilibrium_not_converging", "--kaa 0 --bias-current 0", "did not converge"},
                      BadInput{"option_unknown", "--no-such-option 3", "no-such-option"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SimulateCommand, MalformedCaseFileNamesTheLine) {
  const std::string path = temp_path("malformed.toml");
  std::ofstream(path) << "dt = 0.001\nkaa = [1, \n";
  const auto r = run_amcd("simulate --config " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(path + ":"), std::string::npos) << r.err;
  std::remove(path.c_str());
}

TEST(SimulateCommand, HelpListsTheContractOptions) {
  const auto r = run_amcd("simulate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--dt", "--print-interval", "--rpm-initial", "--rpm-final", "--axial-warp",
                             "--radial-warp", "--kaa", "--kar", "--kra", "--krr", "--set-point", "--set-point-a",
                             "--spin-torque", "--fix-radial", "--integrator", "--substeps", "--duration", "--config",
                             "--csv", "--history", "--history-every"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

// The command line as a whole (apps/src/main.cpp): the version, and misspelled names answered
// with the closest valid one.
TEST(CommandLine, VersionIsTheProjectVersion) {
  const auto r = run_amcd("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("amcd ") + AMCD_PROJECT_VERSION + "\n");
}

TEST(CommandLine, MisspelledNamesAreAnsweredWithTheClosestValidOne) {
  struct Case {
    const char* args;
    const char* expected;
  };
  for (const Case& c : {Case{"simulte", "unknown subcommand 'simulte'; did you mean 'simulate'?"},
                        Case{"fit-wrap --data x.csv", "unknown subcommand 'fit-wrap'; did you mean 'fit-warp'?"},
                        Case{"simulate --kaaa 5000", "amcd simulate: unknown option '--kaaa'; did you mean '--kaa'?"},
                        Case{"simulate --rpm-finale=100", "unknown option '--rpm-finale'; did you mean '--rpm-final'?"},
                        Case{"tune --tune kaa --max-evaluation 3", "did you mean '--max-evaluations'?"},
                        Case{"sweep --study s.toml --resme", "unknown option '--resme'; did you mean '--resume'?"}}) {
    const auto r = run_amcd(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
  }
  // A bad value of a valid option keeps CLI11's message (it names the option).
  const auto bad_value = run_amcd("simulate --kaa abc");
  EXPECT_EQ(bad_value.status, 2);
  EXPECT_NE(bad_value.err.find("--kaa"), std::string::npos) << bad_value.err;
  EXPECT_EQ(bad_value.err.find("did you mean"), std::string::npos) << bad_value.err;
  // A name far from every option gets no suggestion (not "--dt" for "--xyzzy").
  const auto far = run_amcd("simulate --xyzzy 1");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("unknown option '--xyzzy' (amcd simulate --help lists the options)"), std::string::npos) << far.err;
  const auto far_command = run_amcd("optimise");
  EXPECT_EQ(far_command.status, 2);
  EXPECT_EQ(far_command.err.find("did you mean"), std::string::npos) << far_command.err;
}

// simulate --plot, like every other subcommand's: the spin-up's gap statistics and supply
// current against RPM, named curves, drawn as far as a run that touched down went.
TEST(SimulateCommand, PlotDrawsTheSpinUpWithNamedCurvesAlsoAfterATouchdown) {
  const std::string png = temp_path("spinup.png");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 2 --rpm-final 100 --report none --plot " + png);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no gnuplot warnings
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  std::vector<IntervalRow> rows(3);
  rows[1].rpm = 10, rows[2].rpm = 20;
  const std::string script = apps::simulate_plot_script(rows, 30.0, "title", "x.png");
  EXPECT_EQ(apps::gnuplot_legend(script), (std::vector<std::string>{"GPPP, peak to peak", "GPRMS", "CRBAR, mean",
                                                                    "CRU, largest", "CRLIM 30 A, the supply limit"}));
  EXPECT_NE(script.find("set ylabel 'station A gap (in)'"), std::string::npos);
  EXPECT_NE(script.find("set ylabel 'supply current (A)'"), std::string::npos);
  EXPECT_NE(script.find("set xlabel 'spin rate RPM (rev/min)'"), std::string::npos);
  std::remove(png.c_str());
  const auto td = run_amcd("simulate --dt 0.001 --print-interval 1 --rpm-final 400 --axial-warp 0.05 --report none "
                           "--plot " + png);
  EXPECT_EQ(td.status, 3) << td.err;
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  std::remove(png.c_str());
}

// Options that cannot apply are errors, never silently ignored.
TEST(SimulateCommand, HistoryEveryWithoutHistoryIsAnError) {
  const auto r = run_amcd("simulate --rpm-final 10 --history-every 5 --report none");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--history-every applies to --history"), std::string::npos) << r.err;
}

// A study file runs as a case file: its [case] table.
TEST(SimulateCommand, AStudyFileRunsItsCaseTable) {
  const std::string study = temp_path("study_case.toml"), a = temp_path("study_case_a.csv"), b = temp_path("study_case_b.csv");
  std::ofstream(study) << "out = \"x.csv\"\n[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 20\nkaa = 7000\n"
                          "[grid]\nkar = [10, 20]\n";
  ASSERT_EQ(run_amcd("simulate --config " + study + " --report none --csv " + a).status, 0);
  ASSERT_EQ(run_amcd("simulate --dt 0.001 --print-interval 2 --rpm-final 20 --kaa 7000 --report none --csv " + b).status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  for (const auto& p : {study, a, b}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
