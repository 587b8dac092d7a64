#include "amcd/apps/fit_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"

namespace amcd::apps {

namespace opt = amcd::optimize;

namespace {

// One colour per run (cycled).
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string unit_of(const std::string& column) { return column == "CRBAR" ? std::string("A") : std::string("in"); }

// The panels' geometry by hand (screen fractions): per block of up to three columns, the data
// panel (the upper 62% of the block) above its residuals, sharing the x axis.
struct Layout {
  std::size_t per_row;  // columns side by side
  double top_margin;    // the figure's title, above the panels' keys
  double block_height, width;
};

// The data inline: one block per run and column, "x measured fitted residual" (x: rpm for a
// per-interval table, time s for a history).
std::string data_blocks(const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r, bool intervals) {
  std::string g;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const opt::MeasuredRun& d = runs[k];
    for (std::size_t c = 0; c < d.columns.size(); ++c) {
      g += "$d" + std::to_string(k) + "_" + d.columns[c] + " << EOD\n";
      // A per-interval table's first row (the one-sample print at TIME = 0) is not fitted: not drawn.
      for (std::size_t i = intervals ? 1 : 0; i < d.time.size(); ++i) {
        const double x = intervals ? (d.rpm.empty() ? r.runs[k].model_rpm[i] : d.rpm[i]) : d.time[i];
        const double fitted = r.runs[k].fitted[c][i];
        // gnuplot's NaN (a point not drawn) where the model's run did not reach the row.
        g += plot_data(x) + " " + plot_data(d.values[c][i]) + " " + plot_data(fitted) + " " +
             plot_data(fitted - d.values[c][i]) + "\n";
      }
      g += "EOD\n";
    }
  }
  return g;
}

// The estimates for the title: "name value +- stddev unit, ...".
std::string estimates_text(const opt::WarpFitResult& r) {
  std::string estimates;
  for (const auto& p : r.parameters) {
    char b[160];
    if (p.stddev) std::snprintf(b, sizeof b, "%s %.4g +- %.3g %s", p.name.c_str(), p.value, *p.stddev, p.unit.c_str());
    else std::snprintf(b, sizeof b, "%s %.4g %s", p.name.c_str(), p.value, p.unit.c_str());
    estimates += (estimates.empty() ? "" : ", ") + std::string(b);
  }
  return estimates;
}

// The largest finite residual of one column over the runs that have it (1e-9 if none is above 0).
double largest_residual(const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r, const std::string& column,
                        bool intervals) {
  double largest = 0.0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& d = runs[k];
    const auto at = std::find(d.columns.begin(), d.columns.end(), column) - d.columns.begin();
    if (at >= static_cast<long>(d.columns.size())) continue;
    for (std::size_t i = intervals ? 1 : 0; i < d.time.size(); ++i)
      if (std::isfinite(r.runs[k].fitted[at][i] - d.values[at][i]))
        largest = std::max(largest, std::abs(r.runs[k].fitted[at][i] - d.values[at][i]));
  }
  if (!(largest > 0.0)) largest = 1e-9;
  return largest;
}

// The residual strip's tick a: 5, 2 or 1 times the decade of `largest`, the largest not above it.
double residual_tick(double largest) {
  const double decade = std::pow(10.0, std::floor(std::log10(largest)));
  double tick = decade;
  for (double f : {5.0, 2.0, 1.0})
    if (f * decade <= largest) { tick = f * decade; break; }
  return tick;
}

// Column c's curves over the runs: measured points and fitted lines onto the data panel's plot
// command, the residuals' points onto *residuals.
void add_curves(FitPlot& plot, const std::vector<opt::MeasuredRun>& runs, std::size_t c, std::string* residuals) {
  std::string& g = plot.script;
  const std::string& column = runs.front().columns[c];
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string block_name = "$d" + std::to_string(k) + "_" + column;
    const std::string run = runs.size() == 1 ? "" : " (run " + std::to_string(k + 1) + ")";
    const std::string colour = kColours[k % 6];
    const std::string measured = "measured" + run, fitted = "fitted" + run;
    if (c == 0) plot.legend.push_back(measured), plot.legend.push_back(fitted);
    if (k > 0) g += ", ", *residuals += ", ";
    g += block_name + " using 1:2 with points pt 7 ps 0.5 lc rgb '" + colour + "' title " + gnuplot_quote(measured) + ", " +
         block_name + " using 1:3 with lines lw 2 lc rgb '" + colour + "' title " + gnuplot_quote(fitted);
    *residuals += block_name + " using 1:4 with points pt 7 ps 0.4 lc rgb '" + colour + "' notitle";
  }
}

// Column c's two panels: the data and the fit above, the residuals below (a strip symmetric
// about zero with three ticks -a, 0, a).
void column_panels(FitPlot& plot, const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r, std::size_t c,
                   bool intervals, const Layout& layout) {
  std::string& g = plot.script;
  const std::string& column = runs.front().columns[c];
  const std::size_t block = c / layout.per_row, slot = c % layout.per_row;
  const double block_top = 1.0 - layout.top_margin - block * layout.block_height;
  const double data_top = block_top - 0.05 * layout.block_height, split = block_top - 0.60 * layout.block_height;
  const double block_bottom = block_top - layout.block_height + 0.13 * layout.block_height;
  const double largest = largest_residual(runs, r, column, intervals);
  const double tick = residual_tick(largest);
  char geometry[512];
  std::snprintf(geometry, sizeof geometry,
                "set lmargin at screen %.4f\nset rmargin at screen %.4f\nset tmargin at screen %.4f\nset bmargin at screen %.4f\n",
                (slot + 0.2) * layout.width, (slot + 0.97) * layout.width, data_top, split + 0.01);
  g += geometry;
  const std::string title = column + " (" + unit_of(column) + ")";
  plot.panels.push_back(title);
  g += "set label 3 " + gnuplot_quote(column) + " at graph 0, graph 1.04 left font ',12'\n";
  g += "set key at graph 1, graph 1.01 bottom right horizontal nobox noopaque\n";
  g += "set xlabel ''\nset format x ''\nset format y '%.3g'\nset autoscale y\nset ytics autofreq\nset ylabel " +
       gnuplot_quote(title) + "\nplot ";
  std::string residuals = "plot ";
  add_curves(plot, runs, c, &residuals);
  g += "\nunset label 3\nunset key\n";
  std::snprintf(geometry, sizeof geometry,
                "set tmargin at screen %.4f\nset bmargin at screen %.4f\nset yrange [%.6g:%.6g]\nset ytics (%.6g, 0, %.6g)\n",
                split - 0.005, block_bottom, -1.25 * largest, 1.25 * largest, -tick, tick);
  g += geometry;
  const std::string xlabel = intervals ? "spin rate RPM (rev/min)" : "TIME (s)";
  g += "set format x '%g'\nset format y '%.3g'\nset xlabel " + gnuplot_quote(xlabel) + "\nset ylabel " +
       gnuplot_quote("residual (" + unit_of(column) + ")") + "\n" + residuals + ", 0 with lines lc rgb 'black' notitle\n";
}

}  // namespace

FitPlot fit_plot(const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r, const std::string& file) {
  FitPlot plot;
  plot.file = file;
  if (runs.empty()) return plot;
  const bool intervals = runs.front().kind == opt::DataKind::kIntervals;
  const std::size_t n = runs.front().columns.size();
  Layout layout;
  layout.per_row = std::min<std::size_t>(n, 3);
  const std::size_t blocks = (n + layout.per_row - 1) / layout.per_row;
  std::string& g = plot.script;
  g = data_blocks(runs, r, intervals);
  const std::string source = runs.size() == 1 ? runs.front().path : std::to_string(runs.size()) + " runs";
  char size[64];
  const int height = static_cast<int>(380 * blocks + 60);  // pixels
  std::snprintf(size, sizeof size, "%d,%d", static_cast<int>(440 * layout.per_row + 40), height);
  g = "set terminal pngcairo size " + std::string(size) + " font ',10'\nset output " + gnuplot_quote(file) +
      "\nset termoption noenhanced\n" + g;
  g += "set multiplot title " + gnuplot_quote("amcd fit-warp: " + source + ": " + estimates_text(r)) + "\n";
  g += "set grid\nset autoscale xfix\n";
  layout.top_margin = 55.0 / height;
  layout.block_height = (1.0 - layout.top_margin) / static_cast<double>(blocks);
  layout.width = 1.0 / static_cast<double>(layout.per_row);
  for (std::size_t c = 0; c < n; ++c) column_panels(plot, runs, r, c, intervals, layout);
  g += "unset multiplot\n";
  return plot;
}

}  // namespace amcd::apps
