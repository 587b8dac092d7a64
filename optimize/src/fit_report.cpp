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
  if (w.fit_phase && !w.fit_axial && !w.fit_radial)
    throw InputError("fit phase frees the phases of the fitted amplitudes: add axial or radial");
  for (int order : q.harmonics) {
    if (order < 1 || order > 8 || order == 2)
      throw InputError("harmonics: '" + std::to_string(order) +
                                  "' must be an order 1..8 other than 2 (2/rev is axial_warp)");
    w.harmonics.push_back(order);
  }
  if (!w.fit_axial && !w.fit_radial && w.harmonics.empty()) throw InputError("fit: nothing to fit");
  auto noise = [](double v, const char* name) {
    if (std::isnan(v)) return std::optional<double>{};
    if (!(std::isfinite(v) && v > 0.0)) throw InputError(std::string(name) + " must be finite and > 0");
    return std::optional<double>{v};
  };
  w.noise = noise(q.noise, "noise (in)");
  w.noise_current = noise(q.noise_current, "noise_current (A)");
  w.noise_relative = noise(q.noise_relative, "noise_relative");
  w.rpm_initial_given = q.rpm_initial_given;
  if (q.threads < 0 || q.threads > 1024) throw InputError("threads must be in 0..1024 (0: all cores)");
  if (q.max_iterations < 1 || q.max_iterations > 10000) throw InputError("max_iterations must be in 1..10000");
  w.threads = q.threads;
  w.max_iterations = q.max_iterations;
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

}  // namespace amcd::optimize
