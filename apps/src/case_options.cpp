#include "amcd/apps/case_options.hpp"

#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>

#include "amcd/files/case_file.hpp"
#include "amcd/files/controller_table.hpp"
#include "amcd/files/input_files.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::apps {

using files::apply_case_file;
using files::case_table_of;
using files::parse_toml_input;
using files::read_controller_table;

namespace {

std::string option_name(const char* key) {
  std::string s = std::string("--") + key;
  for (char& ch : s)
    if (ch == '_') ch = '-';
  return s;
}


}  // namespace

std::string with_flags(std::string message, const std::vector<std::string>& fields) {
  auto word = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; };
  for (const std::string& field : fields) {
    const std::string flag = option_name(field.c_str());
    for (std::size_t at = message.find(field); at != std::string::npos; at = message.find(field, at + 1)) {
      const std::size_t end = at + field.size();
      if ((at > 0 && word(message[at - 1])) || (end < message.size() && word(message[end]))) continue;
      message.replace(at, field.size(), flag);  // the first whole-word occurrence names the option
      break;
    }
  }
  return message;
}

bool model_case_option(const std::string& key) {
  for (const char* run_only : {"print_interval", "rpm_initial", "rpm_final", "duration", "touchdown_gap", "max_samples",
                               "set_point_step_a", "set_point_step_b", "set_point_step_c"})
    if (key == run_only) return false;
  return true;
}

void add_case_options(CLI::App& app, CaseOptions& o, CaseOptionSet set) {
  const SimulationCase defaults;
  const auto& table = case_parameters();
  o.values.assign(table.size(), 0.0);
  o.options.assign(table.size(), nullptr);
  for (std::size_t i = 0; i < table.size(); ++i) {
    o.values[i] = table[i].get(defaults);
    if (set == CaseOptionSet::kModel && !model_case_option(table[i].key)) continue;
    std::ostringstream help;
    help << table[i].description << " [default " << o.values[i] << "]";
    o.options[i] = app.add_option(option_name(table[i].key), o.values[i], help.str())->group("Case");
  }
  o.integrator_option = app.add_option("--integrator", o.integrator,
                                       "integrator of the plant: ab2 (the listing's Adams-Bashforth 2) or rk4")
                            ->check(CLI::IsMember({"ab2", "rk4"}))
                            ->group("Case");
  o.trig_option = app.add_option("--trig", o.trig,
                                 "sin and cos of the rim warp: polynomial (fdlibm's polynomials, the same bits in a single "
                                 "run and in a batch's lanes, within 1 ulp of the library) or library (the C library's: "
                                 "the listing's numbers, bit for bit) [default polynomial]")
                      ->check(CLI::IsMember({"library", "polynomial"}))
                      ->group("Case");
  o.substeps_option = app.add_option("--substeps", o.substeps,
                                     "plant steps per controller sample (currents held between samples) [default 1]")
                          ->group("Case");
  o.fix_radial_option =
      app.add_flag("--fix-radial", o.fix_radial,
                   "resolve radial forces as F1 = (FRA+FRB)*sin30 - FRC (consistent with GRA, GRB, GRC) "
                   "instead of the listing's (FRA-FRB)*sin30 - FRC")
          ->group("Case");
  if (set == CaseOptionSet::kAll)  // the linear models have the 2/rev and 3/rev warp only
    o.harmonics_option =
        app.add_option("--warp-harmonic", o.harmonics,
                       "extra axial warp harmonic ORDER,AMPLITUDE_IN,PHASE_DEG (order 1..8; at a point theta from station "
                       "A: A*sin(order*(TH3 + theta) + phase)); repeat for up to 4 [not in the listing]")
            ->group("Case");
  app.add_option("--config", o.config_file, "TOML case file; command-line options override it")
      ->group("Case");
}

SimulationCase build_case(const CaseOptions& o, bool validate) try {
  SimulationCase c;
  if (!o.config_file.empty()) apply_case_file(o.config_file, c);
  const auto& table = case_parameters();
  // Explicit options, general set point first.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < table.size(); ++i) {
      const bool general = std::string(table[i].key) == "set_point";
      if ((pass == 0) != general) continue;
      if (o.options[i] && o.options[i]->count() > 0)
        set_case_parameter(c, table[i].key, o.values[i], option_name(table[i].key));
    }
  if (o.integrator_option && o.integrator_option->count() > 0)
    set_integrator(c, o.integrator, "--integrator");
  if (o.substeps_option && o.substeps_option->count() > 0) set_substeps(c, o.substeps, "--substeps");
  if (o.trig_option && o.trig_option->count() > 0) set_trigonometry(c, o.trig, "--trig");
  if (o.harmonics_option && o.harmonics_option->count() > 0) {
    c.plant.warp.harmonic_count = 0;
    for (const std::string& h : o.harmonics) add_warp_harmonic(c, h, "--warp-harmonic " + h);
  }
  if (o.fix_radial_option && o.fix_radial_option->count() > 0 && o.fix_radial)
    c.plant.radial_resolution = RadialResolution::kConsistent;
  // The controller tables again, for the case the options made: their checks (Nyquist, the
  // n x rev at the fastest spin) see the final dt and rpm and name the file's line and key.
  if (c.controller_blocks) {
    const toml::table table = parse_toml_input(o.config_file, "--config");
    c.controller_blocks = read_controller_table(case_table_of(table), o.config_file, c);
  }
  if (!validate) return c;
  if (std::string problem = validate_case(c); !problem.empty()) throw InputError(problem);
  return c;
} catch (const ParameterError& e) {
  throw InputError(e.what());
}

}  // namespace amcd::apps
