/// \file
/// Metrics of a run from its per-interval table (the rows after the one at TIME = 0), and the
/// objectives and requirements built from them.
///
/// The listing's metrics:
///
///     gprms          largest GPRMS, in          gppp  largest GPPP, in
///     saturation_pct mean of CNG + CPS, %       crbar mean CRBAR, A
///     cru            largest CRU, A             touchdown  the run hit a pole face (or diverged)
///
/// Every station's (the interval table's station columns, interval_columns()):
///
///     gap.axial.S.STAT    S = A, B, C or * (the worst station); STAT = mean, rms, min, max, pp (in)
///     gap.radial.S.STAT   the same for the radial gaps
///     current.axial.S.STAT, current.radial.S.STAT   STAT = rms, peak (A)
///     current.supply.STAT                           STAT = rms, peak (A)
///
/// Over the run a metric is the largest interval value (rms, pp, peak, max), the smallest (min)
/// or the mean over the intervals (mean); the worst station `*` is the largest of the three
/// stations' (for min, the smallest). Any metric takes a speed band, `gap.axial.A.pp@400:750`:
/// only the intervals whose printed RPM lies in [400, 750] rev/min count.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd::optimize {

/// How a metric reduces its interval values over the run.
enum class Reduction {
  kLargest,   ///< the largest interval value (can only grow as the run goes on)
  kSmallest,  ///< the smallest
  kMean       ///< the mean over the intervals
};

/// One metric, parsed from its name (see the top of this file).
struct MetricSpec {
  std::string name;          ///< as written, e.g. "gap.radial.*.pp@400:750"
  std::string unit;          ///< "in", "A" or "percent"
  std::vector<int> columns;  ///< interval_columns() indices: one per station (3 for *), 2 for saturation
  bool sum_columns = false;  ///< the columns' sum (saturation: CNG + CPS), else the worst of them
  Reduction over_intervals = Reduction::kLargest;  ///< how the intervals reduce
  /// The speed band, rev/min (inclusive); absent: every interval.
  std::optional<std::pair<double, double>> band;
  /// True if the value can only grow as the run goes on (the largest over the intervals).
  bool monotone() const { return over_intervals == Reduction::kLargest; }
  /// The interval's value (the worst or sum of the columns), or nullopt outside the band.
  std::optional<double> interval_value(const IntervalRow& row) const;
};

/// Parses a metric name; throws InputError naming it and the grammar.
MetricSpec parse_metric(const std::string& name);

/// A metric's running value over the rows given so far.
class MetricTracker {
 public:
  /// Follows `spec` from no rows.
  explicit MetricTracker(MetricSpec spec) : spec_(std::move(spec)) {}
  /// Adds one interval row (a row after TIME = 0).
  void add(const IntervalRow& row);
  /// The value so far; nullopt when no interval lay in the band.
  std::optional<double> value() const;
  /// The metric followed.
  const MetricSpec& spec() const { return spec_; }

 private:
  MetricSpec spec_;
  double value_ = 0.0;  // largest, smallest or sum
  long count_ = 0;      // intervals in the band
};

/// A run's metrics (see the top of this file).
struct Metrics {
  /// gprms (in), gppp (in), saturation_pct (percent), crbar (A), cru (A), as above.
  ///@{
  double gprms = 0.0, gppp = 0.0, saturation_pct = 0.0, crbar = 0.0, cru = 0.0;
  ///@}
  bool touchdown = false;  ///< the run did not complete (touchdown or divergence)
  /// The station metrics asked for (metrics_of's `named`), by name; NaN when no interval lay in
  /// the metric's band.
  std::vector<std::pair<std::string, double>> named;
  /// A metric by name (gprms, gppp, saturation or saturation_pct, crbar, cru, or one of
  /// `named`); throws std::invalid_argument for another name.
  double value(const std::string& name) const;
};

/// The listing's metrics an objective may name: gprms, gppp, saturation, crbar, cru.
const std::vector<std::string>& metric_names();
/// Every station metric of one station each (no *, no band), in the interval table's order:
/// gap.axial.A.mean .. current.supply.peak.
std::vector<std::string> station_metric_names();
/// The grammar of station metrics as one line, for messages.
const char* station_metric_grammar();

/// The metrics of a run from its rows after the one at TIME = 0 (all rows when there is only
/// one), with the station metrics `named` besides the listing's.
Metrics metrics_of(const SimulationResult& run, const std::vector<MetricSpec>& named = {});

/// A weighted sum of metrics: "gprms" or "gprms=1,cru=0.001", or any metric above
/// ("gap.radial.*.pp=1,current.supply.peak=0.0005"); weights in the metrics' units.
struct Objective {
  std::vector<std::pair<std::string, double>> terms;  ///< (metric name, weight) pairs
  /// The sum of weight * metric over the terms.
  double evaluate(const Metrics& m) const;
  /// The objective as text: "gprms", "gprms + 0.001*cru".
  std::string describe() const;
  /// The station metrics among the terms (the listing's are always computed).
  std::vector<MetricSpec> station_metrics() const;
};
/// Throws std::invalid_argument naming the bad term and the metric names.
Objective parse_objective(const std::string& spec);

/// A requirement on one metric: value <= limit.
struct Requirement {
  MetricSpec metric;   ///< what is bounded
  double limit = 0.0;  ///< its largest allowed value, the metric's unit
  /// "gap.radial.*.pp <= 0.006 in".
  std::string describe() const;
  /// Whether the run's metrics meet it: value <= limit (no value, a band without intervals: not met).
  bool met(const Metrics& m) const { return m.value(metric.name) <= limit; }
  /// How far a value lies above the limit, relative to it (the infeasible score's violation).
  double excess(double value) const { return (value - limit) / std::max(std::abs(limit), 1e-300); }
};
/// Parses "gap.radial.*.pp<=0.006" (several separated by commas); throws InputError naming the
/// bad item.
std::vector<Requirement> parse_requirements(const std::string& spec);

/// Follows a run's rows for its requirements: which one, if any, is already exceeded for good
/// (a metric that can only grow above its limit). The first row (TIME = 0) is left out, as
/// metrics_of does.
class RequirementWatch {
 public:
  /// Follows `requirements` (kept by reference: they must outlive the watch).
  explicit RequirementWatch(const std::vector<Requirement>& requirements);
  /// Adds the run's next printed row.
  void add(const IntervalRow& row);
  /// The index of the first requirement exceeded for good, or -1.
  int exceeded() const { return exceeded_; }

 private:
  const std::vector<Requirement>* requirements_;
  std::vector<MetricTracker> trackers_;
  long rows_ = 0;
  int exceeded_ = -1;
};

/// "" if the metric's speed band (if any) overlaps the run's rpm range [rpm_low, rpm_high], else
/// why not, naming the metric and the range.
std::string band_problem(const MetricSpec& metric, double rpm_low, double rpm_high);

/// The station metrics (not the listing's) among names, each once, parsed.
std::vector<MetricSpec> station_metrics_of(const std::vector<std::string>& names);

}  // namespace amcd::optimize
