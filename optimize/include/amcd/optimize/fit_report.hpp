/// \file
/// A warp fit as a user states it (the names of `amcd fit-warp`'s options and the Python
/// module's keywords), turned into validated WarpFitOptions, and the report
/// `amcd fit-warp --json` writes. Shared by every door.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

/// Validated options for fit_warp(); throws std::invalid_argument naming the field
/// (fit, harmonics, noise, noise_current, noise_relative, threads, max_iterations).
WarpFitOptions make_fit_options(const FitRequest& request);

/// The `amcd fit-warp --json` report.
nlohmann::json to_json(const WarpFitResult& result);

}  // namespace amcd::optimize
