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
#include "amcd/apps/zone_options.hpp"
#include "amcd/optimize/tune_report.hpp"
#include "amcd/optimize/tuner.hpp"

namespace amcd::apps {

namespace opt = amcd::optimize;
using nlohmann::json;

namespace {

struct TuneCommandOptions {
  CaseOptions case_options;
  std::string tune, objective = "gprms", bounds, algorithm = "halton+pattern", zone = "A", search_trig = "polynomial";
  int max_evaluations = 200, threads = 0, linear_points = 5, batch = 0;
  double max_time = 0.0, global_fraction = 0.6, z_margin = 0.0;
  unsigned seed = 1;
  bool no_saturation = false, allow_supply_limit = false, quiet = false, no_early_stop = false;
  double target_damping = NAN, target_frequency = NAN;
  ZoneOptions zones;
  std::string json_file, csv_file, intervals_file, plot_file;
};

std::string describe_metrics(const opt::Candidate& k) {
  if (!k.simulated) return "not simulated (" + k.reason + ")";
  char b[256];
  std::snprintf(b, sizeof b, "GPRMS %.4E in  GPPP %.4E in  saturation %.3f %%  CRBAR %.3f A  CRU %.3f A%s",
                k.metrics.gprms, k.metrics.gppp, k.metrics.saturation_pct, k.metrics.crbar, k.metrics.cru,
                k.metrics.touchdown ? "  TOUCHDOWN" : "");
  return b;
}

struct RowsObserver : SimulationObserver {
  std::vector<IntervalRow> rows;
  void on_interval(const IntervalRow& r) override { rows.push_back(r); }
};

int run_tune(const TuneCommandOptions& o) {
  const SimulationCase base = build_case(o.case_options);
  opt::TuneRequest request;
  for (std::size_t at = 0; at <= o.tune.size();) {  // "kaa,kar" -> {"kaa", "kar"}
    const std::size_t comma = std::min(o.tune.find(',', at), o.tune.size());
    request.tune.push_back(o.tune.substr(at, comma - at));
    at = comma + 1;
  }
  request.objective = o.objective;
  request.bounds = o.bounds;
  request.algorithm = o.algorithm;
  request.max_evaluations = o.max_evaluations;
  request.early_stop = !o.no_early_stop;
  request.batch = o.batch;
  request.search_trig = o.search_trig;
  request.max_time = o.max_time;
  request.seed = o.seed;
  request.threads = o.threads;
  request.global_fraction = o.global_fraction;
  request.no_saturation = o.no_saturation;
  request.allow_supply_limit = o.allow_supply_limit;
  request.z_margin = o.z_margin;
  request.iso_zone = o.zone;
  request.zones = o.zones.limits;
  request.linear_points = o.linear_points;
  request.target_damping = o.target_damping;
  request.target_frequency = o.target_frequency;
  opt::TuneOptions t;
  try {
    t = opt::make_tune_options(base, request);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), {"tune", "objective", "bounds", "algorithm", "max_evaluations", "max_time", "seed",
                                           "threads", "global_fraction", "z_margin", "linear_points", "iso_zone",
                                           "iso_ab", "iso_bc", "iso_cd", "target_damping", "target_frequency", "batch",
                                           "search_trig"}));
  }

  // Option combinations and output paths first: nothing is opened before they pass.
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
  std::unique_ptr<OutputFile> js, csv, intervals;
  if (!o.json_file.empty()) js = std::make_unique<OutputFile>(o.json_file, "--json");
  if (!o.csv_file.empty()) csv = std::make_unique<OutputFile>(o.csv_file, "--csv");
  if (!o.intervals_file.empty()) intervals = std::make_unique<OutputFile>(o.intervals_file, "--intervals");
  // Tuned controller block fields (axial.notch.frequency ...): reported after the listing's variables.
  std::vector<std::string> block_variables;
  for (const auto& v : t.variables)
    if (is_controller_parameter(v.name)) block_variables.push_back(v.name);
  if (csv) {
    std::fprintf(csv->get(), "# amcd tune: every candidate as evaluated (set points in inches); objective %s\n",
                 t.placement ? "placement" : t.objective.describe().c_str());
    std::fprintf(csv->get(), "evaluation,thread,stage");
    for (const auto& name : opt::reported_variables()) std::fprintf(csv->get(), ",%s", name.c_str());
    for (const auto& name : block_variables) std::fprintf(csv->get(), ",%s", name.c_str());
    std::fprintf(csv->get(), ",feasible,objective,score,gprms,gppp,saturation_pct,crbar,cru,touchdown,max_abs_z,"
                             "worst_sensitivity_peak,seconds,reason,elapsed_s\n");
    csv->flush();
  }
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  double best = INFINITY;
  bool best_feasible = false;
  auto on_candidate = [&](const opt::Candidate& k, int thread, const char* stage, int done) {
    if (k.score < best) best = k.score, best_feasible = k.feasible;
    if (csv) {
      std::FILE* f = csv->get();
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
      std::fprintf(f, ",%s,%s,%s,%s,%s\n", num(k.max_abs_z).c_str(), num(k.worst_peak).c_str(), num(k.seconds).c_str(),
                   reason.c_str(), num(elapsed_s).c_str());
      csv->flush();  // readable as it grows (in the temporary file); errors are checked after the search
      csv->keep_partial();
    }
    const auto now = std::chrono::steady_clock::now();
    if (o.quiet) return;
    if (std::chrono::duration<double>(now - last_progress).count() >= 1.0 || done == o.max_evaluations) {
      last_progress = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      double left = elapsed / done * std::max(0, o.max_evaluations - done);
      if (o.max_time > 0) left = std::min(left, std::max(0.0, o.max_time - elapsed));
      char best_text[96];
      if (best_feasible) std::snprintf(best_text, sizeof best_text, "best %.5g", best);
      else std::snprintf(best_text, sizeof best_text, "no feasible candidate yet");
      std::fprintf(stderr, "amcd tune: %d/%d evaluations, %s (%s), %.0f s elapsed, about %.0f s left\n", done,
                   o.max_evaluations, best_text, t.placement ? "placement" : t.objective.describe().c_str(), elapsed, left);
    }
  };
  opt::TuneResult r;
  try {
    r = opt::tune(base, t, on_candidate);
  } catch (const amcd::InputError& e) {
    throw InputError(with_flags(e.what(), {"objective"}));
  }
  if (csv) csv->commit();  // every candidate, into place (a failed write: exit 2)

  // Report: the answer first.
  const char* unit[7] = {"A/ft", "A*s/ft", "A/ft", "A*s/ft", "in", "in", "in"};
  std::printf(" amcd tune: %s, objective %s, %d evaluations (%d nonlinear runs, %d rejected by the linear checks), "
              "%d thread(s), %.1f s%s\n",
              r.method.c_str(), t.placement ? "placement" : t.objective.describe().c_str(), r.evaluations,
              r.nonlinear_runs, r.linear_rejections, r.threads, r.seconds, r.stopped_by_time ? " (stopped by --max-time)" : "");
  if (r.stopped_early > 0)
    std::printf(" early stop: %d beaten candidate runs ended early, %ld controller samples saved\n", r.stopped_early,
                r.samples_saved);
  std::printf(" %-12s %14s %14s\n", "variable", "baseline", "tuned");
  for (std::size_t i = 0; i < opt::reported_variables().size(); ++i) {
    const std::string& name = opt::reported_variables()[i];
    std::printf(" %-12s %14.6g %14.6g %s\n", name.c_str(), opt::get_variable(r.baseline.c, name),
                opt::get_variable(r.tuned.c, name), unit[i]);
  }
  for (const auto& name : block_variables)  // file units, as in the case file's controller table
    std::printf(" %-12s %14.6g %14.6g (controller block field)\n", name.c_str(), opt::get_variable(r.baseline.c, name),
                opt::get_variable(r.tuned.c, name));
  for (const opt::VariableOnBound& b : r.on_bound) {
    const auto& names = opt::reported_variables();
    const std::size_t i = std::find(names.begin(), names.end(), b.name) - names.begin();
    std::printf(" %s ended on its %s bound %g %s: the optimum may lie beyond it (widen --bounds %s=LO:HI)\n",
                b.name.c_str(), b.bound.c_str(), b.limit, i < names.size() ? unit[i] : "", b.name.c_str());
  }
  std::printf(" baseline: %s\n tuned:    %s\n", describe_metrics(r.baseline).c_str(), describe_metrics(r.tuned).c_str());
  if (r.tuned.simulated && r.baseline.simulated && !t.placement)
    std::printf(" objective %s: baseline %.6g, tuned %.6g (ratio %.4f)\n", t.objective.describe().c_str(),
                r.baseline.objective, r.tuned.objective, r.baseline.objective != 0 ? r.tuned.objective / r.baseline.objective : 0.0);
  std::printf(" tuned candidate %s (sampled loop max |z| %.6f, worst sensitivity peak %.3f %s)\n",
              r.tuned.feasible ? "feasible, re-simulated from scratch" : ("INFEASIBLE: " + r.tuned.reason).c_str(),
              r.tuned.max_abs_z, r.tuned.worst_peak, r.tuned.worst_loop.c_str());
  std::fflush(stdout);

  if (js) {
    js->write(opt::to_json(r, t, request).dump(2) + "\n");
    js->commit();
  }
  if (intervals) {
    // The candidates' own runs; one the linear checks rejected is simulated here for the table.
    auto rows_of = [](const opt::Candidate& k) {
      if (k.simulated) return k.rows;
      RowsObserver observer;
      try {
        simulate(k.c, &observer);
      } catch (const std::exception&) {
      }
      return observer.rows;
    };
    const std::vector<IntervalRow> a = rows_of(r.baseline), b = rows_of(r.tuned);
    std::FILE* f = intervals->get();
    std::fprintf(f, "# amcd tune: per-interval statistics of the baseline and the tuned candidate (in, A)\n");
    std::fprintf(f, "TIME,RPM,GPPP_baseline,GPRMS_baseline,CRBAR_baseline,GPPP_tuned,GPRMS_tuned,CRBAR_tuned\n");
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      std::fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s\n", format_number(a[i].time).c_str(), format_number(a[i].rpm).c_str(),
                   format_number(a[i].gppp).c_str(), format_number(a[i].gprms).c_str(),
                   format_number(a[i].crbar).c_str(), format_number(b[i].gppp).c_str(),
                   format_number(b[i].gprms).c_str(), format_number(b[i].crbar).c_str());
    intervals->commit();
  }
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


namespace {

std::string bounds_help() {
  std::string s = "bounds of the tuned variables, NAME=LOWER:UPPER,... [defaults:";
  for (const auto& v : opt::design_variables()) {
    char b[96];
    std::snprintf(b, sizeof b, " %s %g:%g", v.name.c_str(), v.lower, v.upper);
    s += b;
  }
  return s + " (gains A/ft, A*s/ft; set points in)]";
}

}  // namespace

std::function<int()> add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "tune", "Tune PD gains and set points (NLopt global search + local polish, or Ceres mode placement); every "
              "candidate is checked by the linear models and run in the nonlinear simulation");
  add_case_options(*sub, o->case_options);
  sub->add_option("--tune", o->tune, "design variables, the case-file keys (dashes or underscores): kaa,kar,kra,krr, set_point (all stations) or "
                  "set_point_a,set_point_b,set_point_c; with controller tables in the case file, any block field by name, "
                  "GROUP[.STATION].BLOCK.FIELD, e.g. axial.notch.frequency, axial.pd.kar, radial.pid.ki (default bounds "
                  "from its value: a third to three times, gains as kaa..krr, phases -180:180 deg)")->required()->group("Tuning");
  sub->add_option("--objective", o->objective,
                  "gprms|gppp|saturation|crbar|cru, a weighted sum such as gprms=1,cru=0.0001 (weights in the metrics' "
                  "units), or placement [default gprms]")
      ->group("Tuning");
  sub->add_option("--bounds", o->bounds, bounds_help())->group("Tuning");
  sub->add_option("--algorithm", o->algorithm, "GLOBAL+LOCAL, GLOBAL or LOCAL; " + opt::known_algorithms() + " [default halton+pattern]")
      ->group("Tuning");
  sub->add_option("--max-evaluations", o->max_evaluations, "candidate evaluations, all threads [default 200]")->group("Tuning");
  sub->add_option("--max-time", o->max_time, "stop after S seconds (0: no limit; results then depend on the machine)")->group("Tuning");
  sub->add_option("--seed", o->seed, "seed of the stochastic algorithms (thread t uses seed + t) [default 1]")->group("Tuning");
  sub->add_option("--threads", o->threads, "worker threads [default 0: all cores]")->group("Tuning");
  sub->add_option("--batch", o->batch,
                  "candidates simulated in lock-step per thread by the batched stages (halton, pattern): 0 the CPU's "
                  "natural width, or 1, 2, 4, 8, 16 [default 0]")
      ->group("Tuning");
  sub->add_option("--search-trig", o->search_trig,
                  "sin/cos of the search's candidate runs: polynomial (vectorized, within rounding of the library's) "
                  "or library; the baseline and the tuned candidate are re-run with the case's own (--trig) "
                  "[default polynomial]")
      ->check(CLI::IsMember({"polynomial", "library"}))
      ->group("Tuning");
  sub->add_flag("--no-early-stop", o->no_early_stop,
                "run every candidate to its end (by default a run whose max-over-intervals objective\n"
                "(gprms, gppp, cru) already exceeds its thread's best feasible score is stopped as beaten)")
      ->group("Tuning");
  sub->add_option("--global-fraction", o->global_fraction, "share of the evaluations for the global stage [default 0.6]")->group("Tuning");
  sub->add_option("--target-damping", o->target_damping, "placement: target damping ratio of the tuned loops' modes")->group("Tuning");
  sub->add_option("--target-frequency", o->target_frequency, "placement: target natural frequency, Hz")->group("Tuning");
  sub->add_flag("--no-saturation", o->no_saturation, "constraint: no driver saturation (CNG + CPS = 0 in every interval)")->group("Constraints");
  sub->add_flag("--allow-supply-limit", o->allow_supply_limit, "drop the constraint CRU < CRLIM")->group("Constraints");
  sub->add_option("--z-margin", o->z_margin, "constraint: sampled closed loop max |z| <= 1 - M over the run's rpm range [default 0]")->group("Constraints");
  sub->add_option("--iso-zone", o->zone, "constraint: tuned loops' sensitivity peaks within ISO 14839-3 zone A, B, C (D or none: off) [default A]")
      ->group("Constraints");
  o->zones.add(*sub, "Constraints");
  sub->add_option("--linear-points", o->linear_points, "rpm points of the linear checks from rpm-initial to rpm-final [default 5]")->group("Constraints");
  sub->add_flag("--quiet", o->quiet, "no progress on stderr (errors and the stdout report stay)")->group("Output");
  sub->add_option("--json", o->json_file, "write the report: tuned, baseline, metrics {baseline, tuned}, ...")->group("Output");
  sub->add_option("--csv", o->csv_file, "write every evaluation as it finishes (the history)")->group("Output");
  sub->add_option("--intervals", o->intervals_file, "write the baseline's and the tuned candidate's per-interval GPPP, GPRMS, CRBAR")->group("Output");
  sub->add_option("--plot", o->plot_file, "PNG of baseline versus tuned GPPP and GPRMS against rpm (needs --intervals)")->group("Output");
  return [o]() { return run_tune(*o); };
}

}  // namespace amcd::apps
