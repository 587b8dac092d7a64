// The parallel NLopt box minimizer on problems with closed-form answers; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>

#include "amcd/optimize/minimizer.hpp"
#include "test_support.hpp"

namespace amcd::optimize {
namespace {

// f(u) = sum (u_i - c_i)^2 + 1, minimum 1 at c (inside the unit box).
double bowl(const std::vector<double>& u) {
  const double c[3] = {0.3, 0.72, 0.55};
  double s = 1.0;
  for (std::size_t i = 0; i < u.size(); ++i) s += (u[i] - c[i]) * (u[i] - c[i]);
  return s;
}

class ClosedForm : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(ClosedForm, FindsTheKnownMinimum) {
  const auto [algorithm, threads] = GetParam();
  MinimizerOptions o;
  parse_algorithm(algorithm, o);
  o.max_evaluations = 600;
  o.threads = threads;
  const MinimizerResult r = minimize_box(3, [](const std::vector<double>& u, int, const char*) { return bowl(u); },
                                         {0.9, 0.1, 0.9}, o);
  EXPECT_LE(r.evaluations, o.max_evaluations);
  EXPECT_NEAR(r.best_value, 1.0, 1e-6) << algorithm;
  EXPECT_NEAR(r.best_unit[0], 0.3, 1e-3);
  EXPECT_NEAR(r.best_unit[1], 0.72, 1e-3);
  EXPECT_NEAR(r.best_unit[2], 0.55, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ClosedForm,
                         ::testing::Combine(::testing::Values("direct-l+bobyqa", "crs2+sbplx", "isres+cobyla", "bobyqa",
                                                              "direct+neldermead", "halton+pattern", "pattern",
                                                              "halton+bobyqa", "direct-l+pattern"),
                                            ::testing::Values(1, 2)),
                         [](const auto& info) {  // direct_l_bobyqa_1_thread, ..., direct_neldermead_2_threads
                           const int threads = std::get<1>(info.param);
                           return amcd::testing::test_name(std::get<0>(info.param)) + "_" + std::to_string(threads) +
                                  (threads == 1 ? "_thread" : "_threads");
                         });

TEST(Minimizer, MinimumOnTheBoundaryIsFound) {
  // f = (u0 + 1)^2 + (u1 - 0.4)^2: constrained minimum at u0 = 0 on the box's face.
  MinimizerOptions o;
  o.max_evaluations = 300;
  o.threads = 2;
  const auto r = minimize_box(
      2, [](const std::vector<double>& u, int, const char*) { return (u[0] + 1) * (u[0] + 1) + (u[1] - 0.4) * (u[1] - 0.4); },
      {0.5, 0.5}, o);
  EXPECT_NEAR(r.best_unit[0], 0.0, 1e-6);
  EXPECT_NEAR(r.best_unit[1], 0.4, 1e-3);
}

TEST(Minimizer, SameSeedAndThreadCountGiveTheSameSearch) {
  auto run = [](unsigned seed) {
    MinimizerOptions o;
    parse_algorithm("crs2+sbplx", o);  // stochastic global stage
    o.max_evaluations = 120;
    o.threads = 2;
    o.seed = seed;
    std::mutex m;
    std::vector<std::vector<double>> per_thread(2);
    auto f = [&](const std::vector<double>& u, int t, const char*) {
      std::lock_guard<std::mutex> g(m);
      per_thread[t].insert(per_thread[t].end(), u.begin(), u.end());
      return bowl(u) + 0.1 * std::sin(20 * u[0]);
    };
    const MinimizerResult r = minimize_box(3, f, {0.5, 0.5, 0.5}, o);
    return std::make_pair(r, per_thread);
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a.first.best_unit, b.first.best_unit);
  EXPECT_EQ(a.first.best_value, b.first.best_value);
  EXPECT_EQ(a.second, b.second);  // every thread's sequence of points, bit for bit
  EXPECT_NE(a.second, c.second);  // and the seed matters
}

// The batched stages hand the objective many points at once: halton its slab's share in
// calls of up to 64 points, pattern a round (the stencil, and the parabolas' minimum when a lane is free); the
// budget holds, and the search is a function of the seed and thread count alone.
TEST(Minimizer, BatchedStagesEvaluateBatchesWithinTheBudget) {
  auto run = [](unsigned seed, int lanes) {
    MinimizerOptions o;  // halton+pattern, the default
    o.max_evaluations = 100;
    o.threads = 2;
    o.seed = seed;
    o.lanes = lanes;
    std::mutex m;
    std::vector<std::vector<double>> per_thread(2);
    std::vector<std::vector<std::pair<std::string, std::size_t>>> calls(2);
    BatchObjective f = [&](const std::vector<std::vector<double>>& points, int t, const char* stage) {
      std::vector<double> values;
      std::lock_guard<std::mutex> g(m);
      calls[t].emplace_back(stage, points.size());
      for (const auto& u : points) {
        per_thread[t].insert(per_thread[t].end(), u.begin(), u.end());
        values.push_back(bowl(u) + 0.1 * std::sin(20 * u[0]));
      }
      return values;
    };
    const MinimizerResult r = minimize_box(3, f, {0.5, 0.5, 0.5}, o);
    return std::make_tuple(r, per_thread, calls);
  };
  const auto [r, points, calls] = run(7, 4);
  EXPECT_LE(r.evaluations, 100);
  for (int t = 0; t < 2; ++t) {
    ASSERT_GE(calls[t].size(), 2u);
    EXPECT_EQ(calls[t][0].first, "global");
    EXPECT_EQ(calls[t][0].second, 30u);  // floor(100 * 0.6 / 2): the slab's share, one batch
    std::size_t local = 0;
    for (std::size_t i = 1; i < calls[t].size(); ++i) {
      EXPECT_EQ(calls[t][i].first, "local");
      EXPECT_LE(calls[t][i].second, 6u);  // 2n stencil points, no free lane for a seventh
      EXPECT_GE(calls[t][i].second, 1u);
      local += calls[t][i].second;
    }
    EXPECT_LE(local, 20u);
    EXPECT_GE(local, 10u);
    for (std::size_t k = 0; k < points[t].size(); k += 3) {  // the global points lie in the thread's slab
      if (k / 3 >= 30) break;
      EXPECT_GE(points[t][k], 0.5 * t);
      EXPECT_LE(points[t][k], 0.5 * (t + 1));
    }
  }
  EXPECT_LT(r.best_value, 1.0);  // the sine's dip below the bowl's floor was found
  // A larger share comes in batches of 64: halton alone, 250 points per thread as 64 + 64 + 64 + 58.
  {
    MinimizerOptions o;
    o.max_evaluations = 500;
    o.threads = 2;
    parse_algorithm("halton", o);
    std::mutex m;
    std::vector<std::size_t> sizes;
    BatchObjective f = [&](const std::vector<std::vector<double>>& points, int t, const char*) {
      std::lock_guard<std::mutex> g(m);
      if (t == 0) sizes.push_back(points.size());
      return std::vector<double>(points.size(), 1.0);
    };
    const MinimizerResult big = minimize_box(2, f, {0.5, 0.5}, o);
    EXPECT_EQ(sizes, (std::vector<std::size_t>{64, 64, 64, 58}));
    EXPECT_EQ(big.evaluations, 500);
  }
  const auto again = run(7, 4), other_seed = run(8, 4), wider = run(7, 8);
  EXPECT_EQ(std::get<1>(again), points);  // every thread's points, bit for bit
  EXPECT_EQ(std::get<0>(again).best_unit, r.best_unit);
  EXPECT_NE(std::get<1>(other_seed), points);
  // 8 lanes leave room for the parabolas' minimum beside the 6 stencil points.
  bool seven = false;
  for (const auto& c : std::get<2>(wider)[0]) seven = seven || c.second == 7;
  EXPECT_TRUE(seven);
}

TEST(Minimizer, NonFiniteValuesAreTreatedAsWorst) {
  MinimizerOptions o;
  o.max_evaluations = 200;
  o.threads = 1;
  const auto r = minimize_box(
      2, [](const std::vector<double>& u, int, const char*) { return u[0] > 0.8 ? NAN : bowl(u); }, {0.9, 0.9}, o);
  EXPECT_TRUE(std::isfinite(r.best_value));
  EXPECT_NEAR(r.best_value, 1.0, 1e-5);
}

TEST(Minimizer, UnknownAlgorithmsAreRefused) {
  MinimizerOptions o;
  EXPECT_THROW(parse_algorithm("simplexx", o), std::invalid_argument);
  EXPECT_THROW(parse_algorithm("bobyqa+direct-l", o), std::invalid_argument);
  EXPECT_THROW(parse_algorithm("none+none", o), std::invalid_argument);
  parse_algorithm("crs2", o);
  EXPECT_EQ(o.global, "crs2");
  EXPECT_EQ(o.local, "none");
}

}  // namespace
}  // namespace amcd::optimize
