#include "amcd/optimize/design.hpp"

#include "amcd/model/errors.hpp"

#include "amcd/model/case_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace amcd::optimize {

namespace {
std::string normalize(std::string s) {
  std::replace(s.begin(), s.end(), '-', '_');
  s.erase(std::remove_if(s.begin(), s.end(), [](char ch) { return ch == ' ' || ch == '\t'; }), s.end());
  return s;
}
std::string known_names() {
  std::string out;
  for (const auto& v : design_variables()) out += (out.empty() ? "" : ", ") + v.name;
  return out;
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}
}  // namespace

const std::vector<DesignVariable>& design_variables() {
  // Default bounds: from a third to about three times the listing's gains, set points over
  // the middle of the 0.14 in gap on the gravity side.
  static const std::vector<DesignVariable> v = {
      {"kaa", "KAA axial position gain, A/ft", 2000.0, 20000.0, true, true},
      {"kar", "KAR axial rate gain, A*s/ft", 5.0, 120.0, true, true},
      {"kra", "KRA radial position gain, A/ft", 2000.0, 15000.0, true, false},
      {"krr", "KRR radial rate gain, A*s/ft", 3.0, 60.0, true, false},
      {"set_point", "SPA=SPB=SPC set point of all stations, in", 0.005, 0.07, false, true},
      {"set_point_a", "SPA set point of station A, in", 0.005, 0.07, false, true},
      {"set_point_b", "SPB set point of station B, in", 0.005, 0.07, false, true},
      {"set_point_c", "SPC set point of station C, in", 0.005, 0.07, false, true},
  };
  return v;
}

namespace {
/// A controller block's field as a design variable: default bounds around its value in `base`
/// (gains as kaa/kar/kra/krr, frequencies a third to three times, capped below Nyquist, phases
/// +-180 deg, others a third to three times); bounds NaN when the value gives no scale (0), to be
/// given by --bounds.
DesignVariable controller_variable(const std::string& raw, const std::string& name, const SimulationCase* base) {
  if (!base || !base->controller_blocks)
    throw InputError("tune: '" + raw +
                                "' is a controller block parameter, but the case has no controller table "
                                "([controller.axial] / [controller.radial] in its case file)");
  const std::optional<double> value = base->controller_blocks->get(name);
  if (!value) {
    std::string known;
    for (const std::string& n : base->controller_blocks->parameter_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("tune: '" + raw + "' is not a field of the case's controller blocks (known: " + known + ")");
  }
  DesignVariable v;
  v.name = name;
  v.axial = name.rfind("axial.", 0) == 0;
  const std::string field = name.substr(name.rfind('.') + 1);
  v.description = "controller block field " + name;
  const double x = *value;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto listing_gain = [&](const char* axial, const char* radial) {
    for (const auto& d : design_variables())
      if (d.name == (v.axial ? axial : radial)) {
        v.lower = d.lower, v.upper = d.upper, v.logarithmic = true;
      }
  };
  if (field == "kp" || field == "kaa" || field == "kra") {
    listing_gain("kaa", "kra");
  } else if (field == "kd" || field == "kar" || field == "krr") {
    listing_gain("kar", "krr");
  } else if (field == "phase") {
    v.lower = -180.0, v.upper = 180.0, v.logarithmic = false;
  } else if (x > 0.0) {
    v.lower = x / 3.0, v.upper = x * 3.0, v.logarithmic = true;
    if (field == "frequency" || field == "zero" || field == "pole" || field == "min_frequency")
      v.upper = std::min(v.upper, 0.45 / base->run.time_step);  // below Nyquist, 1/(2 dt)
  } else if (x < 0.0) {
    v.lower = x * 3.0, v.upper = x / 3.0, v.logarithmic = false;
  } else {
    v.lower = v.upper = nan;  // no scale: --bounds must give them
  }
  return v;
}
}  // namespace

std::vector<DesignVariable> parse_design_variables(const std::string& list, const SimulationCase* base) {
  std::vector<DesignVariable> out;
  for (const std::string& raw : split(list, ',')) {
    std::string name = normalize(raw);
    if (name.empty()) continue;
    for (const auto& chosen : out)
      if (chosen.name == name) throw InputError("tune: '" + raw + "' is given twice");
    if (is_controller_parameter(name)) {
      out.push_back(controller_variable(raw, name, base));
      continue;
    }
    const auto& all = design_variables();
    const auto it = std::find_if(all.begin(), all.end(), [&](const DesignVariable& v) { return v.name == name; });
    if (it == all.end())
      throw InputError("tune: '" + raw + "' is not a design variable (known: " + known_names() + ")");
    out.push_back(*it);
  }
  if (out.empty()) throw InputError("tune: give at least one design variable (known: " + known_names() + ")");
  bool common = false, station = false;
  for (const auto& v : out) {
    common = common || v.name == "set_point";
    station = station || v.name.rfind("set_point_", 0) == 0;
  }
  if (common && station)
    throw InputError("tune: set-point (all stations) and set-point-a/-b/-c exclude each other");
  return out;
}

void apply_bounds(const std::string& spec, std::vector<DesignVariable>& variables) {
  for (const std::string& raw : split(spec, ',')) {
    if (normalize(raw).empty()) continue;
    const auto eq = raw.find('=');
    const auto colon = raw.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw InputError("bounds: '" + raw + "' must read NAME=LOWER:UPPER, e.g. kaa=3000:12000");
    const std::string name = normalize(raw.substr(0, eq));
    double lower, upper;
    try {
      std::size_t used = 0;
      const std::string a = raw.substr(eq + 1, colon - eq - 1), b = raw.substr(colon + 1);
      lower = std::stod(a, &used);
      if (used != a.size()) throw InputError("trailing");
      upper = std::stod(b, &used);
      if (used != b.size()) throw InputError("trailing");
    } catch (const std::exception&) {
      throw InputError("bounds: '" + raw + "': LOWER and UPPER must be numbers");
    }
    auto it = std::find_if(variables.begin(), variables.end(), [&](const DesignVariable& v) { return v.name == name; });
    if (it == variables.end()) throw InputError("bounds: '" + name + "' is not among the tuned variables");
    if (!(std::isfinite(lower) && std::isfinite(upper) && lower < upper))
      throw InputError("bounds: " + name + ": need finite LOWER < UPPER");
    if (it->logarithmic && !(lower > 0.0))
      throw InputError("bounds: " + name + ": a gain's bounds must be > 0");
    if (!it->logarithmic && !is_controller_parameter(name) && !(std::abs(lower) < 0.14 && std::abs(upper) < 0.14))
      throw InputError("bounds: " + name + ": a set point must stay inside the nominal gap (|SP| < 0.14 in)");
    it->lower = lower;
    it->upper = upper;
  }
}

double get_variable(const SimulationCase& c, const std::string& name) { return get_case_parameter(c, name); }

void set_variable(SimulationCase& c, const std::string& name, double value) { set_case_parameter(c, name, value); }

double to_unit(const DesignVariable& v, double value) {
  const double u = v.logarithmic ? (std::log(value) - std::log(v.lower)) / (std::log(v.upper) - std::log(v.lower))
                                 : (value - v.lower) / (v.upper - v.lower);
  return std::clamp(u, 0.0, 1.0);
}

double from_unit(const DesignVariable& v, double unit) {
  unit = std::clamp(unit, 0.0, 1.0);
  if (v.logarithmic) return std::exp(std::log(v.lower) + unit * (std::log(v.upper) - std::log(v.lower)));
  return v.lower + unit * (v.upper - v.lower);
}

const std::vector<std::string>& reported_variables() {
  static const std::vector<std::string> names{"kaa", "kar", "kra", "krr", "set_point_a", "set_point_b", "set_point_c"};
  return names;
}

}  // namespace amcd::optimize
