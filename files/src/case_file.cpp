#include "amcd/files/case_file.hpp"

#include <algorithm>
#include <sstream>

#include "amcd/files/controller_table.hpp"
#include "amcd/files/input_files.hpp"
#include "amcd/model/case_parameters.hpp"

namespace amcd::files {

namespace {

std::string toml_where(const std::string& source, const toml::node& node, const std::string& key) {
  std::ostringstream s;
  s << source << ":" << node.source().begin.line << ": key '" << key << "'";
  return s.str();
}

}  // namespace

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
      if (!s) throw FileError(where + ": must be a string, \"ab2\" or \"rk4\"");
      set_integrator(c, s->get(), where);
    } else if (key == "trig") {
      const auto* s = node->as_string();
      if (!s) throw FileError(where + ": must be a string, \"library\" or \"polynomial\"");
      set_trigonometry(c, s->get(), where);
    } else if (key == "warp_harmonics" || key == "warp_harmonic") {  // the option is --warp-harmonic
      // warp_harmonics = [[order, amplitude_in, phase_deg], ...]
      const auto* list = node->as_array();
      if (!list) throw FileError(where + ": must be an array of [order, amplitude_in, phase_deg] arrays");
      c.plant.warp.harmonic_count = 0;
      for (const auto& item : *list) {
        const auto* triple = item.as_array();
        if (!triple || triple->size() != 3) throw FileError(where + ": each entry must be [order, amplitude_in, phase_deg]");
        double v[3];
        for (std::size_t i = 0; i < 3; ++i) {
          const auto value = (*triple)[i].value<double>();
          if (!value) throw FileError(where + ": entries must be numbers");
          v[i] = *value;
        }
        add_warp_harmonic(c, v[0], v[1], v[2], where);  // the file's numbers, not a rounded text of them
      }
    } else if (key == "fix_radial") {
      const auto* b = node->as_boolean();
      if (!b) throw FileError(where + ": must be a boolean (true or false)");
      c.plant.radial_resolution = b->get() ? RadialResolution::kConsistent : RadialResolution::kListing;
    } else if (key == "substeps") {
      const auto* i = node->as_integer();
      if (!i) throw FileError(where + ": must be an integer");
      set_substeps(c, static_cast<double>(i->get()), where);
    } else if (find_case_parameter(key)) {
      double value;
      if (const auto* f = node->as_floating_point())
        value = f->get();
      else if (const auto* i = node->as_integer())
        value = static_cast<double>(i->get());
      else
        throw FileError(where + ": must be a number");
      set_case_parameter(c, key, value, where);
    } else {
      std::string known;
      for (const auto& k : case_keys()) known += (known.empty() ? "" : ", ") + k;
      throw FileError(where + ": unknown key (known keys: " + known + ", controller)");
    }
  }
  if (table.get("controller")) c.controller_blocks = read_controller_table(table, source, c);
} catch (const ParameterError& e) {
  throw FileError(e.what());
}

const toml::table& case_table_of(const toml::table& file) {
  if (const toml::table* study_case = file["case"].as_table()) return *study_case;
  return file;
}

void apply_case_file(const std::string& path, SimulationCase& c) {
  // A regular file of at most 16 MiB, nested at most 64 levels (checked before parsing).
  const toml::table table = parse_toml_input(path, "--config");
  // A study file (amcd sweep --study) is a case file too: its [case] table is the case, the
  // study's other sections are for sweep.
  if (const toml::table* study_case = table["case"].as_table()) {
    for (auto&& [k, node] : table) {
      const std::string key(k.str());
      if (key != "case" && key != "grid" && key != "monte_carlo" && key != "metrics" && key != "out")
        throw FileError(toml_where(path, node, key) +
                         ": a file with a [case] table is a study file; its sections are [case], [grid], [monte_carlo], "
                         "[metrics] and out (put case keys inside [case])");
    }
    apply_case_table(*study_case, path, c);
    return;
  }
  apply_case_table(table, path, c);
}

}  // namespace amcd::files
