#include "amcd/apps/case_options.hpp"
#include "amcd/files/case_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace amcd::apps {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = testing::temp_path(name);
  std::ofstream(path) << text;
  return path;
}

SimulationCase parse(const std::vector<std::string>& args) {
  CLI::App app;
  CaseOptions o;
  add_case_options(app, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
  return build_case(o);
}

TEST(CaseOptions, DefaultsAreTheListings) {
  const SimulationCase c = parse({});
  EXPECT_DOUBLE_EQ(c.controller.axial_position_gain, 5.965e3);
  EXPECT_DOUBLE_EQ(c.controller.radial_position_gain, 351.0 * 12.0);
  EXPECT_DOUBLE_EQ(c.plant.bearing.nominal_gap, 0.14 / 12.0);
  EXPECT_DOUBLE_EQ(c.plant.spin_torque, 1.1);
}

TEST(CaseOptions, LengthsAreInchesOnTheCommandLine) {
  const SimulationCase c = parse({"--axial-warp", "0.006", "--set-point", "0.03", "--set-point-b", "0.02"});
  EXPECT_DOUBLE_EQ(c.plant.warp.axial_amplitude, 0.006 / 12);
  EXPECT_DOUBLE_EQ(c.controller.set_point[0], 0.03 / 12);
  EXPECT_DOUBLE_EQ(c.controller.set_point[1], 0.02 / 12);
  EXPECT_DOUBLE_EQ(c.controller.set_point[2], 0.03 / 12);
}

TEST(CaseOptions, CommandLineOverridesTheCaseFile) {
  const std::string path = write_file("override.toml",
                                      "kaa = 7000\nkar = 30.5\nset_point_a = 0.02\nset_point = 0.03\n"
                                      "integrator = \"rk4\"\nsubsteps = 2\nfix_radial = true\nmass = 1.6\n");
  const SimulationCase c = parse({"--config", path, "--kaa", "6000"});
  EXPECT_DOUBLE_EQ(c.controller.axial_position_gain, 6000);  // command line wins
  EXPECT_DOUBLE_EQ(c.controller.axial_rate_gain, 30.5);      // from the file
  EXPECT_DOUBLE_EQ(c.controller.set_point[0], 0.02 / 12);    // specific after general, whatever the order
  EXPECT_DOUBLE_EQ(c.controller.set_point[1], 0.03 / 12);
  EXPECT_EQ(c.run.integrator, Integrator::kRungeKutta4);
  EXPECT_EQ(c.run.substeps, 2);
  EXPECT_EQ(c.plant.radial_resolution, RadialResolution::kConsistent);
  EXPECT_DOUBLE_EQ(c.plant.rim.mass, 1.6);
}

void expect_error(const std::string& text, const std::string& fragment) {
  const std::string path = write_file("bad.toml", text);
  try {
    parse({"--config", path});
    ADD_FAILURE() << "no error for: " << text;
  } catch (const amcd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(CaseOptions, TrigChoosesTheWarpsSinCosFromTheOptionOrTheFile) {
  EXPECT_EQ(parse({}).plant.warp.trigonometry, Trigonometry::kPolynomial);  // the default
  EXPECT_EQ(parse({"--trig", "library"}).plant.warp.trigonometry, Trigonometry::kLibrary);
  EXPECT_EQ(parse({"--trig", "polynomial"}).plant.warp.trigonometry, Trigonometry::kPolynomial);
  const std::string path = write_file("trig.toml", "trig = \"polynomial\"\n");
  EXPECT_EQ(parse({"--config", path}).plant.warp.trigonometry, Trigonometry::kPolynomial);
  EXPECT_EQ(parse({"--config", path, "--trig", "library"}).plant.warp.trigonometry, Trigonometry::kLibrary);
}

TEST(CaseOptions, CaseFileErrorsNameTheKeyAndLine) {
  expect_error("kaa = 6000\nbogus = 1\n", ":2: key 'bogus': unknown key");
  expect_error("dt = \"fast\"\n", ":1: key 'dt': must be a number");
  expect_error("\n\nkar = -3\n", ":3: key 'kar' = -3 is out of range");
  expect_error("dt = 0\n", ":1: key 'dt' = 0 is out of range");
  expect_error("integrator = \"euler\"\n", ":1: key 'integrator'");
  expect_error("fix_radial = 1\n", ":1: key 'fix_radial': must be a boolean");
  expect_error("\ntrig = \"fast\"\n", ":2: key 'trig' = 'fast' is not a trigonometry: must be library or polynomial");
  expect_error("trig = 1\n", ":1: key 'trig': must be a string");
  expect_error("kaa = nan\n", ":1: key 'kaa' = nan is out of range");
  expect_error("kaa = = 3\n", ":1: malformed TOML");
  expect_error("set_point = 0.2\n", "set-point-a");  // outside the 0.14 in gap
}

TEST(CaseOptions, UnreadableCaseFileIsReported) {
  try {
    parse({"--config", "/nonexistent/case.toml"});
    ADD_FAILURE();
  } catch (const amcd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/case.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace amcd::apps

namespace amcd::apps {
namespace {

TEST(CaseOptions, WarpHarmonicsFromACaseFileKeepEveryDigit) {
  const std::string path = testing::temp_path("harmonics.toml");
  std::ofstream(path) << "warp_harmonics = [[3, 0.0012345678901, 12.345678901]]\n";
  SimulationCase c;
  files::apply_case_file(path, c);
  ASSERT_EQ(c.plant.warp.harmonic_count, 1);
  EXPECT_EQ(c.plant.warp.harmonics[0].order, 3);
  EXPECT_EQ(c.plant.warp.harmonics[0].amplitude, 0.0012345678901 / kInchesPerFoot);
  EXPECT_EQ(c.plant.warp.harmonics[0].phase, 12.345678901 * (3.14159265358979323846 / 180.0));
}

// The README's rule: every case option's case-file key is its long name with underscores
// (--warp-harmonic -> warp_harmonic; warp_harmonics is accepted too).
TEST(CaseOptions, EveryCaseOptionHasTheCaseFileKeyItsNameGives) {
  CLI::App app;
  CaseOptions o;
  add_case_options(app, o);
  const SimulationCase defaults;
  int checked = 0;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_group() != "Case" || option->get_name() == "--config") continue;
    std::string key = option->get_name().substr(2);
    for (char& ch : key)
      if (ch == '-') ch = '_';
    std::ostringstream line;
    line.precision(17);
    if (key == "integrator") line << key << " = \"rk4\"";
    else if (key == "fix_radial") line << key << " = true";
    else if (key == "substeps") line << key << " = 2";
    else if (key == "trig") line << key << " = \"polynomial\"";
    else if (key == "warp_harmonic") line << key << " = [[3, 0.001, 10]]";
    else line << key << " = " << get_case_parameter(defaults, key);  // a numeric parameter: its default
    const std::string path = write_file("rule.toml", line.str() + "\n");
    SimulationCase c;
    EXPECT_NO_THROW(files::apply_case_file(path, c)) << line.str();
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(case_parameters().size()) + 5);  // the table, integrator, trig, substeps, fix_radial, harmonics
  SimulationCase c;
  files::apply_case_file(write_file("singular.toml", "warp_harmonic = [[3, 0.001, 10]]\n"), c);
  EXPECT_EQ(c.plant.warp.harmonic_count, 1);
  EXPECT_EQ(c.plant.warp.harmonics[0].order, 3);
}

// A study file's [case] table is a case file: `simulate --config study.toml` runs its base case.
TEST(CaseOptions, AStudyFileIsACaseFileThroughItsCaseTable) {
  const std::string study = write_file("study_as_case.toml",
                                       "out = \"x.csv\"\n[case]\nkaa = 7100\nrpm_final = 250\nintegrator = \"rk4\"\n"
                                       "[grid]\nkar = [10, 20]\n[metrics]\nlinear = true\n");
  const SimulationCase c = parse({"--config", study});
  EXPECT_DOUBLE_EQ(c.controller.axial_position_gain, 7100);
  EXPECT_DOUBLE_EQ(c.run.rpm_final, 250);
  EXPECT_EQ(c.run.integrator, Integrator::kRungeKutta4);
  EXPECT_DOUBLE_EQ(c.controller.axial_rate_gain, SimulationCase{}.controller.axial_rate_gain);  // [grid] is sweep's
  // Case keys beside a [case] table are a mistake, named with the line.
  expect_error("kaa = 6000\n[case]\nkar = 30\n", ":1: key 'kaa': a file with a [case] table is a study file");
}

TEST(CaseOptions, LibraryFieldNamesBecomeFlags) {
  EXPECT_EQ(with_flags("rpm_step 0 is out of range", {"rpm_step"}), "--rpm-step 0 is out of range");
  EXPECT_EQ(with_flags("rpm_max 1 is below rpm_min 2", {"rpm_min", "rpm_max"}), "--rpm-max 1 is below --rpm-min 2");
  // Whole words only: a longer name or a word that contains the field stays as it is.
  EXPECT_EQ(with_flags("rpm_step_x and tuned", {"rpm_step", "tune"}), "rpm_step_x and tuned");
  EXPECT_EQ(with_flags("tune: 'kxx' is not a design variable", {"tune"}), "--tune: 'kxx' is not a design variable");
  // Only the first occurrence names the option; later ones are prose.
  EXPECT_EQ(with_flags("fit: nothing to fit", {"fit"}), "--fit: nothing to fit");
}

}  // namespace
}  // namespace amcd::apps
