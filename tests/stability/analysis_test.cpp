// The per-channel analysis of a scenario and the `quadsmc stability` output.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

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

// docs/model.md §8 Eq. 16-20 written out for gains (a, b) frozen and x0 = (s0, 0): P and Q in
// closed form, their extreme eigenvalues (the smaller from det P = (a^2 + 8 b) / 4 and
// det Q = a^2 b / 2, free of cancellation), sigma = lmin(P)^{1/2} lmin(Q) / lmax(P),
// V(x0) = P11 |s0| (xi = (|s0|^{1/2} sgn s0, 0)) and T = 2 V(x0)^{1/2} / sigma.
double BoundByHand(double a, double b, double s0) {
  const double p11 = 2.0 * b + a * a / 2.0, p12 = -a / 2.0, p22 = 1.0;
  const double q11 = a / 2.0 * (2.0 * b + a * a), q12 = -a * a / 2.0, q22 = a / 2.0;
  const auto largest = [](double m11, double m12, double m22) {
    return 0.5 * (m11 + m22) + std::hypot(0.5 * (m11 - m22), m12);
  };
  const double p_max = largest(p11, p12, p22), q_max = largest(q11, q12, q22);
  const double p_min = (a * a + 8.0 * b) / 4.0 / p_max, q_min = a * a * b / 2.0 / q_max;
  const double sigma = std::sqrt(p_min) * q_min / p_max;
  return 2.0 * std::sqrt(p11 * std::abs(s0)) / sigma;
}

// ASOSMC's frozen gains at s (docs/model.md §7 default forms, §8): with the kernel
// E = e^{-alpha_mu |s|^p}, mu1 = 1 / (eps + (1 - eps) E), mu2 = (1 - E) / (eps + (1 - eps) E);
// a = alpha + beta mu1, b = gamma mu2.
std::pair<double, double> AsosmcGainsByHand(const ControllerConfig& c, Axis axis, double s) {
  const double e = std::exp(-c.mu_shape.alpha * std::pow(std::abs(s), c.mu_shape.p));
  const double eps = c.epsilon[axis], den = eps + (1.0 - eps) * e;
  return {c.alpha[axis] + c.beta[axis] / den, c.gamma[axis] * (1.0 - e) / den};
}

// The first time the reduced system from (s0 < 0, 0) can bring x1 within `tol` of 0: while
// x1 < 0, x2 = b t and x1' = a |x1|^{1/2} + b t <= a |s0|^{1/2} + b t, so x1 rises by
// |s0| - tol no sooner than the root of b t^2 / 2 + a |s0|^{1/2} t = |s0| - tol.
double FirstEntryNoSooner(double a, double b, double s0, double tol) {
  const double rise = std::abs(s0) - tol, v = a * std::sqrt(std::abs(s0));
  return (-v + std::sqrt(v * v + 2.0 * b * rise)) / b;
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
  const PaperTrajectory ref;
  const double s0 = -SosmcTable2().surface_slope[kZ] * ref.step_height;
  const auto& sz = Point(Sosmc().channels[kZ], FreezePoint::kStep);
  EXPECT_DOUBLE_EQ(sz.s, s0);
  ASSERT_TRUE(sz.lyapunov.certified());
  // The closed form, computed here from the documented formulas, to rounding: the eigenvalues
  // and square roots of the code and of BoundByHand differ by a few ulps.
  const double sosmc_t = BoundByHand(SosmcTable2().alpha[kZ], SosmcTable2().gamma[kZ], s0);
  EXPECT_NEAR(*sz.lyapunov.convergence_time, sosmc_t, 1e-9 * sosmc_t);
  EXPECT_NEAR(sosmc_t, 1356.0, 0.5);  // the table's rounded value
  const auto& az = Point(Asosmc().channels[kZ], FreezePoint::kStep);
  ASSERT_TRUE(az.lyapunov.certified());
  const auto [a, b] = AsosmcGainsByHand(AsosmcTable2(), kZ, s0);
  EXPECT_NEAR(az.gains.gains.a, a, 1e-12 * a);
  EXPECT_NEAR(az.gains.gains.b, b, 1e-12 * b);
  const double asosmc_t = BoundByHand(a, b, s0);
  EXPECT_NEAR(*az.lyapunov.convergence_time, asosmc_t, 1e-9 * asosmc_t);
  EXPECT_NEAR(asosmc_t, 1.69e4, 0.01e4);  // "about 1.7e4 s"

  // The reduced system reaches the origin before T and no sooner than its dynamics allow. It is
  // flown here for T (1 + dwell factor) + min dwell, past the bound, so that a late convergence
  // would show (the fixture's 20 s horizon is far below T).
  for (const FrozenPointReport* p : {&sz, &az}) {
    const double t_bound = *p->lyapunov.convergence_time;
    ReducedSimulationOptions o;
    o.horizon = t_bound * (1.0 + o.dwell_factor) + o.min_dwell;
    const FrozenGains& g = p->gains.gains;
    const auto m = SimulateFrozenSuperTwisting(g, Vec2(s0, 0.0), {}, o, o.horizon);
    ASSERT_TRUE(m.converged) << m.Describe();
    EXPECT_LE(m.time, t_bound);
    EXPECT_GE(m.time, FirstEntryNoSooner(g.a, g.b, s0, m.tolerance_x1));
  }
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

TEST_F(PaperScenario, ClosedLoopZReachesTheBandAndTheBoundRanksTheLawsTheWrongWay) {
  for (const ControllerReport* c : {&Sosmc(), &Asosmc()}) {
    ASSERT_TRUE(c->run_status.has_value());
    EXPECT_EQ(*c->run_status, "completed");
    const auto& cl = c->channels[kZ].closed_loop;
    ASSERT_TRUE(cl.has_value());
    EXPECT_GE(cl->start_time, 1.0);  // the reference steps at 1 s
    EXPECT_LT(cl->start_time, 1.0 + 2.0 * sim_.step);
    EXPECT_DOUBLE_EQ(cl->window_end, 30.0);  // up to the disturbance onset
    ASSERT_TRUE(cl->first_reached_at.has_value()) << c->name;
    // s_z jumps to about -c H at the step, far outside the band: it is entered later.
    EXPECT_LT(cl->s_start, -100.0 * cl->tolerance) << c->name;
    EXPECT_GT(*cl->first_reached_at, cl->start_time) << c->name;
    ASSERT_TRUE(cl->bound.certified()) << c->name;
  }
  // docs/model.md §8 item 7: the bound ranks ASOSMC slower than SOSMC; the closed loop, the other
  // way round.
  const auto& sz = *Sosmc().channels[kZ].closed_loop;
  const auto& az = *Asosmc().channels[kZ].closed_loop;
  EXPECT_GT(*az.bound.convergence_time, *sz.bound.convergence_time);
  EXPECT_LT(*az.first_reached_at - az.start_time, *sz.first_reached_at - sz.start_time);
  // ASOSMC holds |s_z| <= 0.01 for good within a few seconds of the step.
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
  const auto [a, b] = AsosmcGainsByHand(AsosmcTable2(), kZ, -3.75);
  const double t = BoundByHand(a, b, -3.75);
  EXPECT_NEAR(step["lyapunov"]["certificate"]["T"].get<double>(), t, 1e-9 * t);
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

TEST_F(PaperScenario, TextSummaryComesFirstAndNamesTheAssumptionOfEachCertificate) {
  std::ostringstream os;
  cli::WriteStabilityText(report_, os);
  const std::string text = os.str();
  const std::size_t summary = text.find("Summary: "), details = text.find("\nDetails. ");
  ASSERT_NE(summary, std::string::npos) << text;
  ASSERT_NE(details, std::string::npos) << text;
  EXPECT_LT(details, text.find("  channel x: ")) << "the summary comes before the tables";
  const std::string head = text.substr(0, details);
  EXPECT_LE(std::count(head.begin(), head.end(), '\n'), 30) << "more than a screen:\n" << head;
  // SOSMC x, gains (a, b) = (K21, K22) = (0.05, 0.05) against L = 0.5 x 0.5 = 0.25 of the paper's
  // d_x = 0.5 sin(0.5 t): a certificate without the disturbance, none with it (b < L). The two
  // sit in their own columns of one line, each under its assumption.
  std::istringstream lines(head);
  std::string line, sosmc_x;
  while (std::getline(lines, line))
    if (line.rfind("  sosmc      x ", 0) == 0) sosmc_x = line;
  ASSERT_FALSE(sosmc_x.empty()) << head;
  const std::size_t nominal = sosmc_x.find("proven: s = 0 by T = ");
  const std::size_t perturbed = sosmc_x.find("cannot hold s = 0: b = 0.05 <= L = 0.25");
  ASSERT_NE(nominal, std::string::npos) << sosmc_x;
  ASSERT_NE(perturbed, std::string::npos) << sosmc_x;
  EXPECT_LT(nominal, perturbed);
  EXPECT_NE(head.find("d = 0 "), std::string::npos);
  EXPECT_NE(head.find("|d'| <= L "), std::string::npos);
  // Nowhere does a certificate appear without the case it is for.
  std::istringstream all(text);
  while (std::getline(all, line)) {
    if (line.find("finite-time certificate") != std::string::npos &&
        line.find("no finite-time certificate") == std::string::npos) {
      EXPECT_NE(line.find("(d = 0)"), std::string::npos) << line;
    }
  }
}

TEST_F(PaperScenario, SummaryAgreesWithTheDetails) {
  std::ostringstream os;
  cli::WriteStabilityJson(report_, os);
  const auto doc = nlohmann::json::parse(os.str());
  for (std::size_t c = 1; c < report_.controllers.size(); ++c) {
    const ControllerReport& cr = report_.controllers[c];
    const bool constant_gains = cr.law == ReachingLaw::kSosmc;
    for (const ChannelReport& ch : cr.channels) {
      const auto& sum = doc["controllers"][c]["channels"][static_cast<int>(ch.axis)]["summary"];
      const bool has_step = ch.points.back().point == FreezePoint::kStep;
      const FrozenPointReport& p = has_step ? ch.points.back() : ch.points.front();
      const std::string where = cr.name + " " + std::string(kAxisNames[ch.axis]);
      // Proven without the disturbance only by a certificate with constant gains.
      EXPECT_EQ(sum["without_disturbance"]["proven"].get<bool>(),
                constant_gains && p.lyapunov.certified())
          << where;
      // A guarantee against the disturbance needs one without it, and Moreno-Osorio.
      const bool with_d = sum["with_disturbance"]["proven"].get<bool>();
      if (with_d) {
        EXPECT_TRUE(sum["without_disturbance"]["proven"].get<bool>()) << where;
      }
      EXPECT_EQ(with_d, constant_gains && p.lyapunov.certified() && p.robustness.sufficient_met)
          << where;
      if (!p.robustness.necessary_met) {
        const std::string t = sum["with_disturbance"]["text"].get<std::string>();
        EXPECT_EQ(t.rfind("cannot hold s = 0: ", 0), 0u) << where << ": " << t;
      }
    }
  }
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
