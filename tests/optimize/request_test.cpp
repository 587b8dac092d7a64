// Tuning and fitting requests as the doors state them: validated into the engines' options,
// with messages that name the field and its range (never a command-line flag).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "amcd/optimize/fit_report.hpp"
#include "amcd/optimize/tune_report.hpp"

namespace amcd::optimize {
namespace {

std::string tune_error(const TuneRequest& q) {
  try {
    make_tune_options(SimulationCase{}, q);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string fit_error(const FitRequest& q) {
  try {
    make_fit_options(q);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TuneRequest, BecomesTheTunersOptions) {
  TuneRequest q;
  q.tune = {"kaa", "kar"};
  q.bounds = "kaa=3000:9000";
  q.max_evaluations = 37;
  q.seed = 9;
  q.iso_zone = "none";
  q.z_margin = 0.01;
  const TuneOptions t = make_tune_options(SimulationCase{}, q);
  ASSERT_EQ(t.variables.size(), 2u);
  EXPECT_EQ(t.variables[0].name, "kaa");
  EXPECT_EQ(t.variables[0].lower, 3000.0);
  EXPECT_EQ(t.variables[0].upper, 9000.0);
  EXPECT_EQ(t.minimizer.max_evaluations, 37);
  EXPECT_EQ(t.minimizer.seed, 9u);
  EXPECT_EQ(t.constraints.iso_zone, 0);
  EXPECT_EQ(t.constraints.z_margin, 0.01);
  EXPECT_FALSE(t.placement);
  EXPECT_EQ(t.objective.describe(), "gprms");
}

TEST(TuneRequest, BadFieldsAreNamed) {
  const struct {
    void (*change)(TuneRequest&);
    const char* field;
  } cases[] = {
      {[](TuneRequest& q) { q.tune = {"kxx"}; }, "tune"},
      {[](TuneRequest& q) { q.tune = {}; }, "tune"},
      {[](TuneRequest& q) { q.objective = "speed"; }, "objective"},
      {[](TuneRequest& q) { q.bounds = "kaa=9:3"; }, "bounds"},
      {[](TuneRequest& q) { q.algorithm = "annealing"; }, "algorithm"},
      {[](TuneRequest& q) { q.max_evaluations = 0; }, "max_evaluations"},
      {[](TuneRequest& q) { q.max_time = -1.0; }, "max_time"},
      {[](TuneRequest& q) { q.threads = 5000; }, "threads"},
      {[](TuneRequest& q) { q.global_fraction = 1.0; }, "global_fraction"},
      {[](TuneRequest& q) { q.z_margin = 1.0; }, "z_margin"},
      {[](TuneRequest& q) { q.iso_zone.assign(1, 'E'); }, "iso_zone"},
      {[](TuneRequest& q) { q.linear_points = 0; }, "linear_points"},
      {[](TuneRequest& q) { q.objective = "placement"; }, "target_damping"},
      {[](TuneRequest& q) { q.zones.ab = 0.5; }, "iso_ab"},
  };
  for (const auto& c : cases) {
    TuneRequest q;
    q.tune = {"kaa"};
    c.change(q);
    const std::string why = tune_error(q);
    EXPECT_NE(why.find(c.field), std::string::npos) << c.field << ": " << why;
    EXPECT_EQ(why.find("--"), std::string::npos) << why;
  }
}

TEST(FitRequest, BecomesTheFitsOptions) {
  FitRequest q;
  q.fit = {"axial", "radial", "offsets"};
  q.harmonics = {3, 4};
  q.noise = 1e-4;
  q.max_iterations = 12;
  const WarpFitOptions w = make_fit_options(q);
  EXPECT_TRUE(w.fit_axial);
  EXPECT_TRUE(w.fit_radial);
  EXPECT_TRUE(w.fit_offsets);
  EXPECT_FALSE(w.fit_phase);
  EXPECT_EQ(w.harmonics, (std::vector<int>{3, 4}));
  ASSERT_TRUE(w.noise.has_value());
  EXPECT_EQ(*w.noise, 1e-4);
  EXPECT_FALSE(w.noise_current.has_value());
  EXPECT_EQ(w.max_iterations, 12);
}

TEST(FitRequest, BadFieldsAreNamed) {
  const struct {
    void (*change)(FitRequest&);
    const char* field;
  } cases[] = {
      {[](FitRequest& q) { q.fit = {"warp"}; }, "fit"},
      {[](FitRequest& q) { q.fit = {"phase"}; }, "fit phase"},
      {[](FitRequest& q) { q.fit = {}; }, "nothing to fit"},
      {[](FitRequest& q) { q.harmonics = {2}; }, "harmonics"},
      {[](FitRequest& q) { q.harmonics = {9}; }, "harmonics"},
      {[](FitRequest& q) { q.noise = -1.0; }, "noise"},
      {[](FitRequest& q) { q.noise_current = INFINITY; }, "noise_current"},
      {[](FitRequest& q) { q.threads = -2; }, "threads"},
      {[](FitRequest& q) { q.max_iterations = 0; }, "max_iterations"},
  };
  for (const auto& c : cases) {
    FitRequest q;
    c.change(q);
    const std::string why = fit_error(q);
    EXPECT_NE(why.find(c.field), std::string::npos) << c.field << ": " << why;
    EXPECT_EQ(why.find("--"), std::string::npos) << why;
  }
}

// The field lists: every field once, with help and a group, so every door lists it.
template <class Request>
void expect_complete_field_list(const std::vector<std::string>& expected) {
  std::vector<std::string> keywords;
  Request q;
  visit_fields(q, [&](const RequestField& f, auto&) {
    keywords.push_back(f.keyword);
    EXPECT_FALSE(f.help.empty()) << f.keyword;
    EXPECT_FALSE(f.group.empty()) << f.keyword;
    EXPECT_EQ(option_of(f).substr(0, 2), "--") << f.keyword;
  });
  EXPECT_EQ(keywords, expected);
}

TEST(RequestFields, ListEveryFieldOnce) {
  expect_complete_field_list<TuneRequest>({"tune", "objective", "bounds", "algorithm", "max_evaluations", "max_time",
                                           "seed", "threads", "global_fraction", "no_saturation", "allow_supply_limit",
                                           "require", "z_margin", "iso_zone", "iso_ab", "iso_bc", "iso_cd", "linear_points",
                                           "target_damping", "target_frequency", "batch", "search_trig", "early_stop"});
  expect_complete_field_list<FitRequest>({"fit", "fit_phase", "harmonics", "noise", "noise_current", "noise_relative",
                                          "rpm_initial_given", "threads", "max_iterations"});
}

TEST(RequestFields, VisitReachesTheFieldsThemselves) {
  // Writing through the visitor changes the request: the doors bind options to these fields.
  TuneRequest q;
  visit_fields(q, [](const RequestField& f, auto& value) {
    using Value = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<Value, int>)
      if (f.keyword == "max_evaluations") value = 41;
    if constexpr (std::is_same_v<Value, double>)
      if (f.keyword == "iso_bc") value = 3.5;
  });
  EXPECT_EQ(q.max_evaluations, 41);
  EXPECT_EQ(q.zones.bc, 3.5);
  EXPECT_EQ(option_of({"max_evaluations", "h", "g"}), "--max-evaluations");
  EXPECT_EQ(option_of({"early_stop", "h", "g", "--no-early-stop"}), "--no-early-stop");
}

TEST(RequestFields, JsonHasEveryFieldWithNanAsNull) {
  TuneRequest q;
  q.tune = {"kaa"};
  q.seed = 7;
  const nlohmann::json j = request_json(q);
  EXPECT_EQ(j.size(), 23u);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["tune"], nlohmann::json::array({"kaa"}));
  EXPECT_TRUE(j["target_damping"].is_null());
  EXPECT_EQ(j["iso_cd"], 5.0);
  FitRequest f;
  f.harmonics = {1, 3};
  EXPECT_EQ(request_json(f)["harmonics"], nlohmann::json::array({1, 3}));
}

TEST(RequestFields, ListTextSplitsTrimmedWithoutEmptyItems) {
  EXPECT_EQ(split_list("kaa, kar"), (std::vector<std::string>{"kaa", "kar"}));
  EXPECT_EQ(split_list("kaa,,kar,"), (std::vector<std::string>{"kaa", "kar"}));
  EXPECT_TRUE(split_list("").empty());
  EXPECT_TRUE(split_list(" , ").empty());
  EXPECT_EQ(split_list("axial"), (std::vector<std::string>{"axial"}));
}

}  // namespace
}  // namespace amcd::optimize
