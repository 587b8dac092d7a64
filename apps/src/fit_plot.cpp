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

FitPlot fit_plot(const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r, const std::string& file) {
  FitPlot plot;
  plot.file = file;
  if (runs.empty()) return plot;
  const bool intervals = runs.front().kind == opt::DataKind::kIntervals;
  const std::vector<std::string>& columns = runs.front().columns;
  const std::size_t n = columns.size();
  const std::size_t per_row = std::min<std::size_t>(n, 3);
  const std::size_t blocks = (n + per_row - 1) / per_row;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  auto unit_of = [](const std::string& column) { return column == "CRBAR" ? std::string("A") : std::string("in"); };
  std::string& g = plot.script;
  // The data inline: one block per run and column, "x measured fitted residual".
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
  std::string estimates;
  for (const auto& p : r.parameters) {
    char b[160];
    if (p.stddev) std::snprintf(b, sizeof b, "%s %.4g +- %.3g %s", p.name.c_str(), p.value, *p.stddev, p.unit.c_str());
    else std::snprintf(b, sizeof b, "%s %.4g %s", p.name.c_str(), p.value, p.unit.c_str());
    estimates += (estimates.empty() ? "" : ", ") + std::string(b);
  }
  const std::string source = runs.size() == 1 ? runs.front().path : std::to_string(runs.size()) + " runs";
  char size[64];
  const int height = static_cast<int>(380 * blocks + 60);
  std::snprintf(size, sizeof size, "%d,%d", static_cast<int>(440 * per_row + 40), height);
  g = "set terminal pngcairo size " + std::string(size) + " font ',10'\nset output " + gnuplot_quote(file) +
      "\nset termoption noenhanced\n" + g;
  g += "set multiplot title " + gnuplot_quote("amcd fit-warp: " + source + ": " + estimates) + "\n";
  g += "set grid\nset autoscale xfix\n";
  const std::string xlabel = intervals ? "spin rate RPM (rev/min)" : "TIME (s)";
  // Panel geometry by hand (screen fractions): per block of up to three columns, the data panel
  // (the upper 62% of the block) above its residuals, sharing the x axis.
  const double top_margin = 55.0 / height;  // the figure's title, above the panels' keys
  const double block_height = (1.0 - top_margin) / static_cast<double>(blocks);
  const double width = 1.0 / static_cast<double>(per_row);
  for (std::size_t c = 0; c < n; ++c) {
    const std::string& column = columns[c];
    const std::size_t block = c / per_row, slot = c % per_row;
    const double block_top = 1.0 - top_margin - block * block_height;
    const double data_top = block_top - 0.05 * block_height, split = block_top - 0.60 * block_height;
    const double block_bottom = block_top - block_height + 0.13 * block_height;
    // The residual strip: symmetric about zero, three ticks (-a, 0, a), a a round number.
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
    const double decade = std::pow(10.0, std::floor(std::log10(largest)));
    double tick = decade;
    for (double f : {5.0, 2.0, 1.0})
      if (f * decade <= largest) { tick = f * decade; break; }
    char geometry[512];
    std::snprintf(geometry, sizeof geometry,
                  "set lmargin at screen %.4f\nset rmargin at screen %.4f\nset tmargin at screen %.4f\nset bmargin at screen %.4f\n",
                  (slot + 0.2) * width, (slot + 0.97) * width, data_top, split + 0.01);
    g += geometry;
    const std::string title = column + " (" + unit_of(column) + ")";
    plot.panels.push_back(title);
    g += "set label 3 " + gnuplot_quote(column) + " at graph 0, graph 1.04 left font ',12'\n";
    g += "set key at graph 1, graph 1.01 bottom right horizontal nobox noopaque\n";
    g += "set xlabel ''\nset format x ''\nset format y '%.3g'\nset autoscale y\nset ytics autofreq\nset ylabel " +
         gnuplot_quote(title) + "\nplot ";
    std::string residuals = "plot ";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const std::string block_name = "$d" + std::to_string(k) + "_" + column;
      const std::string run = runs.size() == 1 ? "" : " (run " + std::to_string(k + 1) + ")";
      const std::string colour = colours[k % 6];
      const std::string measured = "measured" + run, fitted = "fitted" + run;
      if (c == 0) plot.legend.push_back(measured), plot.legend.push_back(fitted);
      if (k > 0) g += ", ", residuals += ", ";
      g += block_name + " using 1:2 with points pt 7 ps 0.5 lc rgb '" + colour + "' title " + gnuplot_quote(measured) + ", " +
           block_name + " using 1:3 with lines lw 2 lc rgb '" + colour + "' title " + gnuplot_quote(fitted);
      residuals += block_name + " using 1:4 with points pt 7 ps 0.4 lc rgb '" + colour + "' notitle";
    }
    g += "\nunset label 3\nunset key\n";
    std::snprintf(geometry, sizeof geometry,
                  "set tmargin at screen %.4f\nset bmargin at screen %.4f\nset yrange [%.6g:%.6g]\nset ytics (%.6g, 0, %.6g)\n",
                  split - 0.005, block_bottom, -1.25 * largest, 1.25 * largest, -tick, tick);
    g += geometry;
    g += "set format x '%g'\nset format y '%.3g'\nset xlabel " + gnuplot_quote(xlabel) + "\nset ylabel " +
         gnuplot_quote("residual (" + unit_of(column) + ")") + "\n" + residuals + ", 0 with lines lc rgb 'black' notitle\n";
  }
  g += "unset multiplot\n";
  return plot;
}

}  // namespace amcd::apps
