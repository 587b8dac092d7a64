#include "amcd/optimize/metrics.hpp"

#include "amcd/model/columns.hpp"
#include "amcd/model/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace amcd::optimize {

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names{"gprms", "gppp", "saturation", "crbar", "cru"};
  return names;
}

std::vector<std::string> station_metric_names() {
  std::vector<std::string> names;
  const auto& columns = interval_columns();
  for (std::size_t i = kListingIntervalColumnCount; i < columns.size(); ++i) names.emplace_back(columns[i].name);
  return names;
}

const char* station_metric_grammar() {
  return "gap.axial|radial.A|B|C|*.mean|rms|min|max|pp (in), current.axial|radial.A|B|C|*.rms|peak, "
         "current.supply.rms|peak (A), each optionally @RPM_LOW:RPM_HIGH";
}

namespace {

int column_index(const std::string& name) {
  const auto& columns = interval_columns();
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (name == columns[i].name) return static_cast<int>(i);
  return -1;
}

std::string known_metrics() {
  std::string known;
  for (const auto& n : metric_names()) known += n + ", ";
  return known + station_metric_grammar();
}

[[noreturn]] void bad_metric(const std::string& name, const std::string& why) {
  throw InputError("metric '" + name + "': " + why + " (known: " + known_metrics() + ")");
}

// "@400:750" -> the band; throws for a malformed or empty one.
std::pair<double, double> parse_band(const std::string& name, const std::string& text) {
  const auto colon = text.find(':');
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || !std::isfinite(v))
      bad_metric(name, "the speed band must be @RPM_LOW:RPM_HIGH with finite numbers in rev/min");
    return v;
  };
  if (colon == std::string::npos) bad_metric(name, "the speed band must be @RPM_LOW:RPM_HIGH (rev/min)");
  const double low = number(text.substr(0, colon)), high = number(text.substr(colon + 1));
  if (!(low <= high)) bad_metric(name, "the speed band's low end must not exceed its high end");
  return {low, high};
}

// The listing's metrics as specs: gprms, gppp, cru (largest), crbar (mean), saturation (CNG + CPS, mean).
bool listing_spec(const std::string& base, MetricSpec& s) {
  if (base == "gprms" || base == "gppp" || base == "cru") {
    std::string column = base;
    std::transform(column.begin(), column.end(), column.begin(), [](char c) { return static_cast<char>(c - 32); });
    s.columns = {column_index(column)};
    s.unit = base == "cru" ? "A" : "in";
  } else if (base == "crbar") {
    s.columns = {column_index("CRBAR")}, s.unit = "A", s.over_intervals = Reduction::kMean;
  } else if (base == "saturation" || base == "saturation_pct") {
    s.columns = {column_index("CNG"), column_index("CPS")}, s.unit = "percent";
    s.sum_columns = true, s.over_intervals = Reduction::kMean;
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// gap.axial.S.STAT, gap.radial.S.STAT, current.axial|radial.S.STAT, current.supply.STAT.
void station_spec(const std::string& name, const std::string& base, MetricSpec& s) {
  const std::vector<std::string> p = split(base, '.');
  const bool gap = !p.empty() && p[0] == "gap", current = !p.empty() && p[0] == "current";
  if (!gap && !current) bad_metric(name, "not a metric");
  std::string statistic;
  std::vector<std::string> stations;
  if (current && p.size() == 3 && p[1] == "supply") {
    statistic = p[2];
    stations = {"current.supply." + statistic};
  } else {
    if (p.size() != 4 || (p[1] != "axial" && p[1] != "radial"))
      bad_metric(name, std::string("expected ") + p[0] + ".axial|radial.STATION.STATISTIC");
    if (p[2] != "A" && p[2] != "B" && p[2] != "C" && p[2] != "*")
      bad_metric(name, "the station must be A, B, C or * (the worst of the three)");
    statistic = p[3];
    for (const char* st : {"A", "B", "C"})
      if (p[2] == "*" || p[2] == st) stations.push_back(p[0] + "." + p[1] + "." + st + "." + statistic);
  }
  const bool known = gap ? (statistic == "mean" || statistic == "rms" || statistic == "min" || statistic == "max" ||
                            statistic == "pp")
                         : (statistic == "rms" || statistic == "peak");
  if (!known) bad_metric(name, gap ? "a gap's statistic is mean, rms, min, max or pp" : "a current's statistic is rms or peak");
  for (const std::string& column : stations) s.columns.push_back(column_index(column));
  s.unit = gap ? "in" : "A";
  s.over_intervals = statistic == "mean" ? Reduction::kMean : statistic == "min" ? Reduction::kSmallest : Reduction::kLargest;
}

}  // namespace

MetricSpec parse_metric(const std::string& name) {
  MetricSpec s;
  s.name = name;
  std::string base = name;
  if (const auto at = name.find('@'); at != std::string::npos) {
    base = name.substr(0, at);
    s.band = parse_band(name, name.substr(at + 1));
  }
  if (base.empty()) bad_metric(name, "give a metric name");
  if (!listing_spec(base, s)) station_spec(name, base, s);
  return s;
}

std::optional<double> MetricSpec::interval_value(const IntervalRow& row) const {
  if (band && !(row.rpm >= band->first && row.rpm <= band->second)) return std::nullopt;
  const auto values = interval_values(row);
  double v = sum_columns ? 0.0 : values[columns.front()];
  for (int c : columns) {
    if (sum_columns)
      v += values[c];
    else
      v = over_intervals == Reduction::kSmallest ? std::min(v, values[c]) : std::max(v, values[c]);
  }
  return v;
}

void MetricTracker::add(const IntervalRow& row) {
  const std::optional<double> v = spec_.interval_value(row);
  if (!v) return;
  if (count_ == 0)
    value_ = *v;
  else if (spec_.over_intervals == Reduction::kLargest)
    value_ = std::max(value_, *v);
  else if (spec_.over_intervals == Reduction::kSmallest)
    value_ = std::min(value_, *v);
  else
    value_ += *v;
  ++count_;
}

std::optional<double> MetricTracker::value() const {
  if (count_ == 0) return std::nullopt;
  return spec_.over_intervals == Reduction::kMean ? value_ / static_cast<double>(count_) : value_;
}

double Metrics::value(const std::string& name) const {
  if (name == "gprms") return gprms;
  if (name == "gppp") return gppp;
  if (name == "saturation" || name == "saturation_pct") return saturation_pct;
  if (name == "crbar") return crbar;
  if (name == "cru") return cru;
  for (const auto& [n, v] : named)
    if (n == name) return v;
  throw InputError("metric " + name + " was not computed for this run");
}

Metrics metrics_of(const SimulationResult& run, const std::vector<MetricSpec>& named) {
  Metrics m;
  m.touchdown = run.status != RunStatus::kCompleted;
  const std::size_t first = run.rows.size() > 1 ? 1 : 0;  // the rows after TIME = 0
  const std::size_t count = run.rows.size() - first;
  std::vector<MetricTracker> trackers(named.begin(), named.end());
  for (std::size_t i = first; i < run.rows.size(); ++i) {
    const IntervalRow& r = run.rows[i];
    m.gprms = std::max(m.gprms, r.gprms);
    m.gppp = std::max(m.gppp, r.gppp);
    m.cru = std::max(m.cru, r.cru);
    m.saturation_pct += r.cng + r.cps;
    m.crbar += r.crbar;
    for (MetricTracker& t : trackers) t.add(r);
  }
  if (count > 0) {
    m.saturation_pct /= static_cast<double>(count);
    m.crbar /= static_cast<double>(count);
  }
  for (const MetricTracker& t : trackers)
    m.named.emplace_back(t.spec().name, t.value().value_or(std::numeric_limits<double>::quiet_NaN()));
  return m;
}

double Objective::evaluate(const Metrics& m) const {
  double total = 0.0;
  for (const auto& [name, weight] : terms) total += weight * m.value(name);
  return total;
}

std::string Objective::describe() const {
  std::ostringstream out;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (i) out << " + ";
    if (terms[i].second != 1.0) out << terms[i].second << "*";
    out << terms[i].first;
  }
  return out.str();
}

RequirementWatch::RequirementWatch(const std::vector<Requirement>& requirements) : requirements_(&requirements) {
  for (const Requirement& r : requirements) trackers_.emplace_back(r.metric);
}

void RequirementWatch::add(const IntervalRow& row) {
  if (rows_++ == 0 || exceeded_ >= 0) return;
  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    trackers_[i].add(row);
    const std::optional<double> v = trackers_[i].value();
    if (exceeded_ < 0 && trackers_[i].spec().monotone() && v && *v > (*requirements_)[i].limit)
      exceeded_ = static_cast<int>(i);
  }
}

std::string band_problem(const MetricSpec& metric, double rpm_low, double rpm_high) {
  if (!metric.band || (metric.band->second >= rpm_low && metric.band->first <= rpm_high)) return "";
  std::ostringstream out;
  out << "metric '" << metric.name << "': its speed band " << metric.band->first << ".." << metric.band->second
      << " rev/min lies outside the run's " << rpm_low << ".." << rpm_high << " rev/min, so no interval would count";
  return out.str();
}

std::vector<MetricSpec> station_metrics_of(const std::vector<std::string>& names) {
  std::vector<MetricSpec> specs;
  for (const std::string& n : names) {
    if (std::find(metric_names().begin(), metric_names().end(), n) != metric_names().end() || n == "saturation_pct")
      continue;
    if (std::none_of(specs.begin(), specs.end(), [&](const MetricSpec& s) { return s.name == n; }))
      specs.push_back(parse_metric(n));
  }
  return specs;
}

std::vector<MetricSpec> Objective::station_metrics() const {
  std::vector<std::string> names;
  for (const auto& term : terms) names.push_back(term.first);
  return station_metrics_of(names);
}

Objective parse_objective(const std::string& spec) {
  Objective o;
  const std::string known = known_metrics();
  for (std::string item : split(spec, ',')) {
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
    if (item.empty()) continue;
    std::string name = item;
    double weight = 1.0;
    if (const auto eq = item.find('='); eq != std::string::npos) {
      name = item.substr(0, eq);
      const std::string w = item.substr(eq + 1);
      std::size_t used = 0;
      try {
        weight = std::stod(w, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != w.size() || !std::isfinite(weight) || weight < 0.0)
        throw InputError("objective: the weight in '" + item + "' must be a finite number >= 0");
    }
    if (name == "saturation_pct") name = "saturation";
    try {
      parse_metric(name);
    } catch (const InputError& e) {
      throw InputError(std::string("objective: ") + e.what() + ", or placement");
    }
    o.terms.emplace_back(name, weight);
  }
  if (o.terms.empty()) throw InputError("objective: give a metric (" + known + ") or placement");
  return o;
}

std::string Requirement::describe() const {
  std::ostringstream out;
  out << metric.name << " <= " << limit << " " << metric.unit;
  return out.str();
}

std::vector<Requirement> parse_requirements(const std::string& spec) {
  std::vector<Requirement> out;
  for (std::string item : split(spec, ',')) {
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
    if (item.empty()) continue;
    const auto le = item.find("<=");
    if (le == std::string::npos)
      throw InputError("require: '" + item + "' must be METRIC<=VALUE, e.g. gap.radial.*.pp<=0.006");
    Requirement r;
    r.metric = parse_metric(item.substr(0, le));
    const std::string v = item.substr(le + 2);
    std::size_t used = 0;
    try {
      r.limit = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (v.empty() || used != v.size() || !std::isfinite(r.limit))
      throw InputError("require: the limit in '" + item + "' must be a finite number (the metric's unit, " +
                       r.metric.unit + ")");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace amcd::optimize
