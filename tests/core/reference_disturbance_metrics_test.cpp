// References (analytic derivatives), disturbances (docs/model.md §10 gating) and metrics on signals
// with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/trajectory/reference.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::NearMax;

TEST(Reference, AnalyticDerivativesMatchCentralDifferences) {
  const std::vector<ReferenceSpec> specs = {PaperTrajectory{}, HoverReference{},
                                            HelixReference{Vec3(1, 2, 3), 1.5, 0.7, 0.2, 0.3, 0},
                                            FigureEightReference{}};
  const double d = 1e-5;  // central difference error ~ d^2 |x'''| ~ 1e-10; rounding ~ 1e-16/d
  for (const ReferenceSpec& spec : specs) {
    for (double t : {2.3, 7.9, 15.0}) {  // away from the paper's z step at 1 s
      const ReferenceSample a = SampleReference(spec, t - d), b = SampleReference(spec, t + d);
      const ReferenceSample s = SampleReference(spec, t);
      EXPECT_TRUE(NearMax((b.position - a.position) / (2 * d), s.velocity, 1e-8))
          << ReferenceKindName(spec);
      EXPECT_TRUE(NearMax((b.velocity - a.velocity) / (2 * d), s.acceleration, 1e-8))
          << ReferenceKindName(spec);
    }
  }
}

TEST(Reference, PaperTrajectoryStartsAndSteps) {
  const PaperTrajectory p;
  EXPECT_TRUE(NearMax(SampleReference(p, 0.0).position, Vec3(0, 2, 0), 0.0));
  EXPECT_EQ(SampleReference(p, 0.999).position.z(), 0.0);
  EXPECT_EQ(SampleReference(p, 1.0).position.z(), 1.5);
  EXPECT_TRUE(NearMax(SampleReference(p, 0.0).velocity, Vec3(2, 0, 0), 0.0));
}

TEST(Disturbance, PaperDisturbanceIsGatedNotShifted) {
  const DisturbanceSpec d = PaperDisturbance();
  EXPECT_TRUE(d.Evaluate(29.999).isZero());
  const Vec6 v = d.Evaluate(31.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i], 0.5 * std::sin(0.5 * 31.0), 1e-15);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(v[i], 0.25 * std::cos(kPi * 31.0), 1e-14);
  EXPECT_EQ(d.OnsetTime(), 30.0);
  const Vec6 s = PaperDisturbance(true).Evaluate(31.0);  // shifted option: sin(0.5 (t - 30))
  EXPECT_NEAR(s[0], 0.5 * std::sin(0.5), 1e-15);
}

TEST(Disturbance, StepComponentAndScale) {
  DisturbanceSpec d;
  d.components.push_back({kY, DisturbanceShape::kStep, 0.3, 0, 0, 5.0, 6.0, false});
  d.scale = -2.0;
  EXPECT_EQ(d.Evaluate(4.9)[kY], 0.0);
  EXPECT_EQ(d.Evaluate(5.5)[kY], -0.6);
  EXPECT_EQ(d.Evaluate(6.0)[kY], 0.0);
  d.components[0].end_time = 4.0;
  EXPECT_THROW(d.Validate(), std::invalid_argument);
}

LogRow Row(double t, double e, double u) {
  LogRow r;
  r.t = t;
  r.error.fill(e);
  r.u.fill(u);
  return r;
}

TEST(Metrics, ConstantErrorHasKnownIntegrals) {
  const double h = 0.01, T = 10.0;
  std::vector<LogRow> log;
  for (int k = 0; k <= 1000; ++k) log.push_back(Row(k * h, -0.5, 2.0));
  const Metrics m =
      ComputeMetrics(log, {{"whole", 0.0, T}, {"late", 5.0, T}}, MetricsConfig{}, StepSpec{}, h, T);
  ASSERT_EQ(m.windows.size(), 2u);
  const AxisMetrics& a = m.windows[0].axes[0];
  EXPECT_DOUBLE_EQ(a.rmse, 0.5);
  EXPECT_DOUBLE_EQ(a.max_abs, 0.5);
  EXPECT_NEAR(a.iae, 0.5 * (T + h), 1e-12);  // rectangle rule over 1001 samples
  EXPECT_EQ(m.windows[1].samples, 501u);
  EXPECT_NEAR(m.windows[0].inputs[0].effort, 4.0 * (T + h), 1e-10);
  EXPECT_EQ(m.windows[0].inputs[0].total_variation_rate, 0.0);
}

TEST(Metrics, HighFrequencyShareSeparatesSlowAndFastSinusoids) {
  const double h = 0.005;
  std::vector<double> slow, fast, mixed;
  for (int k = 0; k < 6001; ++k) {
    const double t = k * h;
    slow.push_back(std::sin(2 * kPi * 2.0 * t));
    fast.push_back(std::sin(2 * kPi * 40.0 * t));
    mixed.push_back(std::sin(2 * kPi * 2.0 * t) + std::sin(2 * kPi * 40.0 * t));
  }
  EXPECT_LT(HighFrequencyPowerShare(slow.data(), slow.size(), 1, h, 10.0), 0.01);
  EXPECT_GT(HighFrequencyPowerShare(fast.data(), fast.size(), 1, h, 10.0), 0.99);
  // Equal powers: half above the cutoff (leakage of a non-periodic window: a few percent).
  EXPECT_NEAR(HighFrequencyPowerShare(mixed.data(), mixed.size(), 1, h, 10.0), 0.5, 0.03);
}

TEST(Metrics, TotalVariationOfASquareWave) {
  const double h = 0.01, T = 2.0;
  std::vector<LogRow> log;
  for (int k = 0; k <= 200; ++k) log.push_back(Row(k * h, 0.0, (k % 2) ? 1.0 : -1.0));
  const Metrics m = ComputeMetrics(log, {{"whole", 0.0, T}}, MetricsConfig{}, StepSpec{}, h, T);
  EXPECT_NEAR(m.windows[0].inputs[2].total_variation_rate, 200 * 2.0 / T, 1e-9);
}

TEST(Metrics, StepSettlingAndOvershoot) {
  // z = H (1 - e^{-t'}) + overshoot bump: enters the 2 % band for good at t' = ln 50 = 3.912 s.
  const double h = 0.001, H = 1.5;
  std::vector<LogRow> log;
  for (int k = 0; k <= 10000; ++k) {
    LogRow r = Row(k * h, 0.0, 0.0);
    const double tp = k * h - 1.0;
    r.position[2] = tp < 0 ? 0.0 : H * (1 - std::exp(-tp));
    log.push_back(r);
  }
  StepSpec step{true, 1.0, H, 10.0};
  const Metrics m = ComputeMetrics(log, {{"whole", 0.0, 10.0}}, MetricsConfig{}, step, h, 10.0);
  ASSERT_TRUE(m.z_step.applicable);
  ASSERT_TRUE(m.z_step.settled);
  EXPECT_NEAR(m.z_step.settling_time, std::log(50.0), 2 * h);
  EXPECT_EQ(m.z_step.overshoot_percent, 0.0);
}

}  // namespace
}  // namespace quadsmc
