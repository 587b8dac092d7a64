#include "amcd/apps/fit_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/request_options.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/optimize/fit_report.hpp"
#include "amcd/optimize/warp_fit.hpp"

namespace amcd::apps {

namespace opt = amcd::optimize;
using nlohmann::json;

namespace {

bool option_given(const CaseOptions& o, const std::string& name) {
  for (CLI::Option* opt : o.options)
    if (opt && opt->check_name(name) && opt->count() > 0) return true;  // (get_name() is "" for a hidden option)
  return false;
}

struct FitOptions {
  CaseOptions case_options;
  std::vector<std::string> data;
  opt::FitRequest request;  // its fields are the Fit options
  RequestOptions<opt::FitRequest> request_options;
  std::string columns, json_file, csv_file, plot_file;
};

// Case options fit-warp cannot honour: each run's schedule is the data's. Not listed in its help.
const char* const kScheduleFromData[][2] = {
    {"--print-interval", "the print interval is the data's TIME step (per-interval tables) or its span (histories)"},
    {"--duration", "each run lasts as long as its data"},
    {"--rpm-final", "each run ends at its data's last row"},
};

/// Schedule options given though the data's schedule is used: not an error (a script may pass
/// the synthetic case's options to both synth-data and fit-warp), but never silent.
void note_schedule_options(const FitOptions& o) {
  for (const auto& [option, why] : kScheduleFromData)
    if (option_given(o.case_options, option))
      std::fprintf(stderr, "amcd fit-warp: note: %s is not used: %s\n", option, why);
}

/// The fit's request from the options (whether --rpm-initial was given among them).
opt::FitRequest fit_request(const FitOptions& o) {
  o.request_options.finish();
  opt::FitRequest request = o.request;
  request.rpm_initial_given = option_given(o.case_options, "--rpm-initial");
  return request;
}

/// The fit's settings from the request (a bad request names its options).
opt::WarpFitOptions fit_options(const FitOptions& o, const opt::FitRequest& request) {
  try {
    return opt::make_fit_options(request);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), o.request_options.keywords()));
  }
}

/// Option combinations and output paths first: nothing is opened (or emptied) before they pass.
void check_outputs(const FitOptions& o) {
  if (!o.plot_file.empty() && o.csv_file.empty()) throw InputError("--plot needs --csv FILE (the plot reads that table)");
  std::vector<std::pair<std::string, std::string>> inputs{{"--config", o.case_options.config_file}};
  for (const std::string& path : o.data) inputs.emplace_back("--data", path);
  for (const auto& [option, path] : std::vector<std::pair<std::string, std::string>>{
           {"--json", o.json_file}, {"--csv", o.csv_file}, {"--plot", o.plot_file}}) {
    check_output_path({option, path}, inputs);
    inputs.emplace_back(option, path);  // and the outputs differ from each other
  }
}

/// The measured runs read into *runs, and the fit to them.
opt::WarpFitResult fit_runs(const FitOptions& o, const SimulationCase& base, const opt::WarpFitOptions& w,
                            std::vector<opt::MeasuredRun>* runs) {
  try {
    for (const std::string& path : o.data) runs->push_back(opt::read_measured(path, opt::split_list(o.columns)));
    return opt::fit_warp(base, *runs, w);
  } catch (const opt::DataError& e) {
    throw InputError(with_flags(e.what(), {"dt", "spin_torque", "rpm_initial", "harmonics"}));
  }
}

/// The report: the fit's work, each parameter's start, estimate and standard deviation, the
/// sensor offsets per run, and the residual.
void print_estimates(const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r) {
  std::printf(" amcd fit-warp: %zu run(s), %d simulations, %d Ceres iterations, %s; linear solver %s\n", runs.size(),
              r.evaluations, r.iterations, r.converged ? "converged" : ("stopped: " + r.termination).c_str(),
              r.linear_solver.c_str());
  // Four significant digits for every figure (a standard deviation of 4.3e-6 in is not "0.000004").
  auto figure = [](const std::optional<double>& v) {
    if (!v) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", *v);
    return std::string(b);
  };
  std::printf(" %-24s %14s %14s %14s\n", "parameter", "start", "estimate", "std dev");
  for (const auto& p : r.parameters)
    std::printf(" %-24s %14.6g %14.6g %14s %s\n", p.name.c_str(), p.start, p.value,
                figure(p.stddev).c_str(), p.unit.c_str());
  for (const auto& run : r.runs)
    for (const auto& p : run.offsets)
      std::printf(" %-24s %14s %14.6g %14s in (%s)\n", p.name.c_str(), "0", p.value,
                  figure(p.stddev).c_str(), run.path.c_str());
  std::printf(" residual RMS %.4g (normalized by the noise%s), %.4E raw\n", r.residual_rms,
              r.noise_estimated ? ", estimated from the residuals" : "", r.residual_rms_raw);
  if (!r.covariance_note.empty()) std::printf(" note: %s\n", r.covariance_note.c_str());
}

/// A fitted parameter given as a case option is a start value the fit may replace: say so.
void note_replaced_starts(const FitOptions& o, const opt::WarpFitResult& r) {
  const auto& table = case_parameters();
  for (const auto& p : r.parameters)
    for (std::size_t i = 0; i < table.size(); ++i)
      if (p.name == table[i].key && o.case_options.options[i] && o.case_options.options[i]->count() > 0 &&
          std::abs(o.case_options.values[i] - p.start) > 1e-12 * std::max(1.0, std::abs(p.start)))
        std::printf(" note: %s %g %s is not the fit's start: the fit starts from %g %s, %s\n",
                    o.case_options.options[i]->get_name().c_str(), o.case_options.values[i], p.unit.c_str(), p.start,
                    p.unit.c_str(),
                    p.unit == "in" ? "the linear warp transmissibility's estimate from the data"
                                   : "the start the fit derives from the data");
}

/// The --csv table: each run's data against the fitted model, row by row (in; A for CRBAR),
/// committed.
void write_fit_table(OutputFile& csv, const std::vector<opt::MeasuredRun>& runs, const opt::WarpFitResult& r) {
  std::FILE* f = csv.get();
  std::fprintf(f, "# amcd fit-warp: the data against the fitted model (in; A for CRBAR)\n");
  std::fprintf(f, "file,kind,line,TIME,RPM,column,measured,fitted,residual\n");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const opt::MeasuredRun& d = runs[k];
    const opt::RunFit& fit = r.runs[k];
    for (std::size_t c = 0; c < d.columns.size(); ++c)
      for (std::size_t i = 0; i < d.time.size(); ++i) {
        const double rpm = d.rpm.empty() ? fit.model_rpm[i] : d.rpm[i];
        std::fprintf(f, "%s,%s,%d,%s,%s,%s,%s,%s,%s\n", d.path.c_str(),
                     d.kind == opt::DataKind::kIntervals ? "intervals" : "history", d.line[i],
                     format_number(d.time[i]).c_str(), format_number(rpm).c_str(), d.columns[c].c_str(),
                     format_number(d.values[c][i]).c_str(), format_number(fit.fitted[c][i]).c_str(),
                     format_number(fit.fitted[c][i] - d.values[c][i]).c_str());
      }
  }
  csv.commit();
}

int run_fit(const FitOptions& o) {
  note_schedule_options(o);
  const SimulationCase base = build_case(o.case_options, false);  // fit_warp takes the schedule from the data
  const opt::FitRequest request = fit_request(o);
  const opt::WarpFitOptions w = fit_options(o, request);
  check_outputs(o);
  std::unique_ptr<OutputFile> js, csv;
  js = open_if_named(o.json_file, "--json");
  csv = open_if_named(o.csv_file, "--csv");

  std::vector<opt::MeasuredRun> runs;
  const opt::WarpFitResult r = fit_runs(o, base, w, &runs);
  print_estimates(runs, r);
  note_replaced_starts(o, r);

  if (js) {
    js->write(opt::to_json(r, request).dump(2) + "\n");
    js->commit();
  }
  if (csv) write_fit_table(*csv, runs, r);
  if (!o.plot_file.empty()) {
    draw_picture([&](const std::string& file) { return fit_plot(runs, r, file).script; }, o.plot_file, "--plot");
  }
  return kExitOk;
}

struct SynthCommandOptions {
  CaseOptions case_options;
  std::string kind = "intervals", out;
  double noise = 0.0, noise_relative = 0.0, noise_current = 0.0;
  unsigned long seed = 1;
  long history_every = 1;
  CLI::Option* history_every_option = nullptr;
};

int run_synth(const SynthCommandOptions& o) {
  const SimulationCase c = build_case(o.case_options);
  opt::SynthOptions s;
  if (o.kind == "intervals") s.kind = opt::DataKind::kIntervals;
  else if (o.kind == "history") s.kind = opt::DataKind::kHistory;
  else throw InputError("--kind must be intervals or history");
  for (auto [v, name] : {std::pair{o.noise, "--noise"}, {o.noise_relative, "--noise-relative"}, {o.noise_current, "--noise-current"}})
    if (!(std::isfinite(v) && v >= 0.0)) throw InputError(std::string(name) + " must be finite and >= 0");
  if (o.history_every < 1) throw InputError("--history-every must be a whole number >= 1");
  if (o.history_every_option && o.history_every_option->count() > 0 && s.kind != opt::DataKind::kHistory)
    throw InputError("--history-every applies to --kind history (a per-interval table has one row per print)");
  s.noise = o.noise, s.noise_relative = o.noise_relative, s.noise_current = o.noise_current;
  s.seed = o.seed, s.history_every = o.history_every;
  if (std::string why; !opt::IsValid(s, &why))
    throw InputError(with_flags(why, {"noise_relative", "noise_current", "noise", "history_every"}));
  check_output_path({"--out", o.out}, {{"--config", o.case_options.config_file}});
  OutputFile out(o.out, "--out");  // a temporary file beside --out, renamed into place when complete
  int rows = 0;
  try {
    rows = opt::write_synthetic_data(c, s, out.get());
  } catch (const opt::DataError& e) {
    out.commit();  // a touchdown: the rows up to it are kept (a failed write is still exit 2)
    std::fprintf(stderr, "amcd synth-data: %s\n", e.what());
    return kExitTouchdown;
  }
  out.commit();
  std::printf(" amcd synth-data: %d rows (%s) written to %s\n", rows, o.kind.c_str(), o.out.c_str());
  return kExitOk;
}

}  // namespace

std::function<int()> add_fit_warp_command(CLI::App& app) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* sub = app.add_subcommand(
      "fit-warp", "Fit rim-warp amplitudes (phases, extra harmonics, sensor offsets) to measured data with Ceres; "
                  "every residual from the nonlinear simulation of the run");
  add_case_options(*sub, o->case_options);
  for (const auto& [option, why] : kScheduleFromData) sub->get_option(option)->group("");  // not listed (a note if given)
  sub->add_option("--data", o->data,
                  "measured CSV, MAT-file (v5, v7, v7.3) or HDF5 file (repeat for several runs): a per-interval table "
                  "(TIME, RPM, GPPP, GPRMS, GPBAR, GPL, GPU, CRBAR) or a time history (TIME, GAA..GRC, optional RPM); "
                  "a binary file holds one vector per column, named so, or one struct of them")
      ->required()
      ->group("Fit");
  o->request_options.add(*sub, o->request);
  sub->add_option("--columns", o->columns, "fit only these columns, e.g. GPPP,GPRMS")->group("Fit");
  sub->add_option("--json", o->json_file, "write the estimates: axial_warp, axial_warp_stddev (in), ..., residual_rms, evaluations")->group("Output");
  sub->add_option("--csv", o->csv_file, "write the data against the fitted model: file,kind,line,TIME,RPM,column,measured,fitted,residual")->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of data and fit versus rpm or time (needs --csv)")->group("Output");
  return [o]() { return run_fit(*o); };
}

std::function<int()> add_synth_data_command(CLI::App& app) {
  auto o = std::make_shared<SynthCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "synth-data", "Synthetic lab data: the simulation of a case with known warp plus seeded Gaussian measurement noise, "
                    "in simulate's --csv or --history format");
  add_case_options(*sub, o->case_options);
  sub->add_option("--out,--csv", o->out, "output CSV (--csv is the same option)")->required()->group("Output");
  sub->add_option("--kind", o->kind, "intervals (per-interval table) or history (per-sample sensors) [default intervals]")->group("Output");
  sub->add_option("--noise", o->noise, "noise standard deviation added to the gap columns, in [default 0]")->group("Noise");
  sub->add_option("--noise-relative", o->noise_relative, "noise as a fraction of each value [default 0]")->group("Noise");
  sub->add_option("--noise-current", o->noise_current, "noise added to the current columns, A [default 0]")->group("Noise");
  sub->add_option("--seed", o->seed, "seed of the noise [default 1]")->group("Noise");
  o->history_every_option =
      sub->add_option("--history-every", o->history_every, "history: every N-th sample [default 1]")->group("Output");
  return [o]() { return run_synth(*o); };
}

}  // namespace amcd::apps
