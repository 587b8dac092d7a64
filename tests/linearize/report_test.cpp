// The linearization and Campbell reports the doors share: options that validate themselves
// with messages naming fields, and JSON documents that the command line writes unchanged.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "amcd/linearize/report.hpp"
#include "test_support.hpp"

namespace amcd::linearize {
namespace {

using nlohmann::json;

TEST(AnalysisOptions, InvalidFieldsAreNamedWithTheirRange) {
  std::string why;
  AnalysisOptions o;
  o.rpm = 500.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.rpm = NAN;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("rpm", 0), 0u) << why;
  o.rpm = 500.0;
  o.points = 5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("points 5"), std::string::npos) << why;
  EXPECT_NE(why.find("10..100000"), std::string::npos) << why;
  o.points = 100;
  o.zones.bc = 2.0;  // below ab = 3
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("iso_ab"), std::string::npos) << why;
  EXPECT_EQ(why.find("--"), std::string::npos) << "library messages name fields, not flags: " << why;
  EXPECT_THROW(analyse(SimulationCase{}, o), std::invalid_argument);
}

TEST(CampbellOptions, InvalidFieldsAreNamed) {
  std::string why;
  CampbellOptions o;
  EXPECT_TRUE(IsValid(o, &why)) << why;
  o.rpm_step = 0.0;
  EXPECT_FALSE(IsValid(o, &why));
  EXPECT_EQ(why.rfind("rpm_step", 0), 0u) << why;
  o.rpm_step = 5.0;
  o.rpm_max = -1.0;
  EXPECT_FALSE(IsValid(o, &why));
  EXPECT_NE(why.find("rpm_max"), std::string::npos) << why;
  o.rpm_max = 100.0;
  o.threads = -1;
  EXPECT_FALSE(IsValid(o, &why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
  EXPECT_THROW(campbell(SimulationCase{}, o), std::invalid_argument);
}

TEST(LinearizationReport, JsonCarriesTheReportsNumbers) {
  SimulationCase c;
  AnalysisOptions o;
  o.rpm = 500.0;
  o.points = 200;
  const LinearizationReport r = analyse(c, o);
  const json j = to_json(r);
  EXPECT_EQ(j["rpm"].get<double>(), 500.0);
  // Matrices: the model's entries, row by row.
  ASSERT_EQ(j["continuous"]["A"].size(), 12u);
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 12; ++k) EXPECT_EQ(j["continuous"]["A"][i][k].get<double>(), r.models.A(i, k) + 0.0);
  ASSERT_EQ(j["eigenvalues"]["sampled"].size(), r.modes[1].modes.size());
  for (std::size_t i = 0; i < r.modes[1].modes.size(); ++i) {
    EXPECT_EQ(j["eigenvalues"]["sampled"][i]["s"][0].get<double>(), r.modes[1].modes[i].s.real());
    EXPECT_EQ(j["eigenvalues"]["sampled"][i]["abs_z"].get<double>(), std::abs(r.modes[1].modes[i].z));
  }
  EXPECT_EQ(j["stable"]["sampled"].get<bool>(), !r.modes[1].unstable);
  EXPECT_EQ(j["integration_artifact"].get<bool>(), r.integration_artifact());
  ASSERT_EQ(j["sensitivity"]["sampled"].size(), 6u);
  EXPECT_EQ(j["sensitivity"]["sampled"][0]["peak_sensitivity"].get<double>(), r.loops_sampled[0].peak);
  EXPECT_DOUBLE_EQ(j["transmissibility"]["gppp_predicted_in"].get<double>(),
                   r.transmissibility.gppp_sampled * kInchesPerFoot);
}

TEST(LinearizationReport, TheCommandLineWritesTheLibrarysDocument) {
  SimulationCase c;
  AnalysisOptions o;
  o.rpm = 640.0;
  o.points = 150;
  const json library = to_json(analyse(c, o));
  const std::string path = testing::temp_path("report.json");
  const auto run = testing::run_amcd("linearize --rpm 640 --points 150 --json " + path);
  ASSERT_EQ(run.status, 0) << run.err;
  const json cli = json::parse(testing::slurp(path));
  EXPECT_EQ(cli, library);  // every key and every number
}

TEST(CampbellResult, JsonHasTheSweepsSettingsAndBoundaries) {
  SimulationCase c;
  c.run.time_step = 0.002;
  CampbellOptions o;
  o.rpm_min = 990.0;
  o.rpm_max = 1040.0;
  o.rpm_step = 10.0;
  o.threads = 1;
  const CampbellResult r = campbell(c, o);
  const json j = to_json(r);
  EXPECT_EQ(j["points"].get<std::size_t>(), r.rpms.size());
  EXPECT_EQ(j["dt_s"].get<double>(), 0.002);
  EXPECT_EQ(j["rpm_step"].get<double>(), 10.0);
  ASSERT_TRUE(r.first_unstable_rpm[2].has_value());
  EXPECT_EQ(j["first_unstable_rpm"]["simulation"].get<double>(), *r.first_unstable_rpm[2]);
  EXPECT_TRUE(j["first_unstable_rpm"]["continuous"].is_null());
  EXPECT_EQ(j["integration_artifact"].get<bool>(), r.integration_artifact());
  EXPECT_GE(r.seconds, 0.0);
}

}  // namespace
}  // namespace amcd::linearize
