/// \file
/// A warp fit as a user states it (the names of `amcd fit-warp`'s options and the Python
/// module's keywords), turned into validated WarpFitOptions, and the report
/// `amcd fit-warp --json` writes. Shared by every door.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "amcd/optimize/request_fields.hpp"
#include "amcd/optimize/warp_fit.hpp"

namespace amcd::optimize {

/// A warp fit's options as a user gives them (unchecked; make_fit_options validates).
struct FitRequest {
  std::vector<std::string> fit{"axial"};  ///< what to fit: axial, radial, phase, offsets
  std::vector<int> harmonics;             ///< extra axial orders 1..8 other than 2
  bool fit_phase = false;                 ///< same as "phase" in fit
  double noise = NAN;                     ///< sigma of the gap columns, in (NaN: estimated)
  double noise_current = NAN;             ///< sigma of CRBAR, A (NaN: not given)
  double noise_relative = NAN;            ///< sigma = this * |measured| (NaN: not given)
  bool rpm_initial_given = false;         ///< start from the case's rpm_initial, not the data's first RPM
  int threads = 0;                        ///< 0..1024, 0: all cores
  int max_iterations = 50;                ///< 1..10000
};

/// Calls `visit(const RequestField&, field&)` for every FitRequest field, in the order the
/// command line's help and the Python keywords list them. Request: FitRequest, const or not.
template <class Request, class Visitor>
  requires std::is_same_v<std::remove_const_t<Request>, FitRequest>
void visit_fields(Request& q, Visitor&& visit) {
  visit({"fit", "free parameters: axial, radial, phase (of the free amplitudes), offsets (per sensor, histories)", "Fit"},
        q.fit);
  visit({"fit_phase", "also fit the phases of the fitted amplitudes (the same as adding phase to fit)", "Fit"},
        q.fit_phase);
  visit({"harmonics", "extra axial warp harmonics to fit, orders 1..8 except 2 (2/rev is axial_warp), e.g. 1,3", "Fit"},
        q.harmonics);
  visit({"noise", "measurement noise (standard deviation) of the gap columns, in (not given: estimated)", "Fit"},
        q.noise);
  visit({"noise_current", "noise of CRBAR, A", "Fit"}, q.noise_current);
  visit({"noise_relative",
         "noise as a fraction of each value (e.g. 0.02; taken of the fitted model's values in a second pass)", "Fit"},
        q.noise_relative);
  visit({"rpm_initial_given",
         "start from the case's rpm_initial instead of the data's first RPM (the command line: --rpm-initial given)",
         "Fit", "", false},
        q.rpm_initial_given);
  visit({"threads", "threads for the perturbed simulations, 0..1024 (0: all cores)", "Fit"}, q.threads);
  visit({"max_iterations", "Ceres iterations, 1..10000", "Fit"}, q.max_iterations);
}

/// Validated options for fit_warp(); throws std::invalid_argument naming the field
/// (fit, harmonics, noise, noise_current, noise_relative, threads, max_iterations).
WarpFitOptions make_fit_options(const FitRequest& request);

/// The `amcd fit-warp --json` report.
nlohmann::json to_json(const WarpFitResult& result);

/// The `amcd fit-warp --json` report with the request it answers (`request`: every field).
nlohmann::json to_json(const WarpFitResult& result, const FitRequest& request);

}  // namespace amcd::optimize
