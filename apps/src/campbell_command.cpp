#include "amcd/apps/campbell_command.hpp"

#include <cmath>
#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/linearize/campbell.hpp"
#include "amcd/linearize/report.hpp"
#include "amcd/model/case_parameters.hpp"

namespace amcd::apps {

namespace lin = amcd::linearize;
using nlohmann::json;

namespace {

constexpr double kIn = kInchesPerFoot;

// ---------------------------------------------------------------- campbell

struct CampbellCommandOptions {
  CaseOptions case_options;
  lin::CampbellOptions sweep;
  std::string csv_file, json_file, transmissibility_file, critical_speeds_file, plot_file, plot_script_file;
  double speed_range_min = -1.0, speed_range_max = -1.0;  // < 0: the case's run
  bool no_refine = false, real_poles = false, quiet = false;
};

/// What the picture draws of one sweep point's mode.
struct PlotSample {
  double rpm, frequency_hz, damping;
};

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string optional_text(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, format, *v);
  return b;
}

/// The gnuplot script of the Campbell diagram: one column per model, frequency above, damping
/// below; a line per tracked mode (forward whirl reds, backward blues, no whirl greens),
/// excitation lines n x rev dashed, crossings circled, peak responses as vertical lines. Forward
// lines are drawn wider, so a backward line of the same damping (the continuous tilt pair) shows both.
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
        s += number_text(p.rpm) + " " + number_text(p.frequency_hz) + " " + number_text(p.damping) + "\n";
        last = p.rpm;
      }
      s += "EOD\n";
    }
    s += "$real" + std::to_string(k) + " << EOD\n";
    for (const PlotSample& p : real_poles[k]) s += number_text(p.rpm) + " " + number_text(p.frequency_hz) + " " + number_text(p.damping) + "\n";
    s += "EOD\n$cross" + std::to_string(k) + " << EOD\n";
    for (const lin::CriticalSpeed& c : r.critical_speeds)
      if (c.kind == lin::CriticalSpeedKind::kCrossing && c.model == lin::kAllModels[k])
        s += number_text(c.rpm) + " " + number_text(c.frequency_hz) + " " + number_text(c.damping) + "\n";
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
       "set xlabel 'spin rate (rpm)'\nset xrange [" + number_text(x_min) + ":" + number_text(x_max) + "]\n";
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
        s += "set ylabel 'damped natural frequency |Im s|/2 pi (Hz)'\nset yrange [0:" + number_text(y_max) + "]\n";
        // Excitation lines n x rev, labelled where they leave the panel.
        for (const lin::ExcitationOrder& e : r.excitation_orders) {
          const double x_end = std::min(x_max, y_max * 60.0 / e.order);
          char label[256];
          std::snprintf(label, sizeof label, "set label '%dX' at %s,%s left offset 0.3,0 textcolor rgb '#555555'\n", e.order,
                        number_text(0.97 * x_end).c_str(), number_text(0.97 * x_end * e.order / 60.0).c_str());
          s += label;
          parts.push_back("x*" + std::to_string(e.order) + "/60.0 with lines dt 2 lw 1.2 lc rgb '#777777' title '" +
                          std::to_string(e.order) + "X (" + e.source + ")'");
        }
      } else {
        s += "set ylabel 'damping ratio -Re s/|s| (unstable below 0)'\nset yrange [" + number_text(damping_low) + ":" +
             number_text(damping_high) + "]\n"
             "set object 1 rect from graph 0, first " + number_text(damping_low) + " to graph 1, first 0 fc rgb '#ffdddd' fs solid 1.0 noborder behind\n"
             "set arrow from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#aa0000' lw 1\n";
      }
      // Peak responses: vertical lines (station A's gaps labelled).
      for (const lin::CriticalSpeed& c : r.critical_speeds) {
        if (c.kind != lin::CriticalSpeedKind::kPeakResponse || c.model != kind) continue;
        s += "set arrow from " + number_text(c.rpm) + ", graph 0 to " + number_text(c.rpm) +
             ", graph 1 nohead dt 3 lw 1 lc rgb '" + (c.order == 2 ? std::string("#9467bd") : std::string("#bc80bd")) + "'\n";
        if (panel == 0 && (c.gap == "GAA" || c.gap == "GRA")) {
          char label[256];
          std::snprintf(label, sizeof label, "set label '%dX peak %s %.0f rpm' at %s, graph %s rotate by 90 right offset -0.4,0 textcolor rgb '#6a3d9a'\n",
                        c.order, c.gap.c_str(), c.rpm, number_text(c.rpm).c_str(), c.order == 2 ? "0.98" : "0.6");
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

int run_campbell(const CampbellCommandOptions& o) {
  SimulationCase c = build_case(o.case_options);
  lin::CampbellOptions s = o.sweep;
  s.refine = !o.no_refine;
  s.keep_points = false;
  if (o.speed_range_min >= 0.0) s.speed_range_min = o.speed_range_min;
  if (o.speed_range_max >= 0.0) s.speed_range_max = o.speed_range_max;
  if (std::string why; !lin::IsValid(s, &why))
    throw InputError(with_flags(why, {"rpm_min", "rpm_max", "rpm_step", "threads", "speed_range_min", "speed_range_max",
                                      "max_memory_mb"}));
  // Option combinations and output paths first: nothing is opened before they pass.
  if (!o.plot_file.empty() && o.csv_file.empty()) throw InputError("--plot needs --csv FILE (the plot's modes are that table)");
  if (!o.plot_script_file.empty() && o.plot_file.empty()) throw InputError("--plot-script needs --plot FILE.png");
  const std::string& config = o.case_options.config_file;
  check_output_path({"--csv", o.csv_file}, {{"--config", config}, {"--json", o.json_file},
                                            {"--transmissibility", o.transmissibility_file}, {"--critical-speeds", o.critical_speeds_file},
                                            {"--plot", o.plot_file}, {"--plot-script", o.plot_script_file}});
  check_output_path({"--json", o.json_file}, {{"--config", config}, {"--transmissibility", o.transmissibility_file},
                                              {"--critical-speeds", o.critical_speeds_file}, {"--plot", o.plot_file},
                                              {"--plot-script", o.plot_script_file}});
  check_output_path({"--transmissibility", o.transmissibility_file}, {{"--config", config}, {"--critical-speeds", o.critical_speeds_file},
                                                                      {"--plot", o.plot_file}, {"--plot-script", o.plot_script_file}});
  check_output_path({"--critical-speeds", o.critical_speeds_file}, {{"--config", config}, {"--plot", o.plot_file},
                                                                    {"--plot-script", o.plot_script_file}});
  check_output_path({"--plot", o.plot_file}, {{"--config", config}, {"--plot-script", o.plot_script_file}});
  check_output_path({"--plot-script", o.plot_script_file}, {{"--config", config}});
  std::unique_ptr<OutputFile> csv, js, tr, cs, script_out;
  if (!o.csv_file.empty()) csv = std::make_unique<OutputFile>(o.csv_file, "--csv");
  if (!o.json_file.empty()) js = std::make_unique<OutputFile>(o.json_file, "--json");
  if (!o.transmissibility_file.empty()) tr = std::make_unique<OutputFile>(o.transmissibility_file, "--transmissibility");
  if (!o.critical_speeds_file.empty()) cs = std::make_unique<OutputFile>(o.critical_speeds_file, "--critical-speeds");
  if (!o.plot_script_file.empty()) script_out = std::make_unique<OutputFile>(o.plot_script_file, "--plot-script");
  if (csv) {
    std::fprintf(csv->get(), "# amcd campbell: dt %g s, integrator %s x%d; s in 1/s and rad/s, z for the discrete models;"
                             " neutral spin states left out; mode: the tracked mode, label: its name (its whirl: the JSON's modes)\n",
                 c.run.time_step, integrator_name(c.run.integrator), c.run.substeps);
    std::fprintf(csv->get(), "model,rpm,mode,label,s_real,s_imag,z_real,z_imag,z_abs,frequency_hz,natural_frequency_hz,"
                             "damping_ratio,unstable\n");
  }
  if (tr)
    std::fprintf(tr->get(), "rpm,axial_a_sampled,axial_b_sampled,axial_c_sampled,axial_a_continuous,radial_a_sampled,"
                            "radial_a_continuous,gppp_predicted_in,gppp_predicted_continuous_in\n");
  // What the picture draws: per model, each drawn mode's line (upper half plane; memory modes
  // and real or overdamped poles left out; those poles with --real-poles as points).
  std::array<std::map<int, std::vector<PlotSample>>, 3> lines;
  std::array<std::vector<PlotSample>, 3> real_poles;
  auto on_point = [&](const lin::CampbellPoint& p) {
    for (int k = 0; k < 3; ++k) {
      const bool discrete = lin::kAllModels[k] != lin::ModelKind::kContinuous;
      for (std::size_t j = 0; j < p.models[k].modes.size(); ++j) {
        const lin::Mode& m = p.models[k].modes[j];
        if (csv)
          std::fprintf(csv->get(), "%s,%.10g,%d,%s,%s,%s,", lin::model_name(lin::kAllModels[k]), p.rpm, m.id, m.label.c_str(),
                       format_number(m.s.real()).c_str(), format_number(m.s.imag()).c_str());
        if (csv && discrete)
          std::fprintf(csv->get(), "%s,%s,%s,", format_number(m.z.real()).c_str(), format_number(m.z.imag()).c_str(),
                       format_number(std::abs(m.z)).c_str());
        else if (csv)
          std::fprintf(csv->get(), ",,,");
        if (csv)
          std::fprintf(csv->get(), "%s,%s,%s,%d\n", format_number(m.frequency_hz).c_str(),
                       format_number(m.natural_frequency_hz).c_str(), format_number(m.damping_ratio).c_str(), m.unstable ? 1 : 0);
        if (o.plot_file.empty() || m.label.find("memory") != std::string::npos) continue;
        const bool real = discrete ? m.z.imag() == 0.0 : m.s.imag() == 0.0;
        if (real || m.damping_ratio >= 0.99) {
          if (o.real_poles) real_poles[k].push_back({p.rpm, m.frequency_hz, m.damping_ratio});
        } else if (m.s.imag() > 0.0) {
          lines[k][m.id].push_back({p.rpm, m.frequency_hz, m.damping_ratio});
        }
      }
    }
    if (tr) {
      const lin::Transmissibility& t = p.transmissibility;
      std::fprintf(tr->get(), "%.10g,%s,%s,%s,%s,%s,%s,%s,%s\n", p.rpm, format_number(t.axial_sampled[0]).c_str(),
                   format_number(t.axial_sampled[1]).c_str(), format_number(t.axial_sampled[2]).c_str(),
                   format_number(t.axial_continuous[0]).c_str(), format_number(t.radial_sampled[0]).c_str(),
                   format_number(t.radial_continuous[0]).c_str(), format_number(t.gppp_sampled * kIn).c_str(),
                   format_number(t.gppp_continuous * kIn).c_str());
    }
  };
  lin::CampbellResult r;
  try {
    r = lin::campbell(c, s, on_point);
  } catch (const lin::LinearizationError& e) {
    throw InputError(e.what());
  }
  const double seconds = r.seconds;
  // The tables into place (a failed write: exit 2, the previous files left as they were).
  if (csv) csv->commit();
  if (tr) tr->commit();
  if (cs) {
    std::FILE* f = cs->get();
    std::fprintf(f, "# amcd campbell critical speeds: %s\n", lin::kCriticalSpeedNote);
    std::fprintf(f, "kind,model,rpm,order,mode,mode_id,whirl,frequency_hz,damping,gap,peak_response,amplification_factor,"
                    "half_power_low_rpm,half_power_high_rpm,in_speed_range,separation_margin_percent\n");
    auto opt = [](const std::optional<double>& v) { return v ? format_number(*v) : std::string(); };
    for (const lin::CriticalSpeed& x : r.critical_speeds) {
      const bool crossing = x.kind == lin::CriticalSpeedKind::kCrossing;
      std::fprintf(f, "%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%d,%s\n", lin::critical_speed_kind_name(x.kind),
                   lin::model_name(x.model), format_number(x.rpm).c_str(), x.order, crossing ? x.mode.c_str() : "",
                   crossing ? std::to_string(x.mode_id).c_str() : "", crossing ? lin::whirl_name(x.whirl) : "",
                   crossing ? format_number(x.frequency_hz).c_str() : "", crossing ? format_number(x.damping).c_str() : "",
                   crossing ? "" : x.gap.c_str(), crossing ? "" : format_number(x.peak_response).c_str(),
                   opt(x.amplification_factor).c_str(), opt(x.half_power_low_rpm).c_str(), opt(x.half_power_high_rpm).c_str(),
                   x.in_speed_range ? 1 : 0, format_number(x.separation_margin_percent).c_str());
    }
    cs->commit();
  }

  if (!o.quiet) {
    std::printf(" AMCD modes versus spin rate: %zu rpm points %g..%g by %g, dt %g s, integrator %s x%d (%.3f s)\n",
                r.rpms.size(), s.rpm_min, s.rpm_max, s.rpm_step, c.run.time_step, integrator_name(c.run.integrator),
                c.run.substeps, seconds);
    const char* meaning[3] = {"ideal analog PD", "the real sampled-data loop (ZOH plant, listing PD)",
                              "the listing's simulation (its integrator at dt)"};
    if (r.controller_blocks) {
      meaning[0] = "analog prototypes of the controller blocks";
      meaning[1] = "the sampled-data loop (ZOH plant, controller blocks)";
      meaning[2] = "the simulation's step (its integrator and controller blocks at dt)";
    }
    for (int k = 0; k < 3; ++k) {
      if (r.first_unstable_rpm[k]) {
        std::printf("   %-10s first unstable at %9.3f rpm", lin::model_name(lin::kAllModels[k]), *r.first_unstable_rpm[k]);
        if (r.boundary_rpm[k]) std::printf(" (boundary %.4f rpm)", *r.boundary_rpm[k]);
        std::printf(": %s at %.2f Hz  [%s]\n", r.first_unstable_mode[k].c_str(), r.first_unstable_frequency_hz[k], meaning[k]);
      } else {
        std::printf("   %-10s stable over the sweep  [%s]\n", lin::model_name(lin::kAllModels[k]), meaning[k]);
      }
    }
    if (r.integration_artifact())
      std::printf(" note: the simulation and sampled boundaries differ; the difference is an artifact of the integration "
                  "(%s at dt), not of the hardware\n", integrator_name(c.run.integrator));
    std::printf(" critical speeds (excitation orders");
    for (const lin::ExcitationOrder& e : r.excitation_orders) std::printf(" %dX", e.order);
    std::printf("; operating speed range %g..%g rpm for the separation margin):\n", r.speed_range_min, r.speed_range_max);
    std::printf("   %-13s %-10s %10s %5s  %-26s %9s %8s %7s %9s\n", "kind", "model", "rpm", "order", "mode (whirl) / gap",
                "f Hz", "damping", "AF", "margin %");
    for (const lin::CriticalSpeed& x : r.critical_speeds) {
      if (x.kind == lin::CriticalSpeedKind::kCrossing) {
        const std::string what = x.mode + " (" + lin::whirl_name(x.whirl) + ")";
        std::printf("   %-13s %-10s %10.2f %4dX  %-26s %9.3f %8.4f %7s %9.1f\n", "crossing", lin::model_name(x.model), x.rpm,
                    x.order, what.c_str(), x.frequency_hz, x.damping, "-", x.separation_margin_percent);
      } else {
        std::printf("   %-13s %-10s %10.2f %4dX  %-26s %9.3f %8s %7s %9.1f\n", "peak_response", lin::model_name(x.model), x.rpm,
                    x.order, x.gap.c_str(), x.order * x.rpm / 60.0, "-", optional_text(x.amplification_factor, "%.3f").c_str(),
                    x.separation_margin_percent);
      }
    }
    for (const lin::ExcitationOrder& e : r.excitation_orders)
      if (!e.peak_response && e.order != 1)
        std::printf("   %dX (%s): crossings only; the linear models' warp inputs are the 2X axial and 3X radial warp\n", e.order,
                    e.source.c_str());
    std::printf(" note: %s\n", lin::kCriticalSpeedNote);
  }
  if (js) {
    js->write(lin::to_json(r).dump(2) + "\n");
    js->commit();
  }
  if (!o.plot_file.empty()) {
    if (script_out) {
      script_out->write(campbell_script(r, lines, real_poles, o.real_poles, o.plot_file));
      script_out->commit();
    }
    draw_picture([&](const std::string& file) { return campbell_script(r, lines, real_poles, o.real_poles, file); },
                 o.plot_file, "--plot");
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_campbell_command(CLI::App& app) {
  auto o = std::make_shared<CampbellCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "campbell",
      "Campbell diagram: eigenvalues versus spin rate of the continuous (analog PD), sampled (the real sampled-data loop) "
      "and simulation (the listing's integrator) models, tracked and named modes with their whirl, each model's first "
      "unstable rpm, and the critical speeds (crossings with n x rev, peaks of the warp response)");
  add_case_options(*sub, o->case_options);
  // Case options of a run in time that a sweep of operating points does not use: not offered.
  // (--rpm-initial and --rpm-final name the sweep's ends here, as aliases of --rpm-min and --rpm-max.)
  const auto& table = case_parameters();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string key = table[i].key;
    for (const char* unused : {"print_interval", "rpm_initial", "rpm_final", "duration", "touchdown_gap", "max_samples",
                               "set_point_step_a", "set_point_step_b", "set_point_step_c", "spin_torque"})
      if (key == unused && o->case_options.options[i]) {
        sub->remove_option(o->case_options.options[i]);
        o->case_options.options[i] = nullptr;
      }
  }
  sub->add_option("--rpm-min,--rpm-initial", o->sweep.rpm_min, "first spin rate of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--rpm-max,--rpm-final", o->sweep.rpm_max, "last spin rate of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--rpm-step", o->sweep.rpm_step, "step of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--threads", o->sweep.threads, "worker threads [default 0: all cores]")->group("Sweep");
  sub->add_option("--max-memory-mb", o->sweep.max_memory_mb,
                  "work bound: a sweep estimated to need more memory than this is refused before it starts (about 10 KB "
                  "a point), MB [default 4096]")
      ->group("Sweep");
  sub->add_flag("--no-refine", o->no_refine, "do not bisect each model's stability boundary between sweep points")->group("Sweep");
  sub->add_option("--speed-range-min", o->speed_range_min,
                  "lowest operating speed for the critical speeds' separation margins, rev/min [default: the case's "
                  "rpm_initial..rpm_final, 0..1000]")
      ->group("Critical speeds");
  sub->add_option("--speed-range-max", o->speed_range_max, "highest operating speed for the separation margins, rev/min")
      ->group("Critical speeds");
  sub->add_option("--csv", o->csv_file,
                  "write every eigenvalue: model,rpm,mode,label,s_real,s_imag,z_real,z_imag,z_abs,frequency_hz,"
                  "natural_frequency_hz,damping_ratio,unstable (label: the tracked mode's name, the same at every rpm)")
      ->group("Output");
  sub->add_option("--json", o->json_file,
                  "write the summary: first_unstable_rpm, stability_boundary_rpm per model, critical_speeds, modes")
      ->group("Output");
  sub->add_option("--transmissibility", o->transmissibility_file,
                  "write the warp-to-gap transmissibility versus rpm and the GPPP it predicts (CSV)")
      ->group("Output");
  sub->add_option("--critical-speeds", o->critical_speeds_file,
                  "write the critical speeds (CSV): kind,model,rpm,order,mode,mode_id,whirl,frequency_hz,damping,gap,"
                  "peak_response,amplification_factor,half_power_low_rpm,half_power_high_rpm,in_speed_range,"
                  "separation_margin_percent")
      ->group("Output");
  sub->add_option("--plot", o->plot_file,
                  "PNG of the Campbell diagram: frequency and damping of each tracked mode versus rpm per model, "
                  "excitation lines, critical speeds (needs --csv)")
      ->group("Output");
  sub->add_flag("--real-poles", o->real_poles, "draw the real and overdamped poles (damping ratio >= 0.99) as points on the plot")
      ->group("Output");
  sub->add_option("--plot-script", o->plot_script_file, "also write the plot's gnuplot script (with its data)")->group("Output");
  sub->add_flag("--quiet", o->quiet, "print no report (errors still go to standard error)")->group("Output");
  return [o]() { return run_campbell(*o); };
}

}  // namespace amcd::apps
