/// \file
/// What `amcd simulate` says of a finished run beside its tables: every station's gaps and
/// currents, largest over the run's print intervals (the report's station table), and the
/// run as JSON (`--json`: its status and every metric of the listing and of every station).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "amcd/model/simulator.hpp"

namespace amcd::apps {

/// The report's station table: per station and axis the largest peak-to-peak and RMS gap (in)
/// and coil current peak and RMS (A) over the intervals after TIME = 0, each with the RPM of
/// its interval, and the supply current's.
void print_station_summary(const SimulationResult& result);

/// `simulate --json`: status, samples, intervals, equilibrium_gap_in, touchdown (when it ended
/// early), and metrics: gprms .. cru and every station metric (station_metric_names), over the
/// run's intervals after TIME = 0, and the worst-of-stations forms gap.axial.*.pp ...
nlohmann::json simulation_json(const SimulationCase& c, const SimulationResult& result);

}  // namespace amcd::apps
