#include "amcd/apps/linearize_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/apps/zone_options.hpp"
#include "amcd/linearize/report.hpp"
#include "amcd/linearize/stiffness.hpp"
#include "amcd/model/equilibrium.hpp"

namespace amcd::apps {

namespace lin = amcd::linearize;
using nlohmann::json;

namespace {

constexpr double kIn = kInchesPerFoot;

// ---------------------------------------------------------------- linearize

struct LinearizeOptions {
  CaseOptions case_options;
  double rpm = 0.0;
  std::string json_file, sensitivity_file, plot_file;
  int points = 1200;
  ZoneOptions zones;
};

void print_modes(const char* title, const lin::ModalAnalysis& a, bool discrete) {
  std::printf(" %s: %s (max %s = %.6f)\n", title, a.unstable ? "UNSTABLE" : "stable", discrete ? "|z|" : "Re s",
              a.growth);
  std::printf("   %-18s %12s %12s %9s %9s %9s\n", "mode", "Re s 1/s", "Im s rad/s", "f Hz", "zeta", discrete ? "|z|" : "");
  for (const lin::Mode& m : a.modes) {
    if (m.s.imag() < 0.0) continue;  // one line per conjugate pair
    if (discrete)
      std::printf("   %-18s %12.4f %12.4f %9.3f %9.4f %9.6f%s\n", m.label.c_str(), m.s.real(), m.s.imag(), m.frequency_hz,
                  m.damping_ratio, std::abs(m.z), m.unstable ? "  unstable" : "");
    else
      std::printf("   %-18s %12.4f %12.4f %9.3f %9.4f%s\n", m.label.c_str(), m.s.real(), m.s.imag(), m.frequency_hz,
                  m.damping_ratio, m.unstable ? "  unstable" : "");
  }
}

int run_linearize(const LinearizeOptions& o) {
  SimulationCase c = build_case(o.case_options);
  lin::AnalysisOptions analysis;
  analysis.rpm = o.rpm;
  analysis.points = o.points;
  analysis.zones = o.zones.limits;
  if (std::string why; !analysis.IsValid(&why)) throw InputError(with_flags(why, {"rpm", "points", "iso_ab", "iso_bc", "iso_cd"}));
  // Option combinations and output paths first: nothing is opened before they pass.
  if (!o.plot_file.empty() && o.sensitivity_file.empty())
    throw InputError("--plot needs --sensitivity FILE (the plot reads that table)");
  const std::string& config = o.case_options.config_file;
  check_output_path({"--json", o.json_file}, {{"--config", config}, {"--sensitivity", o.sensitivity_file}, {"--plot", o.plot_file}});
  check_output_path({"--sensitivity", o.sensitivity_file}, {{"--config", config}, {"--plot", o.plot_file}});
  check_output_path({"--plot", o.plot_file}, {{"--config", config}});
  std::unique_ptr<OutputFile> json_out, sens_out;
  if (!o.json_file.empty()) json_out = std::make_unique<OutputFile>(o.json_file, "--json");
  if (!o.sensitivity_file.empty()) sens_out = std::make_unique<OutputFile>(o.sensitivity_file, "--sensitivity");

  lin::LinearizationReport report;
  try {
    report = lin::analyse(c, analysis);
  } catch (const lin::LinearizationError& e) {
    throw InputError(e.what());
  }
  const lin::LinearModels& m = report.models;
  const lin::OperatingPoint& p = m.point;
  const lin::BearingStiffness& k = report.stiffness;
  const auto& modes = report.modes;
  const lin::ModalAnalysis& open_modes = report.open_loop;
  const auto& loops_sampled = report.loops_sampled;
  const auto& loops_continuous = report.loops_continuous;
  const lin::Transmissibility& t = report.transmissibility;

  // Report.
  std::printf(" AMCD linearization at %.3f rpm (OMG3 = %.6f rad/s), controller period dt = %g s, integrator %s x%d\n",
              o.rpm, p.spin_rate, m.dt, integrator_name(m.integrator), m.substeps);
  std::printf(" operating point: X30 = %.9E / %.9E / %.9E in (stations A/B/C, the listing's secant)%s\n",
              p.equilibrium_gap[0] * kIn, p.equilibrium_gap[1] * kIn, p.equilibrium_gap[2] * kIn,
              p.refined ? "; Newton-polished for the differing set points" : "");
  std::printf("   X3 = %.9E in, TH1 = %.6E rad, TH2 = %.6E rad; currents IAA/IAB/IAC = %.6f/%.6f/%.6f A\n",
              p.state[kX3] * kIn, p.state[kTH1], p.state[kTH2], p.current[0], p.current[1], p.current[2]);
  std::printf("   equilibrium residual: force %.3E lb, torque %.3E lb ft%s\n", p.max_force_residual, p.max_torque_residual,
              p.current_limits_active ? "; a current limit is active at the operating point" : "");
  std::printf(" stiffness per station (lb/in, lb/A):  kx = dF/dgap   ki = dF/dI   ki*KAA - kx   ki*KAR (lb s/in)\n");
  for (int st = 0; st < 3; ++st)
    std::printf("   axial  %c  %12.3f %12.5f %13.3f %12.5f\n", 'A' + st, k.axial[st].position_stiffness / kIn,
                k.axial[st].current_gain, k.axial[st].closed_loop_stiffness / kIn, k.axial[st].closed_loop_damping / kIn);
  std::printf("   radial    %12.3f %12.5f %13.3f %12.5f   (KRM, KRB)\n", k.radial[0].position_stiffness / kIn,
              k.radial[0].current_gain, k.radial[0].closed_loop_stiffness / kIn, k.radial[0].closed_loop_damping / kIn);
  print_modes("open loop (currents held)", open_modes, false);
  print_modes("continuous closed loop (analog PD)", modes[0], false);
  print_modes("sampled (ZOH plant, the listing's PD)", modes[1], true);
  print_modes("simulation (one step of the simulator)", modes[2], true);
  if (report.integration_artifact())
    std::printf(" note: the sampled loop is %s but the simulation is %s: an artifact of the integration, not of the hardware\n",
                modes[1].unstable ? "unstable" : "stable", modes[2].unstable ? "unstable" : "stable");
  std::printf(" sensitivity (sampled loop, others closed):  peak |S|  (dB)   at Hz  zone  GM+ dB  GM- dB  PM deg\n");
  for (const auto& l : loops_sampled) {
    auto f = [](const std::optional<double>& v) {
      char b[32];
      if (v) std::snprintf(b, sizeof b, "%7.2f", *v);
      else std::snprintf(b, sizeof b, "%7s", "-");
      return std::string(b);
    };
    std::printf("   %-9s %28.3f %6.2f %7.2f   %c  %s %s %s\n", l.loop.c_str(), l.peak, 20 * std::log10(l.peak),
                l.peak_frequency_hz, l.zone, f(l.gain_margin_upper_db).c_str(), f(l.gain_margin_lower_db).c_str(),
                f(l.phase_margin_deg).c_str());
  }
  std::printf(" warp transmissibility: axial 2/rev |GAA|/WAL = %.4f (sampled), %.4f (continuous); predicted GPPP %.4E in;"
              " radial 3/rev |GRA|/WRL = %.4f\n",
              t.axial_sampled[0], t.axial_continuous[0], t.gppp_sampled * kIn, t.radial_sampled[0]);

  if (sens_out) {
    std::FILE* f = sens_out->get();
    std::fprintf(f, "# amcd linearize --rpm %g: station-loop sensitivity |S| = |1/(1+L)| and loop gain |L|, other loops closed\n", o.rpm);
    std::fprintf(f, "frequency_hz");
    for (const char* model : {"sampled", "continuous"})
      for (const auto& l : loops_sampled) {
        std::string name = l.loop;
        for (char& ch : name) if (ch == ' ') ch = '_';
        std::fprintf(f, ",S_%s_%s,L_%s_%s", model, name.c_str(), model, name.c_str());
      }
    std::fprintf(f, "\n");
    for (std::size_t i = 0; i < loops_sampled[0].frequency_hz.size(); ++i) {
      std::fprintf(f, "%s", format_number(loops_sampled[0].frequency_hz[i]).c_str());
      for (const auto* set : {&loops_sampled, &loops_continuous})
        for (const auto& l : *set)
          std::fprintf(f, ",%s,%s", format_number(l.sensitivity[i]).c_str(), format_number(l.loop_gain[i]).c_str());
      std::fprintf(f, "\n");
    }
    sens_out->commit();
  }

  if (json_out) {
    json_out->write(lin::to_json(report).dump(2) + "\n");
    json_out->commit();
  }
  if (!o.plot_file.empty()) {
    OutputFile probe(o.plot_file, "--plot");  // writable?
    std::string script = "set terminal pngcairo size 1000,650\nset output " + gnuplot_quote(o.plot_file) +
                         "\nset datafile separator ','\nset logscale x\nset grid\nset key outside right\n"
                         "set xlabel 'frequency (Hz)'\nset ylabel '|S| (sensitivity, loop broken at one station)'\n"
                         "set title 'Station-loop sensitivity at " + std::to_string(o.rpm) + " rpm, dt " + std::to_string(m.dt) +
                         " s (sampled loop)'\n"
                         "set arrow from graph 0, first 3 to graph 1, first 3 nohead dt 2 lc rgb 'gray'\n"
                         "plot for [k=0:5] " + gnuplot_quote(o.sensitivity_file) +
                         " skip 2 using 1:(column(2+2*k)) with lines lw 2 title columnheader(2+2*k)\n";
    if (std::string e = run_gnuplot(script); !e.empty()) std::fprintf(stderr, "amcd linearize: --plot: %s\n", e.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_linearize_command(CLI::App& app) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* sub = app.add_subcommand(
      "linearize",
      "Linear models at one spin rate: operating point, bearing stiffnesses, state-space matrices (continuous, "
      "sampled, simulation), eigenvalues, station-loop sensitivity and margins, warp transmissibility");
  add_case_options(*sub, o->case_options);
  sub->add_option("--rpm", o->rpm, "spin rate of the operating point, rev/min")->required()->group("Linearization");
  sub->add_option("--json", o->json_file, "write everything as JSON (matrices in the listing's units)")->group("Output");
  sub->add_option("--sensitivity", o->sensitivity_file, "write the sensitivity |S| and loop gain |L| of each station loop versus frequency (CSV)")
      ->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of the sensitivity functions (needs --sensitivity)")->group("Output");
  sub->add_option("--points", o->points, "frequency points from 0.01 Hz to the Nyquist frequency [default 1200]")
      ->group("Frequency response");
  o->zones.add(*sub, "Frequency response");
  return [o]() { return run_linearize(*o); };
}

}  // namespace amcd::apps
