// The five golden outputs of the listing (gfortran -fdefault-real-8), every row and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "amcd/model/batch_simulator.hpp"
#include "amcd/model/simulator.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

constexpr double kRelative = 1e-9;       // the bound for every cell
constexpr double kNearZeroShare = 1e-6;  // near-zero cells: |diff| <= 1e-6 * the column's largest |value|

struct GoldenCase {
  const char* file;
  double dt, print_interval, rpm_initial, rpm_final, axial_warp_in;
  bool overrides;  // g5: KAA 8000, KAR 40, KRA 4500, KRR 20, set point 0.03, radial warp 0.001, fix-radial
};

// The five golden files and their cases (the table of tests/data/README.md).
const GoldenCase kAllGoldens[] = {{"g1_short_spinup.csv", 0.001, 1, 0, 10, 0.005, false},
                                  {"g2_critical_speed.csv", 0.0005, 10, 0, 1000, 0.005, false},
                                  {"g3_current_limits.csv", 0.0005, 10, 0, 1000, 0.01, false},
                                  {"g4_discrete_instability.csv", 0.002, 2, 900, 1100, 0.005, false},
                                  {"g5_overrides_fixed_radial.csv", 0.001, 5, 100, 400, 0.004, true}};

SimulationCase make_case(const GoldenCase& g) {
  SimulationCase c;
  c.run.time_step = g.dt;
  c.run.print_interval = g.print_interval;
  c.run.rpm_initial = g.rpm_initial;
  c.run.rpm_final = g.rpm_final;
  c.plant.warp.axial_amplitude = g.axial_warp_in / 12.0;
  if (g.overrides) {
    c.controller.axial_position_gain = 8000;
    c.controller.axial_rate_gain = 40;
    c.controller.radial_position_gain = 4500;
    c.controller.radial_rate_gain = 20;
    c.controller.set_point = {0.03 / 12.0, 0.03 / 12.0, 0.03 / 12.0};
    c.plant.warp.radial_amplitude = 0.001 / 12.0;
    c.plant.radial_resolution = RadialResolution::kConsistent;
  }
  return c;
}

std::vector<double> as_vector(const IntervalRow& r) {
  return {r.time, r.rpm, r.gpbar, r.gprms, r.gpl, r.gpu, r.gppp, r.crbar, r.crl, r.cru, r.cng, r.cps, r.rbl, r.rbu};
}

// Largest relative difference over rows [first, last), near-zero cells measured against the column scale.
double worst_difference(const testing::Table& golden, const std::vector<IntervalRow>& rows, std::size_t first,
                        std::size_t last, std::string* where) {
  std::vector<double> scale(14, 0.0);
  for (const auto& g : golden.rows)
    for (int j = 0; j < 14; ++j) scale[j] = std::max(scale[j], std::abs(g[j]));
  double worst = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    const std::vector<double> m = as_vector(rows[i]);
    for (int j = 0; j < 14; ++j) {
      const double g = golden.rows[i][j];
      const double diff = std::abs(m[j] - g);
      const double relative = diff / std::max(std::abs(g), 1e-300);
      const double near_zero = diff / (scale[j] > 0 ? scale[j] : 1.0) * (kRelative / kNearZeroShare);
      const double measure = std::abs(g) < 1e-12 * scale[j] ? near_zero : relative;
      if (measure > worst) {
        worst = measure;
        *where = "row " + std::to_string(i) + " column " + golden.header[j] + ": golden " + std::to_string(g) +
                 ", simulated " + std::to_string(m[j]);
      }
    }
  }
  return worst;
}

// GoogleTest prints the parameter in failure messages and --gtest_list_tests: its file, not its bytes.
void PrintTo(const GoldenCase& g, std::ostream* os) { *os << g.file; }

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, ReproducesEveryRowAndColumn) {
  const GoldenCase& g = GetParam();
  const testing::Table golden = testing::read_csv(testing::data_path(g.file));
  const SimulationResult result = simulate(make_case(g));
  ASSERT_EQ(result.status, RunStatus::kCompleted);
  ASSERT_EQ(result.rows.size(), golden.rows.size());
  // The first comment line carries X30 in inches.
  const std::string& x30_line = golden.comments.at(0);
  const double x30_in = std::stod(x30_line.substr(x30_line.find('=') + 1));
  EXPECT_NEAR(result.equilibrium_gap[0] * 12.0, x30_in, 1e-15 * x30_in);
  std::string where;
  const double worst = worst_difference(golden, result.rows, 0, golden.rows.size(), &where);
  EXPECT_LE(worst, kRelative) << where;
}

INSTANTIATE_TEST_SUITE_P(
    Listing, Golden,
    ::testing::Values(GoldenCase{"g1_short_spinup.csv", 0.001, 1, 0, 10, 0.005, false},
                      GoldenCase{"g2_critical_speed.csv", 0.0005, 10, 0, 1000, 0.005, false},
                      GoldenCase{"g3_current_limits.csv", 0.0005, 10, 0, 1000, 0.01, false},
                      GoldenCase{"g5_overrides_fixed_radial.csv", 0.001, 5, 100, 400, 0.004, true}),
    [](const auto& info) { return std::string(info.param.file).substr(0, 2); });

// The five golden cases through the batch simulator, side by side with copies of themselves
// (g1 and g3 twice, other gains beside them): every row equals simulate()'s bit for bit, so it
// is within the golden bound (checked again here for the four cases matched throughout).
TEST(GoldenBatched, EveryGoldenCaseThroughTheBatchEqualsItsSingleRun) {
  const auto& goldens = kAllGoldens;
  std::vector<SimulationCase> cases;
  for (const GoldenCase& g : goldens) cases.push_back(make_case(g));
  cases.push_back(make_case(goldens[0]));
  cases.push_back(make_case(goldens[2]));
  cases.back().controller.axial_rate_gain = 25;
  BatchOptions options;
  options.lanes = 4;
  const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ASSERT_FALSE(batched[i].error) << i;
    const SimulationResult single = simulate(cases[i]);
    const SimulationResult& r = batched[i].result;
    ASSERT_EQ(r.rows.size(), single.rows.size()) << i;
    EXPECT_EQ(r.status, single.status) << i;
    for (std::size_t k = 0; k < r.rows.size(); ++k)
      ASSERT_EQ(std::memcmp(&r.rows[k], &single.rows[k], sizeof(IntervalRow)), 0) << "case " << i << " row " << k;
    if (i < 5 && i != 3) {
      const testing::Table golden = testing::read_csv(testing::data_path(goldens[i].file));
      ASSERT_EQ(r.rows.size(), golden.rows.size());
      std::string where;
      EXPECT_LE(worst_difference(golden, r.rows, 0, golden.rows.size(), &where), kRelative) << goldens[i].file << where;
    }
  }
}

// g4 crosses the listing's discrete stability boundary near 1015 rpm: rows up to 1030 rpm
// match to 1e-9, later ones to 20%, and the GPPP jump falls in the same print interval.
TEST(GoldenG4, MatchesToTheStabilityBoundaryAndJumpsInTheSameInterval) {
  const GoldenCase g{"g4_discrete_instability.csv", 0.002, 2, 900, 1100, 0.005, false};
  const testing::Table golden = testing::read_csv(testing::data_path(g.file));
  const SimulationResult result = simulate(make_case(g));
  ASSERT_EQ(result.status, RunStatus::kCompleted);
  ASSERT_EQ(result.rows.size(), golden.rows.size());
  std::size_t boundary = 0;
  while (boundary < golden.rows.size() && golden.rows[boundary][1] <= 1030.0) ++boundary;
  ASSERT_GT(boundary, 50u);
  std::string where;
  EXPECT_LE(worst_difference(golden, result.rows, 0, boundary, &where), kRelative) << where;
  for (std::size_t i = boundary; i < golden.rows.size(); ++i) {
    const std::vector<double> m = as_vector(result.rows[i]);
    for (int j = 0; j < 14; ++j) {
      const double gv = golden.rows[i][j];
      if (j == 10 || j == 11) {  // CNG, CPS percentages: within 20 percentage points' share of 100
        EXPECT_NEAR(m[j], gv, 20.0) << "row " << i << " column " << golden.header[j];
      } else {
        EXPECT_LE(std::abs(m[j] - gv), 0.2 * std::abs(gv)) << "row " << i << " column " << golden.header[j];
      }
    }
  }
  auto jump = [](const std::vector<double>& gppp, const std::vector<double>& rpm) {
    for (std::size_t i = 1; i < gppp.size(); ++i)
      if (rpm[i] > 1000.0 && gppp[i] > 1.05 * gppp[i - 1]) return i;
    return gppp.size();
  };
  std::vector<double> golden_gppp, golden_rpm, gppp, rpm;
  for (std::size_t i = 0; i < golden.rows.size(); ++i) {
    golden_gppp.push_back(golden.rows[i][6]);
    golden_rpm.push_back(golden.rows[i][1]);
    gppp.push_back(result.rows[i].gppp);
    rpm.push_back(result.rows[i].rpm);
  }
  const std::size_t golden_jump = jump(golden_gppp, golden_rpm);
  ASSERT_LT(golden_jump, golden_gppp.size());
  EXPECT_NEAR(golden_rpm[golden_jump], 1037.0, 3.0);
  EXPECT_EQ(jump(gppp, rpm), golden_jump);
}

// With the C library's sin/cos (--trig library, trig = "library") the port is the listing: all
// five golden files, g4 through its instability included, to every printed digit (each cell
// printed as the golden files are, %.15E, and read back equal).
// The default, the polynomial sin/cos, is held to the golden bound by the tests above.
TEST(GoldenLibraryTrig, ReproducesEveryPrintedDigitOfAllFiveFiles) {
  const auto& goldens = kAllGoldens;
  auto printed = [](double v) {
    char text[64];
    std::snprintf(text, sizeof text, "%.15E", v);
    return std::strtod(text, nullptr);
  };
  for (const GoldenCase& g : goldens) {
    SimulationCase c = make_case(g);
    c.plant.warp.trigonometry = Trigonometry::kLibrary;
    const testing::Table golden = testing::read_csv(testing::data_path(g.file));
    const SimulationResult result = simulate(c);
    ASSERT_EQ(result.rows.size(), golden.rows.size()) << g.file;
    const std::string& x30_line = golden.comments.at(0);
    // X30 is printed from the listing's 16-byte secant variable, the port's from its double.
    const double x30_in = std::stod(x30_line.substr(x30_line.find('=') + 1));
    EXPECT_NEAR(result.equilibrium_gap[0] * 12.0, x30_in, 1e-15 * x30_in) << g.file;
    int differing = 0;
    for (std::size_t i = 0; i < golden.rows.size(); ++i) {
      const std::vector<double> m = as_vector(result.rows[i]);
      for (int j = 0; j < 14; ++j)
        if (printed(m[j]) != golden.rows[i][j] && ++differing <= 3)
          ADD_FAILURE() << g.file << " row " << i << " column " << golden.header[j] << ": golden " << golden.rows[i][j]
                        << ", simulated " << m[j];
    }
    EXPECT_EQ(differing, 0) << g.file;
  }
}

// The polynomial sin/cos (trig.hpp, --trig polynomial): the golden cases through the batch
// equal their single polynomial runs bit for bit, stay within the golden bound, and differ
// from the library runs by rounding only (every cell within 1e-12 relative; cells near zero,
// under 1e-12 of the column's largest value, within 1e-9 of it).
TEST(GoldenPolynomialTrig, BatchedRunsEqualTheirSingleRunsAndTheLibraryRunsToRounding) {
  const GoldenCase goldens[] = {{"g1_short_spinup.csv", 0.001, 1, 0, 10, 0.005, false},
                                {"g2_critical_speed.csv", 0.0005, 10, 0, 1000, 0.005, false},
                                {"g3_current_limits.csv", 0.0005, 10, 0, 1000, 0.01, false},
                                {"g5_overrides_fixed_radial.csv", 0.001, 5, 100, 400, 0.004, true}};
  std::vector<SimulationCase> cases;
  for (const GoldenCase& g : goldens) {
    cases.push_back(make_case(g));
    cases.back().plant.warp.trigonometry = Trigonometry::kPolynomial;
  }
  BatchOptions options;
  options.lanes = 4;
  const std::vector<BatchCaseResult> batched = simulate_batch(cases, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ASSERT_FALSE(batched[i].error) << i;
    const SimulationResult& r = batched[i].result;
    const SimulationResult single = simulate(cases[i]);
    ASSERT_EQ(r.rows.size(), single.rows.size()) << goldens[i].file;
    for (std::size_t k = 0; k < r.rows.size(); ++k)
      ASSERT_EQ(std::memcmp(&r.rows[k], &single.rows[k], sizeof(IntervalRow)), 0) << goldens[i].file << " row " << k;
    const testing::Table golden = testing::read_csv(testing::data_path(goldens[i].file));
    ASSERT_EQ(r.rows.size(), golden.rows.size());
    std::string where;
    EXPECT_LE(worst_difference(golden, r.rows, 0, golden.rows.size(), &where), kRelative) << goldens[i].file << where;
    // Against the library run, as a table of its own (the same near-zero rule, at 1e-12).
    SimulationCase library_case = cases[i];
    library_case.plant.warp.trigonometry = Trigonometry::kLibrary;
    const SimulationResult library = simulate(library_case);
    // GPRMS is the listing's one-pass variance, (sum g^2 - n GPBAR^2)/(n - 1): its subtraction
    // multiplies a rounding-level change of the sums by (GPBAR/GPRMS)^2, up to 4e5 here (1e-16
    // becomes 6e-11). So GPRMS is compared through what the run accumulates, the mean square
    // GPRMS^2 (n - 1)/n + GPBAR^2 (column 3 of both tables).
    auto mean_square = [](const IntervalRow& row) {
      const double n = static_cast<double>(row.samples);
      return n > 0 ? row.gprms * row.gprms * (n - 1) / n + row.gpbar * row.gpbar : 0.0;
    };
    testing::Table library_table = golden;
    std::vector<IntervalRow> polynomial_rows = r.rows;
    for (std::size_t k = 0; k < library.rows.size(); ++k) {
      library_table.rows[k] = as_vector(library.rows[k]);
      library_table.rows[k][3] = mean_square(library.rows[k]);
      polynomial_rows[k].gprms = mean_square(r.rows[k]);
    }
    const double worst = worst_difference(library_table, polynomial_rows, 0, r.rows.size(), &where);
    EXPECT_LE(worst, 1e-12) << goldens[i].file << " " << where;
    std::printf("%s: polynomial against library sin/cos, worst cell %.3g (relative, near-zero cells by scale)\n",
                goldens[i].file, worst);
  }
}

}  // namespace
}  // namespace amcd
