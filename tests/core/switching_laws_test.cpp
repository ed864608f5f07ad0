// The boundary-layer and nonsingular terminal sliding-mode laws (docs/baselines.md §3-4): each
// law's guarantee checked on a disturbed double integrator integrated here, and on the paper's
// flight.
#include "quadsmc/stability/switching_laws.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/simulation/simulation.hpp"
#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc {
namespace {

// One sliding channel flying e'' = bracket + d(t) (the cascade's inversion is exact on a double
// integrator with the reference at rest), integrated with classical RK4 at step h. The law is
// evaluated at every step and held over it, as a sampled controller at Ts = h does.
struct ChannelRun {
  double e, edot;
};

template <class Law>
void FlyChannel(ChannelRun& x, double t0, double t1, double h, Law&& law, double d_amplitude,
                const auto& on_step) {
  for (double t = t0; t < t1 - 0.5 * h; t += h) {
    const double u = law(x.e, x.edot);
    auto f = [&](double tt, double e, double ed, double& de, double& ded) {
      de = ed;
      ded = u + d_amplitude * std::sin(3.0 * tt);
      (void)e;
    };
    double k1e, k1v, k2e, k2v, k3e, k3v, k4e, k4v;
    f(t, x.e, x.edot, k1e, k1v);
    f(t + h / 2, x.e + h / 2 * k1e, x.edot + h / 2 * k1v, k2e, k2v);
    f(t + h / 2, x.e + h / 2 * k2e, x.edot + h / 2 * k2v, k3e, k3v);
    f(t + h, x.e + h * k3e, x.edot + h * k3v, k4e, k4v);
    x.e += h / 6 * (k1e + 2 * k2e + 2 * k3e + k4e);
    x.edot += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    on_step(t + h, x);
  }
}

TEST(BoundaryLayer, SaturatesOutsideTheLayerAndIsLinearInside) {
  const double k = 2.0, phi = 0.1;
  EXPECT_DOUBLE_EQ(BoundaryLayerReaching(0.05, k, phi).r, -1.0);  // -K s / Phi
  EXPECT_DOUBLE_EQ(BoundaryLayerReaching(-0.02, k, phi).r, 0.4);
  EXPECT_DOUBLE_EQ(BoundaryLayerReaching(3.0, k, phi).r, -2.0);  // -K sgn(s)
  EXPECT_DOUBLE_EQ(BoundaryLayerReaching(-3.0, k, phi).r, 2.0);
  EXPECT_EQ(BoundaryLayerReaching(0.0, k, phi).r, 0.0);
}

// Slotine and Li: with K > D the layer |s| <= Phi is reached and invariant, and then
// |e| <= Phi / c up to a transient decaying at rate c.
TEST(BoundaryLayer, ErrorEndsInsidePhiOverSlopeUnderABoundedDisturbance) {
  const double c = 2.5, k = 1.0, phi = 0.05, d = 0.5;
  ChannelRun x{1.0, 0.0};
  auto law = [&](double e, double edot) {
    double s;
    ReachingTerm r;
    return SlidingChannel(
        c, false, e, edot, 0.0, [&](double si) { return BoundaryLayerReaching(si, k, phi); }, s, r);
  };
  // The reaching time bound (|s0| - Phi) / (K - D) = 1.9 s, then 10 / c = 4 s of decay.
  const double t_inside = (1.0 * c - phi) / (k - d) + 10.0 / c;
  double worst_e = 0.0, worst_s = 0.0;
  FlyChannel(x, 0.0, 40.0, 1e-3, law, d, [&](double t, const ChannelRun& r) {
    if (t >= t_inside) {
      worst_e = std::max(worst_e, std::abs(r.e));
      worst_s = std::max(worst_s, std::abs(c * r.e + r.edot));
    }
  });
  EXPECT_LE(worst_s, phi);
  EXPECT_LE(worst_e, phi / c);
  // The bound is not vacuous: the disturbance keeps the error at a good fraction of it
  // (inside the layer the law is linear, e'' = -c e' - (K/Phi) s + d).
  EXPECT_GT(worst_e, 0.05 * phi / c);
}

// Feng, Yu and Man: on s = e + sig(e')^{p/q} / beta = 0 the error reaches 0 in exactly
// p |e_r|^{1 - q/p} / (beta^{q/p} (p - q)).
TEST(Ntsmc, MeasuredSlidingTimeAgreesWithTheFormula) {
  const double beta = 1.5, k = 2.0;
  const int p = 5, q = 3;
  ChannelRun x{1.0, 0.0};
  auto law = [&](double e, double edot) {
    double s;
    ReachingTerm r;
    return TerminalSlidingChannel(
        beta, double(p) / q, e, edot, 0.0, [&](double si) { return CsmcReaching(si, k); }, s, r);
  };
  const double h = 1e-5;
  double reached_at = -1.0, e_reached = 0.0, zero_at = -1.0;
  FlyChannel(x, 0.0, 6.0, h, law, 0.0, [&](double t, const ChannelRun& r) {
    const double s = r.e + std::pow(std::abs(r.edot), double(p) / q) *
                               (r.edot > 0   ? 1.0
                                : r.edot < 0 ? -1.0
                                             : 0.0) /
                               beta;
    if (reached_at < 0.0 && s <= 0.0) {
      reached_at = t;
      e_reached = r.e;
    }
    if (reached_at >= 0.0 && zero_at < 0.0 && std::abs(r.e) < 1e-4) zero_at = t;
  });
  ASSERT_GT(reached_at, 0.0) << "the surface is never reached";
  ASSERT_GT(zero_at, 0.0) << "e never reaches 0 on the surface";
  // The formula, written here independently of the library.
  const double qp = double(q) / p;
  const double predicted =
      p * std::pow(std::abs(e_reached), 1.0 - qp) / (std::pow(beta, qp) * (p - q));
  EXPECT_NEAR(stability::TerminalSlidingTime(e_reached, beta, p, q), predicted, 1e-12 * predicted);
  // Measured to |e| < 1e-4, not to 0: the residual time from 1e-4 is predicted * 1e-4^(2/5)
  // ~ 2.5 % of it; chattering about s = 0 at step h adds less than 1 %.
  const double measured = zero_at - reached_at;
  EXPECT_NEAR(measured, predicted, 0.04 * predicted)
      << "e_r = " << e_reached << ", reached at " << reached_at;
  EXPECT_LE(measured, predicted * (1.0 + 1e-3));  // the formula is an upper bound to e = 0
}

TEST(Ntsmc, EquivalentControlCancelsTheRateInTheSurfaceDerivative) {
  // s' = e' + (p/q) |e'|^{p/q - 1} e'' / beta; with e'' = bracket (R = 0) it must vanish.
  const double beta = 0.8, ratio = 7.0 / 5.0;
  for (double edot : {-2.0, -0.3, 0.01, 0.5, 3.0}) {
    double s;
    ReachingTerm r;
    const double edd = TerminalSlidingChannel(
        beta, ratio, 0.2, edot, 0.0, [](double) { return ReachingTerm{}; }, s, r);
    const double sdot = edot + ratio * std::pow(std::abs(edot), ratio - 1.0) * edd / beta;
    EXPECT_NEAR(sdot, 0.0, 1e-12 * std::max(1.0, std::abs(edot)));
  }
}

TEST(Ntsmc, ConfigurationRejectsExponentsOutsideTheNonsingularRange) {
  ControllerConfig c = NtsmcPreset();
  c.Validate();
  for (auto [p, q] : {std::pair{3, 3}, {7, 3}, {4, 3}, {5, 2}, {1, 3}, {5, -3}}) {
    c.terminal_p = p;
    c.terminal_q = q;
    EXPECT_THROW(c.Validate(), ValidationError) << p << "/" << q;
  }
}

// The stability report's reading of the gains: CSMC's Table 2 attitude gains (0.001 rad/s^2)
// are below the paper disturbance's 0.25 rad/s^2, the baselines' presets are above it.
TEST(SwitchingLawAnalysis, ReachingConditionComparesTheGainWithTheDisturbanceAmplitude) {
  SimulationConfig sim;
  const stability::StabilityOptions opts = [] {
    stability::StabilityOptions o;
    o.run_closed_loop = false;
    return o;
  }();
  const auto report = stability::AnalyzeStability(
      sim, {CsmcTable2(), CsmcBoundaryLayerPreset(), NtsmcPreset()}, opts);
  ASSERT_EQ(report.controllers.size(), 3u);
  const auto& csmc = report.controllers[0].switching;
  ASSERT_EQ(csmc.size(), 6u);
  EXPECT_DOUBLE_EQ(csmc[kX].disturbance_bound, 0.5);  // 0.5 sin(0.5 t), docs/model.md §10
  EXPECT_DOUBLE_EQ(csmc[kRoll].disturbance_bound, 0.25);
  EXPECT_FALSE(csmc[kRoll].reaching_condition);
  EXPECT_FALSE(csmc[kX].reaching_condition);
  for (const auto& r : report.controllers[1].switching) {
    EXPECT_TRUE(r.reaching_condition);
    ASSERT_TRUE(r.ultimate_bound);
    EXPECT_DOUBLE_EQ(*r.ultimate_bound, 0.05 / 2.5);
  }
  for (const auto& r : report.controllers[2].switching) {
    EXPECT_TRUE(r.reaching_condition);
    ASSERT_TRUE(r.sliding_time_per_unit_error);
    EXPECT_DOUBLE_EQ(*r.sliding_time_per_unit_error, 2.5);  // 5 / (1 * 2)
  }
}

// Both presets are stated to suit the paper's vehicle: they fly its disturbed 60 s flight.
TEST(BaselinePresets, FlyThePaperFlightToTheEnd) {
  for (const ControllerConfig& c : {CsmcBoundaryLayerPreset(), NtsmcPreset()}) {
    SimulationConfig sim;
    sim.keep_log = false;
    const RunResult r = Simulate(sim, c);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << c.name << ": " << r.Describe();
  }
}

}  // namespace
}  // namespace quadsmc
