// `amcd tune` end to end: the JSON contract, the history CSV, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "amcd/apps/plot.hpp"
#include "amcd/apps/tune_command.hpp"
#include "amcd/optimize/tune_report.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

const char* kShortCase = "--dt 0.001 --print-interval 1 --rpm-final 10 ";

TEST(TuneCommand, JsonHasTunedBaselineAndMetricsWithEveryKey) {
  const std::string js = temp_path("tune.json"), csv = temp_path("tune.csv"), iv = temp_path("iv.csv");
  const auto r = run_amcd(std::string("tune ") + kShortCase +
                          "--tune kar,set-point-b --objective gprms --max-evaluations 8 --seed 3 --json " + js +
                          " --csv " + csv + " --intervals " + iv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  for (const char* side : {"tuned", "baseline"})
    for (const char* key : {"kaa", "kar", "kra", "krr", "set_point_a", "set_point_b", "set_point_c"})
      EXPECT_TRUE(j[side][key].is_number()) << side << " " << key;
  EXPECT_EQ(j["baseline"]["kar"].get<double>(), 20.2);
  EXPECT_EQ(j["baseline"]["set_point_b"].get<double>(), 0.025);  // inches
  EXPECT_EQ(j["tuned"]["kaa"].get<double>(), 5965.0);             // not tuned: unchanged
  for (const char* side : {"baseline", "tuned"})
    for (const char* key : {"gprms", "gppp", "saturation_pct", "crbar", "cru", "touchdown"})
      EXPECT_TRUE(j["metrics"][side].contains(key)) << side << " " << key;
  EXPECT_LE(j["metrics"]["tuned"]["gprms"].get<double>(), j["metrics"]["baseline"]["gprms"].get<double>());
  EXPECT_LE(j["evaluations"].get<int>(), 8);
  // The history: a header and one line per evaluation (text columns stage and reason).
  const std::string text = slurp(csv);
  int lines = 0;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++lines;
  EXPECT_EQ(lines - 1, j["evaluations"].get<int>());
  EXPECT_NE(text.find("evaluation,thread,stage,kaa,kar,kra,krr,set_point_a,set_point_b,set_point_c,feasible,objective"),
            std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const auto intervals = testing::read_csv(iv);
  EXPECT_EQ(intervals.rows.size(), testing::read_csv(testing::data_path("g1_short_spinup.csv")).rows.size());  // g1 conditions
  EXPECT_NE(r.err.find("evaluations"), std::string::npos);  // progress on stderr
  // The request the report answers: every field, the options given and the defaults.
  EXPECT_EQ(j["request"]["tune"], json::array({"kar", "set-point-b"}));
  EXPECT_EQ(j["request"]["seed"], 3);
  EXPECT_EQ(j["request"]["max_evaluations"], 8);
  EXPECT_EQ(j["request"]["early_stop"], true);
  EXPECT_EQ(j["request"]["iso_ab"], 3.0);
  for (const auto& p : {js, csv, iv}) std::remove(p.c_str());
}

TEST(TuneCommand, EveryTuneRequestFieldIsAnOptionThatReachesTheRequest) {
  const auto help = run_amcd("tune --help");
  ASSERT_EQ(help.status, 0);
  optimize::TuneRequest q;
  visit_fields(q, [&](const optimize::RequestField& f, auto&) {
    EXPECT_NE(help.out.find(optimize::option_of(f) + " "), std::string::npos) << f.keyword;
  });
  const std::string js = temp_path("request.json");
  const auto r = run_amcd(std::string("tune ") + kShortCase +
                          "--tune 'kaa, kar' --max-evaluations 3 --threads 1 --no-early-stop --iso-bc 4.5 --z-margin 0.001 "
                          "--quiet --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_EQ(j["request"]["tune"], json::array({"kaa", "kar"}));
  EXPECT_EQ(j["request"]["early_stop"], false);
  EXPECT_EQ(j["early_stop"]["enabled"], false);
  EXPECT_EQ(j["request"]["iso_bc"], 4.5);
  EXPECT_EQ(j["request"]["z_margin"], 0.001);
  EXPECT_EQ(j["request"]["threads"], 1);
  std::remove(js.c_str());
}

TEST(TuneCommand, SameSeedSameAnswer) {
  const std::string a = temp_path("a.json"), b = temp_path("b.json");
  const std::string args = std::string("tune ") + kShortCase + "--tune kaa,kar --algorithm crs2+sbplx --max-evaluations 10 --threads 2 --seed 5 --json ";
  ASSERT_EQ(run_amcd(args + a).status, 0);
  ASSERT_EQ(run_amcd(args + b).status, 0);
  EXPECT_EQ(json::parse(slurp(a))["tuned"], json::parse(slurp(b))["tuned"]);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(TuneCommand, BadInputIsRefusedWithExitTwo) {
  for (const std::string args : {"tune", "tune --tune kab", "tune --tune kaa --objective speed",
                                 "tune --tune kaa --bounds kaa=5:1", "tune --tune kaa --algorithm magic",
                                 "tune --tune kaa,kar --objective placement", "tune --tune kaa --max-evaluations 0",
                                 "tune --tune kaa --iso-zone Q", "tune --tune set-point --objective placement --target-damping 0.5 --target-frequency 20",
                                 "tune --tune kaa --json /nonexistent/dir/t.json", "tune --tune kaa --z-margin 2",
                                 "tune --tune kaa --target-damping 0.5",
                                 "tune --tune kaa,kar --objective placement --target-damping 0.5 --target-frequency 20 "
                                 "--max-evaluations 50"}) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  // The batched search's options name themselves and their values.
  const auto lanes = run_amcd("tune --tune kaa --batch 3");
  EXPECT_EQ(lanes.status, 2);
  EXPECT_NE(lanes.err.find("--batch"), std::string::npos) << lanes.err;
  EXPECT_NE(lanes.err.find("1, 2, 4, 8 or 16"), std::string::npos) << lanes.err;
  const auto trig = run_amcd("tune --tune kaa --search-trig fast");
  EXPECT_EQ(trig.status, 2);
  EXPECT_NE(trig.err.find("--search-trig"), std::string::npos) << trig.err;
}

// A variable that ends on a bound of its search box is named in the JSON (on_bound, and in its
// tuned_variables entry) and in the report; checked here against the box computed from the
// JSON's own bounds (gains on a log scale: within 0.1% of the box's log width).
TEST(TuneCommand, AVariableEndingOnItsBoundIsReported) {
  const std::string js = temp_path("bound.json");
  // KAR's box starts at the listing's 20.2 A*s/ft, and on this short run (0 to 10 rpm) the GPRMS
  // grows with KAR: the best candidate is on the lower bound.
  const auto r = run_amcd(std::string("tune ") + kShortCase +
                          "--tune kar --bounds kar=20.2:40 --max-evaluations 12 --seed 2 --quiet --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet: no progress
  const json j = json::parse(slurp(js));
  ASSERT_TRUE(j["on_bound"].is_array());
  int on_bound = 0;
  for (const json& v : j["tuned_variables"]) {
    const std::string name = v["name"];
    const double value = j["tuned"][name], lower = v["lower"], upper = v["upper"];
    const double unit = (std::log(value) - std::log(lower)) / (std::log(upper) - std::log(lower));  // gains: log scale
    const char* expected = unit <= 1e-3 ? "lower" : unit >= 1 - 1e-3 ? "upper" : nullptr;
    if (!expected) {
      EXPECT_TRUE(v["on_bound"].is_null()) << name << " " << value;
      continue;
    }
    ++on_bound;
    EXPECT_EQ(v["on_bound"], expected) << name;
    bool listed = false;
    for (const json& b : j["on_bound"])
      if (b["name"] == name) {
        listed = true;
        EXPECT_EQ(b["bound"], expected);
        EXPECT_EQ(b["value"].get<double>(), value);
        EXPECT_EQ(b["limit"].get<double>(), std::string(expected) == "lower" ? lower : upper);
      }
    EXPECT_TRUE(listed) << name;
    EXPECT_NE(r.out.find(name + " ended on its " + expected + " bound"), std::string::npos) << r.out;
  }
  EXPECT_EQ(static_cast<int>(j["on_bound"].size()), on_bound);
  EXPECT_EQ(on_bound, 1) << j.dump(2);  // the case above is built to end on KAR's lower bound
  std::remove(js.c_str());
}

TEST(TuneCommand, TuneNamesAreTheCaseFileKeysInEitherSpelling) {
  const std::string a = temp_path("keys_a.json"), b = temp_path("keys_b.json");
  const std::string args = std::string("tune ") + kShortCase + "--max-evaluations 4 --seed 4 --quiet --json ";
  ASSERT_EQ(run_amcd(args + a + " --tune set_point_a --bounds set_point_a=0.02:0.03").status, 0);
  ASSERT_EQ(run_amcd(args + b + " --tune set-point-a --bounds set-point-a=0.02:0.03").status, 0);
  EXPECT_EQ(json::parse(slurp(a))["tuned"], json::parse(slurp(b))["tuned"]);
  EXPECT_EQ(json::parse(slurp(a))["tuned_variables"][0]["name"], "set_point_a");
  std::remove(a.c_str());
  std::remove(b.c_str());
}

// tune --plot: baseline and tuned in both panels' legends, gnuplot quiet on stderr.
TEST(TuneCommand, PlotLegendNamesBaselineAndTuned) {
  const std::string iv = temp_path("plot_iv.csv"), png = temp_path("plot_tune.png");
  const auto r = run_amcd(std::string("tune ") + kShortCase + "--tune kaa --max-evaluations 4 --quiet --intervals " + iv +
                          " --plot " + png);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(apps::gnuplot_legend(apps::tune_plot_script(iv, png, "direct-l+bobyqa")),
            (std::vector<std::string>{"baseline", "tuned", "baseline", "tuned"}));
  std::remove(iv.c_str());
  std::remove(png.c_str());
}

TEST(TuneCommand, EarlyStopIsReportedAndCanBeTurnedOff) {
  const std::string on = temp_path("early_on.json"), off = temp_path("early_off.json");
  const std::string args = std::string("tune ") + kShortCase +
                           "--tune kaa,kar --objective gprms --max-evaluations 24 --threads 1 --seed 2 --json ";
  const auto with_stop = run_amcd(args + on);
  ASSERT_EQ(with_stop.status, 0) << with_stop.err;
  const auto without = run_amcd(args + off + " --no-early-stop");
  ASSERT_EQ(without.status, 0) << without.err;
  const json a = json::parse(slurp(on)), b = json::parse(slurp(off));
  EXPECT_TRUE(a["early_stop"]["enabled"].get<bool>());
  EXPECT_FALSE(b["early_stop"]["enabled"].get<bool>());
  EXPECT_EQ(b["early_stop"]["runs_stopped"].get<int>(), 0);
  EXPECT_EQ(b["early_stop"]["samples_saved"].get<long>(), 0);
  const int stopped = a["early_stop"]["runs_stopped"].get<int>();
  const long saved = a["early_stop"]["samples_saved"].get<long>();
  EXPECT_GE(stopped, 0);
  EXPECT_LE(stopped, a["nonlinear_runs"].get<int>());
  EXPECT_EQ(stopped == 0, saved == 0);  // a stopped run saves samples, and only stopped runs do
  EXPECT_EQ(with_stop.out.find("early stop:") != std::string::npos, stopped > 0);
  EXPECT_EQ(without.out.find("early stop:"), std::string::npos);
  // The answer is a full re-simulation either way: never a beaten (stopped) candidate.
  EXPECT_FALSE(a["metrics"]["tuned"]["touchdown"].get<bool>());
  for (const auto& p : {on, off}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
