// Station metrics through the command line: tune's requirements, the dependence probe and the
// synchronous design's baseline; sweep's metric columns, requirements, early stop and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::read_csv_lenient;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

int data_lines(const std::string& path) {
  std::istringstream in(slurp(path));
  int lines = 0;
  for (std::string line; std::getline(in, line);) lines += !line.empty() && line[0] != '#';
  return lines - 1;  // the header
}

TEST(StationMetricsCommand, ASynchronousDesignsBaselineIsFeasibleAndEveryEvaluationIsCounted) {
  // The synchronous weights are held below min_frequency at the start: states the loop cannot
  // move, no pole of it (the linear check leaves them out, as campbell does).
  const std::string js = temp_path("sync.json"), csv = temp_path("sync.csv");
  const auto r = run_amcd(std::string("tune --config ") + AMCD_EXPERIMENTS_DIR +
                          "/controllers/synchronous.toml --rpm-final 120 --print-interval 5 "
                          "--tune axial.synchronous.gain,axial.pd.kar --objective gppp --max-evaluations 10 --quiet "
                          "--json " + js + " --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_TRUE(j["feasible"]["baseline"].get<bool>()) << j["infeasible_reason"]["baseline"];
  EXPECT_TRUE(j["metrics"]["baseline"].is_object());  // simulated
  EXPECT_LE(j["linear"]["baseline"]["max_abs_z"].get<double>(), 1.0);
  const int evaluations = j["evaluations"].get<int>();
  EXPECT_EQ(j["nonlinear_runs"].get<int>() + j["linear_rejections"].get<int>(), evaluations);
  EXPECT_EQ(data_lines(csv), evaluations);
  EXPECT_GT(j["nonlinear_runs"].get<int>(), 0);
}

TEST(StationMetricsCommand, TuneSaysWhichVariablesTheObjectiveDoesNotDependOn) {
  const std::string js = temp_path("indep.json");
  const auto r = run_amcd("tune --dt 0.001 --print-interval 5 --rpm-final 60 --tune kra,kaa --objective gppp "
                          "--iso-zone none --max-evaluations 4 --quiet --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  ASSERT_EQ(j["independent_variables"].size(), 1u) << j["independent_variables"].dump();
  EXPECT_EQ(j["independent_variables"][0]["name"], "kra");  // the radial gain moves no axial gap
  EXPECT_NE(j["independent_variables"][0]["probe"], j["independent_variables"][0]["baseline"]);
  EXPECT_EQ(j["probe_runs"].get<int>(), 2);  // one per variable (the baseline's own run is the reference)
  EXPECT_NE(r.out.find("kra: the objective (gppp) does not depend on it"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sensitivity not checked: --iso-zone none"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("worst sensitivity peak 0.000"), std::string::npos) << r.out;
  // A radial metric does depend on kra: nothing is said then.
  const auto radial = run_amcd("tune --dt 0.001 --print-interval 5 --rpm-final 60 --tune kra --objective "
                               "gap.radial.*.pp --iso-zone none --max-evaluations 3 --quiet --json " + js);
  ASSERT_EQ(radial.status, 0) << radial.err;
  EXPECT_TRUE(json::parse(slurp(js))["independent_variables"].empty());
}

TEST(StationMetricsCommand, TuneRequirementsJudgeAndStopTheRuns) {
  const std::string js = temp_path("req.json"), csv = temp_path("req.csv");
  const std::string base = "tune --dt 0.001 --print-interval 5 --rpm-final 200 --tune krr --iso-zone none "
                           "--objective gap.radial.*.pp --max-evaluations 6 --quiet --json " + js + " --csv " + csv;
  // Met with room: the tuned candidate meets it, and the metric is reported for both.
  const auto loose = run_amcd(base + " --require 'current.supply.peak<=100'");
  ASSERT_EQ(loose.status, 0) << loose.err;
  json j = json::parse(slurp(js));
  const json& q = j["constraints"]["requirements"][0];
  EXPECT_EQ(q["metric"], "current.supply.peak");
  EXPECT_EQ(q["unit"], "A");
  EXPECT_TRUE(q["met"]["tuned"].get<bool>());
  EXPECT_EQ(q["tuned"].get<double>(), j["metrics"]["tuned"]["current.supply.peak"].get<double>());
  // CRU restarts from the interval's mean, so over a run it never exceeds the true peak.
  EXPECT_LE(j["metrics"]["tuned"]["cru"].get<double>(), j["metrics"]["tuned"]["current.supply.peak"].get<double>());
  const auto history = read_csv_lenient(csv);
  EXPECT_NO_THROW(history.column("gap.radial.*.pp"));
  EXPECT_NO_THROW(history.column("current.supply.peak"));
  // Impossible: every run stops once it is exceeded, nothing is feasible, exit 3.
  const auto tight = run_amcd(base + " --require 'gap.radial.*.pp<=1e-9'");
  EXPECT_EQ(tight.status, 3) << tight.err;
  EXPECT_NE(tight.err.find("requirement gap.radial.*.pp <= 1e-09 in exceeded"), std::string::npos) << tight.err;
  j = json::parse(slurp(js));
  EXPECT_FALSE(j["constraints"]["requirements"][0]["met"]["tuned"].get<bool>());
  EXPECT_EQ(j["early_stop"]["runs_stopped"].get<int>(), j["nonlinear_runs"].get<int>());
  // Bad requirements and bands name the option.
  const auto bad = run_amcd(base + " --require 'gap.radial.*.pp<0.1'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("METRIC<=VALUE"), std::string::npos) << bad.err;
  const auto band = run_amcd(base + " --require 'gap.radial.*.pp@500:900<=0.1'");
  EXPECT_EQ(band.status, 2);
  EXPECT_NE(band.err.find("outside the run's"), std::string::npos) << band.err;
}

std::string write_study(const std::string& name, const std::string& metrics) {
  const std::string path = temp_path(name);
  std::ofstream(path) << "[case]\ndt = 0.001\nprint_interval = 5.0\nrpm_final = 200.0\naxial_warp = 0.005\n"
                         "[grid]\nkrr = [8.0, 15.6, 40.0]\n[metrics]\n"
                      << metrics;
  return path;
}

TEST(StationMetricsCommand, SweepWritesStationColumnsJudgesRequirementsAndResumes) {
  const std::string study = write_study("stations.toml", "columns = [\"gap.radial.*.pp\", \"current.supply.peak\"]\n"
                                                         "require = [\"gap.radial.*.pp<=0.012\"]\n");
  const std::string out = temp_path("stations.csv");
  const auto r = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --quiet --no-plot");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = read_csv_lenient(out);
  ASSERT_EQ(t.rows.size(), 3u);
  // Each row's station metric equals the case's own simulate run, and the verdict follows it.
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string csv = temp_path("stations_case.csv");
    char krr[32];
    std::snprintf(krr, sizeof krr, "%.17g", t.rows[i][t.column("krr")]);
    ASSERT_EQ(run_amcd(std::string("simulate --dt 0.001 --print-interval 5 --rpm-final 200 --axial-warp 0.005 "
                                   "--report none --krr ") + krr + " --csv " + csv).status, 0);
    const auto run = testing::read_csv(csv);
    double worst = 0.0;
    for (std::size_t k = 1; k < run.rows.size(); ++k)
      for (const char* st : {"A", "B", "C"})
        worst = std::max(worst, run.rows[k][run.column(std::string("gap.radial.") + st + ".pp")]);
    EXPECT_EQ(t.rows[i][t.column("gap.radial.*.pp")], worst) << "case " << i;
    EXPECT_EQ(t.rows[i][t.column("requirements_met")], worst <= 0.012 ? 1.0 : 0.0) << "case " << i;
  }
  EXPECT_EQ(t.rows[0][t.column("requirements_met")], 0.0);  // the softest radial damping fails it
  const json summary = json::parse(slurp(out + ".summary.json"));
  EXPECT_TRUE(summary["best"].contains("gap.radial.*.pp"));
  // --resume keeps every row (the station cells read back), recomputing none.
  const std::string before = slurp(out);
  const auto again = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --no-plot --resume");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(out), before);
  EXPECT_EQ(again.err.find("line"), std::string::npos) << again.err;  // no kept row refused
}

TEST(StationMetricsCommand, SweepStopsACaseThatExceedsARequirementWhenAsked) {
  // Without stop_early every case runs to its end; with it, each case that fails the
  // requirement stops once it is exceeded: status exceeded, its value so far above the limit
  // and at most the full run's.
  const std::string full = write_study("full.toml", "require = [\"gap.radial.*.pp<=0.012\"]\n");
  const std::string out_full = temp_path("full.csv"), out = temp_path("stop.csv");
  ASSERT_EQ(run_amcd("sweep --study " + full + " --out " + out_full + " --threads 1 --quiet --no-plot").status, 0);
  EXPECT_EQ(slurp(out_full).find("exceeded"), std::string::npos);
  const std::string study = write_study("stop.toml", "require = [\"gap.radial.*.pp<=0.012\"]\nstop_early = true\n");
  const auto stopped = run_amcd("sweep --study " + study + " --out " + out + " --threads 1 --quiet");
  ASSERT_EQ(stopped.status, 0) << stopped.err;
  const auto a = read_csv_lenient(out_full), b = read_csv_lenient(out);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  int failed = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const double whole = a.rows[i][a.column("gap.radial.*.pp")], part = b.rows[i][b.column("gap.radial.*.pp")];
    EXPECT_EQ(b.rows[i][b.column("requirements_met")], a.rows[i][a.column("requirements_met")]) << "case " << i;
    if (a.rows[i][a.column("requirements_met")] == 1.0) {
      EXPECT_EQ(part, whole) << "case " << i;  // ran to its end as before
      continue;
    }
    ++failed;
    EXPECT_GT(part, 0.012) << "case " << i;
    EXPECT_LE(part, whole) << "case " << i;
  }
  EXPECT_GE(failed, 1);
  const json summary = json::parse(slurp(out + ".summary.json"));
  EXPECT_EQ(summary["status_counts"]["exceeded"].get<int>(), failed);
  std::istringstream lines(slurp(out));
  int exceeded = 0;
  for (std::string line; std::getline(lines, line);) exceeded += line.find(",0,exceeded,") != std::string::npos;
  EXPECT_EQ(exceeded, failed);
  // Bad [metrics] entries name the file, line and key.
  const std::string bad = write_study("bad.toml", "columns = [\"gap.radial.Q.pp\"]\n");
  const auto r = run_amcd("sweep --study " + bad + " --out " + out + " --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("[metrics] columns"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.toml:9:"), std::string::npos) << r.err;  // its line
}

TEST(StationMetricsCommand, SimulateJsonAndReportGiveEveryStationOverTheRun) {
  const std::string js = temp_path("sim.json"), csv = temp_path("sim.csv");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 5 --rpm-final 200 --axial-warp 0.005 --report table "
                          "--json " + js + " --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_EQ(j["status"], "completed");
  const auto t = testing::read_csv(csv);
  EXPECT_EQ(j["intervals"].get<std::size_t>(), t.rows.size());
  auto largest = [&](const std::string& column) {
    double v = -1e300;
    for (std::size_t i = 1; i < t.rows.size(); ++i) v = std::max(v, t.rows[i][t.column(column)]);
    return v;
  };
  for (const char* name : {"gap.radial.C.pp", "gap.axial.B.rms", "current.radial.A.peak", "current.supply.peak"})
    EXPECT_EQ(j["metrics"][name].get<double>(), largest(name)) << name;
  EXPECT_EQ(j["metrics"]["gppp"].get<double>(), largest("GPPP"));
  EXPECT_EQ(j["metrics"]["gap.radial.*.pp"].get<double>(),
            std::max({largest("gap.radial.A.pp"), largest("gap.radial.B.pp"), largest("gap.radial.C.pp")}));
  EXPECT_EQ(j["metrics"].size(), 5u + 44u + 7u);  // the listing's, every station's, the worst-of-stations forms
  EXPECT_NE(r.out.find("radial gap pp, in"), std::string::npos) << r.out;
  char cell[40];
  std::snprintf(cell, sizeof cell, "%.4E", largest("gap.radial.C.pp"));
  EXPECT_NE(r.out.find(cell), std::string::npos) << r.out;
}

// The figures docs/guide/simulate.md and tune.md state, from their commands.
TEST(StationMetricsCommand, TheGuidesRadialFiguresReproduce) {
  const std::string js = temp_path("g2.json"), csv = temp_path("g2.csv");
  ASSERT_EQ(run_amcd("simulate --report none --csv " + csv + " --json " + js).status, 0);  // g2
  const auto t = testing::read_csv(csv);
  auto peak = [&](const std::string& column) {
    std::size_t at = 1;
    for (std::size_t i = 1; i < t.rows.size(); ++i)
      if (t.rows[i][t.column(column)] > t.rows[at][t.column(column)]) at = i;
    return std::make_pair(t.rows[at][t.column(column)], t.rows[at][t.column("RPM")]);
  };
  EXPECT_NEAR(peak("gap.radial.C.pp").first, 0.0139, 0.00005);
  EXPECT_NEAR(peak("gap.radial.C.pp").second, 178, 0.5);
  for (const char* st : {"A", "B"}) {
    EXPECT_NEAR(peak(std::string("gap.radial.") + st + ".pp").first, 0.0100, 0.00005) << st;
    EXPECT_NEAR(peak(std::string("gap.radial.") + st + ".pp").second, 168, 0.5) << st;
  }
  EXPECT_NEAR(peak("current.supply.peak").first, 17.88, 0.005);
  EXPECT_NEAR(peak("current.supply.peak").second, 168, 0.5);
  const double listing = peak("gap.radial.C.pp").first;
  // The radial tuning with the supply requirement, and without it.
  const std::string tuned = temp_path("radial.json");
  const std::string command = "tune --rpm-final 700 --tune kra,krr --objective gap.radial.*.pp --bounds krr=3:150 "
                              "--max-evaluations 60 --threads 2 --quiet --json " + tuned;
  ASSERT_EQ(run_amcd(command + " --require 'current.supply.peak<=18.5'").status, 0);
  json j = json::parse(slurp(tuned));
  EXPECT_NEAR(j["tuned"]["kra"].get<double>(), 2871, 0.5);
  EXPECT_NEAR(j["tuned"]["krr"].get<double>(), 26.39, 0.005);
  EXPECT_NEAR(j["metrics"]["tuned"]["gap.radial.*.pp"].get<double>(), 0.00730, 0.000005);
  EXPECT_NEAR(j["metrics"]["tuned"]["gap.radial.*.pp"].get<double>() / listing, 0.52, 0.005);
  EXPECT_NEAR(j["linear"]["tuned"]["worst_sensitivity_peak"].get<double>(), 2.83, 0.005);
  EXPECT_NEAR(j["metrics"]["tuned"]["current.supply.peak"].get<double>(), 18.37, 0.005);
  ASSERT_EQ(run_amcd(command).status, 0);
  j = json::parse(slurp(tuned));
  EXPECT_NEAR(j["tuned"]["krr"].get<double>(), 123.9, 0.05);
  EXPECT_NEAR(j["metrics"]["tuned"]["gap.radial.*.pp"].get<double>(), 0.00611, 0.000005);
  EXPECT_NEAR(j["metrics"]["tuned"]["gap.radial.*.pp"].get<double>() / listing, 0.44, 0.005);
  EXPECT_NEAR(j["metrics"]["tuned"]["cru"].get<double>(), 27.95, 0.005);
}

}  // namespace
}  // namespace amcd
