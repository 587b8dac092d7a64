#include "amcd/apps/case_options.hpp"

#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>

#include "amcd/apps/controller_table.hpp"
#include "amcd/apps/input_files.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::apps {

namespace {

std::string option_name(const char* key) {
  std::string s = std::string("--") + key;
  for (char& ch : s)
    if (ch == '_') ch = '-';
  return s;
}

std::string toml_where(const std::string& source, const toml::node& node, const std::string& key) {
  std::ostringstream s;
  s << source << ":" << node.source().begin.line << ": key '" << key << "'";
  return s.str();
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
                                 "sin and cos of the rim warp: library (the listing's numbers, bit for bit) or polynomial "
                                 "(vectorized in a batch, within 1 ulp of the library; for sweeps, tuning and fits) "
                                 "[default library]")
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

void apply_case_table(const toml::table& table, const std::string& source, SimulationCase& c) try {
  // General before specific (set_point before set_point_a ..), whatever the file's order.
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (auto&& [k, node] : table) entries.emplace_back(std::string(k.str()), &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.first == "set_point" && b.first != "set_point";
  });
  for (const auto& [key, node] : entries) {
    const std::string where = toml_where(source, *node, key);
    if (key == "controller") {
      continue;  // read below, once the case's own keys (dt, gains, spin range) are in
    } else if (key == "integrator") {
      const auto* s = node->as_string();
      if (!s) throw InputError(where + ": must be a string, \"ab2\" or \"rk4\"");
      set_integrator(c, s->get(), where);
    } else if (key == "trig") {
      const auto* s = node->as_string();
      if (!s) throw InputError(where + ": must be a string, \"library\" or \"polynomial\"");
      set_trigonometry(c, s->get(), where);
    } else if (key == "warp_harmonics" || key == "warp_harmonic") {  // the option is --warp-harmonic
      // warp_harmonics = [[order, amplitude_in, phase_deg], ...]
      const auto* list = node->as_array();
      if (!list) throw InputError(where + ": must be an array of [order, amplitude_in, phase_deg] arrays");
      c.plant.warp.harmonic_count = 0;
      for (const auto& item : *list) {
        const auto* triple = item.as_array();
        if (!triple || triple->size() != 3) throw InputError(where + ": each entry must be [order, amplitude_in, phase_deg]");
        double v[3];
        for (std::size_t i = 0; i < 3; ++i) {
          const auto value = (*triple)[i].value<double>();
          if (!value) throw InputError(where + ": entries must be numbers");
          v[i] = *value;
        }
        add_warp_harmonic(c, v[0], v[1], v[2], where);  // the file's numbers, not a rounded text of them
      }
    } else if (key == "fix_radial") {
      const auto* b = node->as_boolean();
      if (!b) throw InputError(where + ": must be a boolean (true or false)");
      c.plant.radial_resolution = b->get() ? RadialResolution::kConsistent : RadialResolution::kListing;
    } else if (key == "substeps") {
      const auto* i = node->as_integer();
      if (!i) throw InputError(where + ": must be an integer");
      set_substeps(c, static_cast<double>(i->get()), where);
    } else if (find_case_parameter(key)) {
      double value;
      if (const auto* f = node->as_floating_point())
        value = f->get();
      else if (const auto* i = node->as_integer())
        value = static_cast<double>(i->get());
      else
        throw InputError(where + ": must be a number");
      set_case_parameter(c, key, value, where);
    } else {
      std::string known;
      for (const auto& k : case_keys()) known += (known.empty() ? "" : ", ") + k;
      throw InputError(where + ": unknown key (known keys: " + known + ", controller)");
    }
  }
  if (table.get("controller")) c.controller_blocks = read_controller_table(table, source, c);
} catch (const ParameterError& e) {
  throw InputError(e.what());
}

namespace {
/// The case table of a case file: the file itself, or a study file's [case].
const toml::table& case_table_of(const toml::table& file) {
  if (const toml::table* study_case = file["case"].as_table()) return *study_case;
  return file;
}
}  // namespace

void apply_case_file(const std::string& path, SimulationCase& c) {
  // A regular file of at most 16 MiB, nested at most 64 levels (checked before parsing).
  const toml::table table = parse_toml_input(path, "--config");
  // A study file (amcd sweep --study) is a case file too: its [case] table is the case, the
  // study's other sections are for sweep.
  if (const toml::table* study_case = table["case"].as_table()) {
    for (auto&& [k, node] : table) {
      const std::string key(k.str());
      if (key != "case" && key != "grid" && key != "monte_carlo" && key != "metrics" && key != "out" && key != "output")
        throw InputError(toml_where(path, node, key) +
                         ": a file with a [case] table is a study file; its sections are [case], [grid], [monte_carlo], "
                         "[metrics] and out (put case keys inside [case])");
    }
    apply_case_table(*study_case, path, c);
    return;
  }
  apply_case_table(table, path, c);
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
