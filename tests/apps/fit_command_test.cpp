// `amcd fit-warp` and `amcd synth-data` end to end: the JSON contract and bad data.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "amcd/apps/fit_command.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/optimize/fit_report.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

TEST(FitWarpCommand, RecoversTheAxialWarpOfSyntheticDataWithTheJsonContract) {
  const std::string data = temp_path("synth.csv"), js = temp_path("fit.json"), csv = temp_path("fit.csv");
  const auto s = run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-initial 250 --rpm-final 600 --axial-warp 0.0045 "
                          "--noise-relative 0.02 --seed 21 --out " + data);
  ASSERT_EQ(s.status, 0) << s.err;
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.001 --columns GPPP,GPRMS --noise-relative 0.02 --json " + js +
                          " --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  ASSERT_TRUE(j["axial_warp"].is_number());
  ASSERT_TRUE(j["axial_warp_stddev"].is_number());
  EXPECT_NEAR(j["axial_warp"].get<double>(), 0.0045, 0.03 * 0.0045);
  EXPECT_LE(std::abs(j["axial_warp"].get<double>() - 0.0045), 5 * j["axial_warp_stddev"].get<double>());
  EXPECT_TRUE(j["residual_rms"].is_number());
  EXPECT_GT(j["evaluations"].get<int>(), 2);
  const std::string table = slurp(csv);
  EXPECT_NE(table.find("file,kind,line,TIME,RPM,column,measured,fitted,residual\n"), std::string::npos);
  EXPECT_NE(table.find(",GPRMS,"), std::string::npos);
  // The request the fit answers: every field, the options given and the defaults.
  EXPECT_EQ(j["request"]["noise_relative"], 0.02);
  EXPECT_EQ(j["request"]["fit"], json::array({"axial"}));
  EXPECT_EQ(j["request"]["max_iterations"], 50);
  EXPECT_TRUE(j["request"]["noise"].is_null());
  for (const auto& p : {data, js, csv}) std::remove(p.c_str());
}

TEST(FitWarpCommand, EveryFitRequestFieldIsAnOption) {
  const auto help = run_amcd("fit-warp --help");
  ASSERT_EQ(help.status, 0);
  optimize::FitRequest q;
  visit_fields(q, [&](const optimize::RequestField& f, auto&) {
    if (f.command_line) {
      EXPECT_NE(help.out.find(optimize::option_of(f) + " "), std::string::npos) << f.keyword;
    }
  });
  const auto bad = run_amcd("fit-warp --data x.csv --harmonics 1,x");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--harmonics: 'x' is not a whole number"), std::string::npos) << bad.err;
  // List items follow the whole-number options' rule: decimal digits only, within range.
  for (const char* item : {"0x3", "3.0"}) {
    const auto r = run_amcd(std::string("fit-warp --data x.csv --harmonics ") + item);
    EXPECT_EQ(r.status, 2) << item;
    EXPECT_NE(r.err.find("is not a whole number (decimal digits only)"), std::string::npos) << r.err;
  }
  const auto huge = run_amcd("fit-warp --data x.csv --harmonics 99999999999");
  EXPECT_EQ(huge.status, 2);
  EXPECT_NE(huge.err.find("--harmonics: '99999999999' does not fit"), std::string::npos) << huge.err;
}

TEST(FitWarpCommand, FitPhaseFlagFreesThePhases) {
  const std::string data = temp_path("synth_h.csv"), js = temp_path("fit_h.json");
  ASSERT_EQ(run_amcd("synth-data --kind history --dt 0.0005 --spin-torque 0 --rpm-initial 700 --duration 1 "
                     "--print-interval 0.5 --axial-warp 0.004 --axial-warp-phase 25 --noise 0.0001 --seed 3 "
                     "--history-every 4 --out " + data).status, 0);
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.0005 --spin-torque 0 --fit-phase --noise 0.0001 --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_NEAR(j["axial_warp"].get<double>(), 0.004, 0.02 * 0.004);
  EXPECT_NEAR(j["axial_warp_phase"].get<double>(), 25.0, 0.5);
  EXPECT_TRUE(j["axial_warp_phase_stddev"].is_number());
  for (const auto& p : {data, js}) std::remove(p.c_str());
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(FitWarpCommand, BadDataNamesTheFileAndLineAndExitsTwo) {
  const std::string f = temp_path("bad.csv");
  struct Case {
    const char* text;
    const char* expect;  // in the message
  };
  const Case cases[] = {
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n20,320,abc\n", ":4:"},                       // non-numeric cell
      {"TIME,RPM,GPPP\n0,300,0\n10,310,nan\n20,320,0.001\n", ":3:"},                       // NaN
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n5,320,0.001\n", ":4:"},                      // time not increasing
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n", "at least 3"},                            // too few rows
      {"RPM,GPPP\n300,0\n310,0.001\n320,0.001\n", "TIME"},                                 // missing TIME
      {"TIME,GPPP\n0,0\n10,0.001\n20,0.001\n", "RPM"},                                      // interval table without RPM
      {"TIME,RPM,IAA\n0,300,1\n10,310,1\n20,320,1\n", "no column to fit"},                 // nothing to fit
      {"TIME,RPM,GPPP\n0,300,0\n10,800,0.001\n20,1300,0.001\n", "spin"},                   // schedule the fit cannot simulate
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n25,320,0.001\n", ":4:"},                     // uneven print interval
      {"TIME,GAA\n0,0.01\n0.0013,0.01\n0.0026,0.01\n", "whole number of --dt"},            // history off the sample grid
  };
  for (const Case& c : cases) {
    write(f, c.text);
    const auto r = run_amcd("fit-warp --data " + f + " --dt 0.001");
    EXPECT_EQ(r.status, 2) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  }
  const auto missing = run_amcd("fit-warp --data /nonexistent/data.csv --dt 0.001");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/data.csv"), std::string::npos);
  for (const char* args : {"fit-warp --dt 0.001", "fit-warp --data x.csv --fit wobble", "fit-warp --data x.csv --harmonics 2",
                           "fit-warp --data x.csv --noise -1", "synth-data --out x.csv --kind table",
                           "synth-data --out x.csv --noise -0.1", "synth-data"}) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  }
  std::remove(f.c_str());
}

// The fit's picture: one panel per fitted column with measured and fitted in its legend and the
// residuals below; gnuplot quiet on stderr. And the start value: a fitted amplitude given as an
// option is replaced by the data's estimate, which the report says.
TEST(FitWarpCommand, PlotHasOnePanelPerSensorWithMeasuredAndFittedAndTheStartIsExplained) {
  const std::string data = temp_path("plot_h.csv"), csv = temp_path("plot_h_fit.csv"), png = temp_path("plot_h.png");
  ASSERT_EQ(run_amcd("synth-data --kind history --dt 0.0005 --spin-torque 0 --rpm-initial 600 --duration 0.5 "
                     "--print-interval 0.5 --axial-warp 0.004 --radial-warp 0.002 --noise 0.0001 --seed 5 "
                     "--history-every 4 --csv " + data).status, 0);  // --csv: synth-data's --out
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.0005 --spin-torque 0 --fit axial,radial --noise 0.0001 "
                          "--axial-warp 0.001 --threads 2 --csv " + csv + " --plot " + png);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no gnuplot warning
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_NE(r.out.find("note: --axial-warp 0.001 in is not the fit's start"), std::string::npos) << r.out;

  const optimize::MeasuredRun run = optimize::read_measured(data, {});
  SimulationCase base;
  base.run.time_step = 0.0005;
  base.plant.spin_torque = 0.0;
  optimize::WarpFitOptions w;
  w.fit_radial = true;
  w.noise = 0.0001;
  w.threads = 2;
  const optimize::WarpFitResult fit = optimize::fit_warp(base, {run}, w);
  const apps::FitPlot plot = apps::fit_plot({run}, fit, png);
  EXPECT_EQ(plot.panels, (std::vector<std::string>{"GAA (in)", "GAB (in)", "GAC (in)", "GRA (in)", "GRB (in)", "GRC (in)"}));
  EXPECT_EQ(plot.legend, (std::vector<std::string>{"measured", "fitted"}));
  std::vector<std::string> drawn;  // every panel's legend: measured and fitted
  for (int panel = 0; panel < 6; ++panel) drawn.insert(drawn.end(), {"measured", "fitted"});
  EXPECT_EQ(apps::gnuplot_legend(plot.script), drawn);
  for (const char* column : {"GAA", "GRC"})
    EXPECT_NE(plot.script.find(std::string("$d0_") + column + " using 1:4"), std::string::npos) << column;  // residuals
  EXPECT_NE(plot.script.find("set ylabel 'residual (in)'"), std::string::npos);
  EXPECT_NE(plot.script.find("set xlabel 'TIME (s)'"), std::string::npos);
  // Two runs: each in its own colour, named in the legend.
  const apps::FitPlot two = apps::fit_plot({run, run}, optimize::fit_warp(base, {run, run}, w), png);
  EXPECT_EQ(two.legend, (std::vector<std::string>{"measured (run 1)", "fitted (run 1)", "measured (run 2)", "fitted (run 2)"}));
  for (const auto& p : {data, csv, png}) std::remove(p.c_str());
}

TEST(FitWarpCommand, ScheduleOptionsTakenFromTheDataDrawANote) {
  const std::string data = temp_path("note.csv");
  ASSERT_EQ(run_amcd("synth-data --dt 0.002 --print-interval 2 --rpm-initial 300 --rpm-final 400 --out " + data).status, 0);
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.002 --print-interval 2 --rpm-final 400 --threads 1");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("note: --print-interval is not used"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("note: --rpm-final is not used"), std::string::npos) << r.err;
  const auto help = run_amcd("fit-warp --help");
  EXPECT_EQ(help.out.find("--print-interval"), std::string::npos);  // not offered
  const auto synth = run_amcd("synth-data --history-every 5 --out " + data);
  EXPECT_EQ(synth.status, 2);
  EXPECT_NE(synth.err.find("--history-every applies to --kind history"), std::string::npos) << synth.err;
  std::remove(data.c_str());
}

}  // namespace
}  // namespace amcd
