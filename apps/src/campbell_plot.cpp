#include "amcd/apps/campbell_plot.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "amcd/apps/plot.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd::apps {

namespace lin = amcd::linearize;

std::string campbell_script(const lin::CampbellResult& r, const std::array<std::map<int, std::vector<PlotSample>>, 3>& lines,
                            const std::array<std::vector<PlotSample>, 3>& real_poles, bool show_real_poles,
                            const std::string& png) {
  std::string s = "set terminal pngcairo size 1800,1400 font ',10'\nset output " + gnuplot_quote(png) + "\n";
  char title[256];
  std::snprintf(title, sizeof title, "Campbell diagram: damped natural frequencies and damping versus spin rate, dt %g s, %s x%d",
                r.time_step, integrator_name(r.integrator), r.substeps);
  // The data, one block per line: rows rpm, frequency, damping; a blank row where the line is not drawn.
  for (int k = 0; k < 3; ++k) {
    for (const auto& [id, samples] : lines[k]) {
      s += "$m" + std::to_string(k) + "_" + std::to_string(id) + " << EOD\n";
      double last = -1e300;
      for (const PlotSample& p : samples) {
        if (last > -1e300 && p.rpm - last > 1.5 * r.options.rpm_step) s += "\n";
        s += plot_number(p.rpm) + " " + plot_number(p.frequency_hz) + " " + plot_number(p.damping) + "\n";
        last = p.rpm;
      }
      s += "EOD\n";
    }
    s += "$real" + std::to_string(k) + " << EOD\n";
    for (const PlotSample& p : real_poles[k]) s += plot_number(p.rpm) + " " + plot_number(p.frequency_hz) + " " + plot_number(p.damping) + "\n";
    s += "EOD\n$cross" + std::to_string(k) + " << EOD\n";
    for (const lin::CriticalSpeed& c : r.critical_speeds)
      if (c.kind == lin::CriticalSpeedKind::kCrossing && c.model == lin::kAllModels[k])
        s += plot_number(c.rpm) + " " + plot_number(c.frequency_hz) + " " + plot_number(c.damping) + "\n";
    s += "EOD\n";
  }
  double f_max = 0.0, d_min = 0.0, d_max = 0.0;
  for (int k = 0; k < 3; ++k)
    for (const auto& [id, samples] : lines[k])
      for (const PlotSample& p : samples) f_max = std::max(f_max, p.frequency_hz), d_min = std::min(d_min, p.damping), d_max = std::max(d_max, p.damping);
  if (show_real_poles)  // their damping on the scale too (their frequency: 0 Hz, or the Nyquist frequency off the scale)
    for (int k = 0; k < 3; ++k)
      for (const PlotSample& p : real_poles[k]) d_min = std::min(d_min, p.damping), d_max = std::max(d_max, p.damping);
  const double x_min = r.options.rpm_min, x_max = r.options.rpm_max > r.options.rpm_min ? r.options.rpm_max : r.options.rpm_min + 1.0;
  const double y_max = 1.1 * std::max(f_max, 1.0);
  const double damping_low = d_min - 0.05 * std::max(0.2, d_max - d_min);
  const double damping_high = d_max + 0.05 * std::max(0.2, d_max - d_min);
  s += "set multiplot layout 2,3 title '" + std::string(title) + "'\nset grid\nset key outside below center horizontal maxcols 2 font ',9' samplen 3\n"
       "set xlabel 'spin rate (rpm)'\nset xrange [" + plot_number(x_min) + ":" + plot_number(x_max) + "]\n";
  const char* forward[] = {"#d62728", "#ff7f0e", "#e377c2", "#8c1a1a"};
  const char* backward[] = {"#1f77b4", "#17becf", "#393b79", "#6baed6"};
  const char* none[] = {"#2ca02c", "#8c564b", "#bcbd22", "#7f7f7f"};
  const char* model_title[3] = {"continuous (ideal analog PD)", "sampled (ZOH plant, listing PD)",
                                "simulation (listing integrator at dt)"};
  if (r.controller_blocks) {
    model_title[0] = "continuous (analog prototypes of the blocks)";
    model_title[1] = "sampled (ZOH plant, controller blocks)";
    model_title[2] = "simulation (integrator and controller blocks at dt)";
  }
  for (int panel = 0; panel < 2; ++panel)
    for (int k = 0; k < 3; ++k) {
      const lin::ModelKind kind = lin::kAllModels[k];
      s += "unset label\nunset arrow\nunset object\n";
      s += "set title '" + std::string(model_title[k]) + "'\n";
      std::vector<std::string> parts;
      if (panel == 0) {
        s += "set ylabel 'damped natural frequency |Im s|/2 pi (Hz)'\nset yrange [0:" + plot_number(y_max) + "]\n";
        // Excitation lines n x rev, labelled where they leave the panel.
        for (const lin::ExcitationOrder& e : r.excitation_orders) {
          const double x_end = std::min(x_max, y_max * 60.0 / e.order);
          char label[256];
          std::snprintf(label, sizeof label, "set label '%dX' at %s,%s left offset 0.3,0 textcolor rgb '#555555'\n", e.order,
                        plot_number(0.97 * x_end).c_str(), plot_number(0.97 * x_end * e.order / 60.0).c_str());
          s += label;
          parts.push_back("x*" + std::to_string(e.order) + "/60.0 with lines dt 2 lw 1.2 lc rgb '#777777' title '" +
                          std::to_string(e.order) + "X (" + e.source + ")'");
        }
      } else {
        s += "set ylabel 'damping ratio -Re s/|s| (unstable below 0)'\nset yrange [" + plot_number(damping_low) + ":" +
             plot_number(damping_high) + "]\n"
             "set object 1 rect from graph 0, first " + plot_number(damping_low) + " to graph 1, first 0 fc rgb '#ffdddd' fs solid 1.0 noborder behind\n"
             "set arrow from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#aa0000' lw 1\n";
      }
      // Peak responses: vertical lines (station A's gaps labelled).
      for (const lin::CriticalSpeed& c : r.critical_speeds) {
        if (c.kind != lin::CriticalSpeedKind::kPeakResponse || c.model != kind) continue;
        s += "set arrow from " + plot_number(c.rpm) + ", graph 0 to " + plot_number(c.rpm) +
             ", graph 1 nohead dt 3 lw 1 lc rgb '" + (c.order == 2 ? std::string("#9467bd") : std::string("#bc80bd")) + "'\n";
        if (panel == 0 && (c.gap == "GAA" || c.gap == "GRA")) {
          char label[256];
          std::snprintf(label, sizeof label, "set label '%dX peak %s %.0f rpm' at %s, graph %s rotate by 90 right offset -0.4,0 textcolor rgb '#6a3d9a'\n",
                        c.order, c.gap.c_str(), c.rpm, plot_number(c.rpm).c_str(), c.order == 2 ? "0.98" : "0.6");
          s += label;
        }
      }
      std::map<std::string, int> seen;
      int f = 0, b = 0, n = 0;
      const int every = std::max<int>(1, static_cast<int>(r.rpms.size() / 12));
      for (const auto& [id, samples] : lines[k]) {
        const lin::TrackedMode& t = r.tracks[k][id];
        const char* colour = t.whirl == lin::Whirl::kForward ? forward[f++ % 4]
                             : t.whirl == lin::Whirl::kBackward ? backward[b++ % 4] : none[n++ % 4];
        const char* marker = t.whirl == lin::Whirl::kForward ? "9" : t.whirl == lin::Whirl::kBackward ? "11" : "7";
        std::string name = t.name;
        const int count = ++seen[t.name];
        if (count > 1) name += " #" + std::to_string(count);
        name += t.whirl == lin::Whirl::kNone ? std::string(", no whirl") : std::string(", ") + lin::whirl_name(t.whirl) + " whirl";
        parts.push_back("$m" + std::to_string(k) + "_" + std::to_string(id) + " using 1:" + (panel == 0 ? "2" : "3") +
                        " with linespoints lw " + (t.whirl == lin::Whirl::kForward ? "3" : "1.5") + " pt " + marker + " ps 1.1 pi " + std::to_string(every) + " lc rgb '" + colour +
                        "' title '" + name + "'");
      }
      bool any_crossing = false;
      for (const lin::CriticalSpeed& c : r.critical_speeds)
        any_crossing = any_crossing || (c.kind == lin::CriticalSpeedKind::kCrossing && c.model == kind);
      if (show_real_poles && !real_poles[k].empty())  // an empty block would make gnuplot warn
        parts.push_back("$real" + std::to_string(k) + " using 1:" + (panel == 0 ? "2" : "3") +
                        " with points pt 7 ps 0.3 lc rgb 'black' title 'real poles'");
      if (any_crossing)
        parts.push_back("$cross" + std::to_string(k) + " using 1:" + (panel == 0 ? "2" : "3") +
                        " with points pt 6 ps 2 lw 2 lc rgb 'black' title 'crossing (critical speed)'");
      if (parts.empty()) parts.push_back("NaN notitle");  // nothing to draw in this panel
      s += "plot ";
      for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? ", \\\n     " : "") + parts[i];
      s += "\n";
    }
  s += "unset multiplot\n";
  return s;
}

}  // namespace amcd::apps
