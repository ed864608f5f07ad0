// Control math (docs/model.md §4-7): desired-angle inversion, reaching laws, mu functions,
// controller configuration validation and the differentiators.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/angle_differentiator.hpp"
#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/desired_attitude.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::Uniform;

TEST(DesiredAttitude, Eq4InvertsEq3ForRandomInputs) {
  for (int trial = 0; trial < 1000; ++trial) {
    const double u1 = Uniform(0.05, 2.0), phi = Uniform(-1.4, 1.4), theta = Uniform(-1.4, 1.4);
    const double psi = Uniform(-kPi, kPi);
    const Vec3 uv = VirtualInputsFromThrust(u1, phi, theta, psi);
    const DesiredTilt tilt = DesiredTiltFromVirtualInputs(uv, psi);
    // Exact inversion up to rounding amplified by 1/cos near +-80 deg (~ 1e3 ulps).
    EXPECT_NEAR(tilt.roll, phi, 1e-12);
    EXPECT_NEAR(tilt.pitch, theta, 1e-12);
    EXPECT_NEAR(uv.z() / (std::cos(phi) * std::cos(theta)), u1, 1e-12 * u1 / 0.03);
  }
}

TEST(DesiredAttitude, WrapAngleIsInHalfOpenRange) {
  for (double a : {-10.0, -kPi, -1.0, 0.0, 1.0, kPi, 3 * kPi, 100.0}) {
    const double w = WrapAngle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(ReachingLaws, SgnOfZeroIsZero) {
  EXPECT_EQ(Sgn(0.0), 0.0);
  EXPECT_EQ(Sgn(-0.0), 0.0);
  EXPECT_EQ(Sgn(1e-300), 1.0);
  EXPECT_EQ(Sgn(-3.0), -1.0);
}

TEST(ReachingLaws, EachLawPushesTowardsTheSurface) {
  for (double s : {-2.0, -1e-3, 1e-3, 0.7}) {
    EXPECT_LT(CsmcReaching(s, 0.1).r * s, 0.0);
    const ReachingTerm st = SuperTwistingReaching(s, 0.0, 1.0, 15.0);
    EXPECT_LT(st.r * s, 0.0);
    EXPECT_LT(st.integral_rate * s, 0.0);
    const ReachingTerm a = AsosmcReaching(s, 0.0, {1.0, 12.0, 15.0, 0.65});
    EXPECT_LT(a.r * s, 0.0);
    EXPECT_LT(a.integral_rate * s, 0.0);
  }
  // On the surface with no integral state, nothing pushes.
  EXPECT_EQ(SuperTwistingReaching(0.0, 0.0, 1.0, 15.0).r, 0.0);
  EXPECT_EQ(AsosmcReaching(0.0, 0.0, {1.0, 12.0, 15.0, 0.65}).integral_rate, 0.0);
}

TEST(ReachingLaws, AsosmcIsSuperTwistingPlusTheLinearTerm) {
  const AsosmcChannel c{1.0, 12.0, 15.0, 0.65};
  for (double s : {-1.5, 0.2, 3.0}) {
    const double z = 0.3;
    const ReachingTerm a = AsosmcReaching(s, z, c);
    const ReachingTerm st = SuperTwistingReaching(s, z, 1.0, 15.0);
    EXPECT_NEAR(a.r, st.r - 12.0 * Mu1(s, 0.65) * s, 1e-14);
    EXPECT_NEAR(a.integral_rate, st.integral_rate * Mu2(s, 0.65), 1e-14);
  }
}

TEST(MuFunctions, LimitsMatchThePaperProse) {
  // docs/model.md §7: mu1 -> 1 and mu2 -> 0 as |s| -> 0; both -> 1/eps as |s| grows.
  for (double eps : {0.5, 0.65, 0.9}) {
    for (double sign : {-1.0, 1.0}) {
      EXPECT_NEAR(Mu1(sign * 1e-9, eps), 1.0, 1e-8);
      EXPECT_NEAR(Mu2(sign * 1e-9, eps), 0.0, 1e-8);
      EXPECT_NEAR(Mu1(sign * 50.0, eps), 1.0 / eps, 1e-12);
      EXPECT_NEAR(Mu2(sign * 50.0, eps), 1.0 / eps, 1e-12);
      EXPECT_NEAR(Mu2(sign * 50.0, eps, Mu2Form::kOverEpsilon), 1.0 / eps, 1e-12);
    }
    // Monotone increasing in |s| (the gains grow away from the surface).
    double prev1 = 0.0, prev2 = -1.0;
    for (double s = 0.0; s < 10.0; s += 0.25) {
      EXPECT_GT(Mu1(s, eps), prev1);
      EXPECT_GT(Mu2(s, eps), prev2);
      prev1 = Mu1(s, eps);
      prev2 = Mu2(s, eps);
    }
    // The recommended mu2 is (mu1 - 1)/(1 - eps) (docs/model.md §7 table).
    EXPECT_NEAR(Mu2(0.8, eps), (Mu1(0.8, eps) - 1.0) / (1.0 - eps), 1e-14);
  }
  // The rejected non-inverted mu1 falls to eps; the literal mu2 is singular at eps = 1/2.
  EXPECT_NEAR(Mu1(50.0, 0.65, Mu1Form::kNonInverted), 0.65, 1e-12);
  EXPECT_FALSE(std::isfinite(Mu2(0.0, 0.5, Mu2Form::kPaperLiteral)));
}

void ExpectEpsilonRejected(double eps) {
  ControllerConfig c = AsosmcTable2();
  c.epsilon[3] = eps;
  try {
    c.Validate();
    FAIL() << "accepted epsilon " << eps;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "asosmc.epsilon[3]");
    EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
  }
}

TEST(ControllerConfig, EpsilonOutsideTheOpenUnitIntervalIsRejected) {
  for (double eps : {0.0, 1.0, std::nan(""), std::numeric_limits<double>::infinity(), -0.2, 1.2})
    ExpectEpsilonRejected(eps);
}

TEST(ControllerConfig, Table2PresetsAreValidAndMapTheGains) {
  for (const std::string& n : ControllerPresetNames()) {
    const auto c = ControllerPreset(n);
    ASSERT_TRUE(c.has_value()) << n;
    EXPECT_NO_THROW(c->Validate()) << n;
  }
  const ControllerConfig a = AsosmcTable2(), b = AsosmcTable2(AsosmcGainMapping::kBetaK32);
  EXPECT_EQ(a.beta[kZ], 12.0);  // beta = K33 (docs/model.md §9 recommended)
  EXPECT_EQ(a.gamma[kZ], 15.0);
  EXPECT_EQ(b.beta[kZ], 15.0);
  EXPECT_EQ(b.gamma[kZ], 12.0);
  EXPECT_EQ(SosmcTable2().gamma[kYaw], 0.01);
  EXPECT_EQ(CsmcTable2().switching_gain[kZ], 0.10);
}

TEST(ControllerConfig, NegativeGainIsRejected) {
  ControllerConfig c = SosmcTable2();
  c.gamma[2] = -1.0;
  EXPECT_THROW(c.Validate(), ValidationError);
}

TEST(AngleDifferentiator, BackwardDifferenceStartsAtZeroThenDifferences) {
  AngleDifferentiator d(DesiredAngleDerivative::kBackwardDifference, 0.0);
  const double h = 0.005;
  DerivativeEstimate e = d.Estimate(0.1, 0.0);
  EXPECT_EQ(e.first, 0.0);  // Simulink Derivative block initial output
  EXPECT_EQ(e.second, 0.0);
  d.Commit(0.1, 0.0, e);
  e = d.Estimate(0.1 + 2 * h, h);  // slope 2
  EXPECT_NEAR(e.first, 2.0, 1e-12);
  EXPECT_NEAR(e.second, 2.0 / h, 1e-9);  // cascaded: (2 - 0) / h
  d.Commit(0.1 + 2 * h, h, e);
  e = d.Estimate(0.1 + 4 * h, 2 * h);
  EXPECT_NEAR(e.first, 2.0, 1e-9);
  EXPECT_NEAR(e.second, 0.0, 1e-6);
}

TEST(AngleDifferentiator, CommandFilterTracksARamp) {
  // A critically damped filter's rate converges to a ramp's slope.
  AngleDifferentiator d(DesiredAngleDerivative::kCommandFilter, 50.0);
  const double h = 0.001;
  DerivativeEstimate e;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * h;
    e = d.Estimate(0.5 * t, t);
    d.Commit(0.5 * t, t, e);
  }
  EXPECT_NEAR(e.first, 0.5, 1e-6);
  EXPECT_NEAR(e.second, 0.0, 1e-4);
}

TEST(CascadeController, HoverOnTheReferenceGivesHoverThrustAndNoTorque) {
  const VehicleParameters p = PaperTable1Parameters();
  for (ControllerConfig c : {CsmcTable2(), SosmcTable2(), AsosmcTable2()}) {
    CascadeController ctrl(c, p);
    VehicleMeasurement m;
    m.position = Vec3(0.5, 0.2, 1.0);
    ReferenceSample ref;
    ref.position = m.position;
    ControlOutput out;
    ctrl.SampledStep(0.0, 0.005, m, ref, out);
    EXPECT_NEAR(out.u[0], p.mass * p.gravity, 1e-15) << c.name;
    EXPECT_EQ(out.u[1], 0.0);
    EXPECT_EQ(out.u[2], 0.0);
    EXPECT_EQ(out.u[3], 0.0);
    EXPECT_TRUE(out.telemetry.sliding.isZero());
  }
}

TEST(CascadeController, ClosedLoopSlidingDynamicsEqualTheReachingLaw) {
  // docs/model.md §6: with exact model knowledge, s' = R on the position channels. Check by finite
  // differences of s along the model's flow under a held input.
  const VehicleParameters p = PaperTable1Parameters();
  const ControllerConfig c = AsosmcTable2();
  CascadeController ctrl(c, p);
  VehicleMeasurement m;
  m.velocity = Vec3(0.3, -0.2, 0.1);
  ReferenceSample ref;  // hover at origin
  ref.position = Vec3(0.1, 0.1, 0.2);
  ControlOutput out;
  ctrl.Evaluate(0.0, m, ref, Vec6::Zero(), out);
  // Vertical channel: z'' = u1 cphi ctheta / m - g - (r3/m) z' at level attitude.
  const double zdd = out.u[0] / p.mass - p.gravity - p.drag[2] / p.mass * m.velocity.z();
  const double sdot = c.surface_slope[2] * m.velocity.z() + zdd;  // e_z'' = z''
  const double s = out.telemetry.sliding[2];
  const double r = -c.alpha[2] * std::sqrt(std::abs(s)) * Sgn(s) - c.beta[2] * Mu1(s, 0.65) * s;
  EXPECT_NEAR(sdot, r, 1e-12);
}

}  // namespace
}  // namespace quadsmc
