#include "amcd/model/case_parameters.hpp"

#include <cmath>
#include <sstream>

#include "amcd/model/geometry.hpp"

namespace amcd {

namespace {
constexpr double kIn = kInchesPerFoot;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

}  // namespace

namespace {

using C = SimulationCase;

// The parameters of the run (block 1000 and beyond) and the rim warp.
std::vector<CaseParameter> run_and_warp_parameters() {
  return {
      // Run: the listing's case input (block 1000) and what lies beyond it.
      {"dt", "DELT: integration step and controller sample period, s", "s", ParameterRange::kPositive,
       [](const C& c) { return c.run.time_step; }, [](C& c, double v) { c.run.time_step = v; }},
      {"print_interval", "DELTPR: print interval of the statistics, s", "s", ParameterRange::kPositive,
       [](const C& c) { return c.run.print_interval; }, [](C& c, double v) { c.run.print_interval = v; }},
      {"rpm_initial", "RPMI: initial spin rate, rev/min", "rev/min", ParameterRange::kFinite,
       [](const C& c) { return c.run.rpm_initial; }, [](C& c, double v) { c.run.rpm_initial = v; }},
      {"rpm_final", "RPMF: the run ends at the first print whose RPM reaches this, rev/min", "rev/min", ParameterRange::kFinite,
       [](const C& c) { return c.run.rpm_final; }, [](C& c, double v) { c.run.rpm_final = v; }},
      {"duration", "run length, s: ends at the first print with TIME >= S (then --rpm-final is ignored); 0: off", "s",
       ParameterRange::kNonNegative, [](const C& c) { return c.run.duration; }, [](C& c, double v) { c.run.duration = v; }},
      {"touchdown_gap", "|axial gap| at which the rim touches a pole face, in (default XBARO)", "in", ParameterRange::kPositive,
       [](const C& c) { return c.run.touchdown_gap * kIn; }, [](C& c, double v) { c.run.touchdown_gap = v / kIn; }},
      {"max_samples", "work bound: a run estimated to take more controller samples than this is refused", "samples",
       ParameterRange::kPositive, [](const C& c) { return c.run.max_samples; }, [](C& c, double v) { c.run.max_samples = v; }},
      // Warp.
      {"axial_warp", "WAL: axial 2/rev rim warp amplitude, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.plant.warp.axial_amplitude * kIn; },
       [](C& c, double v) { c.plant.warp.axial_amplitude = v / kIn; }},
      {"radial_warp", "WRL: radial 3/rev rim warp amplitude, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.plant.warp.radial_amplitude * kIn; },
       [](C& c, double v) { c.plant.warp.radial_amplitude = v / kIn; }},
      {"axial_warp_phase", "phase added to 2*TH3 in the axial warp, deg (listing: 0)", "deg", ParameterRange::kFinite,
       [](const C& c) { return c.plant.warp.axial_phase / kDegree; },
       [](C& c, double v) { c.plant.warp.axial_phase = v * kDegree; }},
      {"radial_warp_phase", "phase added to 3*TH3 in the radial warp, deg (listing: 0)", "deg", ParameterRange::kFinite,
       [](const C& c) { return c.plant.warp.radial_phase / kDegree; },
       [](C& c, double v) { c.plant.warp.radial_phase = v * kDegree; }},
  };
}

// The parameters of the PD controller, its set points and current limits.
std::vector<CaseParameter> controller_parameters() {
  return {
      // Controller.
      {"kaa", "KAA: axial position gain, A/ft", "A/ft", ParameterRange::kNonNegative,
       [](const C& c) { return c.controller.axial_position_gain; },
       [](C& c, double v) { c.controller.axial_position_gain = v; }},
      {"kar", "KAR: axial rate gain, A*s/ft", "A*s/ft", ParameterRange::kNonNegative,
       [](const C& c) { return c.controller.axial_rate_gain; },
       [](C& c, double v) { c.controller.axial_rate_gain = v; }},
      {"kra", "KRA: radial position gain, A/ft", "A/ft", ParameterRange::kNonNegative,
       [](const C& c) { return c.controller.radial_position_gain; },
       [](C& c, double v) { c.controller.radial_position_gain = v; }},
      {"krr", "KRR: radial rate gain, A*s/ft", "A*s/ft", ParameterRange::kNonNegative,
       [](const C& c) { return c.controller.radial_rate_gain; },
       [](C& c, double v) { c.controller.radial_rate_gain = v; }},
      {"set_point", "SPA=SPB=SPC: axial position set point of all stations, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.controller.set_point[0] * kIn; },
       [](C& c, double v) { c.controller.set_point = {v / kIn, v / kIn, v / kIn}; }},
      {"set_point_a", "SPA: set point of station A, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.controller.set_point[0] * kIn; },
       [](C& c, double v) { c.controller.set_point[0] = v / kIn; }},
      {"set_point_b", "SPB: set point of station B, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.controller.set_point[1] * kIn; },
       [](C& c, double v) { c.controller.set_point[1] = v / kIn; }},
      {"set_point_c", "SPC: set point of station C, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.controller.set_point[2] * kIn; },
       [](C& c, double v) { c.controller.set_point[2] = v / kIn; }},
      {"set_point_step_a", "step added to SPA at TIME = 0 (after the equilibrium is set), in [not in the listing]", "in",
       ParameterRange::kFinite, [](const C& c) { return c.run.set_point_step[0] * kIn; },
       [](C& c, double v) { c.run.set_point_step[0] = v / kIn; }},
      {"set_point_step_b", "step added to SPB at TIME = 0, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.run.set_point_step[1] * kIn; },
       [](C& c, double v) { c.run.set_point_step[1] = v / kIn; }},
      {"set_point_step_c", "step added to SPC at TIME = 0, in", "in", ParameterRange::kFinite,
       [](const C& c) { return c.run.set_point_step[2] * kIn; },
       [](C& c, double v) { c.run.set_point_step[2] = v / kIn; }},
      {"pilim", "PILIM: power-driver positive current limit, A", "A", ParameterRange::kPositive,
       [](const C& c) { return c.controller.positive_current_limit; },
       [](C& c, double v) { c.controller.positive_current_limit = v; }},
      {"nilim", "NILIM: power-driver negative current limit, A", "A", ParameterRange::kNegative,
       [](const C& c) { return c.controller.negative_current_limit; },
       [](C& c, double v) { c.controller.negative_current_limit = v; }},
      {"crlim", "CRLIM: power-supply limit on the sum of |currents|, A", "A", ParameterRange::kPositive,
       [](const C& c) { return c.controller.supply_current_limit; },
       [](C& c, double v) { c.controller.supply_current_limit = v; }},
  };
}

// The parameters of the bearings and the rim.
std::vector<CaseParameter> bearing_and_rim_parameters() {
  return {
      // Bearings.
      {"k1", "K1: axial electromagnet constant, lb*ft^2/A^2", "lb*ft^2/A^2", ParameterRange::kPositive,
       [](const C& c) { return c.plant.bearing.axial_force_constant; },
       [](C& c, double v) { c.plant.bearing.axial_force_constant = v; }},
      {"bias_current", "IBIAS: equivalent permanent-magnet bias current, A", "A", ParameterRange::kNonNegative,
       [](const C& c) { return c.plant.bearing.bias_current; },
       [](C& c, double v) { c.plant.bearing.bias_current = v; }},
      {"nominal_gap", "XBARO: equivalent nominal bearing gap, in (also sets --touchdown-gap unless given)", "in",
       ParameterRange::kPositive, [](const C& c) { return c.plant.bearing.nominal_gap * kIn; },
       [](C& c, double v) { c.plant.bearing.nominal_gap = v / kIn; }},
      {"krb", "KRB: radial electromagnet gain, lb/A", "lb/A", ParameterRange::kNonNegative,
       [](const C& c) { return c.plant.bearing.radial_current_gain; },
       [](C& c, double v) { c.plant.bearing.radial_current_gain = v; }},
      {"krm", "KRM: radial permanent-magnet (negative) stiffness, lb/ft", "lb/ft", ParameterRange::kFinite,
       [](const C& c) { return c.plant.bearing.radial_stiffness; },
       [](C& c, double v) { c.plant.bearing.radial_stiffness = v; }},
      // Rim.
      {"mass", "M: rim mass, slug", "slug", ParameterRange::kPositive, [](const C& c) { return c.plant.rim.mass; },
       [](C& c, double v) { c.plant.rim.mass = v; }},
      {"gravity", "g: WEIGHT = M*g, ft/s^2", "ft/s^2", ParameterRange::kNonNegative, [](const C& c) { return c.plant.rim.gravity; },
       [](C& c, double v) { c.plant.rim.gravity = v; }},
      {"inertia_transverse", "INA1 = INA2: transverse moment of inertia, slug*ft^2", "slug*ft^2", ParameterRange::kPositive,
       [](const C& c) { return c.plant.rim.inertia_transverse; },
       [](C& c, double v) { c.plant.rim.inertia_transverse = v; }},
      {"inertia_polar", "INA3: polar moment of inertia, slug*ft^2", "slug*ft^2", ParameterRange::kPositive,
       [](const C& c) { return c.plant.rim.inertia_polar; }, [](C& c, double v) { c.plant.rim.inertia_polar = v; }},
      {"rim_radius", "RM: rim radius, in", "in", ParameterRange::kPositive, [](const C& c) { return c.plant.rim.radius * kIn; },
       [](C& c, double v) { c.plant.rim.radius = v / kIn; }},
      {"spin_torque", "T3: spin motor torque, lb*ft", "lb*ft", ParameterRange::kFinite, [](const C& c) { return c.plant.spin_torque; },
       [](C& c, double v) { c.plant.spin_torque = v; }},
  };
}

}  // namespace

const std::vector<CaseParameter>& case_parameters() {
  static const std::vector<CaseParameter> table = [] {
    std::vector<CaseParameter> all = run_and_warp_parameters();
    for (auto group : {controller_parameters, bearing_and_rim_parameters}) {
      std::vector<CaseParameter> more = group();
      all.insert(all.end(), more.begin(), more.end());
    }
    return all;
  }();
  return table;
}

namespace {

std::string normalized(std::string_view key) {
  std::string s(key);
  for (char& ch : s)
    if (ch == '-') ch = '_';
  return s;
}

std::string prefix(const std::string& where, std::string_view key) { return where.empty() ? std::string(key) : where; }

}  // namespace

const CaseParameter* find_case_parameter(std::string_view key) {
  const std::string k = normalized(key);
  for (const CaseParameter& p : case_parameters())
    if (k == p.key) return &p;
  return nullptr;
}

std::vector<std::string> case_keys() {
  std::vector<std::string> keys;
  for (const CaseParameter& p : case_parameters()) keys.push_back(p.key);
  keys.insert(keys.end(), {"integrator", "substeps", "fix_radial", "warp_harmonics", "trig"});
  return keys;
}

const char* range_text(ParameterRange r) {
  switch (r) {
    case ParameterRange::kFinite: return "a finite number";
    case ParameterRange::kPositive: return "a finite number > 0";
    case ParameterRange::kNonNegative: return "a finite number >= 0";
    case ParameterRange::kNegative: return "a finite number < 0";
  }
  return "";
}

bool in_range(ParameterRange r, double v) {
  if (!std::isfinite(v)) return false;
  switch (r) {
    case ParameterRange::kFinite: return true;
    case ParameterRange::kPositive: return v > 0.0;
    case ParameterRange::kNonNegative: return v >= 0.0;
    case ParameterRange::kNegative: return v < 0.0;
  }
  return false;
}

std::string describe_value(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool is_controller_parameter(std::string_view key) { return key.find('.') != std::string_view::npos; }

void set_case_parameter(SimulationCase& c, std::string_view key, double value, const std::string& where) {
  if (is_controller_parameter(key)) {
    // A controller block's field by name (axial.notch.frequency), file units.
    if (!c.controller_blocks)
      throw ParameterError(prefix(where, key) +
                           ": a controller block parameter, but the case has no controller table "
                           "([controller.axial] / [controller.radial] in its case file)");
    if (!std::isfinite(value))
      throw ParameterError(prefix(where, key) + " = " + describe_value(value) + " is out of range: must be a finite number");
    std::string why;
    if (!c.controller_blocks->set(std::string(key), value, &why)) throw ParameterError(prefix(where, key) + ": " + why);
    return;
  }
  const CaseParameter* p = find_case_parameter(key);
  if (!p) {
    std::string known;
    for (const auto& k : case_keys()) known += (known.empty() ? "" : ", ") + k;
    throw ParameterError(prefix(where, key) + ": unknown parameter (known: " + known + ")");
  }
  if (!in_range(p->range, value))
    throw ParameterError(prefix(where, key) + " = " + describe_value(value) + " is out of range: must be " +
                         range_text(p->range) + " (" + p->description + ")");
  const bool nominal_gap_sets_touchdown =
      std::string_view(p->key) == "nominal_gap" && c.run.touchdown_gap == c.plant.bearing.nominal_gap;
  p->set(c, value);
  if (nominal_gap_sets_touchdown) c.run.touchdown_gap = c.plant.bearing.nominal_gap;
  follow_case_gains(c);  // blocks whose gains follow KAA, KAR, KRA, KRR
}

double get_case_parameter(const SimulationCase& c, std::string_view key) {
  if (is_controller_parameter(key)) {
    const std::optional<double> v =
        c.controller_blocks ? c.controller_blocks->get(std::string(key)) : std::optional<double>{};
    if (!v) throw ParameterError(std::string(key) + ": unknown controller block parameter");
    return *v;
  }
  const CaseParameter* p = find_case_parameter(key);
  if (!p) throw ParameterError(std::string(key) + ": unknown parameter");
  return p->get(c);
}

void set_integrator(SimulationCase& c, std::string_view name, const std::string& where) {
  if (name == "ab2")
    c.run.integrator = Integrator::kAdamsBashforth2;
  else if (name == "rk4")
    c.run.integrator = Integrator::kRungeKutta4;
  else
    throw ParameterError(where + " = '" + std::string(name) + "' is not an integrator: must be ab2 or rk4");
}

void set_trigonometry(SimulationCase& c, std::string_view name, const std::string& where) {
  if (name == "library")
    c.plant.warp.trigonometry = Trigonometry::kLibrary;
  else if (name == "polynomial")
    c.plant.warp.trigonometry = Trigonometry::kPolynomial;
  else
    throw ParameterError(where + " = '" + std::string(name) + "' is not a trigonometry: must be library or polynomial");
}

const char* trigonometry_name(Trigonometry trigonometry) {
  return trigonometry == Trigonometry::kPolynomial ? "polynomial" : "library";
}

void set_substeps(SimulationCase& c, double v, const std::string& where) {
  if (!(std::isfinite(v) && v >= 1.0 && v <= 10000.0 && v == std::floor(v)))
    throw ParameterError(where + " = " + describe_value(v) + " is out of range: must be a whole number in 1..10000");
  c.run.substeps = static_cast<int>(v);
}

void add_warp_harmonic(SimulationCase& c, double order, double amplitude_in, double phase_deg,
                       const std::string& where) {
  if (!(order >= 1 && order <= kMaxWarpOrder && order == std::floor(order)))
    throw ParameterError(where + ": order " + describe_value(order) + " is out of range: a whole number 1..8");
  if (!std::isfinite(amplitude_in) || !std::isfinite(phase_deg))
    throw ParameterError(where + ": amplitude and phase must be finite numbers");
  WarpParameters& w = c.plant.warp;
  if (w.harmonic_count >= WarpParameters::kMaxHarmonics) throw ParameterError(where + ": at most 4 extra harmonics");
  w.harmonics[w.harmonic_count++] = {static_cast<int>(order), amplitude_in / kIn, phase_deg * kDegree};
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
      throw ParameterError(where + ": '" + cell + "' is not a finite number (give ORDER,AMPLITUDE_IN,PHASE_DEG)");
    v.push_back(x);
  }
  if (v.size() != 3) throw ParameterError(where + ": give ORDER,AMPLITUDE_IN,PHASE_DEG");
  add_warp_harmonic(c, v[0], v[1], v[2], where);
}

}  // namespace amcd
