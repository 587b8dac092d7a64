// Metrics of a candidate from its nonlinear run's per-interval table (the rows after the
// one at TIME = 0), and objectives built from them.
//   gprms          largest GPRMS, in          gppp  largest GPPP, in
//   saturation_pct mean of CNG + CPS, %       crbar mean CRBAR, A
//   cru            largest CRU, A             touchdown  the run hit a pole face (or diverged)
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd::optimize {

struct Metrics {
  double gprms = 0.0, gppp = 0.0, saturation_pct = 0.0, crbar = 0.0, cru = 0.0;
  bool touchdown = false;
  double value(const std::string& name) const;  // by metric name; throws std::invalid_argument
};

const std::vector<std::string>& metric_names();  // gprms, gppp, saturation, crbar, cru

Metrics metrics_of(const SimulationResult& run);

/// A weighted sum of metrics: "gprms" or "gprms=1,cru=0.001" (weights in the metrics' units).
struct Objective {
  std::vector<std::pair<std::string, double>> terms;
  double evaluate(const Metrics& m) const;
  std::string describe() const;
};
/// Throws std::invalid_argument naming the bad term and the metric names.
Objective parse_objective(const std::string& spec);

}  // namespace amcd::optimize
