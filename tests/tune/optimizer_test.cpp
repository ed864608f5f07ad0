// The optimisers on a problem whose optimum is known: each reaches it within tolerance, never
// asks for more new points than its budget, starts at the start, and repeats itself for a seed.
#include "quadsmc/tune/optimizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace quadsmc::tune {
namespace {

/// A shifted, anisotropic quadratic bowl in [0, 1]^3 with its minimum 0 at kOptimum.
constexpr std::array<double, 3> kOptimum = {0.3, 0.7, 0.55};
double Bowl(const std::vector<double>& x) {
  const std::array<double, 3> w = {1.0, 4.0, 0.5};
  double f = 0.0;
  for (std::size_t i = 0; i < 3; ++i) f += w[i] * (x[i] - kOptimum[i]) * (x[i] - kOptimum[i]);
  return f;
}

struct Recorder {
  std::vector<std::vector<double>> points;
  std::map<std::vector<double>, double> distinct;
  BatchCost Cost() {
    return [this](const std::vector<std::vector<double>>& batch) {
      std::vector<double> out;
      for (const auto& x : batch) {
        for (double v : x) {
          EXPECT_GE(v, 0.0);
          EXPECT_LE(v, 1.0);
        }
        points.push_back(x);
        distinct[x] = Bowl(x);
        out.push_back(Bowl(x));
      }
      return out;
    };
  }
  std::vector<double> Best() const {
    return std::min_element(distinct.begin(), distinct.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
  }
};

OptimizerSetup SetupOf(Algorithm a, std::uint64_t budget) {
  OptimizerSetup s;
  s.algorithm = a;
  s.start = {0.9, 0.1, 0.2};
  s.budget = budget;
  s.seed = 7;
  s.population = PopulationOf(a, 0, 3);
  return s;
}

class EveryAlgorithm : public ::testing::TestWithParam<Algorithm> {};

TEST_P(EveryAlgorithm, ReachesTheKnownOptimumWithinItsBudget) {
  const std::uint64_t budget = 600;
  Recorder rec;
  const OptimizerOutcome out = Minimize(SetupOf(GetParam(), budget), rec.Cost());
  ASSERT_FALSE(rec.points.empty());
  EXPECT_EQ(rec.points.front(), (std::vector<double>{0.9, 0.1, 0.2})) << "the start comes first";
  EXPECT_LE(rec.distinct.size(), budget);
  EXPECT_GE(out.requested, 1u);
  const std::vector<double> best = rec.Best();
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(best[i], kOptimum[i], 0.02) << EnumName(GetParam()) << " gain " << i;
  EXPECT_LT(Bowl(best), 1e-3) << EnumName(GetParam());
}

TEST_P(EveryAlgorithm, TheSameSeedAsksForTheSamePoints) {
  Recorder a, b;
  Minimize(SetupOf(GetParam(), 120), a.Cost());
  Minimize(SetupOf(GetParam(), 120), b.Cost());
  EXPECT_EQ(a.points, b.points);
}

INSTANTIATE_TEST_SUITE_P(Tune, EveryAlgorithm,
                         ::testing::Values(Algorithm::kCmaes, Algorithm::kPso, Algorithm::kCobyla,
                                           Algorithm::kBobyqa, Algorithm::kNelderMead),
                         [](const auto& p) { return std::string(EnumName(p.param)); });

TEST(Optimizer, PopulationMethodsSpendWholeGenerationsOfTheBudget) {
  Recorder rec;
  OptimizerSetup s = SetupOf(Algorithm::kCmaes, 100);  // population 7 for three gains
  ASSERT_EQ(s.population, 7u);
  const OptimizerOutcome out = Minimize(s, rec.Cost());
  EXPECT_EQ(out.requested, 98u);  // 14 generations of 7, the initial one included
  EXPECT_EQ(rec.points.size(), 98u);
}

TEST(Optimizer, RefusesWhatTheAlgorithmCannotRun) {
  Recorder rec;
  OptimizerSetup one = SetupOf(Algorithm::kBobyqa, 50);
  one.start = {0.5};
  EXPECT_THROW(Minimize(one, rec.Cost()), std::invalid_argument);
  EXPECT_THROW(Minimize(SetupOf(Algorithm::kCmaes, 13), rec.Cost()), std::invalid_argument);
  EXPECT_TRUE(rec.points.empty()) << "nothing evaluated before the refusal";
}

TEST(Optimizer, AnExceptionOfTheCostStopsEveryAlgorithmAndReachesTheCaller) {
  for (Algorithm a : {Algorithm::kCmaes, Algorithm::kPso, Algorithm::kCobyla}) {
    int calls = 0;
    const BatchCost throwing = [&](const std::vector<std::vector<double>>& batch) {
      if (++calls == 3) throw std::runtime_error("stop here");
      return std::vector<double>(batch.size(), 1.0);
    };
    EXPECT_THROW(Minimize(SetupOf(a, 200), throwing), std::runtime_error) << EnumName(a);
    EXPECT_EQ(calls, 3) << EnumName(a);
  }
}

}  // namespace
}  // namespace quadsmc::tune
