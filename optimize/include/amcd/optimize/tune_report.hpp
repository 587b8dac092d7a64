/// \file
/// A tuning as a user states it (the names of `amcd tune`'s options and the Python module's
/// keywords), turned into validated TuneOptions, and the report `amcd tune --json` writes.
/// Shared by every door so none decides anything of its own.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amcd/optimize/tuner.hpp"

namespace amcd::optimize {

/// A tuning's options as a user gives them (unchecked; make_tune_options validates).
struct TuneRequest {
  std::vector<std::string> tune;           ///< design variables: kaa, kar, kra, krr, set_point or set_point_a/_b/_c
  std::string objective = "gprms";         ///< gprms|gppp|saturation|crbar|cru, "gprms=1,cru=1e-4", or placement
  std::string bounds;                      ///< "kaa=3000:12000,kar=10:80" (report units)
  std::string algorithm = "halton+pattern";  ///< GLOBAL+LOCAL, GLOBAL or LOCAL (parse_algorithm)
  int max_evaluations = 200;               ///< 1..1e6, all threads
  double max_time = 0.0;                   ///< s, 0: no limit
  unsigned seed = 1;                       ///< the minimizer's seed
  int threads = 0;                         ///< 0: all cores
  double global_fraction = 0.6;            ///< (0, 1)
  bool no_saturation = false;              ///< require saturation_pct == 0
  bool allow_supply_limit = false;         ///< drop CRU < CRLIM
  double z_margin = 0.0;                   ///< [0, 1)
  std::string iso_zone = "A";              ///< A, B, C, D or none
  linearize::IsoZoneLimits zones;          ///< the ISO zones' limits
  int linear_points = 5;                   ///< 1..1000
  double target_damping = NAN;             ///< placement
  double target_frequency = NAN;           ///< placement, Hz
  bool early_stop = true;                  ///< stop beaten candidates' runs (TuneOptions::early_stop)
  int batch = 0;                           ///< batch simulator lanes (TuneOptions::batch): 0 natural, 1..16
  std::string search_trig = "polynomial";  ///< the search's sin/cos: polynomial or library
};

/// Validated options for tune(); throws std::invalid_argument naming the field
/// (tune, objective, bounds, max_evaluations, ...) and its range.
TuneOptions make_tune_options(const SimulationCase& base, const TuneRequest& request);

/// The `amcd tune --json` report.
nlohmann::json to_json(const TuneResult& result, const TuneOptions& options, const TuneRequest& request);

}  // namespace amcd::optimize
