// The closed loop (docs/model.md §11, §12, §14): the paper scenario's ordering, negative tests,
// determinism, online metrics and the divergence status.
#include "quadsmc/simulation/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {
namespace {

const WindowMetrics& Window(const RunResult& r, const std::string& name) {
  for (const WindowMetrics& w : r.metrics.windows)
    if (w.window.name == name) return w;
  throw std::runtime_error("no window " + name);
}

struct PaperRuns {
  RunResult csmc, sosmc, asosmc;
};

const PaperRuns& Paper() {
  static const PaperRuns runs = [] {
    const SimulationConfig cfg;  // every default is the paper scenario (docs/model.md §13 defaults)
    return PaperRuns{Simulate(cfg, CsmcTable2()), Simulate(cfg, SosmcTable2()),
                     Simulate(cfg, AsosmcTable2())};
  }();
  return runs;
}

TEST(PaperScenario, AsosmcCompletesTheSixtySecondFlight) {
  const RunResult& a = Paper().asosmc;
  EXPECT_TRUE(a.completed()) << a.Describe();
  EXPECT_EQ(a.log.size(), 12001u);
  EXPECT_DOUBLE_EQ(a.log.back().t, 60.0);
}

TEST(PaperScenario, AsosmcTracksAttitudeBestAfterTheDisturbance) {
  // docs/model.md §12: ASOSMC's attitude errors are far smaller than SOSMC's and CSMC's. A diverged
  // run's window covers only its flown part, which can only flatter it.
  const auto& a = Window(Paper().asosmc, "after_disturbance");
  for (const RunResult* other : {&Paper().sosmc, &Paper().csmc}) {
    const auto& o = Window(*other, "after_disturbance");
    for (int axis : {kRoll, kPitch, kYaw})
      EXPECT_LT(a.axes[axis].rmse, o.axes[axis].rmse)
          << kAxisNames[axis] << " vs " << other->controller;
  }
}

TEST(PaperScenario, AsosmcTracksHorizontalPositionBestAfterTheDisturbance) {
  const auto& a = Window(Paper().asosmc, "after_disturbance");
  for (const RunResult* other : {&Paper().sosmc, &Paper().csmc}) {
    const auto& o = Window(*other, "after_disturbance");
    for (int axis : {kX, kY})
      EXPECT_LT(a.axes[axis].rmse, o.axes[axis].rmse)
          << kAxisNames[axis] << " vs " << other->controller;
  }
}

TEST(PaperScenario, AsosmcZErrorUnderTheDisturbanceIsSmallButNotZero) {
  // docs/model.md §7 consequence: mu2 -> 0 removes the integral action on the surface, so ASOSMC
  // leaves a z error of a few millimetres under d_z where SOSMC's integral term cancels it.
  const double z = Window(Paper().asosmc, "after_disturbance").axes[kZ].rmse;
  const double sosmc = Window(Paper().sosmc, "after_disturbance").axes[kZ].rmse;
  // Above: an order of magnitude more than SOSMC's, whose integral gain does not vanish.
  EXPECT_GT(z, 10.0 * sosmc);
  // Below: what the law would leave with no integral term at all, quasi-statically. d_z = 0.5
  // sin(0.5 t) (docs/model.md §10) is slow against the loop (beta mu1 = 12 /s), so s follows
  // alpha |s|^{1/2} + beta |s| = |d| (mu1 = 1 near s = 0), and e follows s / (c + j w), so
  // RMS e = RMS s / (c^2 + w^2)^{1/2}. The integral term (b = gamma mu2 >= 0) works against d,
  // so it can only lower this; it is 7.4 mm, twice what the law leaves.
  const ControllerConfig k = AsosmcTable2();
  const double alpha = k.alpha[kZ], beta = k.beta[kZ], c = k.surface_slope[kZ];
  const double amplitude = 0.5, w = 0.5;
  double sum = 0.0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double d = amplitude * std::abs(std::sin(2.0 * kPi * i / n));
    const double root = (-alpha + std::sqrt(alpha * alpha + 4.0 * beta * d)) / (2.0 * beta);
    sum += std::pow(root * root, 2);
  }
  const double without_integral = std::sqrt(sum / n) / std::hypot(c, w);
  EXPECT_LT(z, without_integral);
}

TEST(PaperScenario, CsmcRollPitchInputsVaryMoreThanAsosmcBeforeTheOnset) {
  // Total variation per second of u2, u3 over [0, 30 s), a window CSMC's start-up burst
  // dominates. This is not the paper's chattering claim: the report judges that one on Fig. 6's
  // window after the onset and rules it not reproduced (tests/plot/test_real_run.py pins it).
  const auto tv = [](const RunResult& r, int i) {
    return Window(r, "before_disturbance").inputs[i].total_variation_rate;
  };
  for (int i : {1, 2}) {
    EXPECT_GT(tv(Paper().csmc, i), tv(Paper().asosmc, i)) << "u" << i + 1;
  }
}

SimulationConfig ShortPaper(double duration) {
  SimulationConfig cfg;
  cfg.duration = duration;
  return cfg;
}

TEST(NegativeTests, LiteralPlusGravityDiverges) {
  SimulationConfig cfg;
  cfg.model.gravity = GravitySign::kPaperLiteral;  // docs/model.md §12
  for (const ControllerConfig& c : {SosmcTable2(), AsosmcTable2()}) {
    const RunResult r = Simulate(cfg, c);
    EXPECT_EQ(r.status, RunStatus::kDiverged) << c.name;
    EXPECT_NE(r.reason, DivergenceReason::kNone);
    EXPECT_LT(r.end_time, 60.0);
    EXPECT_NE(r.Describe().find("diverged at t = "), std::string::npos) << r.Describe();
    // The data up to the divergence is kept.
    ASSERT_FALSE(r.log.empty());
    EXPECT_NEAR(r.log.back().t, r.end_time - cfg.step, 1e-9);
  }
}

TEST(NegativeTests, YawDragMismatchDivergesWithinASecond) {
  // docs/model.md §2/§12: r6 l/I_z in the plant and r6/I_z in the controller make yaw
  // self-exciting.
  SimulationConfig cfg = ShortPaper(5.0);
  cfg.model.yaw_drag = YawDragForm::kWithArm;
  const RunResult r = Simulate(cfg, AsosmcTable2());
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_LT(r.end_time, 1.0);
  // And when both use the same form, the run completes.
  ControllerConfig matched = AsosmcTable2();
  matched.yaw_drag = YawDragForm::kWithArm;
  EXPECT_TRUE(Simulate(cfg, matched).completed());
}

TEST(Determinism, TwoRunsGiveBitIdenticalLogs) {
  const SimulationConfig cfg = ShortPaper(10.0);
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    SimulationConfig c = cfg;
    c.timing = timing;
    const RunResult a = Simulate(c, AsosmcTable2()), b = Simulate(c, AsosmcTable2());
    ASSERT_EQ(a.log.size(), b.log.size());
    EXPECT_EQ(0, std::memcmp(a.log.data(), b.log.data(), a.log.size() * sizeof(LogRow)));
  }
}

TEST(Metrics, OnlineEqualsFromTheLog) {
  SimulationConfig with_log = ShortPaper(40.0), without = with_log;
  without.keep_log = false;
  const RunResult a = Simulate(with_log, AsosmcTable2()), b = Simulate(without, AsosmcTable2());
  EXPECT_TRUE(b.log.empty());
  const Metrics m = ComputeMetrics(a.log, with_log.EffectiveMetricWindows(), with_log.metrics,
                                   with_log.EffectiveStepSpec(), with_log.step, with_log.duration);
  ASSERT_EQ(m.windows.size(), b.metrics.windows.size());
  for (std::size_t w = 0; w < m.windows.size(); ++w)
    for (int axis = 0; axis < 6; ++axis) {
      EXPECT_EQ(m.windows[w].axes[axis].rmse, b.metrics.windows[w].axes[axis].rmse);
      EXPECT_EQ(m.windows[w].axes[axis].itae, b.metrics.windows[w].axes[axis].itae);
    }
  EXPECT_EQ(m.z_step.settling_time, b.metrics.z_step.settling_time);
}

TEST(Timing, ContinuousInLoopAlsoFliesAsosmc) {
  // docs/model.md §12: both timings give the same ASOSMC behaviour.
  SimulationConfig cfg;
  cfg.timing = ControllerTiming::kContinuous;
  const RunResult c = Simulate(cfg, AsosmcTable2());
  ASSERT_TRUE(c.completed()) << c.Describe();
  const double sampled = Window(Paper().asosmc, "after_disturbance").axes[kX].rmse;
  EXPECT_NEAR(Window(c, "after_disturbance").axes[kX].rmse, sampled, 0.2 * sampled);
}

TEST(Timing, ControlPeriodLongerThanTheStepHoldsTheInputs) {
  SimulationConfig cfg = ShortPaper(2.0);
  cfg.step = 0.001;
  cfg.control_period = 0.005;
  const RunResult r = Simulate(cfg, AsosmcTable2());
  ASSERT_TRUE(r.completed());
  for (std::size_t k = 0; k + 1 < r.log.size(); ++k)
    if ((k + 1) % 5 != 0) {
      EXPECT_EQ(r.log[k].u, r.log[k + 1].u) << k;
    }
}

TEST(Validation, StepMustDivideDurationAndControlPeriod) {
  SimulationConfig cfg;
  cfg.step = 0.007;
  EXPECT_THROW(cfg.Validate(), ValidationError);
  cfg = {};
  cfg.control_period = 0.0075;
  EXPECT_THROW(cfg.Validate(), ValidationError);
  cfg = {};
  cfg.duration = -1;
  EXPECT_THROW(cfg.Validate(), ValidationError);
  cfg = {};
  cfg.plant.mass = -1;
  try {
    cfg.Validate();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "plant.mass");
  }
}

}  // namespace
}  // namespace quadsmc
