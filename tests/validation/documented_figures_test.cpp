// Figures docs/validation.md states about the simulator itself (its "Known limits"), each
// measured here on the full nonlinear model: AB2's shortfall through the critical speed against
// a converged RK4, and how a rounding-level change of the warp travels through golden g4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd {
namespace {

double peak_gppp(const SimulationResult& r) {
  double peak = 0.0;
  for (const IntervalRow& row : r.rows) peak = std::max(peak, row.gppp);
  return peak;
}

// docs/validation.md, Known limits, "AB2 at the listing's dt underestimates the resonance":
// through the critical speed AB2's peak GPPP is up to 8% below RK4's, and RK4 is converged.
// Golden case g2 (the default case: dt 0.0005 s, 0 -> 1000 rpm printed every 10 s, axial warp
// 0.005 in) with each integrator: peak GPPP 0.02145 in (AB2) against 0.02328 in (RK4), -7.8%;
// the worst interval-by-interval shortfall 7.9% at 544 rpm. Convergence is checked on the band
// around the peak only (500 -> 620 rpm, the same spin-up schedule, ended by rpm_final), where
// RK4 with 4 substeps gives the same peak as with 1 (the full g2 with 4 substeps takes 2 s).
TEST(DocumentedFigures, Ab2AtTheListingsDtIsUpToEightPercentBelowAConvergedRk4ThroughTheCriticalSpeed) {
  SimulationCase c;  // g2
  const SimulationResult ab2 = simulate(c);
  c.run.integrator = Integrator::kRungeKutta4;
  const SimulationResult rk4 = simulate(c);
  ASSERT_EQ(ab2.status, RunStatus::kCompleted);
  ASSERT_EQ(rk4.status, RunStatus::kCompleted);
  EXPECT_NEAR(peak_gppp(ab2), 0.02145, 0.00005);
  EXPECT_NEAR(peak_gppp(rk4), 0.02328, 0.00005);
  double worst = 0.0, worst_rpm = 0.0;
  for (std::size_t i = 1; i < std::min(ab2.rows.size(), rk4.rows.size()); ++i) {
    const double shortfall = (rk4.rows[i].gppp - ab2.rows[i].gppp) / rk4.rows[i].gppp;
    if (shortfall > worst) worst = shortfall, worst_rpm = rk4.rows[i].rpm;
  }
  EXPECT_GE(worst, 0.06);
  EXPECT_LE(worst, 0.09);
  EXPECT_NEAR(worst_rpm, 544.0, 15.0);  // the rows are about 10 rpm apart
  // Converged: 4 RK4 substeps per sample move the peak by less than 0.5%.
  SimulationCase band = c;
  band.run.rpm_initial = 500.0, band.run.rpm_final = 620.0;
  const double one = peak_gppp(simulate(band));
  band.run.substeps = 4;
  const double four = peak_gppp(simulate(band));
  EXPECT_NEAR(one, four, 0.005 * four);
  EXPECT_NEAR(four, peak_gppp(rk4), 0.005 * four);  // the band holds g2's peak
}

// Golden g4 (dt 0.002 s, 900 -> 1100 rpm printed every 2 s, axial warp 0.005 in), and the same
// with the warp's amplitude changed by 2e-14 relative (0.005 * (1 + 2e-14) in, as a case file
// would give it): GPPP's relative change per row.
std::vector<std::pair<double, double>> g4_change(Trigonometry trigonometry) {
  SimulationCase c;
  c.run.time_step = 0.002, c.run.print_interval = 2.0, c.run.rpm_initial = 900.0, c.run.rpm_final = 1100.0;
  c.plant.warp.trigonometry = trigonometry;
  const SimulationResult golden = simulate(c);
  c.plant.warp.axial_amplitude = 0.005 * (1.0 + 2e-14) / kInchesPerFoot;
  const SimulationResult changed = simulate(c);
  EXPECT_EQ(golden.status, RunStatus::kCompleted);
  EXPECT_EQ(changed.status, RunStatus::kCompleted);
  std::vector<std::pair<double, double>> change;  // (rpm, |relative change of GPPP|)
  for (std::size_t i = 1; i < std::min(golden.rows.size(), changed.rows.size()); ++i)
    change.emplace_back(golden.rows[i].rpm, std::abs(changed.rows[i].gppp - golden.rows[i].gppp) / golden.rows[i].gppp);
  return change;
}

// The change at the row nearest `rpm`.
double change_near(const std::vector<std::pair<double, double>>& change, double rpm) {
  return std::min_element(change.begin(), change.end(), [&](const auto& a, const auto& b) {
           return std::abs(a.first - rpm) < std::abs(b.first - rpm);
         })->second;
}

// docs/validation.md, Known limits (speed): the golden tolerance would accept rounding-level
// changes, since a 2e-14 relative change of the warp stays at rounding level in g4's GPPP up to
// 1030 rpm (measured at most 2.4e-14, both trigonometries) and grows only past the instability:
// with the library's sin/cos (the listing's numbers) 8.7e-13 at 1032.6 rpm and 0.10 at
// 1038.6 rpm; with the default polynomial it grows from 1034.6 rpm (5e-14 at 1032.6 rpm,
// 0.036 at 1038.6 rpm). g4 is cheap (four runs, 0.1 s).
TEST(DocumentedFigures, RoundingLevelWarpChangeStaysAtRoundingInG4UpTo1030RpmAndGrowsOnlyPastTheInstability) {
  const auto library = g4_change(Trigonometry::kLibrary), polynomial = g4_change(Trigonometry::kPolynomial);
  for (const auto* change : {&library, &polynomial}) {
    const char* trig = change == &library ? "library" : "polynomial";
    ASSERT_GT(change->size(), 90u) << trig;
    for (const auto& [rpm, relative] : *change)
      if (rpm <= 1030.0) {
        EXPECT_LE(relative, 4e-14) << rpm << " rpm, trig " << trig;
      }
    EXPECT_GT(change_near(*change, 1038.6), 1e-2) << trig;
  }
  EXPECT_GT(change_near(library, 1032.6), 3e-13);
  EXPECT_LT(change_near(library, 1032.6), 3e-12);
  EXPECT_GT(change_near(library, 1038.6), 0.05);
  EXPECT_LT(change_near(library, 1038.6), 0.2);
  EXPECT_LT(change_near(polynomial, 1032.6), 1e-13);
  EXPECT_GT(change_near(polynomial, 1034.6), 1e-11);
}

}  // namespace
}  // namespace amcd
