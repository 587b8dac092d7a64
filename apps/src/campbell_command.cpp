#include "amcd/apps/campbell_command.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/linearize/campbell.hpp"
#include "amcd/linearize/report.hpp"

namespace amcd::apps {

namespace lin = amcd::linearize;
using nlohmann::json;

namespace {

constexpr double kIn = kInchesPerFoot;

// ---------------------------------------------------------------- campbell

struct CampbellCommandOptions {
  CaseOptions case_options;
  lin::CampbellOptions sweep;
  std::string csv_file, json_file, transmissibility_file, plot_file;
  bool no_refine = false;
};

int run_campbell(const CampbellCommandOptions& o) {
  SimulationCase c = build_case(o.case_options);
  lin::CampbellOptions s = o.sweep;
  s.refine = !o.no_refine;
  s.keep_points = false;
  if (std::string why; !lin::IsValid(s, &why)) throw InputError(with_flags(why, {"rpm_min", "rpm_max", "rpm_step", "threads"}));
  // Option combinations and output paths first: nothing is opened before they pass.
  if (!o.plot_file.empty() && o.csv_file.empty()) throw InputError("--plot needs --csv FILE (the plot reads that table)");
  const std::string& config = o.case_options.config_file;
  check_output_path({"--csv", o.csv_file}, {{"--config", config}, {"--json", o.json_file},
                                            {"--transmissibility", o.transmissibility_file}, {"--plot", o.plot_file}});
  check_output_path({"--json", o.json_file}, {{"--config", config}, {"--transmissibility", o.transmissibility_file},
                                              {"--plot", o.plot_file}});
  check_output_path({"--transmissibility", o.transmissibility_file}, {{"--config", config}, {"--plot", o.plot_file}});
  check_output_path({"--plot", o.plot_file}, {{"--config", config}});
  std::unique_ptr<OutputFile> csv, js, tr;
  if (!o.csv_file.empty()) csv = std::make_unique<OutputFile>(o.csv_file, "--csv");
  if (!o.json_file.empty()) js = std::make_unique<OutputFile>(o.json_file, "--json");
  if (!o.transmissibility_file.empty()) tr = std::make_unique<OutputFile>(o.transmissibility_file, "--transmissibility");
  if (csv) {
    std::fprintf(csv->get(), "# amcd campbell: dt %g s, integrator %s x%d; s in 1/s and rad/s, z for the discrete models;"
                             " neutral spin states left out\n",
                 c.run.time_step, integrator_name(c.run.integrator), c.run.substeps);
    std::fprintf(csv->get(), "model,rpm,mode,label,s_real,s_imag,z_real,z_imag,z_abs,frequency_hz,natural_frequency_hz,"
                             "damping_ratio,unstable\n");
  }
  if (tr)
    std::fprintf(tr->get(), "rpm,axial_a_sampled,axial_b_sampled,axial_c_sampled,axial_a_continuous,radial_a_sampled,"
                            "radial_a_continuous,gppp_predicted_in,gppp_predicted_continuous_in\n");
  auto on_point = [&](const lin::CampbellPoint& p) {
    if (csv) {
      std::FILE* f = csv->get();
      for (int k = 0; k < 3; ++k) {
        const bool discrete = lin::kAllModels[k] != lin::ModelKind::kContinuous;
        for (const lin::Mode& m : p.models[k].modes) {
          std::fprintf(f, "%s,%.10g,%d,%s,%s,%s,", lin::model_name(lin::kAllModels[k]), p.rpm, m.id, m.label.c_str(),
                       format_number(m.s.real()).c_str(), format_number(m.s.imag()).c_str());
          if (discrete)
            std::fprintf(f, "%s,%s,%s,", format_number(m.z.real()).c_str(), format_number(m.z.imag()).c_str(),
                         format_number(std::abs(m.z)).c_str());
          else
            std::fprintf(f, ",,,");
          std::fprintf(f, "%s,%s,%s,%d\n", format_number(m.frequency_hz).c_str(),
                       format_number(m.natural_frequency_hz).c_str(), format_number(m.damping_ratio).c_str(),
                       m.unstable ? 1 : 0);
        }
      }
      csv->flush();  // readable as it grows (in the temporary file); errors are checked after the sweep
      csv->keep_partial();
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

  std::printf(" AMCD modes versus spin rate: %zu rpm points %g..%g by %g, dt %g s, integrator %s x%d (%.3f s)\n",
              r.rpms.size(), s.rpm_min, s.rpm_max, s.rpm_step, c.run.time_step, integrator_name(c.run.integrator),
              c.run.substeps, seconds);
  const char* meaning[3] = {"ideal analog PD", "the real sampled-data loop (ZOH plant, listing PD)",
                            "the listing's simulation (its integrator at dt)"};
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
  if (js) {
    js->write(lin::to_json(r).dump(2) + "\n");
    js->commit();
  }
  if (!o.plot_file.empty()) {
    OutputFile probe(o.plot_file, "--plot");
    const std::string data = gnuplot_quote(o.csv_file);
    auto series = [&](const char* model, const char* column, const char* style) {
      // Physical modes only (memory modes stay in the table), one line per conjugate pair.
      return data + " skip 2 using 2:((strcol(1) eq '" + model + "' && strstrt(strcol(4), 'memory') == 0 && $6 >= 0) ? $" +
             column + " : 1/0) " + style;
    };
    std::string script =
        "set terminal pngcairo size 1100,900\nset output " + gnuplot_quote(o.plot_file) +
        "\nset datafile separator ','\nset multiplot layout 2,1 title 'AMCD modes versus spin rate, dt " +
        std::to_string(c.run.time_step) + " s (unstable points: black x)'\nset grid\nset key outside right\n"
        "set xlabel 'spin rate (rpm)'\nset ylabel 'frequency |Im s|/2 pi (Hz)'\n"
        "plot " + series("continuous", "10", "with points pt 7 ps 0.3 lc rgb '#1f77b4' title 'continuous'") + ", " +
        series("sampled", "10", "with points pt 7 ps 0.3 lc rgb '#2ca02c' title 'sampled'") + ", " +
        series("simulation", "10", "with points pt 7 ps 0.3 lc rgb '#d62728' title 'simulation'") + ", " + data +
        " skip 2 using 2:($13 == 1 && $6 >= 0 ? $10 : 1/0) with points pt 2 ps 0.8 lc rgb 'black' title 'unstable'\n"
        "set ylabel 'damping ratio'\nset yrange [-0.2:1.05]\n"
        "plot " + series("continuous", "12", "with points pt 7 ps 0.3 lc rgb '#1f77b4' title 'continuous'") + ", " +
        series("sampled", "12", "with points pt 7 ps 0.3 lc rgb '#2ca02c' title 'sampled'") + ", " +
        series("simulation", "12", "with points pt 7 ps 0.3 lc rgb '#d62728' title 'simulation'") + ", " + data +
        " skip 2 using 2:($13 == 1 && $6 >= 0 ? $12 : 1/0) with points pt 2 ps 0.8 lc rgb 'black' title 'unstable'\n"
        "unset multiplot\n";
    if (std::string e = run_gnuplot(script); !e.empty()) std::fprintf(stderr, "amcd campbell: --plot: %s\n", e.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_campbell_command(CLI::App& app) {
  auto o = std::make_shared<CampbellCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "campbell",
      "Eigenvalues versus spin rate of the continuous (analog PD), sampled (the real sampled-data loop) and simulation "
      "(the listing's integrator) models, with mode tracking and each model's first unstable rpm");
  add_case_options(*sub, o->case_options);
  sub->add_option("--rpm-min", o->sweep.rpm_min, "first spin rate of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--rpm-max", o->sweep.rpm_max, "last spin rate of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--rpm-step", o->sweep.rpm_step, "step of the sweep, rev/min")->required()->group("Sweep");
  sub->add_option("--threads", o->sweep.threads, "worker threads [default 0: all cores]")->group("Sweep");
  sub->add_flag("--no-refine", o->no_refine, "do not bisect each model's stability boundary between sweep points")->group("Sweep");
  sub->add_option("--csv", o->csv_file,
                  "write every eigenvalue: model,rpm,mode,label,s_real,s_imag,z_real,z_imag,z_abs,frequency_hz,"
                  "natural_frequency_hz,damping_ratio,unstable")
      ->group("Output");
  sub->add_option("--json", o->json_file, "write the summary: first_unstable_rpm, stability_boundary_rpm per model")->group("Output");
  sub->add_option("--transmissibility", o->transmissibility_file,
                  "write the warp-to-gap transmissibility versus rpm and the GPPP it predicts (CSV)")
      ->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of frequency and damping versus rpm (needs --csv)")->group("Output");
  return [o]() { return run_campbell(*o); };
}

}  // namespace amcd::apps
