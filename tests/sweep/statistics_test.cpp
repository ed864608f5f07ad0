// Quantiles, bootstrap intervals, completion rates and paired win rates (docs/sweeps.md).
#include "quadsmc/sweep/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quadsmc::sweep {
namespace {

TEST(Quantile, IsTheType7Definition) {
  // Hand-computed: h = (n - 1) q; x[floor h] + frac(h) (x[floor h + 1] - x[floor h]).
  const std::vector<double> x = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(Quantile(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(x, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile({7.0}, 0.3), 7.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

/// One controller pair over hand-made results: metric "m" only.
struct Fixture {
  TableLayout layout;
  SweepSpec spec;
  std::vector<SampleResult> results;

  Fixture() {
    layout.controllers = {"a", "b"};
    layout.metrics.names = {"whole.x.rmse"};
    spec.seed = 5;
    spec.bootstrap = 0;
    spec.compare = {"whole.x.rmse"};
  }
  void Add(bool a_ok, double a, bool b_ok, double b) {
    SampleResult r;
    r.index = results.size();
    for (auto [ok, v] : {std::pair{a_ok, a}, std::pair{b_ok, b}}) {
      RunOutcome o;
      o.status = ok ? RunStatus::kCompleted : RunStatus::kDiverged;
      o.reason = ok ? DivergenceReason::kNone : DivergenceReason::kAttitudeLimit;
      o.metrics = {ok ? v : std::nan("")};
      r.runs.push_back(o);
    }
    results.push_back(r);
  }
  SweepSummary Run() const { return Summarize(layout, spec, results, "t", "h"); }
};

TEST(Summarize, QuantilesUseTheCompletedRunsOnly) {
  Fixture f;
  for (int i = 1; i <= 10; ++i) f.Add(true, i, i <= 8, 100.0 + i);
  const SweepSummary s = f.Run();
  const MetricSummary& a = s.controllers[0].metrics[0];
  EXPECT_EQ(a.n, 10u);
  EXPECT_DOUBLE_EQ(a.median.value, 5.5);
  EXPECT_DOUBLE_EQ(a.p5.value, 1.45);   // h = 0.45
  EXPECT_DOUBLE_EQ(a.p95.value, 9.55);  // h = 8.55
  const MetricSummary& b = s.controllers[1].metrics[0];
  EXPECT_EQ(b.n, 8u);
  EXPECT_DOUBLE_EQ(b.median.value, 104.5);
  EXPECT_TRUE(std::isnan(a.median.ci_low)) << "no bootstrap asked for";
}

TEST(Summarize, QuantilesOfTwoAndThreeValuesAreType7) {
  // Levels that share floor(h) (n <= 3) once read the wrong order statistic: the median of
  // {1, 2} came out as 2. Expected values by hand from x[floor h] + frac(h) (x[floor h + 1] -
  // x[floor h]), h = (n - 1) q.
  Fixture two;
  two.Add(true, 2.0, true, 30.0);
  two.Add(true, 1.0, true, 10.0);
  const SweepSummary s2 = two.Run();  // kept: a reference into the temporary would dangle
  const MetricSummary& a2 = s2.controllers[0].metrics[0];
  EXPECT_DOUBLE_EQ(a2.p5.value, 1.05);
  EXPECT_DOUBLE_EQ(a2.median.value, 1.5);
  EXPECT_DOUBLE_EQ(a2.p95.value, 1.95);
  Fixture three;
  for (double v : {30.0, 10.0, 20.0}) three.Add(true, v, false, 0.0);
  const SweepSummary s3 = three.Run();
  const MetricSummary& a3 = s3.controllers[0].metrics[0];
  EXPECT_DOUBLE_EQ(a3.p5.value, 11.0);  // h = 0.1
  EXPECT_DOUBLE_EQ(a3.median.value, 20.0);
  EXPECT_DOUBLE_EQ(a3.p95.value, 29.0);  // h = 1.9
}

TEST(Summarize, CompletionRateHasTheWilsonInterval) {
  Fixture f;
  for (int i = 0; i < 10; ++i) f.Add(true, 1.0, i < 8, 1.0);
  const SweepSummary s = f.Run();
  const ControllerSummary& b = s.controllers[1];
  EXPECT_EQ(b.completed, 8u);
  EXPECT_DOUBLE_EQ(b.completion_rate, 0.8);
  // Wilson score interval for 8/10 at 95 %: [0.4902, 0.9433] (standard tables).
  EXPECT_NEAR(b.rate_ci_low, 0.4902, 5e-5);
  EXPECT_NEAR(b.rate_ci_high, 0.9433, 5e-5);
  EXPECT_EQ(b.divergences[1].first, "attitude_limit");
  EXPECT_EQ(b.divergences[1].second, 2u);
}

TEST(Summarize, PairedWinsCountDivergenceAsALossAndEqualityAsATie) {
  Fixture f;
  f.Add(true, 1.0, true, 2.0);           // a wins
  f.Add(true, 3.0, true, 2.0);           // b wins
  f.Add(true, 2.0, true, 2.0);           // tie
  f.Add(true, 9.0, false, 0.0);          // a wins: b diverged
  f.Add(false, 0.0, false, 0.0);         // tie: both diverged
  f.Add(false, 0.0, true, 50.0);         // b wins
  f.Add(true, std::nan(""), true, 4.0);  // b wins: a's value is missing (not settled)
  const SweepSummary s = f.Run();
  ASSERT_EQ(s.paired.size(), 1u);
  const PairedComparison& p = s.paired[0];
  EXPECT_EQ(p.a_wins, 2u);
  EXPECT_EQ(p.b_wins, 3u);
  EXPECT_EQ(p.ties, 2u);
  EXPECT_DOUBLE_EQ(p.a_win_rate, 2.0 / 7.0);
  EXPECT_EQ(s.controllers[0].metrics[0].missing, 1u);
}

TEST(Summarize, BootstrapIntervalsBracketTheEstimateAndAreReproducible) {
  Fixture f;
  f.spec.bootstrap = 500;
  for (int i = 0; i < 200; ++i) f.Add(true, std::sin(0.37 * i) + 0.01 * i, true, 1.0);
  const SweepSummary s1 = f.Run(), s2 = f.Run();
  const MetricSummary& a = s1.controllers[0].metrics[0];
  for (const Estimate* e : {&a.median, &a.p5, &a.p95}) {
    EXPECT_LE(e->ci_low, e->value);
    EXPECT_GE(e->ci_high, e->value);
    EXPECT_LT(e->ci_low, e->ci_high);
  }
  EXPECT_EQ(SummaryJson(s1, f.spec), SummaryJson(s2, f.spec));
  // A constant metric has a degenerate interval.
  const MetricSummary& b = s1.controllers[1].metrics[0];
  EXPECT_EQ(b.median.ci_low, 1.0);
  EXPECT_EQ(b.median.ci_high, 1.0);
  // Another seed resamples differently.
  Fixture g = f;
  g.spec.seed = 6;
  EXPECT_NE(SummaryJson(g.Run(), g.spec), SummaryJson(s1, f.spec));
}

TEST(Summarize, BootstrapIntervalOfTheMedianCoversTheTrueMedianUsually) {
  // Coverage check: 40 independent data sets of 101 values from a known distribution (a fixed,
  // deterministic sequence: x_i = Phi^-1 of an equidistributed point, shuffled by i); the 95 %
  // interval must contain the true median 0 in at least 30 of 40 (binomial(40, 0.95) is below
  // 30 with probability < 1e-5).
  int covered = 0;
  for (int set = 0; set < 40; ++set) {
    Fixture f;
    f.spec.bootstrap = 400;
    f.spec.seed = static_cast<std::uint64_t>(set);
    for (int i = 0; i < 101; ++i) {
      const double u = std::fmod(0.5 + (i * 0.6180339887498949) + set * 0.1234567, 1.0);
      f.Add(true, std::tan(3.14159265358979 * (u - 0.5)), true, 0.0);  // Cauchy: median 0
    }
    const SweepSummary s = f.Run();
    const MetricSummary& m = s.controllers[0].metrics[0];
    covered += m.median.ci_low <= 0.0 && 0.0 <= m.median.ci_high;
  }
  EXPECT_GE(covered, 30);
}

TEST(SummaryJson, WritesNullForStatisticsThatDoNotExist) {
  Fixture f;
  f.Add(false, 0.0, true, 1.0);
  const std::string j = SummaryJson(f.Run(), f.spec);
  EXPECT_NE(j.find("\"n\": 0, \"missing\": 0, \"median\": null"), std::string::npos) << j;
  EXPECT_EQ(j.find("nan"), std::string::npos) << j;
}

}  // namespace
}  // namespace quadsmc::sweep
