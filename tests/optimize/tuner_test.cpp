// Tuning against the nonlinear simulator: infeasible candidates, verification of the
// reported metrics, mode placement, and the acceptance case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <tuple>
#include <vector>

#include "amcd/linearize/modes.hpp"
#include "amcd/optimize/tuner.hpp"

namespace amcd::optimize {
namespace {

SimulationCase short_case() {  // golden g1's conditions: 0 -> 10 rpm, dt 0.001, 1 s prints
  SimulationCase c;
  c.run.time_step = 0.001;
  c.run.print_interval = 1.0;
  c.run.rpm_final = 10.0;
  return c;
}

TuneOptions gains_options(const std::string& vars, const std::string& objective) {
  TuneOptions o;
  o.variables = parse_design_variables(vars);
  o.objective = parse_objective(objective);
  o.minimizer.max_evaluations = 16;
  o.minimizer.threads = 2;
  return o;
}

TEST(Tuner, MetricsAreTheIntervalTablesAfterTimeZero) {
  SimulationCase c = short_case();
  const SimulationResult run = simulate(c);
  const Metrics m = metrics_of(run);
  double gprms = 0, crbar = 0;
  for (std::size_t i = 1; i < run.rows.size(); ++i) gprms = std::max(gprms, run.rows[i].gprms), crbar += run.rows[i].crbar;
  EXPECT_EQ(m.gprms, gprms);
  EXPECT_DOUBLE_EQ(m.crbar, crbar / (run.rows.size() - 1));
  EXPECT_FALSE(m.touchdown);
  const Objective o = parse_objective("gprms=2,cru=0.5");
  EXPECT_DOUBLE_EQ(o.evaluate(m), 2 * m.gprms + 0.5 * m.cru);
  EXPECT_THROW(parse_objective("gprms,speed"), std::invalid_argument);
  EXPECT_THROW(parse_objective("gprms=-1"), std::invalid_argument);
  EXPECT_THROW(parse_objective("gprms=abc"), std::invalid_argument);
}

TEST(Tuner, AnInfeasibleCandidateIsScoredNotThrown) {
  const SimulationCase c = short_case();
  TuneOptions o = gains_options("kaa,kar", "gprms");
  o.constraints.iso_zone = 0;
  // KAR = 0.01: an almost undamped loop; KAA = 300: far too soft to lift the rim.
  for (const std::vector<double>& values : {std::vector<double>{300.0, 20.2}, std::vector<double>{5965.0, 0.01}}) {
    const Candidate k = evaluate_candidate(c, o, values);
    EXPECT_FALSE(k.feasible) << values[0] << " " << values[1];
    EXPECT_FALSE(k.reason.empty());
    EXPECT_GE(k.score, kInfeasibleScore);
    EXPECT_TRUE(std::isfinite(k.score));
  }
  // A touchdown in the nonlinear run (the linear checks switched off so the run happens).
  TuneOptions loose = o;
  loose.constraints.z_margin = -1e9;
  SimulationCase heavy = c;
  heavy.run.touchdown_gap = 0.0171 / 12;  // just above the equilibrium gap: any motion touches down
  heavy.plant.warp.axial_amplitude = 0.01 / 12;
  const Candidate t = evaluate_candidate(heavy, loose, {5965.0, 20.2});
  EXPECT_TRUE(t.simulated);
  EXPECT_TRUE(t.metrics.touchdown);
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("touchdown"), std::string::npos) << t.reason;
}

TEST(Tuner, ReportedMetricsAreAnIndependentSimulationsAndDeterministic) {
  const SimulationCase c = short_case();
  TuneOptions o = gains_options("kar", "gprms");
  o.constraints.linear_points = 2;
  const TuneResult a = tune(c, o);
  ASSERT_TRUE(a.tuned.feasible) << a.tuned.reason;
  EXPECT_LE(a.tuned.metrics.gprms, a.baseline.metrics.gprms);
  SimulationCase check = c;
  check.controller.axial_rate_gain = a.tuned.c.controller.axial_rate_gain;
  const Metrics m = metrics_of(simulate(check));
  EXPECT_EQ(m.gprms, a.tuned.metrics.gprms);
  EXPECT_EQ(m.cru, a.tuned.metrics.cru);
  const TuneResult b = tune(c, o);
  EXPECT_EQ(a.tuned.values, b.tuned.values);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(Tuner, EarlyStopEndsOnlyRunsAlreadyBeatenAndNeverTheBest) {
  SimulationCase c = short_case();
  c.run.rpm_final = 40.0;  // 0 -> 40 rpm: 15 print intervals
  TuneOptions o = gains_options("kar", "gprms");
  o.constraints.iso_zone = 0;
  o.constraints.linear_points = 1;
  EXPECT_TRUE(monotone_objective(o.objective));
  EXPECT_TRUE(monotone_objective(parse_objective("gppp=2,cru=0.001")));
  EXPECT_FALSE(monotone_objective(parse_objective("gprms,crbar=0.01")));  // a mean can fall
  EXPECT_FALSE(monotone_objective(parse_objective("saturation")));
  // Candidates in the order a search might meet them: the winner (KAR 30) comes last.
  const std::vector<double> kar = {20.2, 8.0, 12.0, 30.0};
  std::vector<Candidate> full;
  for (double v : kar) full.push_back(evaluate_candidate(c, o, {v}));
  double best = std::numeric_limits<double>::infinity();
  std::size_t winner = 0;
  for (std::size_t i = 0; i < kar.size(); ++i) {
    ASSERT_TRUE(full[i].feasible) << kar[i] << ": " << full[i].reason;
    if (full[i].score < best) best = full[i].score, winner = i;
  }
  ASSERT_EQ(winner, kar.size() - 1) << "the test needs its winner last";
  // With the early stop: the bound is the best feasible score so far, as tune() keeps it.
  double bound = std::numeric_limits<double>::infinity();
  long saved = 0;
  int stopped = 0;
  for (std::size_t i = 0; i < kar.size(); ++i) {
    const Candidate k = evaluate_candidate(c, o, {kar[i]}, bound);
    if (k.stopped_early) {
      ++stopped;
      saved += k.samples_saved;
      EXPECT_FALSE(k.feasible);
      EXPECT_GT(k.score, bound);                 // scored as beaten: never the best
      EXPECT_LE(k.objective, full[i].objective);  // a running maximum: at most the full run's
      EXPECT_GT(full[i].objective, bound);        // it was truly beaten
      EXPECT_LT(k.rows.size(), full[i].rows.size());
      for (std::size_t r = 0; r < k.rows.size(); ++r) EXPECT_EQ(k.rows[r].gprms, full[i].rows[r].gprms);
      EXPECT_GT(k.samples_saved, 0);
    } else {
      EXPECT_EQ(k.feasible, full[i].feasible);
      EXPECT_EQ(k.score, full[i].score);  // a run not stopped is the full run
      EXPECT_EQ(k.rows.size(), full[i].rows.size());
    }
    if (k.feasible) bound = std::min(bound, k.score);
  }
  EXPECT_GE(stopped, 1);
  EXPECT_GT(saved, 0);
  EXPECT_EQ(bound, full[winner].score);  // the late winner was run in full and kept
  // Off: the same candidates run in full.
  o.early_stop = false;
  EXPECT_FALSE(evaluate_candidate(c, o, {kar[2]}, full[0].score).stopped_early);
}

// The batched evaluation: the candidates run in lock-step, each one that finishes feasible
// lowering the bound for the others' later rows. With two lanes and the winner last, it starts
// only after a beaten one has stopped, meets the lowest bound, and is still run in full and
// kept; every candidate equals its evaluate_candidate() at the bound it met.
TEST(Tuner, BatchedCandidatesStopOnlyBeatenRunsAndKeepTheLateWinner) {
  SimulationCase c = short_case();
  c.run.rpm_final = 40.0;
  TuneOptions o = gains_options("kar", "gprms");
  o.constraints.iso_zone = 0;
  o.constraints.linear_points = 1;
  o.batch = 2;
  const std::vector<std::vector<double>> kar = {{20.2}, {12.0}, {8.0}, {10.0}, {30.0}};
  std::vector<Candidate> full;
  for (const auto& v : kar) full.push_back(evaluate_candidate(c, o, v));
  std::size_t winner = 0;
  for (std::size_t i = 0; i < kar.size(); ++i) {
    ASSERT_TRUE(full[i].feasible) << kar[i][0] << ": " << full[i].reason;
    if (full[i].score < full[winner].score) winner = i;
  }
  ASSERT_EQ(winner, kar.size() - 1) << "the test needs its winner last";
  double bound = std::numeric_limits<double>::infinity();
  const std::vector<Candidate> batched = evaluate_candidates(c, o, kar, &bound);
  ASSERT_EQ(batched.size(), kar.size());
  int stopped = 0;
  for (std::size_t i = 0; i < kar.size(); ++i) {
    const Candidate& k = batched[i];
    if (k.stopped_early) {
      ++stopped;
      EXPECT_FALSE(k.feasible);
      EXPECT_GT(full[i].objective, full[winner].objective);  // truly beaten
      EXPECT_LE(k.objective, full[i].objective);
      for (std::size_t r = 0; r < k.rows.size(); ++r) EXPECT_EQ(k.rows[r].gprms, full[i].rows[r].gprms);
    } else {
      EXPECT_EQ(k.feasible, full[i].feasible) << i;
      EXPECT_EQ(k.score, full[i].score) << i;  // not stopped: the full run, bit for bit
      EXPECT_EQ(k.rows.size(), full[i].rows.size()) << i;
    }
  }
  EXPECT_GE(stopped, 1);
  EXPECT_TRUE(batched[winner].feasible);
  EXPECT_EQ(bound, full[winner].score);  // the late winner was run in full and kept
  // The same candidates one lane at a time, or four, give the same verdicts where no bound
  // intervenes: early stop off, every run in full, equal to the single runs.
  o.early_stop = false;
  for (int lanes : {1, 4}) {
    o.batch = lanes;
    double unused = std::numeric_limits<double>::infinity();
    const std::vector<Candidate> all = evaluate_candidates(c, o, kar, &unused);
    for (std::size_t i = 0; i < kar.size(); ++i) {
      EXPECT_FALSE(all[i].stopped_early);
      EXPECT_EQ(all[i].score, full[i].score) << i << " at " << lanes << " lanes";
    }
  }
}

// The batched search is deterministic for a seed, thread count and lane count; without early
// stop the lanes do not matter (the batch's rows are simulate()'s).
TEST(Tuner, TheBatchedSearchIsDeterministic) {
  const SimulationCase c = short_case();
  TuneOptions o = gains_options("kaa,kar", "gprms");
  o.minimizer.max_evaluations = 24;
  o.constraints.linear_points = 2;
  auto run = [&](int lanes, bool early_stop) {
    o.batch = lanes;
    o.early_stop = early_stop;
    std::vector<std::vector<double>> seen[2];  // per thread, in order
    const TuneResult r = tune(c, o, [&](const Candidate& k, int thread, const char*, int) {
      seen[thread].push_back({k.values[0], k.values[1], k.score});
    });
    EXPECT_EQ(r.method, "halton+pattern");
    EXPECT_EQ(r.batch_lanes, lanes);
    return std::make_tuple(seen[0], seen[1], r.tuned.values);
  };
  EXPECT_EQ(run(4, true), run(4, true));
  EXPECT_EQ(run(1, false), run(4, false));
}

// --max-time ends a batch's runs at the deadline: those candidates are infeasible ("stopped by
// the time limit"), never chosen, and the tuned answer is still a full, verified run.
TEST(Tuner, TheTimeLimitEndsABatchesRunsAndNeverChoosesThem) {
  const SimulationCase c;  // the spin-up through the critical speed: 0.2 s a run
  TuneOptions o = gains_options("kaa,kar", "gprms");
  o.minimizer.max_evaluations = 200;
  o.minimizer.max_time = 0.5;  // well inside the first Halton batch of 60 runs per thread
  int stopped_by_time = 0;
  std::mutex m;
  const TuneResult r = tune(c, o, [&](const Candidate& k, int, const char*, int) {
    if (k.reason.find("time limit") == std::string::npos) return;
    std::lock_guard<std::mutex> g(m);
    ++stopped_by_time;
    EXPECT_FALSE(k.feasible);
    EXPECT_GE(k.score, kInfeasibleScore);
  });
  EXPECT_TRUE(r.stopped_by_time);
  EXPECT_GE(stopped_by_time, 1);
  ASSERT_TRUE(r.tuned.feasible) << r.tuned.reason;
  EXPECT_EQ(r.tuned.reason.find("time limit"), std::string::npos);
  EXPECT_LE(r.tuned.metrics.gprms, r.baseline.metrics.gprms);
}

TEST(Tuner, PlacementPutsTheAxialModeAtTheTarget) {
  SimulationCase c = short_case();
  TuneOptions o = gains_options("kaa,kar", "gprms");
  o.placement = true;
  o.targets = {0.5, 30.0};
  const std::vector<double> values = place_modes(c, o);
  SimulationCase placed = c;
  set_variable(placed, "kaa", values[0]);
  set_variable(placed, "kar", values[1]);
  const auto m = linearize::linearize(placed, placed.run.rpm_initial);
  const auto a = linearize::analyse(linearize::model_matrix(m, linearize::ModelKind::kSampled), placed);
  bool found = false;
  for (const auto& mode : a.modes)
    if (mode.label == "axial translation" && mode.s.imag() > 0) {
      EXPECT_NEAR(mode.damping_ratio, 0.5, 1e-4);
      EXPECT_NEAR(mode.natural_frequency_hz, 30.0, 1e-3);
      found = true;
    }
  EXPECT_TRUE(found);
  EXPECT_THROW(place_modes(c, gains_options("set-point", "gprms")), std::invalid_argument);
}

TEST(Tuner, DesignVariablesParseAndBound) {
  auto v = parse_design_variables("kaa,kar,set-point-a");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[2].name, "set_point_a");
  apply_bounds("kaa=3000:9000", v);
  EXPECT_EQ(v[0].lower, 3000.0);
  EXPECT_NEAR(from_unit(v[0], to_unit(v[0], 4500.0)), 4500.0, 1e-9);
  EXPECT_THROW(parse_design_variables("kaa,kab"), std::invalid_argument);
  EXPECT_THROW(parse_design_variables("set-point,set-point-a"), std::invalid_argument);
  EXPECT_THROW(apply_bounds("kaa=9000:3000", v), std::invalid_argument);
  EXPECT_THROW(apply_bounds("kra=1:2", v), std::invalid_argument);
  EXPECT_THROW(apply_bounds("kaa=-1:2", v), std::invalid_argument);
}

// The acceptance: item 8's case (dt 0.0005, 0 to 1000 rpm, axial warp 0.005 in),
// --tune kaa,kar --objective gprms --max-evaluations 200: largest GPRMS of the tuned gains,
// simulated independently, at most 0.6 of the listing's gains', no saturation, metrics as reported.
TEST(Tuner, AcceptanceCriticalSpeedGprmsAtMostSixTenths) {
  SimulationCase c;  // listing defaults are that case
  TuneOptions o = gains_options("kaa,kar", "gprms");
  o.minimizer.max_evaluations = 200;
  o.minimizer.threads = 0;
  const TuneResult r = tune(c, o);
  ASSERT_TRUE(r.tuned.feasible) << r.tuned.reason;
  SimulationCase check;
  check.controller.axial_position_gain = r.tuned.c.controller.axial_position_gain;
  check.controller.axial_rate_gain = r.tuned.c.controller.axial_rate_gain;
  const Metrics independent = metrics_of(simulate(check));
  const Metrics listing = metrics_of(simulate(SimulationCase{}));
  EXPECT_LE(independent.gprms, 0.6 * listing.gprms);
  EXPECT_EQ(independent.saturation_pct, 0.0);
  EXPECT_NEAR(r.tuned.metrics.gprms, independent.gprms, 0.01 * independent.gprms);
  EXPECT_NEAR(r.tuned.metrics.cru, independent.cru, 0.01 * independent.cru);
  EXPECT_LE(r.evaluations, 200);
}

}  // namespace
}  // namespace amcd::optimize
