#include "amcd/apps/case_options.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "amcd/model/simulator.hpp"

namespace amcd::apps {

namespace {

enum class Range {
  kFinite,       // any finite value
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kNegative,     // < 0
  kCount,        // a whole number >= 1
};

struct Parameter {
  const char* key;          // TOML key; the option is "--" + key with '_' -> '-'
  const char* description;  // with the listing's symbol and the unit
  Range range;
  std::function<double(const SimulationCase&)> get;  // in file units (inches for lengths)
  std::function<void(SimulationCase&, double)> set;
};

constexpr double kIn = kInchesPerFoot;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

const std::vector<Parameter>& parameters() {
  using C = SimulationCase;
  static const std::vector<Parameter> table = {
      // Run: the listing's case input (block 1000) and what lies beyond it.
      {"dt", "DELT: integration step and controller sample period, s", Range::kPositive,
       [](const C& c) { return c.run.time_step; }, [](C& c, double v) { c.run.time_step = v; }},
      {"print_interval", "DELTPR: print interval of the statistics, s", Range::kPositive,
       [](const C& c) { return c.run.print_interval; }, [](C& c, double v) { c.run.print_interval = v; }},
      {"rpm_initial", "RPMI: initial spin rate, rev/min", Range::kFinite,
       [](const C& c) { return c.run.rpm_initial; }, [](C& c, double v) { c.run.rpm_initial = v; }},
      {"rpm_final", "RPMF: the run ends at the first print whose RPM reaches this, rev/min", Range::kFinite,
       [](const C& c) { return c.run.rpm_final; }, [](C& c, double v) { c.run.rpm_final = v; }},
      {"duration", "run length, s: ends at the first print with TIME >= S (then --rpm-final is ignored); 0: off",
       Range::kNonNegative, [](const C& c) { return c.run.duration; }, [](C& c, double v) { c.run.duration = v; }},
      {"touchdown_gap", "|axial gap| at which the rim touches a pole face, in (default XBARO)", Range::kPositive,
       [](const C& c) { return c.run.touchdown_gap * kIn; }, [](C& c, double v) { c.run.touchdown_gap = v / kIn; }},
      // Warp.
      {"axial_warp", "WAL: axial 2/rev rim warp amplitude, in", Range::kFinite,
       [](const C& c) { return c.plant.warp.axial_amplitude * kIn; },
       [](C& c, double v) { c.plant.warp.axial_amplitude = v / kIn; }},
      {"radial_warp", "WRL: radial 3/rev rim warp amplitude, in", Range::kFinite,
       [](const C& c) { return c.plant.warp.radial_amplitude * kIn; },
       [](C& c, double v) { c.plant.warp.radial_amplitude = v / kIn; }},
      {"axial_warp_phase", "phase added to 2*TH3 in the axial warp, deg (listing: 0)", Range::kFinite,
       [](const C& c) { return c.plant.warp.axial_phase / kDegree; },
       [](C& c, double v) { c.plant.warp.axial_phase = v * kDegree; }},
      {"radial_warp_phase", "phase added to 3*TH3 in the radial warp, deg (listing: 0)", Range::kFinite,
       [](const C& c) { return c.plant.warp.radial_phase / kDegree; },
       [](C& c, double v) { c.plant.warp.radial_phase = v * kDegree; }},
      // Controller.
      {"kaa", "KAA: axial position gain, A/ft", Range::kNonNegative,
       [](const C& c) { return c.controller.axial_position_gain; },
       [](C& c, double v) { c.controller.axial_position_gain = v; }},
      {"kar", "KAR: axial rate gain, A*s/ft", Range::kNonNegative,
       [](const C& c) { return c.controller.axial_rate_gain; },
       [](C& c, double v) { c.controller.axial_rate_gain = v; }},
      {"kra", "KRA: radial position gain, A/ft", Range::kNonNegative,
       [](const C& c) { return c.controller.radial_position_gain; },
       [](C& c, double v) { c.controller.radial_position_gain = v; }},
      {"krr", "KRR: radial rate gain, A*s/ft", Range::kNonNegative,
       [](const C& c) { return c.controller.radial_rate_gain; },
       [](C& c, double v) { c.controller.radial_rate_gain = v; }},
      {"set_point", "SPA=SPB=SPC: axial position set point of all stations, in", Range::kFinite,
       [](const C& c) { return c.controller.set_point[0] * kIn; },
       [](C& c, double v) { c.controller.set_point = {v / kIn, v / kIn, v / kIn}; }},
      {"set_point_a", "SPA: set point of station A, in", Range::kFinite,
       [](const C& c) { return c.controller.set_point[0] * kIn; },
       [](C& c, double v) { c.controller.set_point[0] = v / kIn; }},
      {"set_point_b", "SPB: set point of station B, in", Range::kFinite,
       [](const C& c) { return c.controller.set_point[1] * kIn; },
       [](C& c, double v) { c.controller.set_point[1] = v / kIn; }},
      {"set_point_c", "SPC: set point of station C, in", Range::kFinite,
       [](const C& c) { return c.controller.set_point[2] * kIn; },
       [](C& c, double v) { c.controller.set_point[2] = v / kIn; }},
      {"set_point_step_a", "step added to SPA at TIME = 0 (after the equilibrium is set), in [not in the listing]",
       Range::kFinite, [](const C& c) { return c.run.set_point_step[0] * kIn; },
       [](C& c, double v) { c.run.set_point_step[0] = v / kIn; }},
      {"set_point_step_b", "step added to SPB at TIME = 0, in", Range::kFinite,
       [](const C& c) { return c.run.set_point_step[1] * kIn; },
       [](C& c, double v) { c.run.set_point_step[1] = v / kIn; }},
      {"set_point_step_c", "step added to SPC at TIME = 0, in", Range::kFinite,
       [](const C& c) { return c.run.set_point_step[2] * kIn; },
       [](C& c, double v) { c.run.set_point_step[2] = v / kIn; }},
      {"pilim", "PILIM: power-driver positive current limit, A", Range::kPositive,
       [](const C& c) { return c.controller.positive_current_limit; },
       [](C& c, double v) { c.controller.positive_current_limit = v; }},
      {"nilim", "NILIM: power-driver negative current limit, A", Range::kNegative,
       [](const C& c) { return c.controller.negative_current_limit; },
       [](C& c, double v) { c.controller.negative_current_limit = v; }},
      {"crlim", "CRLIM: power-supply limit on the sum of |currents|, A", Range::kPositive,
       [](const C& c) { return c.controller.supply_current_limit; },
       [](C& c, double v) { c.controller.supply_current_limit = v; }},
      // Bearings.
      {"k1", "K1: axial electromagnet constant, lb*ft^2/A^2", Range::kPositive,
       [](const C& c) { return c.plant.bearing.axial_force_constant; },
       [](C& c, double v) { c.plant.bearing.axial_force_constant = v; }},
      {"bias_current", "IBIAS: equivalent permanent-magnet bias current, A", Range::kNonNegative,
       [](const C& c) { return c.plant.bearing.bias_current; },
       [](C& c, double v) { c.plant.bearing.bias_current = v; }},
      {"nominal_gap", "XBARO: equivalent nominal bearing gap, in (also sets --touchdown-gap unless given)",
       Range::kPositive, [](const C& c) { return c.plant.bearing.nominal_gap * kIn; },
       [](C& c, double v) { c.plant.bearing.nominal_gap = v / kIn; }},
      {"krb", "KRB: radial electromagnet gain, lb/A", Range::kNonNegative,
       [](const C& c) { return c.plant.bearing.radial_current_gain; },
       [](C& c, double v) { c.plant.bearing.radial_current_gain = v; }},
      {"krm", "KRM: radial permanent-magnet (negative) stiffness, lb/ft", Range::kFinite,
       [](const C& c) { return c.plant.bearing.radial_stiffness; },
       [](C& c, double v) { c.plant.bearing.radial_stiffness = v; }},
      // Rim.
      {"mass", "M: rim mass, slug", Range::kPositive, [](const C& c) { return c.plant.rim.mass; },
       [](C& c, double v) { c.plant.rim.mass = v; }},
      {"gravity", "g: WEIGHT = M*g, ft/s^2", Range::kNonNegative, [](const C& c) { return c.plant.rim.gravity; },
       [](C& c, double v) { c.plant.rim.gravity = v; }},
      {"inertia_transverse", "INA1 = INA2: transverse moment of inertia, slug*ft^2", Range::kPositive,
       [](const C& c) { return c.plant.rim.inertia_transverse; },
       [](C& c, double v) { c.plant.rim.inertia_transverse = v; }},
      {"inertia_polar", "INA3: polar moment of inertia, slug*ft^2", Range::kPositive,
       [](const C& c) { return c.plant.rim.inertia_polar; }, [](C& c, double v) { c.plant.rim.inertia_polar = v; }},
      {"rim_radius", "RM: rim radius, in", Range::kPositive, [](const C& c) { return c.plant.rim.radius * kIn; },
       [](C& c, double v) { c.plant.rim.radius = v / kIn; }},
      {"spin_torque", "T3: spin motor torque, lb*ft", Range::kFinite, [](const C& c) { return c.plant.spin_torque; },
       [](C& c, double v) { c.plant.spin_torque = v; }},
  };
  return table;
}

const Parameter* find_parameter(const std::string& key) {
  for (const Parameter& p : parameters())
    if (key == p.key) return &p;
  return nullptr;
}

std::string option_name(const char* key) {
  std::string s = std::string("--") + key;
  for (char& ch : s)
    if (ch == '_') ch = '-';
  return s;
}

const char* range_text(Range r) {
  switch (r) {
    case Range::kFinite: return "a finite number";
    case Range::kPositive: return "a finite number > 0";
    case Range::kNonNegative: return "a finite number >= 0";
    case Range::kNegative: return "a finite number < 0";
    case Range::kCount: return "a whole number >= 1";
  }
  return "";
}

bool in_range(Range r, double v) {
  if (!std::isfinite(v)) return false;
  switch (r) {
    case Range::kFinite: return true;
    case Range::kPositive: return v > 0.0;
    case Range::kNonNegative: return v >= 0.0;
    case Range::kNegative: return v < 0.0;
    case Range::kCount: return v >= 1.0 && v == std::floor(v);
  }
  return false;
}

std::string describe_value(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string toml_where(const std::string& source, const toml::node& node, const std::string& key) {
  std::ostringstream s;
  s << source << ":" << node.source().begin.line << ": key '" << key << "'";
  return s.str();
}

}  // namespace

std::vector<std::string> case_keys() {
  std::vector<std::string> keys;
  for (const Parameter& p : parameters()) keys.push_back(p.key);
  keys.insert(keys.end(), {"integrator", "substeps", "fix_radial", "warp_harmonics"});
  return keys;
}

void set_case_parameter(SimulationCase& c, const std::string& key, double value, const std::string& where) {
  const Parameter* p = find_parameter(key);
  if (!p) throw InputError(where + ": unknown parameter");
  if (!in_range(p->range, value))
    throw InputError(where + " = " + describe_value(value) + " is out of range: must be " + range_text(p->range) +
                     " (" + p->description + ")");
  const bool nominal_gap_sets_touchdown =
      key == "nominal_gap" && c.run.touchdown_gap == c.plant.bearing.nominal_gap;
  p->set(c, value);
  if (nominal_gap_sets_touchdown) c.run.touchdown_gap = c.plant.bearing.nominal_gap;
}

void add_case_options(CLI::App& app, CaseOptions& o) {
  const SimulationCase defaults;
  const auto& table = parameters();
  o.values.assign(table.size(), 0.0);
  o.options.assign(table.size(), nullptr);
  for (std::size_t i = 0; i < table.size(); ++i) {
    o.values[i] = table[i].get(defaults);
    std::ostringstream help;
    help << table[i].description << " [default " << o.values[i] << "]";
    o.options[i] = app.add_option(option_name(table[i].key), o.values[i], help.str())->group("Case");
  }
  o.integrator_option = app.add_option("--integrator", o.integrator,
                                       "integrator of the plant: ab2 (the listing's Adams-Bashforth 2) or rk4")
                            ->check(CLI::IsMember({"ab2", "rk4"}))
                            ->group("Case");
  o.substeps_option = app.add_option("--substeps", o.substeps,
                                     "plant steps per controller sample (currents held between samples) [default 1]")
                          ->group("Case");
  o.fix_radial_option =
      app.add_flag("--fix-radial", o.fix_radial,
                   "resolve radial forces as F1 = (FRA+FRB)*sin30 - FRC (consistent with GRA, GRB, GRC) "
                   "instead of the listing's (FRA-FRB)*sin30 - FRC")
          ->group("Case");
  o.harmonics_option =
      app.add_option("--warp-harmonic", o.harmonics,
                     "extra axial warp harmonic ORDER,AMPLITUDE_IN,PHASE_DEG (order 1..8; at a point theta from station A: "
                     "A*sin(order*(TH3 + theta) + phase)); repeat for up to 4 [not in the listing]")
          ->group("Case");
  app.add_option("--config", o.config_file, "TOML case file; command-line options override it")
      ->group("Case");
}

namespace {

Integrator parse_integrator(const std::string& name, const std::string& where) {
  if (name == "ab2") return Integrator::kAdamsBashforth2;
  if (name == "rk4") return Integrator::kRungeKutta4;
  throw InputError(where + " = '" + name + "' is not an integrator: must be ab2 or rk4");
}

void set_substeps(SimulationCase& c, double v, const std::string& where) {
  if (!(std::isfinite(v) && v >= 1.0 && v <= 10000.0 && v == std::floor(v)))
    throw InputError(where + " = " + describe_value(v) + " is out of range: must be a whole number in 1..10000");
  c.run.substeps = static_cast<int>(v);
}

}  // namespace

void apply_case_table(const toml::table& table, const std::string& source, SimulationCase& c) {
  // General before specific (set_point before set_point_a ..), whatever the file's order.
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (auto&& [k, node] : table) entries.emplace_back(std::string(k.str()), &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.first == "set_point" && b.first != "set_point";
  });
  for (const auto& [key, node] : entries) {
    const std::string where = toml_where(source, *node, key);
    if (key == "integrator") {
      const auto* s = node->as_string();
      if (!s) throw InputError(where + ": must be a string, \"ab2\" or \"rk4\"");
      c.run.integrator = parse_integrator(s->get(), where);
    } else if (key == "warp_harmonics") {
      // warp_harmonics = [[order, amplitude_in, phase_deg], ...]
      const auto* list = node->as_array();
      if (!list) throw InputError(where + ": must be an array of [order, amplitude_in, phase_deg] arrays");
      c.plant.warp.harmonic_count = 0;
      for (const auto& item : *list) {
        const auto* triple = item.as_array();
        if (!triple || triple->size() != 3) throw InputError(where + ": each entry must be [order, amplitude_in, phase_deg]");
        std::string spec;
        for (std::size_t i = 0; i < 3; ++i) {
          const auto v = (*triple)[i].value<double>();
          if (!v) throw InputError(where + ": entries must be numbers");
          spec += (i ? "," : "") + describe_value(*v);
        }
        add_warp_harmonic(c, spec, where);
      }
    } else if (key == "fix_radial") {
      const auto* b = node->as_boolean();
      if (!b) throw InputError(where + ": must be a boolean (true or false)");
      c.plant.radial_resolution = b->get() ? RadialResolution::kConsistent : RadialResolution::kListing;
    } else if (key == "substeps") {
      const auto* i = node->as_integer();
      if (!i) throw InputError(where + ": must be an integer");
      set_substeps(c, static_cast<double>(i->get()), where);
    } else if (find_parameter(key)) {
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
      throw InputError(where + ": unknown key (known keys: " + known + ")");
    }
  }
}

void apply_case_file(const std::string& path, SimulationCase& c) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    const auto& where = e.source();
    if (where.begin.line == 0 && where.path == nullptr)
      msg << "--config " << path << ": cannot read the file (" << e.description() << ")";
    else
      msg << path << ":" << where.begin.line << ": malformed TOML: " << e.description();
    throw InputError(msg.str());
  }
  apply_case_table(table, path, c);
}

void add_warp_harmonic(SimulationCase& c, const std::string& spec, const std::string& where) {
  std::vector<double> v;
  std::stringstream in(spec);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cell.size() || !std::isfinite(x))
      throw InputError(where + ": '" + cell + "' is not a finite number (give ORDER,AMPLITUDE_IN,PHASE_DEG)");
    v.push_back(x);
  }
  if (v.size() != 3) throw InputError(where + ": give ORDER,AMPLITUDE_IN,PHASE_DEG");
  if (!(v[0] >= 1 && v[0] <= kMaxWarpOrder && v[0] == std::floor(v[0])))
    throw InputError(where + ": order " + describe_value(v[0]) + " is out of range: a whole number 1..8");
  WarpParameters& w = c.plant.warp;
  if (w.harmonic_count >= WarpParameters::kMaxHarmonics) throw InputError(where + ": at most 4 extra harmonics");
  w.harmonics[w.harmonic_count++] = {static_cast<int>(v[0]), v[1] / kIn, v[2] * kDegree};
}

SimulationCase build_case(const CaseOptions& o, bool validate) {
  SimulationCase c;
  if (!o.config_file.empty()) apply_case_file(o.config_file, c);
  const auto& table = parameters();
  // Explicit options, general set point first.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < table.size(); ++i) {
      const bool general = std::string(table[i].key) == "set_point";
      if ((pass == 0) != general) continue;
      if (o.options[i] && o.options[i]->count() > 0)
        set_case_parameter(c, table[i].key, o.values[i], option_name(table[i].key));
    }
  if (o.integrator_option && o.integrator_option->count() > 0)
    c.run.integrator = parse_integrator(o.integrator, "--integrator");
  if (o.substeps_option && o.substeps_option->count() > 0) set_substeps(c, o.substeps, "--substeps");
  if (o.harmonics_option && o.harmonics_option->count() > 0) {
    c.plant.warp.harmonic_count = 0;
    for (const std::string& h : o.harmonics) add_warp_harmonic(c, h, "--warp-harmonic " + h);
  }
  if (o.fix_radial_option && o.fix_radial_option->count() > 0 && o.fix_radial)
    c.plant.radial_resolution = RadialResolution::kConsistent;
  if (!validate) return c;
  if (std::string problem = validate_case(c); !problem.empty()) throw InputError(problem);
  return c;
}

}  // namespace amcd::apps
