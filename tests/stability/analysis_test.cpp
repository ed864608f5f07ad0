// The per-channel analysis of a scenario and the `quadsmc stability` output.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/stability/stability_analysis.hpp"
#include "stability_command.hpp"

namespace quadsmc::stability {
namespace {

const FrozenPointReport& Point(const ChannelReport& ch, FreezePoint p) {
  for (const auto& r : ch.points) {
    if (r.point == p) return r;
  }
  throw std::runtime_error("point not found");
}

bool Contains(const std::vector<std::string>& v, const std::string& needle) {
  for (const auto& s : v) {
    if (s.find(needle) != std::string::npos) return true;
  }
  return false;
}

// The paper scenario (docs/model.md defaults) with the three Table 2 controllers, analysed once.
class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    controllers_ = {CsmcTable2(), SosmcTable2(), AsosmcTable2()};
    StabilityOptions o;
    o.reduced.horizon = 20.0;  // the z-step runs converge within 5 s; keeps the suite fast
    report_ = AnalyzeStability(sim_, controllers_, o);
  }
  static const ControllerReport& Csmc() { return report_.controllers[0]; }
  static const ControllerReport& Sosmc() { return report_.controllers[1]; }
  static const ControllerReport& Asosmc() { return report_.controllers[2]; }

  static inline SimulationConfig sim_;
  static inline std::vector<AnyControllerConfig> controllers_;
  static inline StabilityReport report_;
};

TEST_F(PaperScenario, InitialSlidingValuesOfThePositionChannelsByHand) {
  // Zero initial state, x_d = 2 sin t, y_d = 2 cos t, z_d = 1.5 H(t - 1), c = 2.5 (docs/model.md
  // §11): s_x = c (0 - 0) + (0 - 2) = -2, s_y = c (0 - 2) + 0 = -5, s_z = 0, s_yaw = 0.
  for (const auto& c : {SosmcTable2(), AsosmcTable2()}) {
    const auto s0 = InitialSlidingValues(sim_, c);
    EXPECT_DOUBLE_EQ(s0[kX], -2.0);
    EXPECT_DOUBLE_EQ(s0[kY], -5.0);
    EXPECT_DOUBLE_EQ(s0[kZ], 0.0);
    EXPECT_DOUBLE_EQ(s0[kYaw], 0.0);
    // Roll and pitch see the desired tilt of Eq. 4 at t = 0, which is not zero here.
    EXPECT_LT(s0[kPitch], -0.1);
  }
}

TEST_F(PaperScenario, InitialSlidingValuesAreWhatTheSimulatorLogsAtTimeZero) {
  for (const auto& c : {SosmcTable2(), AsosmcTable2()}) {
    const auto s0 = InitialSlidingValues(sim_, c);
    const RunResult run = Simulate(sim_, c);
    ASSERT_FALSE(run.log.empty());
    ASSERT_EQ(run.log.front().t, 0.0);
    for (int i = 0; i < kNumAxes; ++i) {
      EXPECT_EQ(s0[i], run.log.front().controller[CascadeController::kSlidingColumn + i])
          << c.name << " " << kAxisNames[i];
    }
  }
}

TEST_F(PaperScenario, CsmcIsNotApplicable) {
  EXPECT_FALSE(Csmc().applicable);
  EXPECT_TRUE(Csmc().channels.empty());
  EXPECT_NE(Csmc().not_applicable_reason.find("not applicable"), std::string::npos);
}

TEST_F(PaperScenario, ZStepPointReproducesTheSpecTable) {
  // docs/model.md §8 item 7 is the z channel after the step, from rest: s0 = -c H = -3.75.
  const auto& sz = Point(Sosmc().channels[kZ], FreezePoint::kStep);
  EXPECT_DOUBLE_EQ(sz.s, -3.75);
  ASSERT_TRUE(sz.lyapunov.certified());
  EXPECT_NEAR(*sz.lyapunov.convergence_time, 1356.0, 0.5);
  const auto& az = Point(Asosmc().channels[kZ], FreezePoint::kStep);
  ASSERT_TRUE(az.lyapunov.certified());
  EXPECT_NEAR(*az.lyapunov.convergence_time, 1.7e4, 0.05e4);
  // The reduced system converges long before either bound.
  ASSERT_TRUE(sz.reduced.converged);
  EXPECT_LT(sz.reduced.time, *sz.lyapunov.convergence_time);
  ASSERT_TRUE(az.reduced.converged);
  EXPECT_LT(az.reduced.time, *az.lyapunov.convergence_time);
}

TEST_F(PaperScenario, AsosmcNearTheSurfaceHasNoCertificateOnAnyChannel) {
  for (const auto& ch : Asosmc().channels) {
    const auto& zero = Point(ch, FreezePoint::kZero);
    EXPECT_EQ(zero.gains.gains.b, 0.0) << kAxisNames[ch.axis];
    EXPECT_FALSE(zero.lyapunov.certified()) << kAxisNames[ch.axis];
    EXPECT_FALSE(zero.lyapunov.convergence_time.has_value()) << kAxisNames[ch.axis];
    EXPECT_FALSE(zero.robustness.necessary_met) << kAxisNames[ch.axis];
    const auto& inf = Point(ch, FreezePoint::kInfinity);
    EXPECT_TRUE(inf.lyapunov.certified()) << kAxisNames[ch.axis];
  }
  EXPECT_TRUE(Contains(Asosmc().statements, "mu2(0) = 0"));
  EXPECT_TRUE(Contains(Asosmc().statements, "not equivalent"));
}

TEST_F(PaperScenario, SosmcGainsAreConstantAcrossFreezePoints) {
  for (const auto& ch : Sosmc().channels) {
    const auto& p0 = Point(ch, FreezePoint::kInitial);
    for (const auto& p : ch.points) {
      EXPECT_EQ(p.gains.gains.a, p0.gains.gains.a);
      EXPECT_EQ(p.gains.gains.b, p0.gains.gains.b);
    }
  }
  // x: K22 = 0.05 is below L = |0.5| * 0.5 = 0.25: SOSMC cannot reject d_x exactly.
  EXPECT_FALSE(Point(Sosmc().channels[kX], FreezePoint::kInitial).robustness.necessary_met);
  EXPECT_TRUE(Contains(Sosmc().statements, "x: integral gain b = 0.05"));
  // z: K22 = 15 meets Moreno-Osorio against L = 0.25.
  EXPECT_TRUE(Point(Sosmc().channels[kZ], FreezePoint::kInitial).robustness.sufficient_met);
}

TEST_F(PaperScenario, ClosedLoopZReachesTheSurfaceWithinTheBound) {
  for (const ControllerReport* c : {&Sosmc(), &Asosmc()}) {
    ASSERT_TRUE(c->run_status.has_value());
    EXPECT_EQ(*c->run_status, "completed");
    const auto& cl = c->channels[kZ].closed_loop;
    ASSERT_TRUE(cl.has_value());
    EXPECT_GE(cl->start_time, 1.0);  // the reference steps at 1 s
    EXPECT_LT(cl->start_time, 1.0 + 2.0 * sim_.step);
    EXPECT_DOUBLE_EQ(cl->window_end, 30.0);  // up to the disturbance onset
    ASSERT_TRUE(cl->first_reached_at.has_value()) << c->name;
    ASSERT_TRUE(cl->bound.certified()) << c->name;
    EXPECT_LT(*cl->first_reached_at - cl->start_time, *cl->bound.convergence_time) << c->name;
  }
  // ASOSMC holds |s_z| <= 0.01 for good within a few seconds of the step.
  const auto& az = *Asosmc().channels[kZ].closed_loop;
  ASSERT_TRUE(az.elapsed.has_value());
  EXPECT_LT(*az.elapsed, 10.0);
}

TEST_F(PaperScenario, JsonHasNullNotInfinityWhereThereIsNoCertificate) {
  std::ostringstream os;
  cli::WriteStabilityJson(report_, os);
  const std::string text = os.str();
  EXPECT_EQ(text.find("Infinity"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  const auto doc = nlohmann::json::parse(text);
  ASSERT_EQ(doc["controllers"].size(), 3u);
  EXPECT_FALSE(doc["controllers"][0]["applicable"].get<bool>());
  const auto& z = doc["controllers"][2]["channels"][kZ];
  EXPECT_EQ(z["axis"], "z");
  const auto& zero = z["points"][1];
  EXPECT_EQ(zero["point"], "|s|->0");
  EXPECT_TRUE(zero["lyapunov"]["certificate"]["T"].is_null());
  EXPECT_EQ(zero["lyapunov"]["certificate"]["status"], "no_finite_time_certificate");
  EXPECT_EQ(zero["lyapunov"]["certificate"]["reason"], "integral_gain_not_positive");
  const auto& step = z["points"][3];
  EXPECT_EQ(step["point"], "z step");
  EXPECT_EQ(step["lyapunov"]["certificate"]["status"], "finite_time");
  EXPECT_NEAR(step["lyapunov"]["certificate"]["T"].get<double>(), 1.7e4, 0.05e4);
  EXPECT_NEAR(step["lyapunov"]["P"][0][0].get<double>(), 229.414, 5e-4);
}

TEST_F(PaperScenario, TextTableNamesTheMissingCertificate) {
  std::ostringstream os;
  cli::WriteStabilityText(report_, os);
  const std::string text = os.str();
  EXPECT_NE(text.find("not applicable"), std::string::npos);
  std::istringstream lines(text);
  std::string line;
  int zero_rows = 0;
  while (std::getline(lines, line)) {
    // Every certificate row frozen at |s| -> 0 of ASOSMC ends with the reason, not a time.
    if (line.find("|s|->0") != std::string::npos && line.find("none: ") != std::string::npos) {
      ++zero_rows;
      EXPECT_NE(line.find("integral_gain_not_positive"), std::string::npos) << line;
    }
    EXPECT_EQ(line.find("inf s"), std::string::npos) << line;
  }
  EXPECT_EQ(zero_rows, kNumAxes);
}

TEST(Analysis, IsDeterministic) {
  SimulationConfig sim;
  sim.duration = 5.0;
  StabilityOptions o;
  o.reduced.horizon = 5.0;
  const std::vector<AnyControllerConfig> c = {AsosmcTable2()};
  std::ostringstream a, b;
  cli::WriteStabilityJson(AnalyzeStability(sim, c, o), a);
  cli::WriteStabilityJson(AnalyzeStability(sim, c, o), b);
  EXPECT_EQ(a.str(), b.str());
}

TEST(Analysis, InvalidInputsAreRejectedWithTheField) {
  SimulationConfig sim;
  StabilityOptions o;
  o.reaching_tolerance = 0.0;
  try {
    AnalyzeStability(sim, {SosmcTable2()}, o);
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "stability.reaching_tolerance");
  }
  ControllerConfig bad = AsosmcTable2();
  bad.epsilon[kZ] = 1.5;
  EXPECT_THROW(AnalyzeStability(sim, {bad}, {}), ValidationError);
}

TEST(ReachingTimes, FromAHandMadeLog) {
  SimulationConfig sim;
  sim.reference = HoverReference{};
  sim.disturbance = PaperDisturbance(false, 20.0);
  RunResult run;
  run.end_time = 0.1 * 300;
  for (int k = 0; k <= 300; ++k) {
    LogRow row;
    row.t = 0.1 * k;
    double s = row.t < 2.0 ? 1.0 : 1e-3;
    if (k == 30) s = 0.5;        // one excursion at t = 3.0
    if (row.t >= 20.0) s = 1.0;  // after the onset: outside the window
    row.controller[CascadeController::kSlidingColumn + kX] = s;
    row.controller[CascadeController::kSlidingColumn + kY] = -s;
    run.log.push_back(row);
  }
  StabilityOptions o;
  o.reaching_tolerance = 1e-2;
  const auto m = MeasureReachingTimes(run, sim, SosmcTable2(), o);
  for (Axis axis : {kX, kY}) {
    EXPECT_DOUBLE_EQ(m[axis].start_time, 0.0);
    EXPECT_DOUBLE_EQ(m[axis].window_end, 20.0);
    ASSERT_TRUE(m[axis].first_reached_at.has_value());
    EXPECT_DOUBLE_EQ(*m[axis].first_reached_at, 0.1 * 20);
    ASSERT_TRUE(m[axis].reached_at.has_value());
    EXPECT_DOUBLE_EQ(*m[axis].reached_at, 0.1 * 31);
    EXPECT_DOUBLE_EQ(m[axis].residual, 1e-3);  // over [14.9, 19.9]
    EXPECT_DOUBLE_EQ(m[axis].s_start, axis == kX ? 1.0 : -1.0);
    EXPECT_TRUE(m[axis].bound.certified());
  }
  EXPECT_DOUBLE_EQ(*m[kZ].reached_at, 0.0);  // s_z = 0 throughout

  // Without a disturbance the window runs to the last row, which is outside the band.
  sim.disturbance = {};
  const auto open = MeasureReachingTimes(run, sim, SosmcTable2(), o);
  EXPECT_DOUBLE_EQ(open[kX].window_end, 30.0);
  EXPECT_FALSE(open[kX].reached_at.has_value());
  EXPECT_DOUBLE_EQ(*open[kX].first_reached_at, 2.0);
}

}  // namespace
}  // namespace quadsmc::stability
