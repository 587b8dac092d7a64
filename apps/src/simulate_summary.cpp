#include "amcd/apps/simulate_summary.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "amcd/model/columns.hpp"
#include "amcd/optimize/metrics.hpp"

namespace amcd::apps {

namespace {

// The interval after TIME = 0 with the largest value of interval_columns()[column], or null.
const IntervalRow* largest_row(const SimulationResult& result, std::size_t column) {
  const IntervalRow* best = nullptr;
  double best_value = 0.0;
  for (std::size_t i = 1; i < result.rows.size(); ++i) {
    const double v = interval_values(result.rows[i])[column];
    if (!best || v > best_value) best = &result.rows[i], best_value = v;
  }
  return best;
}

// The interval table's column of one station's statistic ("gap.radial.C.pp"), as the metric names it.
std::size_t column_of(const std::string& name) {
  return static_cast<std::size_t>(optimize::parse_metric(name).columns.front());
}

}  // namespace

void print_station_summary(const SimulationResult& result) {
  if (result.rows.size() < 2) return;
  std::printf(" every station, largest over the print intervals (RPM of the interval):\n");
  std::printf(" %-20s %20s %20s %20s\n", "", "station A", "station B", "station C");
  const char* const rows[][3] = {{"gap.axial", "pp", "axial gap pp, in"},        {"gap.axial", "rms", "axial gap rms, in"},
                                 {"gap.radial", "pp", "radial gap pp, in"},      {"gap.radial", "rms", "radial gap rms, in"},
                                 {"current.axial", "peak", "axial coil peak, A"}, {"current.radial", "peak", "radial coil peak, A"}};
  for (const auto& row : rows) {
    std::printf(" %-20s", row[2]);
    for (const char* st : {"A", "B", "C"}) {
      const std::size_t k = column_of(std::string(row[0]) + "." + st + "." + row[1]);
      const IntervalRow* r = largest_row(result, k);
      char cell[40];
      std::snprintf(cell, sizeof cell, "%.4E (%.1f)", interval_values(*r)[k], r->rpm);
      std::printf(" %20s", cell);
    }
    std::printf("\n");
  }
  const std::size_t peak = column_of("current.supply.peak"), rms = column_of("current.supply.rms");
  const IntervalRow* p = largest_row(result, peak);
  const IntervalRow* q = largest_row(result, rms);
  std::printf(" supply current: peak %.3f A at RPM %.1f, largest interval RMS %.3f A at RPM %.1f\n",
              interval_values(*p)[peak], p->rpm, interval_values(*q)[rms], q->rpm);
}

nlohmann::json simulation_json(const SimulationCase& c, const SimulationResult& result) {
  using nlohmann::json;
  std::vector<std::string> names = optimize::station_metric_names();
  for (const char* worst : {"gap.axial.*.pp", "gap.axial.*.rms", "gap.axial.*.min", "gap.radial.*.pp",
                            "gap.radial.*.rms", "current.axial.*.peak", "current.radial.*.peak"})
    names.emplace_back(worst);
  const optimize::Metrics m = optimize::metrics_of(result, optimize::station_metrics_of(names));
  json metrics = {{"gprms", m.gprms}, {"gppp", m.gppp}, {"saturation_pct", m.saturation_pct}, {"crbar", m.crbar},
                  {"cru", m.cru}};
  for (const auto& [name, value] : m.named) metrics[name] = std::isfinite(value) ? json(value) : json(nullptr);
  json j;
  j["status"] = result.status == RunStatus::kCompleted ? "completed"
                : result.status == RunStatus::kTouchdown ? "touchdown"
                                                         : "diverged";
  j["samples"] = result.samples;
  j["intervals"] = result.rows.size();
  j["equilibrium_gap_in"] = {result.equilibrium_gap[0] * 12, result.equilibrium_gap[1] * 12,
                             result.equilibrium_gap[2] * 12};
  if (result.status != RunStatus::kCompleted)
    j["touchdown"] = {{"time_s", result.touchdown.time}, {"rpm", result.touchdown.rpm},
                      {"where", result.touchdown.describe()}};
  j["rpm_final"] = result.rows.empty() ? 0.0 : result.rows.back().rpm;
  j["metrics"] = metrics;
  j["metrics_over"] = "the print intervals after TIME = 0: largest (rms, pp, peak, max), smallest (min) or mean";
  j["dt_s"] = c.run.time_step;
  return j;
}

}  // namespace amcd::apps
