#include "amcd/optimize/metrics.hpp"

#include "amcd/model/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace amcd::optimize {

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names{"gprms", "gppp", "saturation", "crbar", "cru"};
  return names;
}

double Metrics::value(const std::string& name) const {
  if (name == "gprms") return gprms;
  if (name == "gppp") return gppp;
  if (name == "saturation" || name == "saturation_pct") return saturation_pct;
  if (name == "crbar") return crbar;
  if (name == "cru") return cru;
  throw InputError("unknown metric " + name);
}

Metrics metrics_of(const SimulationResult& run) {
  Metrics m;
  m.touchdown = run.status != RunStatus::kCompleted;
  const std::size_t first = run.rows.size() > 1 ? 1 : 0;  // the rows after TIME = 0
  const std::size_t count = run.rows.size() - first;
  if (count == 0) return m;
  for (std::size_t i = first; i < run.rows.size(); ++i) {
    const IntervalRow& r = run.rows[i];
    m.gprms = std::max(m.gprms, r.gprms);
    m.gppp = std::max(m.gppp, r.gppp);
    m.cru = std::max(m.cru, r.cru);
    m.saturation_pct += r.cng + r.cps;
    m.crbar += r.crbar;
  }
  m.saturation_pct /= static_cast<double>(count);
  m.crbar /= static_cast<double>(count);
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

Objective parse_objective(const std::string& spec) {
  Objective o;
  std::stringstream in(spec);
  std::string item;
  std::string known;
  for (const auto& n : metric_names()) known += (known.empty() ? "" : ", ") + n;
  while (std::getline(in, item, ',')) {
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
    if (std::find(metric_names().begin(), metric_names().end(), name) == metric_names().end())
      throw InputError("objective: '" + name + "' is not a metric (known: " + known + ", or placement)");
    o.terms.emplace_back(name, weight);
  }
  if (o.terms.empty()) throw InputError("objective: give a metric (" + known + ") or placement");
  return o;
}

}  // namespace amcd::optimize
