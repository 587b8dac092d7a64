#include "amcd/apps/simulate_command.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/apps/simulate_plot.hpp"
#include "amcd/apps/simulate_summary.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::apps {

namespace {

struct SimulateOptions {
  CaseOptions case_options;
  std::string csv_file, history_file, plot_file, json_file, report = "seed";
  long history_every = 1;
  CLI::Option* history_every_option = nullptr;
};

void print_case_header(const SimulationCase& c) {
  const RunParameters& r = c.run;
  std::printf(" AMCD laboratory model: nonlinear simulation (seed listing, appendix A)\n");
  std::printf(" DELT = %g s  DELTPR = %g s  RPMI = %g  RPMF = %g  WAL = %g in  WRL = %g in\n", r.time_step,
              r.print_interval, r.rpm_initial, r.rpm_final, c.plant.warp.axial_amplitude * 12,
              c.plant.warp.radial_amplitude * 12);
  std::printf(" KAA = %g A/ft  KAR = %g A*s/ft  KRA = %g A/ft  KRR = %g A*s/ft  SPA/SPB/SPC = %g/%g/%g in\n",
              c.controller.axial_position_gain, c.controller.axial_rate_gain, c.controller.radial_position_gain,
              c.controller.radial_rate_gain, c.controller.set_point[0] * 12, c.controller.set_point[1] * 12,
              c.controller.set_point[2] * 12);
  std::printf(" integrator %s, %d step(s) per sample%s; radial resolution %s; spin torque T3 = %g lb*ft%s\n",
              integrator_name(r.integrator), r.substeps,
              c.plant.warp.trigonometry == Trigonometry::kLibrary ? ", warp sin/cos library" : "",
              c.plant.radial_resolution == RadialResolution::kListing ? "as listed (FRA-FRB)" : "fixed (FRA+FRB)",
              c.plant.spin_torque, r.duration > 0 ? (", duration " + std::to_string(r.duration) + " s").c_str() : "");
}

/// Streams rows to the files and the report as the simulator produces them.
class Writer : public SimulationObserver {
 public:
  Writer(const SimulateOptions& o, const SimulationCase& c, OutputFile* csv, OutputFile* history)
      : o_(o), c_(c), csv_(csv), history_(history) {}

  // The equilibrium first: it is what the rest of the run starts from. Then the file headers.
  void on_equilibrium(const std::array<double, 3>& x30) override {
    if (o_.report != "none") {
      print_case_header(c_);
      std::printf(" equilibrium axial gap X30 = %.6E in", x30[0] * 12);
      if (x30[1] != x30[0] || x30[2] != x30[0])
        std::printf(" (A), %.6E in (B), %.6E in (C)", x30[1] * 12, x30[2] * 12);
      std::printf("\n");
    }
    if (csv_) {
      std::fprintf(csv_->get(), "# equilibrium axial gap X30 (in) = %.15e\n", x30[0] * 12);
      std::fprintf(csv_->get(),
                   "# amcd simulate: dt %g s, print interval %g s, rpm %g -> %g, axial warp %g in, radial warp %g in, "
                   "integrator %s x%d, radial resolution %s%s\n",
                   c_.run.time_step, c_.run.print_interval, c_.run.rpm_initial, c_.run.rpm_final,
                   c_.plant.warp.axial_amplitude * 12, c_.plant.warp.radial_amplitude * 12,
                   integrator_name(c_.run.integrator), c_.run.substeps,
                   c_.plant.radial_resolution == RadialResolution::kListing ? "listing" : "fixed",
                   c_.plant.warp.trigonometry == Trigonometry::kLibrary ? ", warp sin/cos library" : "");
      std::fprintf(csv_->get(), "%s\n", kIntervalCsvHeader);
      csv_->flush();
    }
    if (history_) {
      std::fprintf(history_->get(),
                   "# amcd simulate time history: s, rev/min, in (gaps, X3), A (currents, CR), rad (TH1, TH2); "
                   "every %ld sample(s)\n%s\n",
                   o_.history_every, kHistoryCsvHeader);
    }
  }

  void on_first_print(const FirstPrintState& f) override {
    if (o_.report != "seed") return;
    const auto& x = f.state;
    const auto& d = f.derivative;
    // The listing's first-print state dump (FORMAT 6010..6070), listing units.
    std::printf(" H1DT  = %10.3E  H2DT  = %10.3E  H3DT  = %10.3E  P3DT  = %10.3E\n", d[kH1], d[kH2], d[kH3], d[kP3]);
    std::printf(" H1    = %10.3E  H2    = %10.3E  H3    = %10.3E  P3    = %10.3E\n", x[kH1], x[kH2], x[kH3], x[kP3]);
    std::printf(" OMG1  = %10.3E  OMG2  = %10.3E  OMG3  = %10.3E  X3DT  = %10.3E\n", d[kTH1], d[kTH2], d[kTH3], d[kX3]);
    std::printf(" TH1   = %10.3E  TH2   = %10.3E  TH3   = %10.3E  X3    = %10.3E\n", x[kTH1], x[kTH2], x[kTH3], x[kX3]);
    std::printf(" T1    = %10.3E  T2    = %10.3E  F3    = %10.3E\n", f.torque_x, f.torque_y, f.force_z);
    std::printf(" FA    = %10.3E  FB    = %10.3E  FC    = %10.3E\n", f.station_force[0], f.station_force[1],
                f.station_force[2]);
    std::printf(" IAA   = %10.3E  IAB   = %10.3E  IAC   = %10.3E\n", f.current[0], f.current[1], f.current[2]);
  }

  void on_interval(const IntervalRow& r) override {
    if (csv_) {
      write_interval_row(csv_->get(), r);
      csv_->keep_partial();  // from the first row on, a later failure keeps the completed rows
      csv_->check();         // a failed write stops the run (exit 2)
    }
    if (history_) {
      history_->keep_partial();
      history_->check();
    }
    if (o_.report == "seed") {
      std::printf("  TIME  = %10.3f  RPM  = %10.3f\n", r.time, r.rpm);
      std::printf(" GPBAR = %10.3E  GPRMS = %10.3E  GPL   = %10.3E  GPU   = %10.3E\n", r.gpbar, r.gprms, r.gpl, r.gpu);
      std::printf(" GPPP  = %10.3E  CRBAR = %10.3E  CRL   = %10.3E  CRU   = %10.3E\n", r.gppp, r.crbar, r.crl, r.cru);
      std::printf(" CNG   = %10.3f  CPS   = %10.3f  RBL   = %10.3E  RBU   = %10.3E\n", r.cng, r.cps, r.rbl, r.rbu);
    } else if (o_.report == "table") {
      if (!table_header_) {
        std::printf("%10s %9s %10s %10s %10s %10s %8s %8s %6s %6s\n", "TIME s", "RPM", "GPBAR in", "GPRMS in",
                    "GPPP in", "RBU in", "CRBAR A", "CRU A", "CNG %", "CPS %");
        table_header_ = true;
      }
      std::printf("%10.3f %9.3f %10.3E %10.3E %10.3E %10.3E %8.3f %8.3f %6.2f %6.2f\n", r.time, r.rpm, r.gpbar,
                  r.gprms, r.gppp, r.rbu, r.crbar, r.cru, r.cng, r.cps);
    }
    std::fflush(stdout);
  }

  long history_every() const override { return history_ ? o_.history_every : 0; }

  void on_sample(const SampleRecord& s) override { write_history_row(history_->get(), s); }

 private:
  const SimulateOptions& o_;
  const SimulationCase& c_;
  OutputFile* csv_;
  OutputFile* history_;
  bool table_header_ = false;
};

/// The report's end: the largest GPPP and CRU, the saturation, every station's table, the run's figures.
void print_summary(const SimulationResult& result, double seconds) {
  const IntervalRow* worst_gppp = nullptr;
  const IntervalRow* worst_cru = nullptr;
  double saturation = 0.0;
  int counted = 0;
  for (std::size_t i = 1; i < result.rows.size(); ++i) {  // rows after TIME = 0
    const IntervalRow& r = result.rows[i];
    if (!worst_gppp || r.gppp > worst_gppp->gppp) worst_gppp = &r;
    if (!worst_cru || r.cru > worst_cru->cru) worst_cru = &r;
    saturation += r.cng + r.cps;
    ++counted;
  }
  std::printf(" ---\n");
  if (worst_gppp)
    std::printf(" largest GPPP %.4E in at RPM %.1f; largest CRU %.3f A at RPM %.1f; station A driver at its limit %.3f%% of samples\n",
                worst_gppp->gppp, worst_gppp->rpm, worst_cru->cru, worst_cru->rpm, counted ? saturation / counted : 0.0);
  print_station_summary(result);
  std::printf(" %zu print intervals, %ld samples in %.3f s (%.1f M samples/s)\n", result.rows.size(), result.samples,
              seconds, seconds > 0 ? result.samples / seconds / 1e6 : 0.0);
}

int run_simulate(const SimulateOptions& o) {
  const SimulationCase c = build_case(o.case_options);
  if (o.history_every < 1) throw InputError("--history-every " + std::to_string(o.history_every) +
                                            " is out of range: must be a whole number >= 1");
  if (o.history_every_option && o.history_every_option->count() > 0 && o.history_file.empty())
    throw InputError("--history-every applies to --history FILE (no history is written)");
  if (o.report != "seed" && o.report != "table" && o.report != "none")
    throw InputError("--report " + o.report + ": must be seed, table or none");
  // Outputs: never an input, never each other, never a directory; checked before anything is opened.
  check_output_path({"--csv", o.csv_file},
                    {{"--config", o.case_options.config_file}, {"--history", o.history_file}, {"--plot", o.plot_file}});
  check_output_path({"--history", o.history_file}, {{"--config", o.case_options.config_file}, {"--plot", o.plot_file}});
  check_output_path({"--plot", o.plot_file}, {{"--config", o.case_options.config_file}, {"--json", o.json_file}});
  check_output_path({"--json", o.json_file}, {{"--config", o.case_options.config_file}, {"--csv", o.csv_file},
                                              {"--history", o.history_file}});
  std::unique_ptr<OutputFile> csv, history, js;
  csv = open_if_named(o.csv_file, "--csv");
  history = open_if_named(o.history_file, "--history");
  js = open_if_named(o.json_file, "--json");

  Writer writer(o, c, csv.get(), history.get());
  const auto start = std::chrono::steady_clock::now();
  SimulationResult result;
  try {
    result = simulate(c, &writer);
  } catch (const EquilibriumError& e) {
    throw InputError(e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Into place: a touchdown (exit 3) keeps every completed interval and the partial one.
  if (csv) csv->commit();
  if (history) history->commit();

  // Summary: the answer first.
  if (o.report != "none") print_summary(result, seconds);
  std::fflush(stdout);
  if (js) {
    js->write(simulation_json(c, result).dump(2) + "\n");
    js->commit();
  }
  // The picture after the tables (a failed picture never loses them); a run that touched down
  // is drawn as far as it went.
  if (!o.plot_file.empty()) {
    char title[200];
    std::snprintf(title, sizeof title,
                  "amcd simulate: station A gap and supply current per print interval (dt %g s, axial warp %g in)",
                  c.run.time_step, c.plant.warp.axial_amplitude * kInchesPerFoot);
    draw_picture([&](const std::string& file) {
      return simulate_plot_script(result.rows, c.controller.supply_current_limit, title, file);
    }, o.plot_file, "--plot");
  }
  if (result.status != RunStatus::kCompleted) {
    const TouchdownEvent& t = result.touchdown;
    if (result.status == RunStatus::kTouchdown)
      std::fprintf(stderr,
                   "amcd simulate: touchdown at TIME = %.6f s, RPM = %.3f: %s reached the touchdown gap %.5f in "
                   "(a pole face); run stopped",
                   t.time, t.rpm, t.describe().c_str(), c.run.touchdown_gap * 12);
    else
      std::fprintf(stderr, "amcd simulate: the run diverged (non-finite state) at TIME = %.6f s; run stopped", t.time);
    std::fprintf(stderr, "; %zu interval row(s) written, the last one partial\n", result.rows.size());
    return kExitTouchdown;
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Nonlinear simulation of the AMCD lab model (the seed listing): spin-up from --rpm-initial to --rpm-final "
      "with print-interval statistics of station A's gap and the supply current");
  add_case_options(*sub, options->case_options);
  sub->add_option("--csv", options->csv_file,
                  "write one row per print interval: the listing's TIME,RPM,GPBAR,GPRMS,GPL,GPU,GPPP,CRBAR,CRL,CRU,CNG,"
                  "CPS,RBL,RBU,RBBAR,NP (s, rev/min, in, A, percent), then every station's gap.axial|radial.A|B|C."
                  "mean|rms|min|max|pp (in) and current.axial|radial.A|B|C.rms|peak, current.supply.rms|peak (A)")
      ->group("Output");
  sub->add_option("--history", options->history_file,
                  "write per-sample values: TIME,RPM,GAA..GRC (in),IAA..IRC (A),CR (A),X3 (in),TH1,TH2 (rad)")
      ->group("Output");
  options->history_every_option =
      sub->add_option("--history-every", options->history_every, "write every N-th sample to --history [default 1]")
      ->group("Output");
  sub->add_option("--plot", options->plot_file,
                  "PNG of GPPP, GPRMS (in) and CRBAR, CRU (A) per print interval against RPM, with the supply limit CRLIM")
      ->group("Output");
  sub->add_option("--json", options->json_file,
                  "write the run's status and metrics: gprms .. cru and every station's (gap.radial.C.pp, "
                  "current.supply.peak, ... and the worst-of-stations gap.radial.*.pp ...), over the print intervals")
      ->group("Output");
  sub->add_option("--report", options->report, "stdout report: seed (the listing's printout), table, none [default seed]")
      ->group("Output");
  return [options]() { return run_simulate(*options); };
}

}  // namespace amcd::apps
