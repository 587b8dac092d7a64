#include "amcd/apps/tune_command.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/apps/request_options.hpp"
#include "amcd/optimize/tune_report.hpp"
#include "amcd/optimize/tuner.hpp"

namespace amcd::apps {

namespace opt = amcd::optimize;
using nlohmann::json;

namespace {

struct TuneCommandOptions {
  CaseOptions case_options;
  opt::TuneRequest request;  // its fields are the Tuning and Constraints options
  RequestOptions<opt::TuneRequest> request_options;
  bool quiet = false;
  std::string json_file, csv_file, intervals_file, plot_file;
};

std::string describe_metrics(const opt::Candidate& k) {
  if (!k.simulated) return "not simulated (" + k.reason + ")";
  char b[256];
  std::snprintf(b, sizeof b, "GPRMS %.4E in  GPPP %.4E in  saturation %.3f %%  CRBAR %.3f A  CRU %.3f A%s",
                k.metrics.gprms, k.metrics.gppp, k.metrics.saturation_pct, k.metrics.crbar, k.metrics.cru,
                k.metrics.touchdown ? "  TOUCHDOWN" : "");
  std::string text = b;
  for (const auto& [name, value] : k.metrics.named) {  // the station metrics the objective and requirements name
    if (std::isfinite(value))
      std::snprintf(b, sizeof b, "\n           %s %.4E", name.c_str(), value);
    else
      std::snprintf(b, sizeof b, "\n           %s: no print interval in its speed band", name.c_str());
    text += b;
  }
  return text;
}

struct RowsObserver : SimulationObserver {
  std::vector<IntervalRow> rows;
  void on_interval(const IntervalRow& r) override { rows.push_back(r); }
};

/// Units of opt::reported_variables(), in order: kaa, kar, kra, krr and the set points.
const char* const kVariableUnits[7] = {"A/ft", "A*s/ft", "A/ft", "A*s/ft", "in", "in", "in"};

/// What the search minimizes, for the report and the history: "placement" or the objective.
std::string objective_text(const opt::TuneOptions& t) { return t.placement ? "placement" : t.objective.describe(); }

/// The search's settings from the case and the request (a bad request names its options).
opt::TuneOptions tune_options(const SimulationCase& base, const TuneCommandOptions& o) {
  o.request_options.finish();
  try {
    return opt::make_tune_options(base, o.request);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), o.request_options.keywords()));
  }
}

/// Option combinations and output paths first: nothing is opened before they pass.
void check_outputs(const TuneCommandOptions& o) {
  if (!o.plot_file.empty() && o.intervals_file.empty())
    throw InputError("--plot needs --intervals FILE (the plot reads that table)");
  if (!o.plot_file.empty() && !readable_output(o.intervals_file))
    throw InputError("--plot reads --intervals " + o.intervals_file +
                     " back, which standard output, a device or a FIFO cannot be: give --intervals a file");
  const std::string& config = o.case_options.config_file;
  check_output_path({"--json", o.json_file}, {{"--config", config}, {"--csv", o.csv_file},
                                              {"--intervals", o.intervals_file}, {"--plot", o.plot_file}});
  check_output_path({"--csv", o.csv_file}, {{"--config", config}, {"--intervals", o.intervals_file}, {"--plot", o.plot_file}});
  check_output_path({"--intervals", o.intervals_file}, {{"--config", config}, {"--plot", o.plot_file}});
  check_output_path({"--plot", o.plot_file}, {{"--config", config}});
}

/// The output files asked for (null: not asked for), each renamed into place when committed.
struct TuneOutputs {
  std::unique_ptr<OutputFile> js, csv, intervals;
};

TuneOutputs open_outputs(const TuneCommandOptions& o) {
  TuneOutputs out;
  out.js = open_if_named(o.json_file, "--json");
  out.csv = open_if_named(o.csv_file, "--csv");
  out.intervals = open_if_named(o.intervals_file, "--intervals");
  return out;
}

/// Tuned controller block fields (axial.notch.frequency ...): reported after the listing's variables.
std::vector<std::string> block_variables_of(const opt::TuneOptions& t) {
  std::vector<std::string> block_variables;
  for (const auto& v : t.variables)
    if (is_controller_parameter(v.name)) block_variables.push_back(v.name);
  return block_variables;
}

/// The --csv history's comment and header.
void write_history_header(OutputFile& csv, const opt::TuneOptions& t, const std::vector<std::string>& block_variables) {
  std::fprintf(csv.get(), "# amcd tune: every candidate as evaluated (set points in inches); objective %s\n",
               objective_text(t).c_str());
  std::fprintf(csv.get(), "evaluation,thread,stage");
  for (const auto& name : opt::reported_variables()) std::fprintf(csv.get(), ",%s", name.c_str());
  for (const auto& name : block_variables) std::fprintf(csv.get(), ",%s", name.c_str());
  std::fprintf(csv.get(), ",feasible,objective,score,gprms,gppp,saturation_pct,crbar,cru,touchdown,max_abs_z,"
                          "worst_sensitivity_peak,seconds,reason,elapsed_s");
  for (const opt::MetricSpec& m : opt::tuned_metrics(t)) std::fprintf(csv.get(), ",%s", m.name.c_str());
  std::fprintf(csv.get(), "\n");
  csv.flush();
}

/// A candidate's row of the --csv history, flushed: its variables, feasibility, objective and
/// metrics (empty cells where not simulated), checks, reason (commas and newlines as ';') and
/// the seconds since `start`.
void write_candidate_row(OutputFile& csv, const opt::Candidate& k, int thread, const char* stage, int done,
                         const std::vector<std::string>& block_variables, const std::vector<opt::MetricSpec>& named_metrics,
                         std::chrono::steady_clock::time_point start) {
  std::FILE* f = csv.get();
  std::fprintf(f, "%d,%d,%s", done, thread, stage);
  for (const auto& name : opt::reported_variables()) std::fprintf(f, ",%s", format_number(opt::get_variable(k.c, name)).c_str());
  for (const auto& name : block_variables) std::fprintf(f, ",%s", format_number(opt::get_variable(k.c, name)).c_str());
  auto num = [](double v) { return std::isfinite(v) ? format_number(v) : std::string(); };
  std::fprintf(f, ",%d,%s,%s", k.feasible ? 1 : 0, k.simulated ? num(k.objective).c_str() : "", num(k.score).c_str());
  if (k.simulated)
    std::fprintf(f, ",%s,%s,%s,%s,%s,%d", num(k.metrics.gprms).c_str(), num(k.metrics.gppp).c_str(),
                 num(k.metrics.saturation_pct).c_str(), num(k.metrics.crbar).c_str(), num(k.metrics.cru).c_str(),
                 k.metrics.touchdown ? 1 : 0);
  else
    std::fprintf(f, ",,,,,,");
  std::string reason = k.reason;
  for (char& ch : reason) if (ch == ',' || ch == '\n') ch = ';';
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(f, ",%s,%s,%s,%s,%s", num(k.max_abs_z).c_str(), num(k.worst_peak).c_str(), num(k.seconds).c_str(),
               reason.c_str(), num(elapsed_s).c_str());
  for (const auto& named : named_metrics) {
    const double v = k.simulated ? k.metrics.value(named.name) : NAN;
    std::fprintf(f, ",%s", num(v).c_str());
  }
  std::fprintf(f, "\n");
  csv.flush();  // readable as it grows (in the temporary file); errors are checked after the search
  csv.keep_partial();
}

/// The progress line on standard error: evaluations done, the best score so far, the time
/// elapsed and an estimate of the time left (s).
void print_progress(const opt::TuneRequest& request, const opt::TuneOptions& t, int done, double elapsed, double best,
                    bool best_feasible) {
  double left = elapsed / done * std::max(0, request.max_evaluations - done);
  if (request.max_time > 0) left = std::min(left, std::max(0.0, request.max_time - elapsed));
  char best_text[96];
  if (best_feasible) std::snprintf(best_text, sizeof best_text, "best %.5g", best);
  else std::snprintf(best_text, sizeof best_text, "no feasible candidate yet");
  std::fprintf(stderr, "amcd tune: %d/%d evaluations, %s (%s), %.0f s elapsed, about %.0f s left\n", done,
               request.max_evaluations, best_text, objective_text(t).c_str(), elapsed, left);
}

/// The report's head: the search, and each variable's baseline and tuned values with its unit
/// (and those that ended on a bound).
void print_variables(const opt::TuneResult& r, const opt::TuneOptions& t, const std::vector<std::string>& block_variables) {
  std::printf(" amcd tune: %s, objective %s, %d evaluations (%d nonlinear runs, %d rejected by the linear checks), "
              "%d thread(s), %.1f s%s\n",
              r.method.c_str(), objective_text(t).c_str(), r.evaluations,
              r.nonlinear_runs, r.linear_rejections, r.threads, r.seconds, r.stopped_by_time ? " (stopped by --max-time)" : "");
  if (r.stopped_early > 0)
    std::printf(" early stop: %d beaten candidate runs ended early, %ld controller samples saved\n", r.stopped_early,
                r.samples_saved);
  std::printf(" %-12s %14s %14s\n", "variable", "baseline", "tuned");
  for (std::size_t i = 0; i < opt::reported_variables().size(); ++i) {
    const std::string& name = opt::reported_variables()[i];
    std::printf(" %-12s %14.6g %14.6g %s\n", name.c_str(), opt::get_variable(r.baseline.c, name),
                opt::get_variable(r.tuned.c, name), kVariableUnits[i]);
  }
  for (const auto& name : block_variables)  // file units, as in the case file's controller table
    std::printf(" %-12s %14.6g %14.6g (controller block field)\n", name.c_str(), opt::get_variable(r.baseline.c, name),
                opt::get_variable(r.tuned.c, name));
  for (const opt::VariableOnBound& b : r.on_bound) {
    const auto& names = opt::reported_variables();
    const std::size_t i = std::find(names.begin(), names.end(), b.name) - names.begin();
    std::printf(" %s ended on its %s bound %g %s: the optimum may lie beyond it (widen --bounds %s=LO:HI)\n",
                b.name.c_str(), b.bound.c_str(), b.limit, i < names.size() ? kVariableUnits[i] : "", b.name.c_str());
  }
}

/// The report's end: the baseline's and the tuned candidate's metrics, the objective's ratio,
/// and the tuned candidate's checks.
void print_outcome(const opt::TuneResult& r, const opt::TuneOptions& t) {
  std::printf(" baseline: %s\n tuned:    %s\n", describe_metrics(r.baseline).c_str(), describe_metrics(r.tuned).c_str());
  if (r.tuned.simulated && r.baseline.simulated && !t.placement)
    std::printf(" objective %s: baseline %.6g, tuned %.6g (ratio %.4f)\n", t.objective.describe().c_str(),
                r.baseline.objective, r.tuned.objective, r.baseline.objective != 0 ? r.tuned.objective / r.baseline.objective : 0.0);
  char sensitivity[96];
  if (t.constraints.iso_zone)
    std::snprintf(sensitivity, sizeof sensitivity, "worst sensitivity peak %.3f %s", r.tuned.worst_peak,
                  r.tuned.worst_loop.c_str());
  else
    std::snprintf(sensitivity, sizeof sensitivity, "sensitivity not checked: --iso-zone none");
  std::printf(" tuned candidate %s (sampled loop max |z| %.6f, %s)\n",
              r.tuned.feasible ? "feasible, re-simulated from scratch" : ("INFEASIBLE: " + r.tuned.reason).c_str(),
              r.tuned.max_abs_z, sensitivity);
  for (const opt::Requirement& q : t.constraints.requirements) {
    const double v = r.tuned.simulated ? r.tuned.metrics.value(q.metric.name) : NAN;
    if (std::isfinite(v))
      std::printf(" requirement %s: tuned %.4E %s, %s\n", q.describe().c_str(), v, q.metric.unit.c_str(),
                  r.tuned.stopped_early ? "NOT known (the run stopped early; the value is its part's)"
                  : q.met(r.tuned.metrics) ? "met"
                                           : "NOT met");
    else
      std::printf(" requirement %s: NOT met (%s)\n", q.describe().c_str(),
                  r.tuned.simulated ? "no print interval in its speed band" : "not simulated");
  }
}

/// The tuned variables no objective or requirement depends on, said before the search's figures.
void print_independent(const opt::TuneResult& r, const opt::TuneOptions& t) {
  for (const opt::IndependentVariable& v : r.independent)
    std::printf(" %s: the objective (%s)%s does not depend on it: the baseline with %s alone moved from %g to %g "
                "gave the same %s bit for bit (the search still moves it; the linear checks may depend on it)\n",
                v.name.c_str(), objective_text(t).c_str(), t.constraints.requirements.empty() ? "" : " and the requirements",
                v.name.c_str(), v.baseline, v.probe, t.constraints.requirements.empty() ? "value" : "values");
}

/// A candidate's per-interval rows: its own run's; one the linear checks rejected is simulated
/// here for the table.
std::vector<IntervalRow> interval_rows(const opt::Candidate& k) {
  if (k.simulated) return k.rows;
  RowsObserver observer;
  try {
    simulate(k.c, &observer);
  } catch (const std::exception&) {
  }
  return observer.rows;
}

/// The --intervals table: the baseline's and the tuned candidate's GPPP, GPRMS (in) and CRBAR
/// (A) per interval, committed.
void write_intervals(OutputFile& intervals, const opt::TuneResult& r) {
  const std::vector<IntervalRow> a = interval_rows(r.baseline), b = interval_rows(r.tuned);
  std::FILE* f = intervals.get();
  std::fprintf(f, "# amcd tune: per-interval statistics of the baseline and the tuned candidate (in, A)\n");
  std::fprintf(f, "TIME,RPM,GPPP_baseline,GPRMS_baseline,CRBAR_baseline,GPPP_tuned,GPRMS_tuned,CRBAR_tuned\n");
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    std::fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s\n", format_number(a[i].time).c_str(), format_number(a[i].rpm).c_str(),
                 format_number(a[i].gppp).c_str(), format_number(a[i].gprms).c_str(),
                 format_number(a[i].crbar).c_str(), format_number(b[i].gppp).c_str(),
                 format_number(b[i].gprms).c_str(), format_number(b[i].crbar).c_str());
  intervals.commit();
}

int run_tune(const TuneCommandOptions& o) {
  const SimulationCase base = build_case(o.case_options);
  const opt::TuneOptions t = tune_options(base, o);
  const opt::TuneRequest& request = o.request;
  check_outputs(o);
  TuneOutputs out = open_outputs(o);
  const std::vector<std::string> block_variables = block_variables_of(t);
  const std::vector<opt::MetricSpec> named_metrics = opt::tuned_metrics(t);
  if (out.csv) write_history_header(*out.csv, t, block_variables);
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  double best = INFINITY;
  bool best_feasible = false;
  auto on_candidate = [&](const opt::Candidate& k, int thread, const char* stage, int done) {
    if (k.score < best) best = k.score, best_feasible = k.feasible;
    if (out.csv) write_candidate_row(*out.csv, k, thread, stage, done, block_variables, named_metrics, start);
    const auto now = std::chrono::steady_clock::now();
    if (o.quiet) return;
    if (std::chrono::duration<double>(now - last_progress).count() >= 1.0 || done == request.max_evaluations) {
      last_progress = now;
      print_progress(request, t, done, std::chrono::duration<double>(now - start).count(), best, best_feasible);
    }
  };
  opt::TuneResult r;
  try {
    r = opt::tune(base, t, on_candidate);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), {"objective"}));
  }
  if (out.csv) out.csv->commit();  // every candidate, into place (a failed write: exit 2)

  // Report: the answer first.
  print_variables(r, t, block_variables);
  print_independent(r, t);
  print_outcome(r, t);
  std::fflush(stdout);

  if (out.js) {
    out.js->write(opt::to_json(r, t, request).dump(2) + "\n");
    out.js->commit();
  }
  if (out.intervals) write_intervals(*out.intervals, r);
  if (!o.plot_file.empty()) {
    draw_picture([&](const std::string& file) { return tune_plot_script(o.intervals_file, file, r.method); }, o.plot_file,
                 "--plot");
  }
  if (!r.tuned.feasible) {
    std::fprintf(stderr, "amcd tune: no feasible candidate: %s\n", r.tuned.reason.c_str());
    return kExitTouchdown;
  }
  return kExitOk;
}

}  // namespace


std::function<int()> add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "tune", "Tune PD gains and set points (NLopt global search + local polish, or Ceres mode placement); every "
              "candidate is checked by the linear models and run in the nonlinear simulation");
  add_case_options(*sub, o->case_options);
  o->request_options.add(*sub, o->request);
  sub->add_flag("--quiet", o->quiet, "no progress on stderr (errors and the stdout report stay)")->group("Output");
  sub->add_option("--json", o->json_file, "write the report: tuned, baseline, metrics {baseline, tuned}, ...")->group("Output");
  sub->add_option("--csv", o->csv_file, "write every evaluation as it finishes (the history)")->group("Output");
  sub->add_option("--intervals", o->intervals_file, "write the baseline's and the tuned candidate's per-interval GPPP, GPRMS, CRBAR")->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of baseline versus tuned GPPP and GPRMS against rpm (needs --intervals)")->group("Output");
  return [o]() { return run_tune(*o); };
}

}  // namespace amcd::apps
