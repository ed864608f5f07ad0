// The bound checked by simulation: the reduced two-state system integrated from x0.

#include "quadsmc/stability/reduced_system.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc::stability {
namespace {

const std::vector<PerturbationTerm> kNoPerturbation;

TEST(ReducedSystem, PropertyConvergesBeforeTheBoundForRandomPositiveGains) {
  // Whenever A is Hurwitz and P, Q are positive definite, the simulated reduced system must
  // reach the origin before T(x0) (docs/model.md §8 Eq. 20). Seeded draws: every failure
  // reproduces.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> log_gain(-0.5, 1.3), s(-5.0, 5.0), z(-1.0, 1.0);
  ReducedSimulationOptions o;
  o.horizon = 2000.0;  // long enough for every bound drawn here to be tested in full
  int certified = 0;
  for (int i = 0; i < 40; ++i) {
    const FrozenGains g{std::pow(10.0, log_gain(rng)), std::pow(10.0, log_gain(rng))};
    const Vec2 x0(s(rng), z(rng));
    const FrozenGainAnalysis l = AnalyzeFrozenGains(g, x0);
    if (!(l.hurwitz && l.p_positive_definite && l.q_positive_definite)) continue;
    ASSERT_TRUE(l.certified());
    ++certified;
    const double t_bound = *l.convergence_time;
    // Run past T(x0) far enough to see an entry at T dwell in the band (capped at o.horizon:
    // converging within a horizon shorter than T also satisfies the property).
    const auto m = SimulateFrozenSuperTwisting(g, x0, kNoPerturbation, o,
                                               t_bound * (1.0 + o.dwell_factor) + o.min_dwell);
    EXPECT_TRUE(m.converged) << "a = " << g.a << ", b = " << g.b << ", x0 = " << x0.transpose()
                             << ": " << m.Describe();
    EXPECT_LE(m.time, t_bound) << "a = " << g.a << ", b = " << g.b << ", T = " << t_bound;
  }
  EXPECT_EQ(certified, 40);  // positive gains always give a certificate (docs/model.md §8)
}

TEST(ReducedSystem, ZeroIntegralGainMatchesTheClosedFormDecay) {
  // b = 0 and x2(0) = 0: x1' = -a |x1|^{1/2} sgn x1, so |x1|^{1/2} falls at a/2 per second and
  // |x1| reaches tol at t = 2 (|x1(0)|^{1/2} - tol^{1/2}) / a (an exact solution).
  ReducedSimulationOptions o;
  o.step = 1e-5;
  const double a = 2.0, x10 = -4.0;
  const auto m = SimulateFrozenSuperTwisting({a, 0.0}, Vec2(x10, 0.0), kNoPerturbation, o);
  ASSERT_TRUE(m.converged) << m.Describe();
  const double expected = 2.0 * (std::sqrt(std::abs(x10)) - std::sqrt(m.tolerance_x1)) / a;
  // Here x1'' = a^2 / 2 is constant, so Euler's error in x1 is h t a^2 / 4; at the band's edge
  // x1 moves at a tol^{1/2}, which turns that into a time error; plus one step for the entry.
  const double dt = (m.step * expected * a * a / 4.0) / (a * std::sqrt(m.tolerance_x1));
  EXPECT_NEAR(m.time, expected, dt + m.step);
}

TEST(ReducedSystem, PerturbationWithinTheConditionsStillConverges) {
  // a = 5, b = 10, |rho| <= 1: Moreno-Osorio needs b > 3 + 2/25, met.
  const std::vector<PerturbationTerm> rho = {{1.0, 2.0, 0.3}};
  ASSERT_TRUE(CheckSuperTwistingRobustness({5.0, 10.0}, PerturbationBound(rho)).sufficient_met);
  ReducedSimulationOptions o;
  const auto m = SimulateFrozenSuperTwisting({5.0, 10.0}, Vec2(3.0, 0.0), rho, o);
  EXPECT_TRUE(m.converged) << m.Describe();
  EXPECT_TRUE(m.perturbed);
  EXPECT_DOUBLE_EQ(m.perturbation_bound, 1.0);
}

TEST(ReducedSystem, IntegralGainBelowTheBoundCannotHoldTheOrigin) {
  // b = 0.2 < L = 1: the necessary condition fails, x2 drifts with rho and x1 leaves 0.
  const std::vector<PerturbationTerm> rho = {{1.0, 1.0, 0.0}};
  ReducedSimulationOptions o;
  o.horizon = 30.0;
  const auto m = SimulateFrozenSuperTwisting({1.0, 0.2}, Vec2(1.0, 0.0), rho, o);
  EXPECT_FALSE(m.converged) << m.Describe();
  EXPECT_NEAR(m.simulated, 30.0, m.step);
}

TEST(ReducedSystem, AsosmcReachingLawLosesIntegralActionOnTheSurface) {
  // docs/model.md §7 and §12: mu2 -> 0 at s = 0 removes the integral action exactly where a
  // persistent perturbation needs it. Eq. 11 with Table 2 z gains converges without a perturbation
  // but not with d_z' = 0.25 cos(0.5 t); frozen at s0, the STA (b = 22) rejects the same rho.
  const ControllerConfig c = AsosmcTable2();
  const AsosmcChannel ch{c.alpha[kZ], c.beta[kZ], c.gamma[kZ], c.epsilon[kZ]};
  const std::vector<PerturbationTerm> rho = {{0.25, 0.5, 0.0}};
  ReducedSimulationOptions o;
  o.horizon = 60.0;
  const Vec2 x0(-3.75, 0.0);
  EXPECT_TRUE(SimulateAsosmcReachingLaw(ch, x0, kNoPerturbation, o).converged);
  EXPECT_FALSE(SimulateAsosmcReachingLaw(ch, x0, rho, o).converged);
  const ChannelGains frozen = FrozenChannelGains(c, kZ, FreezePoint::kGiven, -3.75);
  EXPECT_TRUE(SimulateFrozenSuperTwisting(frozen.gains, x0, rho, o).converged);
}

TEST(ReducedSystem, StepIsRefinedUntilTheChatterFitsTheBand) {
  ReducedSimulationOptions o;
  // Table 2 ASOSMC roll at |s| -> inf: a = 24, b = 0.8; Euler at 1e-4 would chatter with
  // |x2| ~ h a^2 / 4 = 0.0144 > 0.01.
  const StepAndBands sb = ChooseStepAndBands(o, 24.0, 0.8, 100.0);
  EXPECT_LT(sb.step, o.step);
  const ChatterScale c = DiscretisationChatter(24.0, 0.8);
  EXPECT_LE(kChatterMargin * sb.step * c.x2, o.tolerance_x2 * (1.0 + 1e-12));
  EXPECT_LE(kChatterMargin * sb.step * sb.step * c.x1, o.tolerance_x1 * (1.0 + 1e-12));
  EXPECT_NEAR(sb.tolerance_x2, o.tolerance_x2, 1e-12 * o.tolerance_x2);
  // When the step cannot go lower, the bands widen instead of claiming a false convergence.
  o.min_step = o.step;
  const StepAndBands coarse = ChooseStepAndBands(o, 24.0, 0.8, 100.0);
  EXPECT_EQ(coarse.step, o.step);
  EXPECT_GT(coarse.tolerance_x2, o.tolerance_x2);
}

TEST(ReducedSystem, RunsAreBitIdentical) {
  const std::vector<PerturbationTerm> rho = {{0.7, 3.0, 0.1}};
  for (IntegratorKind k : {IntegratorKind::kEuler, IntegratorKind::kRk4, IntegratorKind::kOde3}) {
    ReducedSimulationOptions o;
    o.integrator = k;
    const auto a = SimulateFrozenSuperTwisting({2.0, 5.0}, Vec2(-1.0, 0.5), rho, o);
    const auto b = SimulateFrozenSuperTwisting({2.0, 5.0}, Vec2(-1.0, 0.5), rho, o);
    EXPECT_TRUE(a.converged) << IntegratorName(k) << ": " << a.Describe();
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.final_x1, b.final_x1);
    EXPECT_EQ(a.final_x2, b.final_x2);
    EXPECT_EQ(a.steps, b.steps);
  }
}

TEST(ReducedSystem, InvalidOptionsNameTheField) {
  ReducedSimulationOptions o;
  o.step = 0.0;
  try {
    o.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "reduced.step");
    EXPECT_EQ(e.value(), "0");
  }
  o = {};
  o.min_step = 1e-3;  // above step = 1e-4
  try {
    o.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "reduced.min_step");
    EXPECT_NE(std::string(e.what()).find("reduced.step"), std::string::npos) << e.what();
  }
  o = {};
  o.tolerance_x2 = -1.0;
  EXPECT_THROW(SimulateFrozenSuperTwisting({1.0, 1.0}, Vec2(1.0, 0.0), kNoPerturbation, o),
               ValidationError);
}

}  // namespace
}  // namespace quadsmc::stability
