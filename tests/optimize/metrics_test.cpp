#include "amcd/optimize/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "amcd/model/columns.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::optimize {
namespace {

// A listing spin-up through the radial resonance, its rows kept.
const SimulationResult& spin_up() {
  static const SimulationResult run = [] {
    SimulationCase c;
    c.run.rpm_final = 400.0;
    c.run.print_interval = 5.0;
    c.plant.warp.axial_amplitude = 0.005 / 12;
    return simulate(c);
  }();
  return run;
}

// A column's values over the rows after TIME = 0 whose RPM lies in [lo, hi].
std::vector<double> column(const SimulationResult& run, const std::string& name, double lo = -1e300, double hi = 1e300) {
  const auto& columns = interval_columns();
  const auto at = std::find_if(columns.begin(), columns.end(), [&](const Column& c) { return name == c.name; });
  EXPECT_NE(at, columns.end()) << name;
  std::vector<double> v;
  for (std::size_t i = 1; i < run.rows.size(); ++i)
    if (run.rows[i].rpm >= lo && run.rows[i].rpm <= hi) v.push_back(interval_values(run.rows[i])[at - columns.begin()]);
  return v;
}

double largest(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

TEST(StationMetrics, EachReducesItsColumnOverTheIntervals) {
  const SimulationResult& run = spin_up();
  const std::vector<std::string> names = {"gap.radial.C.pp", "gap.axial.B.rms", "current.radial.A.peak",
                                          "current.supply.rms", "gap.radial.A.min", "gap.axial.C.mean",
                                          "gap.radial.*.pp", "gap.radial.*.min", "gppp@100:300",
                                          "current.supply.peak@150:200"};
  std::vector<MetricSpec> specs;
  for (const auto& n : names) specs.push_back(parse_metric(n));
  const Metrics m = metrics_of(run, specs);
  EXPECT_EQ(m.value("gap.radial.C.pp"), largest(column(run, "gap.radial.C.pp")));
  EXPECT_EQ(m.value("gap.axial.B.rms"), largest(column(run, "gap.axial.B.rms")));
  EXPECT_EQ(m.value("current.radial.A.peak"), largest(column(run, "current.radial.A.peak")));
  EXPECT_EQ(m.value("current.supply.rms"), largest(column(run, "current.supply.rms")));
  const auto radial_a_min = column(run, "gap.radial.A.min");
  EXPECT_EQ(m.value("gap.radial.A.min"), *std::min_element(radial_a_min.begin(), radial_a_min.end()));
  const auto means = column(run, "gap.axial.C.mean");
  double mean = 0.0;
  for (double v : means) mean += v;
  EXPECT_NEAR(m.value("gap.axial.C.mean"), mean / means.size(), 1e-15);
  double worst_pp = 0.0, worst_min = 1e300;
  for (const char* st : {"A", "B", "C"}) {
    worst_pp = std::max(worst_pp, largest(column(run, std::string("gap.radial.") + st + ".pp")));
    const auto mins = column(run, std::string("gap.radial.") + st + ".min");
    worst_min = std::min(worst_min, *std::min_element(mins.begin(), mins.end()));
  }
  EXPECT_EQ(m.value("gap.radial.*.pp"), worst_pp);
  EXPECT_EQ(m.value("gap.radial.*.min"), worst_min);
  EXPECT_EQ(m.value("gppp@100:300"), largest(column(run, "GPPP", 100, 300)));
  EXPECT_LT(m.value("gppp@100:300"), m.gppp);  // the band leaves out the larger GPPP above 300 rpm
  EXPECT_EQ(m.value("current.supply.peak@150:200"), largest(column(run, "current.supply.peak", 150, 200)));
  // The listing's names keep their meaning.
  EXPECT_EQ(m.gppp, largest(column(run, "GPPP")));
}

TEST(StationMetrics, ABandWithoutIntervalsHasNoValue) {
  const Metrics m = metrics_of(spin_up(), {parse_metric("gap.axial.A.pp@900:1000")});
  EXPECT_TRUE(std::isnan(m.value("gap.axial.A.pp@900:1000")));
  EXPECT_NE(band_problem(parse_metric("gap.axial.A.pp@900:1000"), 0, 400), "");
  EXPECT_EQ(band_problem(parse_metric("gap.axial.A.pp@300:1000"), 0, 400), "");
}

TEST(StationMetrics, BadNamesAreRefusedWithTheGrammar) {
  for (const char* bad : {"gap.axial.D.pp", "gap.axial.A.peak", "current.radial.A.pp", "gap.sideways.A.pp",
                          "current.supply.mean", "gap.axial.A", "gppp@300", "gppp@300:100", "gppp@a:b", "volts", ""}) {
    try {
      parse_metric(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("known:"), std::string::npos) << e.what();
    }
  }
}

TEST(StationMetrics, RequirementsParseAndSayWhatTheyBound) {
  const std::vector<Requirement> r = parse_requirements("gap.radial.*.pp<=0.006, current.supply.peak@0:300<=16");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].metric.name, "gap.radial.*.pp");
  EXPECT_EQ(r[0].limit, 0.006);
  EXPECT_EQ(r[1].describe(), "current.supply.peak@0:300 <= 16 A");
  for (const char* bad : {"gap.radial.*.pp<0.006", "gap.radial.*.pp<=", "gap.radial.*.pp<=x", "gap.radial.*.pp<=nan",
                          "watts<=3"})
    EXPECT_THROW(parse_requirements(bad), std::invalid_argument) << bad;
}

TEST(StationMetrics, ARequirementWatchStopsOnlyForGood) {
  const SimulationResult& run = spin_up();
  const double worst = largest(column(run, "gap.radial.C.pp"));
  std::vector<Requirement> r = parse_requirements("gap.radial.C.pp<=" + std::to_string(0.5 * worst) +
                                                  ",gap.axial.A.mean<=0");  // a mean can fall again: never a stop
  RequirementWatch watch(r);
  std::size_t stopped_at = 0;
  for (std::size_t i = 0; i < run.rows.size() && watch.exceeded() < 0; ++i) watch.add(run.rows[i]), stopped_at = i;
  EXPECT_EQ(watch.exceeded(), 0);
  const auto pp = column(run, "gap.radial.C.pp");
  // The first interval whose pp exceeds the limit (rows after TIME = 0).
  const std::size_t first_above =
      std::find_if(pp.begin(), pp.end(), [&](double v) { return v > 0.5 * worst; }) - pp.begin() + 1;
  EXPECT_EQ(stopped_at, first_above);
}

TEST(StationMetrics, ObjectivesTakeStationMetricsAndKnowWhichCanOnlyGrow) {
  const Objective o = parse_objective("gap.radial.*.pp=1, current.supply.peak=0.0005");
  ASSERT_EQ(o.terms.size(), 2u);
  ASSERT_EQ(o.station_metrics().size(), 2u);
  EXPECT_TRUE(parse_metric("gap.radial.*.pp").monotone());
  EXPECT_FALSE(parse_metric("gap.axial.A.mean").monotone());
  EXPECT_FALSE(parse_metric("gap.axial.A.min").monotone());
  const Metrics m = metrics_of(spin_up(), o.station_metrics());
  EXPECT_EQ(o.evaluate(m), m.value("gap.radial.*.pp") + 0.0005 * m.value("current.supply.peak"));
  EXPECT_THROW(parse_objective("gap.radial.E.pp"), std::invalid_argument);
}

}  // namespace
}  // namespace amcd::optimize
