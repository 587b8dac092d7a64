/// \file
/// A tuning as a user states it (the names of `amcd tune`'s options and the Python module's
/// keywords), turned into validated TuneOptions, and the report `amcd tune --json` writes.
/// Shared by every door so none decides anything of its own.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "amcd/optimize/request_fields.hpp"
#include "amcd/optimize/tuner.hpp"

namespace amcd::optimize {

/// A tuning's options as a user gives them (unchecked; make_tune_options validates).
struct TuneRequest {
  std::vector<std::string> tune;           ///< design variables: kaa, kar, kra, krr, set_point or set_point_a/_b/_c
  std::string objective = "gprms";         ///< gprms|gppp|saturation|crbar|cru, a station metric, "gprms=1,cru=1e-4", or placement
  std::string require;                     ///< requirements "gap.radial.*.pp<=0.006,current.supply.peak<=16"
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

/// The help of TuneRequest::bounds: the form and every design variable's default bounds.
std::string design_bounds_help();

/// Calls `visit(const RequestField&, field&)` for every TuneRequest field, in the order the
/// command line's help and the Python keywords list them. Request: TuneRequest, const or not.
template <class Request, class Visitor>
  requires std::is_same_v<std::remove_const_t<Request>, TuneRequest>
void visit_fields(Request& q, Visitor&& visit) {
  visit({"tune",
         "design variables, the case-file keys (dashes or underscores): kaa, kar, kra, krr (A/ft, A*s/ft), "
         "set_point (all stations) or set_point_a, set_point_b, set_point_c (in); with controller tables in the case "
         "file, any block field by name, GROUP[.STATION].BLOCK.FIELD, e.g. axial.notch.frequency, axial.pd.kar, "
         "radial.pid.ki (default bounds from its value: a third to three times, gains as kaa..krr, phases -180:180 deg)",
         "Tuning", "", true, true},
        q.tune);
  visit({"objective",
         "gprms|gppp|saturation|crbar|cru, any station metric (gap.axial|radial.A|B|C|*.mean|rms|min|max|pp in, "
         "current.axial|radial.A|B|C|*.rms|peak, current.supply.rms|peak A, each optionally @RPM_LOW:RPM_HIGH), a "
         "weighted sum such as gprms=1,cru=0.0001 or gap.radial.*.pp=1,current.supply.peak=0.0005 (weights in the "
         "metrics' units), or placement",
         "Tuning"},
        q.objective);
  visit({"bounds", design_bounds_help(), "Tuning"}, q.bounds);
  visit({"algorithm", known_algorithms(), "Tuning"}, q.algorithm);
  visit({"max_evaluations", "candidate evaluations, all threads, 1..1000000", "Tuning"}, q.max_evaluations);
  visit({"max_time", "stop after S seconds (0: no limit; results then depend on the machine)", "Tuning"}, q.max_time);
  visit({"seed", "seed of the stochastic algorithms (thread t uses seed + t)", "Tuning"}, q.seed);
  visit({"threads", "worker threads, 0..1024 (0: all cores)", "Tuning"}, q.threads);
  visit({"global_fraction", "share of the evaluations for the global stage, (0, 1)", "Tuning"}, q.global_fraction);
  visit({"no_saturation", "constraint: no driver saturation (CNG + CPS = 0 in every interval)", "Constraints"},
        q.no_saturation);
  visit({"allow_supply_limit", "drop the constraint CRU < CRLIM", "Constraints"}, q.allow_supply_limit);
  visit({"require",
         "constraints on the nonlinear run's metrics, METRIC<=VALUE,... (the objective's metrics, the value in the "
         "metric's unit), e.g. gap.radial.*.pp<=0.006,current.supply.peak@0:300<=16; a run that exceeds one that "
         "can only grow (rms, pp, peak, max) is stopped there",
         "Constraints"},
        q.require);
  visit({"z_margin", "constraint: sampled closed loop max |z| <= 1 - M over the run's rpm range, [0, 1)",
         "Constraints"},
        q.z_margin);
  visit({"iso_zone", "constraint: tuned loops' sensitivity peaks within ISO 14839-3 zone A, B, C (D or none: off)",
         "Constraints"},
        q.iso_zone);
  visit({"iso_ab", "ISO 14839-3 zone A/B limit of the peak sensitivity |S| (3 = 9.5 dB)", "Constraints"}, q.zones.ab);
  visit({"iso_bc", "ISO 14839-3 zone B/C limit (4 = 12 dB)", "Constraints"}, q.zones.bc);
  visit({"iso_cd", "ISO 14839-3 zone C/D limit (5 = 14 dB)", "Constraints"}, q.zones.cd);
  visit({"linear_points", "rpm points of the linear checks from rpm-initial to rpm-final, 1..1000", "Constraints"},
        q.linear_points);
  visit({"target_damping", "placement: target damping ratio of the tuned loops' modes, (0, 1.5)", "Tuning"},
        q.target_damping);
  visit({"target_frequency", "placement: target natural frequency, Hz, (0, 1/(4 dt))", "Tuning"},
        q.target_frequency);
  visit({"batch",
         "candidates simulated in lock-step per thread by the batched stages (halton, pattern): 0 the CPU's "
         "natural width, or 1, 2, 4, 8, 16",
         "Tuning"},
        q.batch);
  visit({"search_trig",
         "sin/cos of the search's candidate runs: polynomial (vectorized, within rounding of the library's) or "
         "library; the baseline and the tuned candidate are re-run with the case's own (trig)",
         "Tuning"},
        q.search_trig);
  visit({"early_stop",
         "early stop of beaten candidates: a run whose max-over-intervals objective (gprms, gppp, cru) already "
         "exceeds its thread's best feasible score is stopped; off, every candidate runs to its end",
         "Tuning", "--no-early-stop"},
        q.early_stop);
}

/// Validated options for tune(); throws std::invalid_argument naming the field
/// (tune, objective, bounds, max_evaluations, ...) and its range.
TuneOptions make_tune_options(const SimulationCase& base, const TuneRequest& request);

/// The `amcd tune --json` report.
nlohmann::json to_json(const TuneResult& result, const TuneOptions& options, const TuneRequest& request);

}  // namespace amcd::optimize
