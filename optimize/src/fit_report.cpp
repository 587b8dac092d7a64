#include "amcd/optimize/fit_report.hpp"

#include "amcd/model/errors.hpp"

#include <optional>
#include <stdexcept>

namespace amcd::optimize {

using nlohmann::json;

WarpFitOptions make_fit_options(const FitRequest& q) {
  WarpFitOptions w;
  w.fit_axial = false;
  for (const std::string& item : q.fit) {
    if (item == "axial") w.fit_axial = true;
    else if (item == "radial") w.fit_radial = true;
    else if (item == "phase" || item == "phases") w.fit_phase = true;
    else if (item == "offsets" || item == "offset") w.fit_offsets = true;
    else throw InputError("fit: '" + item + "' is not known: give axial, radial, phase, offsets (comma-separated)");
  }
  if (q.fit_phase) w.fit_phase = true;
  w.harmonics = q.harmonics;
  // NaN: not given (the noise is then estimated); any other value is the option's (IsValid checks it).
  auto given = [](double v) { return std::isnan(v) ? std::optional<double>{} : std::optional<double>{v}; };
  w.noise = given(q.noise);
  w.noise_current = given(q.noise_current);
  w.noise_relative = given(q.noise_relative);
  w.rpm_initial_given = q.rpm_initial_given;
  w.threads = q.threads;
  w.max_iterations = q.max_iterations;
  if (std::string why; !w.IsValid(&why)) throw InputError(why);  // the options' ranges, checked once
  return w;
}

json to_json(const WarpFitResult& r) {
  json j;
  for (const auto& p : r.parameters) {
    j[p.name] = p.value;
    j[p.name + "_stddev"] = p.stddev ? json(*p.stddev) : json(nullptr);
  }
  j["residual_rms"] = r.residual_rms;
  j["residual_rms_raw"] = r.residual_rms_raw;
  j["evaluations"] = r.evaluations;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["linear_solver"] = r.linear_solver;
  j["noise_estimated"] = r.noise_estimated;
  json start, noise, runs_json = json::array();
  for (const auto& p : r.parameters) start[p.name] = p.start;
  j["start"] = start;
  for (const auto& [name, sigma] : r.noise) noise[name] = sigma;
  j["noise"] = noise;
  j["units"] = "amplitudes and offsets in inches, phases in degrees";
  if (r.covariance_ok) {
    json corr = json::array();
    for (int a = 0; a < r.correlation.rows(); ++a) {
      json row = json::array();
      for (int b = 0; b < r.correlation.cols(); ++b) row.push_back(r.correlation(a, b));
      corr.push_back(row);
    }
    j["correlation"] = {{"names", r.correlation_names}, {"matrix", corr}};
  } else {
    j["correlation"] = nullptr;
    j["covariance_note"] = r.covariance_note;
  }
  for (const auto& run : r.runs) {
    json offsets;
    for (const auto& p : run.offsets) {
      offsets[p.name] = p.value;
      offsets[p.name + "_stddev"] = p.stddev ? json(*p.stddev) : json(nullptr);
    }
    runs_json.push_back({{"file", run.path},
                         {"kind", run.kind == DataKind::kIntervals ? "intervals" : "history"},
                         {"columns", run.columns},
                         {"rpm_initial", run.rpm_initial},
                         {"rpm_final", run.rpm_final},
                         {"residual_rms_raw", run.residual_rms},
                         {"offsets", offsets}});
  }
  j["runs"] = runs_json;
  return j;
}

json to_json(const WarpFitResult& result, const FitRequest& request) {
  json j = to_json(result);
  j["request"] = request_json(request);
  return j;
}

}  // namespace amcd::optimize
