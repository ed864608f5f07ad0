// The Moreno-Osorio conditions and the derivative bound L of a scenario's disturbance.

#include "quadsmc/stability/robustness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadsmc/disturbance/disturbance.hpp"

namespace quadsmc::stability {
namespace {

TEST(MorenoOsorio, Delta1ZeroReducesToThreeLPlusTwoLSquaredOverK1Squared) {
  // k2 > k1 (6 L + 4 (L/k1)^2) / (2 k1) = 3 L + 2 L^2 / k1^2.
  for (double k1 : {0.1, 1.0, 7.0}) {
    for (double l : {0.0, 0.25, 3.0}) {
      const auto r = CheckSuperTwistingRobustness({k1, 1.0}, l);
      EXPECT_NEAR(r.k2_required, 3.0 * l + 2.0 * l * l / (k1 * k1), 1e-12 * (1.0 + r.k2_required));
    }
  }
  // The z channel of Table 2 SOSMC against d_z = 0.5 sin(0.5 t): 3/4 + 2/16 = 0.875 < 15.
  const auto z = CheckSuperTwistingRobustness({1.0, 15.0}, 0.25);
  EXPECT_DOUBLE_EQ(z.k2_required, 0.875);
  EXPECT_TRUE(z.sufficient_met);
  EXPECT_TRUE(z.necessary_met);
}

TEST(MorenoOsorio, GeneralFormWithDelta1) {
  // k1 = 4, delta1 = 1, delta2 = 1: 4 (5*1*4 + 6*1 + 4 (1 + 1/4)^2) / (2 (4 - 2)) = 32.25.
  const auto r = CheckSuperTwistingRobustness({4.0, 32.0}, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(r.k2_required, 32.25);
  EXPECT_FALSE(r.sufficient_met);
  EXPECT_TRUE(CheckSuperTwistingRobustness({4.0, 32.3}, 1.0, 1.0).sufficient_met);
  // k1 <= 2 delta1: no gain k2 is enough.
  const auto weak = CheckSuperTwistingRobustness({2.0, 1e9}, 1.0, 1.0);
  EXPECT_FALSE(weak.sufficient_met);
  EXPECT_TRUE(std::isinf(weak.k2_required));
}

TEST(MorenoOsorio, NecessaryConditionIsIntegralGainAboveL) {
  EXPECT_FALSE(CheckSuperTwistingRobustness({0.05, 0.05}, 0.25).necessary_met);  // SOSMC x
  EXPECT_FALSE(CheckSuperTwistingRobustness({13.0, 0.0}, 0.25).necessary_met);   // mu2(0) = 0
  EXPECT_TRUE(CheckSuperTwistingRobustness({1.0, 0.3}, 0.25).necessary_met);
  // The sufficient condition is stronger than the necessary one.
  const auto r = CheckSuperTwistingRobustness({1.0, 0.3}, 0.25);
  EXPECT_FALSE(r.sufficient_met);
}

TEST(DerivativeBound, PaperDisturbanceGated) {
  const DisturbanceSpec d = PaperDisturbance();  // on at 30 s, gated (docs/model.md §10 default)
  const VehicleParameters nominal = PaperTable1Parameters();
  const auto x = DisturbanceDerivativeBound(d, kX, DisturbanceMode::kAcceleration, nominal, 60.0);
  EXPECT_TRUE(x.active);
  EXPECT_DOUBLE_EQ(x.onset, 30.0);
  EXPECT_DOUBLE_EQ(x.lipschitz, 0.25);  // |A| w = 0.5 * 0.5
  ASSERT_EQ(x.jumps.size(), 1u);
  EXPECT_DOUBLE_EQ(x.jumps[0].time, 30.0);
  EXPECT_NEAR(x.jumps[0].change, 0.5 * std::sin(15.0), 1e-15);  // gated: sin(0.5 * 30)
  const auto roll =
      DisturbanceDerivativeBound(d, kRoll, DisturbanceMode::kAcceleration, nominal, 60.0);
  EXPECT_NEAR(roll.lipschitz, 0.25 * kPi, 1e-15);
  ASSERT_EQ(roll.jumps.size(), 1u);
  EXPECT_NEAR(roll.jumps[0].change, 0.25 * std::cos(30.0 * kPi), 1e-12);
  // Beyond the horizon there is nothing to bound.
  EXPECT_FALSE(
      DisturbanceDerivativeBound(d, kX, DisturbanceMode::kAcceleration, nominal, 30.0).active);
}

TEST(DerivativeBound, TimeShiftedSineStartsWithoutAJump) {
  const DisturbanceSpec d = PaperDisturbance(/*time_shifted=*/true);
  const VehicleParameters nominal = PaperTable1Parameters();
  EXPECT_TRUE(DisturbanceDerivativeBound(d, kZ, DisturbanceMode::kAcceleration, nominal, 60.0)
                  .jumps.empty());
  // cos starts at its peak: a jump of 0.25.
  const auto yaw =
      DisturbanceDerivativeBound(d, kYaw, DisturbanceMode::kAcceleration, nominal, 60.0);
  ASSERT_EQ(yaw.jumps.size(), 1u);
  EXPECT_NEAR(yaw.jumps[0].change, 0.25, 1e-15);
}

TEST(DerivativeBound, RateTermsAreTheDerivativeOfTheDisturbance) {
  // rho(tau) must equal d'(onset + tau): checked against a central difference of Evaluate.
  DisturbanceSpec d = PaperDisturbance();
  d.components.push_back({kX, DisturbanceShape::kSinusoid, -0.3, 2.0, 0.7, 35.0,
                          std::numeric_limits<double>::infinity(), true});
  d.scale = 1.5;
  const VehicleParameters nominal = PaperTable1Parameters();
  for (Axis axis : {kX, kPitch}) {
    const auto b =
        DisturbanceDerivativeBound(d, axis, DisturbanceMode::kAcceleration, nominal, 60.0);
    for (double tau : {5.3, 11.0, 17.7}) {  // all after every component's start
      const double t = b.onset + tau, h = 1e-5;
      const double fd = (d.Evaluate(t + h)(axis) - d.Evaluate(t - h)(axis)) / (2.0 * h);
      double rho = 0.0;
      for (const auto& term : b.rate_terms)
        rho += term.amplitude * std::cos(term.frequency * tau + term.phase);
      EXPECT_NEAR(rho, fd, 1e-8) << kAxisNames[axis] << " tau = " << tau;
      EXPECT_LE(std::abs(rho), b.lipschitz * (1.0 + 1e-15));
    }
  }
  const auto x = DisturbanceDerivativeBound(d, kX, DisturbanceMode::kAcceleration, nominal, 60.0);
  EXPECT_NEAR(x.lipschitz, 1.5 * (0.25 + 0.6), 1e-15);
  EXPECT_EQ(x.jumps.size(), 2u);  // the gated start at 30 s and the shifted one at 35 s
}

TEST(DerivativeBound, StepsHaveJumpsAndNoLipschitzPart) {
  DisturbanceSpec d;
  d.components.push_back({kY, DisturbanceShape::kStep, 0.2, 1.0, 0.0, 10.0, 20.0, false});
  const auto y = DisturbanceDerivativeBound(d, kY, DisturbanceMode::kAcceleration,
                                            PaperTable1Parameters(), 60.0);
  EXPECT_TRUE(y.active);
  EXPECT_EQ(y.lipschitz, 0.0);
  ASSERT_EQ(y.jumps.size(), 2u);
  EXPECT_DOUBLE_EQ(y.jumps[0].change, 0.2);
  EXPECT_DOUBLE_EQ(y.jumps[1].time, 20.0);
  EXPECT_DOUBLE_EQ(y.jumps[1].change, -0.2);
  EXPECT_NE(y.Describe().find("unbounded"), std::string::npos) << y.Describe();
}

TEST(DerivativeBound, GeneralizedForcesAreDividedByNominalMassAndInertia) {
  const DisturbanceSpec d = PaperDisturbance();
  const VehicleParameters nominal = PaperTable1Parameters();
  const auto z =
      DisturbanceDerivativeBound(d, kZ, DisturbanceMode::kGeneralizedForce, nominal, 60.0);
  EXPECT_NEAR(z.lipschitz, 0.25 / nominal.mass, 1e-12);
  const auto pitch =
      DisturbanceDerivativeBound(d, kPitch, DisturbanceMode::kGeneralizedForce, nominal, 60.0);
  EXPECT_NEAR(pitch.lipschitz, 0.25 * kPi / nominal.inertia_y, 1e-9);
}

}  // namespace
}  // namespace quadsmc::stability
