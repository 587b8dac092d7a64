#include "amcd/optimize/tune_report.hpp"

#include "amcd/model/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "amcd/linearize/report.hpp"
#include "amcd/model/case_parameters.hpp"

namespace amcd::optimize {

using nlohmann::json;

namespace {

// A metric's speed band must meet the case's rpm range (a constant-speed run: its rpm).
void check_band(const MetricSpec& m, const SimulationCase& c, const char* option) {
  const double a = c.run.rpm_initial, b = c.run.duration > 0 ? c.run.rpm_initial : c.run.rpm_final;
  if (std::string why = band_problem(m, std::min(a, b), std::max(a, b)); !why.empty())
    throw InputError(std::string(option) + ": " + why);
}

}  // namespace

TuneOptions make_tune_options(const SimulationCase& base, const TuneRequest& q) {
  TuneOptions t;
  std::string list;
  for (const auto& name : q.tune) list += (list.empty() ? "" : ",") + name;
  t.variables = parse_design_variables(list, &base);
  if (!q.bounds.empty()) apply_bounds(q.bounds, t.variables);
  for (const DesignVariable& v : t.variables)
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper)))
      throw InputError("tune: " + v.name + " is 0 in the case, which gives no scale for its bounds: give them, "
                                  "--bounds " + v.name + "=LOWER:UPPER");
  t.placement = q.objective == "placement";
  if (!t.placement) t.objective = parse_objective(q.objective);
  parse_algorithm(q.algorithm, t.minimizer);
  if (t.placement) {
    if (!(std::isfinite(q.target_damping) && q.target_damping > 0.0 && q.target_damping < 1.5))
      throw InputError("objective placement needs target_damping Z with 0 < Z < 1.5");
    if (!(std::isfinite(q.target_frequency) && q.target_frequency > 0.0 && q.target_frequency < 0.25 / base.run.time_step))
      throw InputError("objective placement needs target_frequency HZ with 0 < HZ < 1/(4 dt)");
    // The NLopt search's settings mean nothing to the Ceres fit: refused rather than ignored.
    const TuneRequest defaults;
    const char* search_setting = q.algorithm != defaults.algorithm               ? "algorithm"
                                 : q.max_evaluations != defaults.max_evaluations ? "max_evaluations"
                                 : q.max_time != defaults.max_time               ? "max_time"
                                 : q.seed != defaults.seed                       ? "seed"
                                 : q.global_fraction != defaults.global_fraction ? "global_fraction"
                                                                                 : nullptr;
    if (search_setting)
      throw InputError(std::string(search_setting) +
                                  " applies to the NLopt search, not to objective placement (a Ceres least-squares fit)");
    t.targets = {q.target_damping, q.target_frequency};
    t.objective = parse_objective("gprms");  // reported alongside; placement itself is the least-squares fit
  }
  if (!t.placement && (std::isfinite(q.target_damping) || std::isfinite(q.target_frequency)))
    throw InputError("target_damping and target_frequency apply to objective placement only (objective is " +
                                q.objective + ")");
  const std::string& z = q.iso_zone;
  if (z != "A" && z != "B" && z != "C" && z != "D" && z != "none")
    throw InputError("iso_zone must be A, B, C, D or none");
  t.minimizer.max_evaluations = q.max_evaluations;
  t.early_stop = q.early_stop;
  t.batch = q.batch;
  if (q.search_trig == "polynomial") t.search_trigonometry = Trigonometry::kPolynomial;
  else if (q.search_trig == "library") t.search_trigonometry = Trigonometry::kLibrary;
  else throw InputError("search_trig '" + q.search_trig + "' is not known: polynomial or library");
  t.minimizer.max_time = q.max_time;
  t.minimizer.seed = q.seed;
  t.minimizer.threads = q.threads;
  t.minimizer.global_fraction = q.global_fraction;
  t.constraints.requirements = parse_requirements(q.require);
  for (const Requirement& r : t.constraints.requirements) check_band(r.metric, base, "require");
  for (const MetricSpec& m : t.objective.station_metrics()) check_band(m, base, "objective");
  t.constraints.no_saturation = q.no_saturation;
  t.constraints.cru_below_crlim = !q.allow_supply_limit;
  t.constraints.z_margin = q.z_margin;
  t.constraints.iso_zone = z == "none" || z == "D" ? 0 : z[0];
  t.constraints.zone_limits = q.zones;
  t.constraints.linear_points = q.linear_points;
  // The options' own ranges (TuneOptions::IsValid, MinimizerOptions::IsValid), checked once.
  if (std::string why; !t.IsValid(&why)) throw InputError(why);
  return t;
}

namespace {

json metrics_json(const Candidate& k) {
  if (!k.simulated) return json(nullptr);
  const Metrics& m = k.metrics;
  json j = {{"gprms", m.gprms}, {"gppp", m.gppp}, {"saturation_pct", m.saturation_pct}, {"crbar", m.crbar},
            {"cru", m.cru}, {"touchdown", m.touchdown}};
  for (const auto& [name, value] : m.named) j[name] = std::isfinite(value) ? json(value) : json(nullptr);
  return j;
}

// Each requirement with the baseline's and the tuned candidate's values and verdicts.
json requirements_json(const TuneResult& r, const TuneOptions& t) {
  json out = json::array();
  auto value = [](const Candidate& k, const Requirement& q) {
    if (!k.simulated) return json(nullptr);
    const double v = k.metrics.value(q.metric.name);
    return std::isfinite(v) ? json(v) : json(nullptr);
  };
  auto met = [](const Candidate& k, const Requirement& q) {
    return k.simulated && !k.stopped_early && q.met(k.metrics);
  };
  for (const Requirement& q : t.constraints.requirements)
    out.push_back({{"metric", q.metric.name}, {"limit", q.limit}, {"unit", q.metric.unit},
                   {"baseline", value(r.baseline, q)}, {"tuned", value(r.tuned, q)},
                   {"met", {{"baseline", met(r.baseline, q)}, {"tuned", met(r.tuned, q)}}}});
  return out;
}

json values_json(const SimulationCase& c, const std::vector<DesignVariable>& tuned) {
  json j;
  for (const auto& name : reported_variables()) j[name] = get_variable(c, name);
  for (const DesignVariable& v : tuned)  // controller block fields, by name
    if (is_controller_parameter(v.name)) j[v.name] = get_variable(c, v.name);
  return j;
}

}  // namespace

std::string design_bounds_help() {
  std::string s = "bounds of the tuned variables, NAME=LOWER:UPPER,... [defaults:";
  for (const auto& v : design_variables()) {
    char b[96];
    std::snprintf(b, sizeof b, " %s %g:%g", v.name.c_str(), v.lower, v.upper);
    s += b;
  }
  return s + " (gains A/ft, A*s/ft; set points in)]";
}

json to_json(const TuneResult& r, const TuneOptions& t, const TuneRequest& q) {
  json j;
  j["tuned"] = values_json(r.tuned.c, t.variables);
  j["baseline"] = values_json(r.baseline.c, t.variables);
  j["metrics"] = {{"baseline", metrics_json(r.baseline)}, {"tuned", metrics_json(r.tuned)}};
  j["objective"] = t.placement ? "placement" : t.objective.describe();
  j["objective_value"] = {{"baseline", r.baseline.simulated ? json(r.baseline.objective) : json(nullptr)},
                          {"tuned", r.tuned.simulated ? json(r.tuned.objective) : json(nullptr)}};
  j["feasible"] = {{"baseline", r.baseline.feasible}, {"tuned", r.tuned.feasible}};
  j["infeasible_reason"] = {{"baseline", r.baseline.reason}, {"tuned", r.tuned.reason}};
  j["linear"] = {{"baseline", {{"max_abs_z", r.baseline.max_abs_z}, {"worst_sensitivity_peak", r.baseline.worst_peak}}},
                 {"tuned", {{"max_abs_z", r.tuned.max_abs_z}, {"worst_sensitivity_peak", r.tuned.worst_peak}}}};
  json vars = json::array();
  for (const auto& v : t.variables) {
    json bound = nullptr;  // "lower" or "upper" when the tuned value ended on that bound
    for (const VariableOnBound& b : r.on_bound)
      if (b.name == v.name) bound = b.bound;
    vars.push_back({{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}, {"on_bound", bound}});
  }
  j["tuned_variables"] = vars;
  json on_bound = json::array();  // the tuned variables that ended on a bound of the search
  for (const VariableOnBound& b : r.on_bound)
    on_bound.push_back({{"name", b.name}, {"bound", b.bound}, {"value", b.value}, {"limit", b.limit}});
  j["on_bound"] = on_bound;
  // Tuned variables the objective and the requirements did not depend on (the probe's runs).
  json independent = json::array();
  for (const IndependentVariable& v : r.independent)
    independent.push_back({{"name", v.name}, {"baseline", v.baseline}, {"probe", v.probe}});
  j["independent_variables"] = independent;
  j["probe_runs"] = r.probe_runs;
  j["algorithm"] = r.method;
  j["evaluations"] = r.evaluations;
  j["nonlinear_runs"] = r.nonlinear_runs;
  j["linear_rejections"] = r.linear_rejections;
  j["seconds"] = r.seconds;
  j["threads"] = r.threads;
  j["seed"] = q.seed;
  j["search_trig"] = q.search_trig;
  j["batch_lanes"] = r.batch_lanes;
  j["stopped_by_time"] = r.stopped_by_time;
  // Early stop of beaten candidates: runs ended once their running objective passed the best.
  j["early_stop"] = {{"enabled", t.early_stop}, {"runs_stopped", r.stopped_early}, {"samples_saved", r.samples_saved}};
  j["constraints"] = {{"no_touchdown", true},
                      {"no_saturation", t.constraints.no_saturation},
                      {"cru_below_crlim", t.constraints.cru_below_crlim},
                      {"z_margin", t.constraints.z_margin},
                      {"iso_zone", q.iso_zone},
                      {"linear_points", t.constraints.linear_points},
                      {"requirements", requirements_json(r, t)}};
  j["request"] = request_json(q);
  if (t.placement) j["placement_targets"] = {{"damping", t.targets.damping}, {"frequency_hz", t.targets.frequency_hz}};
  return j;
}

}  // namespace amcd::optimize
