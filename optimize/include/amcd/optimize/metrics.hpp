/// \file
/// Metrics of a candidate from its nonlinear run's per-interval table (the rows after the
/// one at TIME = 0), and objectives built from them.
///
///     gprms          largest GPRMS, in          gppp  largest GPPP, in
///     saturation_pct mean of CNG + CPS, %       crbar mean CRBAR, A
///     cru            largest CRU, A             touchdown  the run hit a pole face (or diverged)
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd::optimize {

/// A run's metrics (see the top of this file).
struct Metrics {
  /// gprms (in), gppp (in), saturation_pct (percent), crbar (A), cru (A), as above.
  ///@{
  double gprms = 0.0, gppp = 0.0, saturation_pct = 0.0, crbar = 0.0, cru = 0.0;
  ///@}
  bool touchdown = false;  ///< the run did not complete (touchdown or divergence)
  /// A metric by name (gprms, gppp, saturation or saturation_pct, crbar, cru); throws
  /// std::invalid_argument for another name.
  double value(const std::string& name) const;
};

/// The metrics an objective may name: gprms, gppp, saturation, crbar, cru.
const std::vector<std::string>& metric_names();

/// The metrics of a run from its rows after the one at TIME = 0 (all rows when there is only one).
Metrics metrics_of(const SimulationResult& run);

/// A weighted sum of metrics: "gprms" or "gprms=1,cru=0.001" (weights in the metrics' units).
struct Objective {
  std::vector<std::pair<std::string, double>> terms;  ///< (metric name, weight) pairs
  /// The sum of weight * metric over the terms.
  double evaluate(const Metrics& m) const;
  /// The objective as text: "gprms", "gprms + 0.001*cru".
  std::string describe() const;
};
/// Throws std::invalid_argument naming the bad term and the metric names.
Objective parse_objective(const std::string& spec);

}  // namespace amcd::optimize
