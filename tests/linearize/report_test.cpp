// The linearization and Campbell reports the doors share: options that validate themselves
// with messages naming fields, and JSON documents that the command line writes unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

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

Eigen::MatrixXd matrix_of(const json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < rows[i].size(); ++k) m(i, k) = rows[i][k].get<double>();
  return m;
}

TEST(LinearizationReport, EveryModelIsCompleteWithNamesUnitsAndSampleTime) {
  SimulationCase c;
  c.run.time_step = 0.0005;
  c.run.integrator = Integrator::kRungeKutta4;
  c.run.substeps = 8;
  AnalysisOptions o;
  o.rpm = 500.0;
  o.points = 50;
  const json j = to_json(analyse(c, o));
  for (const char* name : {"continuous", "sampled", "simulation"}) {
    const json& m = j[name];
    const Eigen::MatrixXd A = matrix_of(m["A"]), B = matrix_of(m["B"]), C = matrix_of(m["C"]), D = matrix_of(m["D"]);
    const std::size_t n = m["state_names"].size();
    EXPECT_EQ(A.rows(), static_cast<long>(n)) << name;
    EXPECT_EQ(A.cols(), static_cast<long>(n)) << name;
    EXPECT_EQ(B.rows(), static_cast<long>(n)) << name;
    EXPECT_EQ(B.cols(), 6) << name;
    EXPECT_EQ(C.rows(), 6) << name;
    EXPECT_EQ(C.cols(), static_cast<long>(n)) << name;
    EXPECT_EQ(D.rows(), 6) << name;
    EXPECT_EQ(m["state_units"].size(), n) << name;
    EXPECT_EQ(m["input_names"], json({"IAA", "IAB", "IAC", "IRA", "IRB", "IRC"})) << name;
    EXPECT_EQ(m["input_units"], json(std::vector<std::string>(6, "A"))) << name;
    EXPECT_EQ(m["output_names"], json({"GAA", "GAB", "GAC", "GRA", "GRB", "GRC"})) << name;
    EXPECT_EQ(m["output_units"], json(std::vector<std::string>(6, "ft"))) << name;
    EXPECT_TRUE(m["sign_convention"].is_string()) << name;
    EXPECT_EQ(m["sample_time_s"].get<double>(), std::string(name) == "continuous" ? 0.0 : 0.0005) << name;
  }
  EXPECT_EQ(j["continuous"]["state_units"][0], "slug*ft^2/s");  // H1
  EXPECT_EQ(j["continuous"]["state_units"][6], "rad");          // TH1
  EXPECT_EQ(j["continuous"]["state_units"][9], "ft");           // X1
  // The sampled loop's input matrix is the held plant's, [Bd; 0]; the simulation's, from its own
  // step's Jacobian (RK4, 8 substeps), agrees with it to the integrator's accuracy.
  const Eigen::MatrixXd Bs = matrix_of(j["sampled"]["B"]), Bsim = matrix_of(j["simulation"]["B"]);
  const Eigen::MatrixXd Bd = matrix_of(j["sampled"]["Bd"]);
  EXPECT_EQ(Bs.topRows(12), Bd);
  EXPECT_EQ(Bs.bottomRows(6).norm(), 0.0);
  ASSERT_EQ(Bsim.rows(), Bs.rows());
  EXPECT_LT((Bsim - Bs).norm(), 1e-6 * Bs.norm());
  EXPECT_GT(Bs.norm(), 0.0);
  // The sampled closed loop is A = Phi.
  EXPECT_EQ(j["sampled"]["A"], j["sampled"]["Phi"]);
}

TEST(LinearizationReport, TheNeutralStatesCanBeLeftOut) {
  SimulationCase c;
  AnalysisOptions o;
  o.rpm = 500.0;
  o.points = 50;
  const LinearizationReport full = analyse(c, o);
  o.keep_neutral_states = false;
  const LinearizationReport reduced = analyse(c, o);
  const json jf = to_json(full), jr = to_json(reduced);
  EXPECT_TRUE(jf["matrices_include_neutral_states"].get<bool>());
  EXPECT_FALSE(jr["matrices_include_neutral_states"].get<bool>());
  const std::map<std::string, std::size_t> sizes{{"continuous", 10}, {"sampled", 16}, {"simulation", 26}};
  for (const auto& [name, n] : sizes) {
    const json& names = jr[name]["state_names"];
    EXPECT_EQ(names.size(), n) << name;
    EXPECT_EQ(jr[name]["A"].size(), n) << name;
    for (const auto& s : names) EXPECT_TRUE(s != "H3" && s != "TH3" && s != "H3DT_prev" && s != "TH3DT_prev") << s;
  }
  // The reduced continuous A is the full one without rows and columns H3 (2), TH3 (8).
  const Eigen::MatrixXd Af = matrix_of(jf["continuous"]["A"]), Ar = matrix_of(jr["continuous"]["A"]);
  const std::vector<int> kept{0, 1, 3, 4, 5, 6, 7, 9, 10, 11};
  EXPECT_EQ(Eigen::MatrixXd(Af(kept, kept)), Ar);
  // Its eigenvalues are the open-loop modes the report lists.
  const Eigen::VectorXcd e = Ar.eigenvalues();
  for (const Mode& m : reduced.open_loop.modes) {
    double nearest = INFINITY;
    for (int i = 0; i < e.size(); ++i) nearest = std::min(nearest, std::abs(e[i] - m.s));
    EXPECT_LT(nearest, 1e-9 * std::max(1.0, std::abs(m.s))) << m.label;
  }
  EXPECT_EQ(jf["eigenvalues"], jr["eigenvalues"]);  // the modes do not depend on it
}

TEST(LinearizationReport, MarginsAndLoopModelsAreInTheJson) {
  SimulationCase c;
  AnalysisOptions o;
  o.rpm = 500.0;
  o.points = 100;
  const LinearizationReport r = analyse(c, o);
  const json j = to_json(r);
  for (std::size_t k = 0; k < 6; ++k) {
    const json& l = j["sensitivity"]["continuous"][k];
    const LoopResponse& lr = r.loops_continuous[k];
    EXPECT_EQ(l["loop"], loop_names()[k]);
    EXPECT_EQ(l["gain_margin_db"].is_null(), !lr.margins.gain_margin_db);
    if (lr.margins.gain_margin_db) {
      EXPECT_EQ(l["gain_margin_db"].get<double>(), *lr.margins.gain_margin_db);
      EXPECT_EQ(l["phase_crossover_hz"].get<double>(), *lr.margins.phase_crossover_hz);
    }
    EXPECT_EQ(l["stability_margin"].get<double>(), 1.0 / lr.peak);
    std::string key = loop_names()[k];
    key[key.find(' ')] = '_';
    const LoopModel model = loop_model(r.models, ModelKind::kSampled, static_cast<int>(k));
    EXPECT_EQ(matrix_of(j["loop_models"]["sampled"][key]["A"]), model.A) << key;
    EXPECT_EQ(j["loop_models"]["sampled"][key]["sample_time_s"].get<double>(), r.models.dt);
  }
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
