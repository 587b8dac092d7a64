#include "amcd/apps/fit_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/optimize/fit_report.hpp"
#include "amcd/optimize/warp_fit.hpp"

namespace amcd::apps {

namespace opt = amcd::optimize;
using nlohmann::json;

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool option_given(const CaseOptions& o, const std::string& name) {
  for (CLI::Option* opt : o.options)
    if (opt && opt->check_name(name) && opt->count() > 0) return true;  // (get_name() is "" for a hidden option)
  return false;
}

struct FitOptions {
  CaseOptions case_options;
  std::vector<std::string> data;
  std::string fit = "axial", harmonics, columns, json_file, csv_file, plot_file;
  double noise = NAN, noise_current = NAN, noise_relative = NAN;
  int threads = 0, max_iterations = 50;
  bool fit_phase = false;
};

// Case options fit-warp cannot honour: each run's schedule is the data's. Not listed in its help.
const char* const kScheduleFromData[][2] = {
    {"--print-interval", "the print interval is the data's TIME step (per-interval tables) or its span (histories)"},
    {"--duration", "each run lasts as long as its data"},
    {"--rpm-final", "each run ends at its data's last row"},
};

int run_fit(const FitOptions& o) {
  // Not an error (a script may pass the synthetic case's options to both synth-data and
  // fit-warp), but never silent.
  for (const auto& [option, why] : kScheduleFromData)
    if (option_given(o.case_options, option))
      std::fprintf(stderr, "amcd fit-warp: note: %s is not used: %s\n", option, why);
  const SimulationCase base = build_case(o.case_options, false);  // fit_warp takes the schedule from the data
  opt::FitRequest request;
  request.fit = split_list(o.fit);
  for (const std::string& h : split_list(o.harmonics)) {
    std::size_t used = 0;
    int order = 0;
    try {
      order = std::stoi(h, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != h.size()) throw InputError("--harmonics: '" + h + "' must be an order 1..8 other than 2 (2/rev is axial_warp)");
    request.harmonics.push_back(order);
  }
  request.fit_phase = o.fit_phase;
  request.noise = o.noise;
  request.noise_current = o.noise_current;
  request.noise_relative = o.noise_relative;
  request.rpm_initial_given = option_given(o.case_options, "--rpm-initial");
  request.threads = o.threads;
  request.max_iterations = o.max_iterations;
  opt::WarpFitOptions w;
  try {
    w = opt::make_fit_options(request);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), {"fit", "harmonics", "noise", "noise_current", "noise_relative", "threads",
                                           "max_iterations"}));
  }
  // Option combinations and output paths first: nothing is opened (or emptied) before they pass.
  if (!o.plot_file.empty() && o.csv_file.empty()) throw InputError("--plot needs --csv FILE (the plot reads that table)");
  std::vector<std::pair<std::string, std::string>> inputs{{"--config", o.case_options.config_file}};
  for (const std::string& path : o.data) inputs.emplace_back("--data", path);
  for (const auto& [option, path] : std::vector<std::pair<std::string, std::string>>{
           {"--json", o.json_file}, {"--csv", o.csv_file}, {"--plot", o.plot_file}}) {
    check_output_path({option, path}, inputs);
    inputs.emplace_back(option, path);  // and the outputs differ from each other
  }
  std::unique_ptr<OutputFile> js, csv;
  if (!o.json_file.empty()) js = std::make_unique<OutputFile>(o.json_file, "--json");
  if (!o.csv_file.empty()) csv = std::make_unique<OutputFile>(o.csv_file, "--csv");

  std::vector<opt::MeasuredRun> runs;
  opt::WarpFitResult r;
  try {
    for (const std::string& path : o.data) runs.push_back(opt::read_measured(path, split_list(o.columns)));
    r = opt::fit_warp(base, runs, w);
  } catch (const opt::DataError& e) {
    throw InputError(with_flags(e.what(), {"dt", "spin_torque", "rpm_initial", "harmonics"}));
  }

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
  // A fitted parameter given as a case option is a start value the fit may replace: say so.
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

  if (js) {
    js->write(opt::to_json(r).dump(2) + "\n");
    js->commit();
  }
  if (csv) {
    std::FILE* f = csv->get();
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
    csv->commit();
  }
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
        auto cell = [](double v) { return std::isfinite(v) ? format_number(v) : std::string("NaN"); };
        g += cell(x) + " " + cell(d.values[c][i]) + " " + cell(fitted) + " " + cell(fitted - d.values[c][i]) + "\n";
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

std::function<int()> add_fit_warp_command(CLI::App& app) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* sub = app.add_subcommand(
      "fit-warp", "Fit rim-warp amplitudes (phases, extra harmonics, sensor offsets) to measured data with Ceres; "
                  "every residual from the nonlinear simulation of the run");
  add_case_options(*sub, o->case_options);
  for (const auto& [option, why] : kScheduleFromData) sub->get_option(option)->group("");  // not listed (a note if given)
  sub->add_option("--data", o->data,
                  "measured CSV (repeat for several runs): a per-interval table (TIME, RPM, GPPP, GPRMS, GPBAR, GPL, GPU, "
                  "CRBAR) or a time history (TIME, GAA..GRC, optional RPM)")
      ->required()
      ->group("Fit");
  sub->add_option("--fit", o->fit, "free parameters: axial, radial, phase (of the free amplitudes), offsets (per sensor, histories) [default axial]")
      ->group("Fit");
  sub->add_flag("--fit-phase", o->fit_phase, "also fit the phases of the fitted amplitudes (the same as adding phase to --fit)")
      ->group("Fit");
  sub->add_option("--harmonics", o->harmonics, "extra axial warp harmonics to fit, orders 1..8 except 2, e.g. 1,3")->group("Fit");
  sub->add_option("--columns", o->columns, "fit only these columns, e.g. GPPP,GPRMS")->group("Fit");
  sub->add_option("--noise", o->noise, "measurement noise (standard deviation) of the gap columns, in [default: estimated]")->group("Fit");
  sub->add_option("--noise-current", o->noise_current, "noise of CRBAR, A")->group("Fit");
  sub->add_option("--noise-relative", o->noise_relative, "noise as a fraction of each value (e.g. 0.02; taken of the fitted model's values in a second pass)")->group("Fit");
  sub->add_option("--threads", o->threads, "threads for the perturbed simulations [default 0: all cores]")->group("Fit");
  sub->add_option("--max-iterations", o->max_iterations, "Ceres iterations [default 50]")->group("Fit");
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
