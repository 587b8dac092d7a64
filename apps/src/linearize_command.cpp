#include "amcd/apps/linearize_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/linearize_outputs.hpp"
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
  std::string json_file, sensitivity_file, plot_file, bode_file, nyquist_file, matlab_file;
  int points = 1200;
  bool no_neutral_states = false;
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

std::string margin_cell(const std::optional<double>& v, const char* format = "%8.2f") {
  char b[32];
  if (v) std::snprintf(b, sizeof b, format, *v);
  else std::snprintf(b, sizeof b, "%8s", "-");
  return b;
}

void print_loops(const char* title, const std::vector<lin::LoopResponse>& loops) {
  std::printf(" station loops, %s, each broken at its current with the others closed:\n", title);
  std::printf("   %-9s %8s %7s %8s %4s %8s %8s %8s %8s %8s %8s %8s\n", "loop", "peak |S|", "(dB)", "at Hz", "zone",
              "GM dB", "at Hz", "GM+ dB", "GM- dB", "PM deg", "at Hz", "1/|S|max");
  for (const auto& l : loops) {
    const lin::LoopMargins& g = l.margins;
    std::printf("   %-9s %8.3f %7.2f %8.2f %4c %s %s %s %s %s %s %8.3f\n", l.loop.c_str(), l.peak, 20 * std::log10(l.peak),
                l.peak_frequency_hz, l.zone, margin_cell(g.gain_margin_db).c_str(),
                margin_cell(g.phase_crossover_hz).c_str(), margin_cell(g.gain_margin_upper_db).c_str(),
                margin_cell(g.gain_margin_lower_db).c_str(), margin_cell(g.phase_margin_deg).c_str(),
                margin_cell(g.gain_crossover_hz).c_str(), l.stability_margin);
  }
}

/// The analysis's settings from the options, checked.
lin::AnalysisOptions analysis_options(const LinearizeOptions& o) {
  lin::AnalysisOptions analysis;
  analysis.rpm = o.rpm;
  analysis.points = o.points;
  analysis.zones = o.zones.limits;
  analysis.keep_neutral_states = !o.no_neutral_states;
  if (std::string why; !analysis.IsValid(&why)) throw InputError(with_flags(why, {"rpm", "points", "iso_ab", "iso_bc", "iso_cd"}));
  return analysis;
}

/// Output paths first: nothing is opened before they pass (each differs from the case file and
/// from the outputs after it).
void check_outputs(const LinearizeOptions& o) {
  const std::string& config = o.case_options.config_file;
  const std::vector<std::pair<std::string, std::string>> outputs{
      {"--json", o.json_file}, {"--sensitivity", o.sensitivity_file}, {"--matlab", o.matlab_file},
      {"--plot", o.plot_file}, {"--bode", o.bode_file},               {"--nyquist", o.nyquist_file}};
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    std::vector<std::pair<std::string, std::string>> others{{"--config", config}};
    others.insert(others.end(), outputs.begin() + i + 1, outputs.end());
    check_output_path(outputs[i], others);
  }
}

/// The document outputs asked for (null: not asked for), each renamed into place when committed.
struct LinearizeOutputs {
  std::unique_ptr<OutputFile> json_out, sens_out, matlab_out;
};

LinearizeOutputs open_outputs(const LinearizeOptions& o) {
  LinearizeOutputs out;
  out.json_out = open_if_named(o.json_file, "--json");
  out.sens_out = open_if_named(o.sensitivity_file, "--sensitivity");
  out.matlab_out = open_if_named(o.matlab_file, "--matlab");
  return out;
}

/// The report's operating point: the gaps (in), the rotor's state and the currents (A), the
/// equilibrium's residual, each station's stiffness, and the controller blocks' set points.
void print_operating_point(const lin::LinearizationReport& report, double rpm) {
  const lin::LinearModels& m = report.models;
  const lin::OperatingPoint& p = m.point;
  const lin::BearingStiffness& k = report.stiffness;
  std::printf(" AMCD linearization at %.3f rpm (OMG3 = %.6f rad/s), controller period dt = %g s, integrator %s x%d\n",
              rpm, p.spin_rate, m.dt, integrator_name(m.integrator), m.substeps);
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
  if (m.controller_blocks)
    std::printf(" controller blocks (the case's tables): set points %.9E / %.9E / %.9E in, commands %.6f/%.6f/%.6f A;"
                " %zu controller states\n",
                p.set_point[0] * kIn, p.set_point[1] * kIn, p.set_point[2] * kIn, p.command[0], p.command[1],
                p.command[2], p.controller_state.size());
}

/// The report's models: the open loop's and the three closed loops' modes, the station loops'
/// margins, and the warp transmissibility.
void print_models(const lin::LinearizationReport& report) {
  const lin::LinearModels& m = report.models;
  const auto& modes = report.modes;
  const lin::Transmissibility& t = report.transmissibility;
  const bool blocks = m.controller_blocks;
  print_modes("open loop (currents held)", report.open_loop, false);
  print_modes(blocks ? "continuous closed loop (the blocks' prototypes)" : "continuous closed loop (analog PD)", modes[0], false);
  print_modes(blocks ? "sampled (ZOH plant, the controller blocks)" : "sampled (ZOH plant, the listing's PD)", modes[1], true);
  print_modes("simulation (one step of the simulator)", modes[2], true);
  if (report.integration_artifact())
    std::printf(" note: the sampled loop is %s but the simulation is %s: an artifact of the integration, not of the hardware\n",
                modes[1].unstable ? "unstable" : "stable", modes[2].unstable ? "unstable" : "stable");
  print_loops(blocks ? "sampled (ZOH plant, the controller blocks)" : "sampled (ZOH plant, the listing's PD)", report.loops_sampled);
  print_loops(blocks ? "continuous (the blocks' prototypes)" : "continuous (analog PD)", report.loops_continuous);
  std::printf("   GM: the gain margin nearest 0 dB (1/|L| where arg L = 180 deg), at its phase crossover; GM+ the gain\n"
              "   increase, GM- the decrease (an unstable open loop) that destabilizes the loop; PM = arg L + 180 deg at\n"
              "   |L| = 1, the smallest; 1/|S|max the distance from -1. '-': no such crossing between 0 Hz and the\n"
              "   Nyquist frequency %g Hz (no phase crossover: no gain margin of that sign; |L| never 1: no PM).\n",
              0.5 / m.dt);
  std::printf(" warp transmissibility: axial 2/rev |GAA|/WAL = %.4f (sampled), %.4f (continuous); predicted GPPP %.4E in;"
              " radial 3/rev |GRA|/WRL = %.4f\n",
              t.axial_sampled[0], t.axial_continuous[0], t.gppp_sampled * kIn, t.radial_sampled[0]);
}

/// The documents into place: the frequency responses, the JSON, the MATLAB script.
void write_documents(LinearizeOutputs& out, const lin::LinearizationReport& report) {
  if (out.sens_out) {
    write_frequency_response_csv(out.sens_out->get(), report);
    out.sens_out->commit();
  }
  if (out.json_out) {
    out.json_out->write(lin::to_json(report).dump(2) + "\n");
    out.json_out->commit();
  }
  if (out.matlab_out) {
    out.matlab_out->write(matlab_script(report));
    out.matlab_out->commit();
  }
}

/// The pictures asked for: the sensitivity, Bode and Nyquist diagrams.
void draw_pictures(const LinearizeOptions& o, const lin::LinearizationReport& report) {
  struct Requested {
    const std::string* file;
    const char* option;
    std::string (*script)(const lin::LinearizationReport&, const std::string&);
  };
  std::vector<apps::Picture> pictures;
  for (const Requested& p : {Requested{&o.plot_file, "--plot", sensitivity_plot_script},
                           Requested{&o.bode_file, "--bode", bode_plot_script},
                           Requested{&o.nyquist_file, "--nyquist", nyquist_plot_script}}) {
    if (p.file->empty()) continue;
    const auto script = p.script;
    pictures.push_back({[&report, script](const std::string& file) { return script(report, file); }, *p.file, p.option});
  }
  apps::draw_pictures(pictures);
}

int run_linearize(const LinearizeOptions& o) {
  SimulationCase c = build_case(o.case_options);
  const lin::AnalysisOptions analysis = analysis_options(o);
  check_outputs(o);
  LinearizeOutputs out = open_outputs(o);
  lin::LinearizationReport report;
  try {
    report = lin::analyse(c, analysis);
  } catch (const lin::LinearizationError& e) {
    throw InputError(e.what());
  }
  print_operating_point(report, o.rpm);
  print_models(report);
  std::fflush(stdout);
  write_documents(out, report);
  draw_pictures(o, report);
  return kExitOk;
}

}  // namespace

std::function<int()> add_linearize_command(CLI::App& app) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* sub = app.add_subcommand(
      "linearize",
      "Linear models at one spin rate: operating point, bearing stiffnesses, state-space matrices (continuous, "
      "sampled, simulation), eigenvalues, station-loop frequency response and margins, warp transmissibility");
  add_case_options(*sub, o->case_options, CaseOptionSet::kModel);  // no run options (--duration, --rpm-final, ..)
  sub->add_option("--rpm", o->rpm, "spin rate of the operating point, rev/min")->required()->group("Linearization");
  sub->add_flag("--no-neutral-states", o->no_neutral_states,
                "leave the neutral spin states H3, TH3 (and their AB2 memory) out of the JSON's and the MATLAB "
                "script's matrices")
      ->group("Linearization");
  sub->add_option("--json", o->json_file,
                  "write everything as JSON: the models' A, B, C, D with names, units (the listing's: ft, A, ...) and "
                  "sample time, eigenvalues, margins ('-': standard output)")
      ->group("Output");
  sub->add_option("--matlab", o->matlab_file,
                  "write a MATLAB/Octave script building ss objects plant_continuous, plant_sampled and the station "
                  "loops L_continuous.axial_A .. L_sampled.radial_C ('-': standard output)")
      ->group("Output");
  sub->add_option("--sensitivity", o->sensitivity_file,
                  "write the frequency response of each station loop (CSV): |S|, |L|, and L, S as dB, phase (deg), "
                  "re, im ('-': standard output)")
      ->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of the sensitivity |S| (dB) of each loop with the ISO 14839-3 zone limits")
      ->group("Output");
  sub->add_option("--bode", o->bode_file, "PNG of the Bode diagram (|L| dB, phase deg) of each station loop")->group("Output");
  sub->add_option("--nyquist", o->nyquist_file,
                  "PNG of the Nyquist diagram of each station loop with the critical point -1 and the |S|-peak circle")
      ->group("Output");
  sub->add_option("--points", o->points,
                  "frequencies, log-spaced from 0.01 Hz to the Nyquist frequency 1/(2 dt), both included [default 1200]")
      ->group("Frequency response");
  o->zones.add(*sub, "Frequency response");
  return [o]() { return run_linearize(*o); };
}

}  // namespace amcd::apps
