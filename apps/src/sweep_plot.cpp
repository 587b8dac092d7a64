#include "amcd/apps/sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/model/case_parameters.hpp"

namespace amcd::apps {

namespace {

using optimize::CaseResult;
using optimize::CaseStatus;
using optimize::StudySpec;

// Labels of the study's metric columns for pictures: what each is, with its unit.
std::string metric_label(const std::string& column) {
  static const std::map<std::string, std::string> labels = {
      {"gprms", "GPRMS, largest (in)"},
      {"gppp", "GPPP, largest (in)"},
      {"saturation_pct", "driver saturation CNG + CPS, mean (%)"},
      {"crbar", "CRBAR, mean supply current (A)"},
      {"cru", "CRU, largest supply current (A)"},
      {"sensitivity_peak", "peak sensitivity |S|, largest of six loops"},
      {"first_unstable_continuous", "first unstable rpm, continuous (rev/min)"},
      {"first_unstable_sampled", "first unstable rpm, sampled (rev/min)"},
      {"first_unstable_simulation", "first unstable rpm, simulation (rev/min)"},
  };
  const auto it = labels.find(column);
  if (it != labels.end()) return it->second;
  try {  // a station metric: its name, how the intervals reduce, its unit
    const optimize::MetricSpec m = optimize::parse_metric(column);
    const char* over = m.over_intervals == optimize::Reduction::kMean       ? "mean"
                       : m.over_intervals == optimize::Reduction::kSmallest ? "smallest"
                                                                             : "largest";
    return column + ", " + over + " (" + m.unit + ")";
  } catch (const std::invalid_argument&) {
    return column;
  }
}

// A study parameter with its unit, "kaa (A/ft)", "axial.notch.frequency (Hz)".
std::string parameter_label(const StudySpec& s, const std::string& key) {
  std::string unit;
  if (is_controller_parameter(key) && s.base.controller_blocks) unit = s.base.controller_blocks->unit(key).value_or("");
  else if (const CaseParameter* p = find_case_parameter(key); p && p->unit) unit = p->unit;
  if (unit == "1") unit = "dimensionless";
  return unit.empty() ? key : key + " (" + unit + ")";
}


// Text for a single-quoted gnuplot string (enhanced text off where it is used).
std::string gp_text(const std::string& text) { return gnuplot_quote(text); }

// The metric columns a picture shows: gprms .. cru, and the sensitivity peak with [metrics] linear.
std::vector<std::pair<std::string, std::size_t>> shown_metrics(const StudySpec& s) {
  const std::vector<std::string> columns = optimize::study_columns(s);
  std::vector<std::pair<std::string, std::size_t>> out;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const std::string& c = columns[k];
    if (c == "gprms" || c == "gppp" || c == "saturation_pct" || c == "crbar" || c == "cru" || c == "sensitivity_peak")
      out.emplace_back(c, k);
  }
  for (const optimize::MetricSpec& m : s.computed_metrics())  // the station metrics, after them
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == m.name) out.emplace_back(m.name, k);
  return out;
}

// A case's value in a column; NaN where the cell is empty, and for a case a requirement stopped
// (status exceeded: its metrics are of the run's first part, not to be drawn beside full runs).
double value_of(const StudySpec& s, const CaseResult& r, std::size_t column) {
  if (r.status == CaseStatus::kExceeded) return NAN;
  const auto values = optimize::study_values(s, r);
  if (column >= values.size()) return NAN;
  const double* v = std::get_if<double>(&values[column]);
  return v ? *v : NAN;
}

// "i v" tick list for gnuplot: at most about `most` labels, every k-th value.
std::string tick_list(const std::vector<double>& values, std::size_t most) {
  const std::size_t every = std::max<std::size_t>(1, (values.size() + most - 1) / most);
  std::string t;
  for (std::size_t i = 0; i < values.size(); i += every)
    t += (t.empty() ? "" : ", ") + std::string("\"") + plot_number(values[i]) + "\" " + std::to_string(i);
  return "(" + t + ")";
}

// A gnuplot range "[lo:hi]" around the finite values of `v`, widened around their middle when
// they are equal but for rounding (optimize::equal_at_rounding: drawn as the constant they
// are, not as noise magnified to fill the axis); "" when no value is finite.
std::string range_of(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo <= hi)) return "";
  if (optimize::equal_at_rounding(lo, hi)) {
    const double middle = 0.5 * (lo + hi);
    const double pad = middle != 0.0 ? std::abs(middle) * 0.05 : 1.0;
    lo = middle - pad, hi = middle + pad;
  }
  return "[" + format_number(lo) + ":" + format_number(hi) + "]";
}

// The finite values' smallest and largest (NaN, NaN if none).
std::pair<double, double> extent_of(const std::vector<double>& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo <= hi)) return {NAN, NAN};
  return {lo, hi};
}

// A tick format with the significant digits that tell lo and hi apart (at least 3, at most
// 10): '%.3g' for 1..5, '%.6g' for 5.3801..5.3812.
std::string tick_format(double lo, double hi) {
  int digits = 3;
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi > lo && scale > 0.0) digits = std::clamp(static_cast<int>(std::ceil(std::log10(scale / (hi - lo)))) + 2, 3, 10);
  return "'%." + std::to_string(digits) + "g'";
}


using ShownMetric = std::pair<std::string, std::size_t>;  // a metric's column name and index

// Rows of three panels that hold `panels`: at least two.
std::size_t panel_rows(std::size_t panels) { return std::max<std::size_t>(2, (panels + 2) / 3); }
// "set multiplot layout R,3": the rows that hold `panels`.
std::string layout(std::size_t panels) { return "set multiplot layout " + std::to_string(panel_rows(panels)) + ",3"; }

// The script's opening: a PNG 1500 wide and 475 high per row of panels (950 for two), UTF-8
// text, enhanced text off.
std::string script_start(const std::string& file, std::size_t panels) {
  return "set terminal pngcairo size 1500," + std::to_string(475 * panel_rows(panels)) + " font ',10'\nset output " +
         gp_text(file) + "\nset encoding utf8\nset termoption noenhanced\n";
}

// A panel: its title recorded for the tests and set for gnuplot.
void add_panel(SweepPlot& plot, const std::string& title) {
  plot.panels.push_back(title);
  plot.script += "set title " + gp_text(title) + "\n";
}

// A legend entry recorded for the tests; its title quoted for gnuplot.
std::string add_legend(SweepPlot& plot, const std::string& title) {
  plot.legend.push_back(title);
  return gp_text(title);
}

// A panel that says no case has a value, rather than an empty one.
void add_no_value_plot(std::string& g) {
  g += "set label 1 'no case has a value' at graph 0.5, graph 0.5 center\nplot [0:1] [0:1] NaN notitle\nunset label 1\n";
}

// ---------------------------------------------------------------- heat maps (a grid of two or more)

// The grid parameters past the first two, at their first value: "c = 1, d = 2" ("" with two).
std::string fixed_parameters(const StudySpec& s) {
  std::string fixed;
  for (std::size_t a = 2; a < s.grid.size(); ++a)
    fixed += (fixed.empty() ? "" : ", ") + s.grid[a].name + " = " + plot_number(s.grid[a].values.front());
  return fixed;
}

// The case at each node of the first two parameters (cell j * nx + i), the further parameters at
// their first value; null where no row is.
std::vector<const CaseResult*> heat_map_cells(const StudySpec& s, const std::vector<CaseResult>& rows) {
  const auto& ax = s.grid[0];
  const auto& ay = s.grid[1];
  const std::size_t nx = ax.values.size(), ny = ay.values.size();
  std::vector<const CaseResult*> cell(nx * ny, nullptr);
  for (const CaseResult& r : rows) {
    bool first_of_rest = true;
    for (std::size_t a = 2; a < s.grid.size(); ++a) first_of_rest = first_of_rest && r.parameters[a] == s.grid[a].values.front();
    if (!first_of_rest) continue;
    const auto i = std::find(ax.values.begin(), ax.values.end(), r.parameters[0]) - ax.values.begin();
    const auto j = std::find(ay.values.begin(), ay.values.end(), r.parameters[1]) - ay.values.begin();
    if (i < static_cast<long>(nx) && j < static_cast<long>(ny)) cell[j * nx + i] = &r;
  }
  return cell;
}

// The "$failed" data block: "i j" of each cell whose case touched down or failed; "" when none did.
std::string failed_cells(const std::vector<const CaseResult*>& cell, std::size_t nx, std::size_t ny) {
  bool any_failed = false;
  std::string failed = "$failed << EOD\n";
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const CaseResult* r = cell[j * nx + i];
      const std::optional<bool> touchdown = r ? r->touchdown() : std::nullopt;
      if (r && (r->status != CaseStatus::kOk || touchdown.value_or(false))) {
        failed += std::to_string(i) + " " + std::to_string(j) + "\n";
        any_failed = true;
      }
    }
  failed += "EOD\n";
  return any_failed ? failed : std::string();
}

// Metric m's "$m<m>" data block: "i j value" per cell, a blank line after each row of cells.
std::string heat_map_block(const StudySpec& s, const std::vector<const CaseResult*>& cell, std::size_t nx,
                           std::size_t ny, std::size_t m, std::size_t column) {
  std::string g = "$m" + std::to_string(m) + " << EOD\n";
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const CaseResult* r = cell[j * nx + i];
      const double v = r ? value_of(s, *r, column) : NAN;
      g += std::to_string(i) + " " + std::to_string(j) + " " + plot_data(v) + "\n";
    }
    g += "\n";
  }
  return g + "EOD\n";
}

// The heat maps' layout and axes: cells of equal size centred on the nodes, ticks at the
// nodes' values, a key only for the failed cases' marks.
std::string heat_map_axes(const StudySpec& s, const std::string& title, bool any_failed, std::size_t panels) {
  const auto& ax = s.grid[0];
  const auto& ay = s.grid[1];
  const std::size_t nx = ax.values.size(), ny = ay.values.size();
  std::string g = layout(panels) + " title " + gp_text(title) + " margins 0.05,0.93,0.07,0.91 spacing 0.13,0.13\n";
  g += "set xlabel " + gp_text(parameter_label(s, ax.name)) + "\nset ylabel " + gp_text(parameter_label(s, ay.name)) + "\n";
  g += "set xrange [-0.5:" + std::to_string(nx - 0.5) + "]\nset yrange [-0.5:" + std::to_string(ny - 0.5) + "]\n";
  g += "set xtics " + tick_list(ax.values, 8) + "\nset ytics " + tick_list(ay.values, 10) + "\n";
  g += "set tics out nomirror\nset palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";
  g += "unset grid\n";
  g += any_failed ? "set key at screen 0.99, screen 0.02 bottom right opaque box\n" : "unset key\n";
  return g;
}

// Metric m's heat map (its block "$m<m>"), the failed cases marked; a constant metric in one
// colour with its value written on the map.
void heat_map_panel(SweepPlot& plot, const StudySpec& s, const std::vector<const CaseResult*>& cell,
                    const ShownMetric& metric, std::size_t m, bool any_failed) {
  std::string& g = plot.script;
  std::vector<double> values;
  for (const CaseResult* r : cell) values.push_back(r ? value_of(s, *r, metric.second) : NAN);
  add_panel(plot, metric_label(metric.first));
  const std::string range = range_of(values);
  if (range.empty()) {  // no case has a value: say so rather than draw an empty map
    add_no_value_plot(g);
    return;
  }
  const auto [lo, hi] = extent_of(values);
  const bool equal = optimize::equal_at_rounding(lo, hi);  // one colour: the value is written on the map
  if (equal)
    g += "set label 2 " + gp_text("every case: " + plot_number(0.5 * (lo + hi)) + " (constant)") +
         " at graph 0.5, graph 0.5 center front\n";
  g += "set format cb " + (equal ? std::string("'%.3g'") : tick_format(lo, hi)) + "\n";
  g += "set cbrange " + range + "\nplot $m" + std::to_string(m) + " using 1:2:3 with image notitle";
  if (any_failed)
    g += ", $failed using 1:2 with points pt 2 ps 2.5 lw 2 lc rgb 'red' title " +
         (m == 0 ? add_legend(plot, "touchdown or failed case") : std::string("''"));
  g += equal ? "\nunset label 2\n" : "\n";
}

// Heat maps: one filled cell per grid node of the first two parameters; further parameters at
// their first value (named in the title).
void heat_maps(SweepPlot& plot, const StudySpec& s, const std::string& heading, const std::vector<CaseResult>& rows,
               const std::vector<ShownMetric>& metrics) {
  const std::size_t nx = s.grid[0].values.size(), ny = s.grid[1].values.size();
  const std::string fixed = fixed_parameters(s);
  const std::vector<const CaseResult*> cell = heat_map_cells(s, rows);
  const std::string failed = failed_cells(cell, nx, ny);
  const bool any_failed = !failed.empty();
  std::string& g = plot.script;
  g += failed;
  for (std::size_t m = 0; m < metrics.size(); ++m) g += heat_map_block(s, cell, nx, ny, m, metrics[m].second);
  g += heat_map_axes(s, heading + (fixed.empty() ? "" : "; " + fixed), any_failed, metrics.size());
  for (std::size_t m = 0; m < metrics.size(); ++m) heat_map_panel(plot, s, cell, metrics[m], m, any_failed);
  g += "unset multiplot\n";
}

// ---------------------------------------------------------------- metric lines (a grid of one)

// Metric m against the parameter: its block "$m<m>" ("x value" per case) and its panel; a
// constant metric says so in the title.
void metric_line_panel(SweepPlot& plot, const StudySpec& s, const std::vector<CaseResult>& rows,
                       const ShownMetric& metric, std::size_t m) {
  std::string& g = plot.script;
  std::vector<double> values;
  g += "$m" + std::to_string(m) + " << EOD\n";
  for (const CaseResult& r : rows) {
    const double v = value_of(s, r, metric.second);
    values.push_back(v);
    g += format_number(r.parameters[0]) + " " + plot_data(v) + "\n";
  }
  g += "EOD\n";
  g += "set ylabel " + gp_text(metric_label(metric.first)) + "\n";
  const std::string range = range_of(values);
  const auto [lo, hi] = extent_of(values);
  const bool equal = !range.empty() && optimize::equal_at_rounding(lo, hi);
  add_panel(plot, metric_label(metric.first) +
                      (equal ? ": every case " + plot_number(0.5 * (lo + hi)) + " (constant)" : std::string()));
  if (range.empty()) {
    add_no_value_plot(g);
    return;
  }
  g += "set format y " + (equal ? std::string("'%.3g'") : tick_format(lo, hi)) + "\n";
  g += "set xrange " + range_of(s.grid[0].values) + "\nset yrange " + range +
       "\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  g += "plot $m" + std::to_string(m) + " using 1:2 with linespoints pt 7 notitle\n";
}

// One parameter: each metric against it.
void metric_lines(SweepPlot& plot, const StudySpec& s, const std::string& heading, const std::vector<CaseResult>& rows,
                  const std::vector<ShownMetric>& metrics) {
  std::string& g = plot.script;
  g += layout(metrics.size()) + " title " + gp_text(heading) + " margins 0.07,0.98,0.08,0.91 spacing 0.09,0.13\nset grid\nset xlabel " +
       gp_text(parameter_label(s, s.grid[0].name)) + "\n";
  for (std::size_t m = 0; m < metrics.size(); ++m) metric_line_panel(plot, s, rows, metrics[m], m);
  g += "unset multiplot\n";
}

// ---------------------------------------------------------------- histograms (Monte Carlo)

// A histogram's pass/fail line: where it is (none for most metrics) and its legend title.
struct HistogramLimit {
  std::optional<double> value;
  std::string title;
};

// The pass/fail limit of a metric's histogram: the yield's for saturation (none allowed: 0 %),
// the run's for CRU (the supply limit CRLIM, A, with the share of the cases `v` below it).
HistogramLimit histogram_limit(const std::string& name, const std::vector<double>& v,
                               const optimize::StudySummary& summary, double crlim, bool crlim_varied) {
  HistogramLimit limit;
  if (name == "saturation_pct") {
    limit.value = 0.0;
    char b[160];
    std::snprintf(b, sizeof b, "pass: 0 %% (%.1f%% of cases)", 100 * summary.yield.no_saturation);
    limit.title = b;
  } else if (name == "cru") {
    limit.value = crlim;
    long below = 0;
    for (double x : v) below += x < crlim;
    char b[160];
    std::snprintf(b, sizeof b, "CRLIM %s A%s: %.1f%% of cases below", plot_number(crlim).c_str(),
                  crlim_varied ? " (base case)" : "", 100.0 * below / static_cast<double>(v.size()));
    limit.title = b;
  }
  return limit;
}

// The finite values of one column over the cases.
std::vector<double> finite_values(const StudySpec& s, const std::vector<CaseResult>& rows, std::size_t column) {
  std::vector<double> v;
  for (const CaseResult& r : rows)
    if (const double x = value_of(s, r, column); std::isfinite(x)) v.push_back(x);
  return v;
}

// Metric m's histogram of the values `v` (not empty): 30 bins from the smallest to the largest
// value (and the limit), its block "$h<m>", the limit's line "$l<m>".
void histogram_panel(SweepPlot& plot, const std::string& name, std::size_t m, const std::vector<double>& v,
                     const HistogramLimit& limit_line) {
  std::string& g = plot.script;
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  double lo = *lo_it, hi = *hi_it;
  // Equal but for rounding: one bar at the value on an axis of +-5 % of it (+-1 for 0),
  // and said so in the title, not rounding noise spread over 30 bins.
  const bool constant = optimize::equal_at_rounding(lo, hi);
  const double middle = 0.5 * (lo + hi);
  if (constant) {
    const double pad = middle != 0.0 ? std::abs(middle) * 0.05 : 1.0;
    lo = middle - pad, hi = middle + pad;
    add_panel(plot, metric_label(name) + ": every case " + plot_number(middle) + " (constant)");
  } else {
    add_panel(plot, metric_label(name));
  }
  const std::optional<double>& limit = limit_line.value;
  if (limit) lo = std::min(lo, *limit), hi = std::max(hi, *limit);
  const int bins = 30;
  const double width = (hi - lo) / bins;
  std::vector<long> count(bins, 0);
  for (double x : v) count[std::min(bins - 1, static_cast<int>(((constant ? middle : x) - lo) / width))]++;
  const long top = *std::max_element(count.begin(), count.end());
  g += "$h" + std::to_string(m) + " << EOD\n";
  for (int b = 0; b < bins; ++b) g += format_number(lo + (b + 0.5) * width) + " " + std::to_string(count[b]) + "\n";
  g += "EOD\n";
  const long ceiling = top + std::max(2L, (top * 2 + 2) / 3);  // room above the tallest bar for the key
  if (limit)
    g += "$l" + std::to_string(m) + " << EOD\n" + format_number(*limit) + " 0\n" + format_number(*limit) + " " +
         std::to_string(ceiling) + "\nEOD\n";
  g += "set format x " + (constant ? std::string("'%.3g'") : tick_format(lo, hi)) + "\n";
  g += "set xrange [" + format_number(lo - width) + ":" + format_number(hi + width) + "]\nset yrange [0:" + std::to_string(ceiling) + "]\nset boxwidth " + format_number(width * 0.9) + " absolute\n";
  g += "plot $h" + std::to_string(m) + " using 1:2 with boxes lc rgb '#3b6fb6' title " +
       add_legend(plot, std::to_string(v.size()) + " cases");
  if (limit) {
    g += ", $l" + std::to_string(m) + " using 1:2 with lines lw 2 dt 2 lc rgb 'red' title " +
         add_legend(plot, limit_line.title);
  }
  g += "\n";
}

// The yield (what passes), as bars of the summary's fractions (%), in the sixth panel when the
// metrics leave it free.
void yield_panel(SweepPlot& plot, const optimize::StudySummary& summary, std::size_t metrics) {
  std::string& g = plot.script;
  std::vector<std::pair<std::string, double>> yield = {{"no touchdown", summary.yield.no_touchdown},
                                                       {"no saturation", summary.yield.no_saturation}};
  if (summary.yield.stable) yield.emplace_back("stable (sampled)", *summary.yield.stable);
  yield.emplace_back("all", summary.yield.all);
  if (metrics >= 6) return;
  g += "$yield << EOD\n";
  for (std::size_t k = 0; k < yield.size(); ++k)
    g += std::to_string(k) + " " + format_number(100 * yield[k].second) + " \"" + yield[k].first + "\"\n";
  g += "EOD\n";
  add_panel(plot, "yield: cases that pass (%)");
  g += "set xlabel ''\nset ylabel 'cases that pass (%)'\nset xrange [-0.6:" + std::to_string(yield.size() - 0.4) +
       "]\nset yrange [0:105]\nset xtics norotate center\nset boxwidth 0.6 relative\nunset key\n"
       "plot $yield using 1:2:xtic(3) with boxes lc rgb '#5ec962' notitle, $yield using 1:2:(sprintf('%.1f', $2)) "
       "with labels offset 0,0.8 notitle\n";
}

// Monte Carlo: a histogram of each metric over the cases that have it, with the pass/fail limit
// where the yield has one (saturation: none allowed) or the run has one (CRU against the supply
// limit CRLIM), and the yield.
void histograms(SweepPlot& plot, const StudySpec& s, const std::string& heading, const std::vector<CaseResult>& rows,
                const optimize::StudySummary& summary, const std::vector<ShownMetric>& metrics) {
  std::string& g = plot.script;
  g += layout(metrics.size() + 1) + " title " + gp_text(heading) +
       " margins 0.05,0.98,0.1,0.91 spacing 0.07,0.16\nset grid ytics\nset style fill solid 0.6 border -1\n";
  g += "set ylabel 'cases'\nset format x '%.3g'\nset key top right opaque box\nset xtics rotate by 30 right\n";
  const double crlim = get_case_parameter(s.base, "crlim");  // A
  bool crlim_varied = false;
  for (const auto& d : s.distributions) crlim_varied = crlim_varied || d.name == "crlim";
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    const std::string& name = metrics[m].first;
    const std::vector<double> v = finite_values(s, rows, metrics[m].second);
    g += "set xlabel " + gp_text(metric_label(name)) + "\n";
    if (v.empty()) {
      add_panel(plot, metric_label(name));
      add_no_value_plot(g);
      continue;
    }
    histogram_panel(plot, name, m, v, histogram_limit(name, v, summary, crlim, crlim_varied));
  }
  yield_panel(plot, summary, metrics.size());
  g += "unset multiplot\n";
}

}  // namespace

std::string default_plot_file(const optimize::StudySpec& s, const std::string& out) {
  const std::string stem = out.size() > 4 && out.substr(out.size() - 4) == ".csv" ? out.substr(0, out.size() - 4) : out;
  if (s.monte_carlo) return stem + "_histograms.png";
  return stem + (s.grid.size() >= 2 ? "_heatmaps.png" : "_metrics.png");
}

SweepPlot sweep_plot(const files::Study& study, const std::string& file, const std::vector<optimize::CaseResult>& rows,
                     const optimize::StudySummary& summary) {
  const StudySpec& s = study.spec;
  SweepPlot plot;
  plot.file = file;
  const std::vector<ShownMetric> metrics = shown_metrics(s);
  plot.script = script_start(file, metrics.size() + (s.monte_carlo ? 1 : 0));
  const std::string kind = s.monte_carlo ? "Monte Carlo" : "grid";
  const std::string heading = "amcd sweep: " + study.path + " (" + kind + ", " + std::to_string(summary.cases) + " cases)";
  if (!s.monte_carlo && s.grid.size() >= 2) heat_maps(plot, s, heading, rows, metrics);
  else if (!s.monte_carlo) metric_lines(plot, s, heading, rows, metrics);
  else histograms(plot, s, heading, rows, summary, metrics);
  return plot;
}

}  // namespace amcd::apps
