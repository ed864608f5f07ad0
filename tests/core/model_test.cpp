// The Euler-rate model (docs/model.md §2), the mixer (docs/model.md §3) and parameter validation
// (docs/model.md §9).
#include <gtest/gtest.h>

#include <cmath>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::NearMax;
using testing::Uniform;

TEST(EulerRateModel, HoverIsAnEquilibrium) {
  for (const auto& params : {PaperTable1Parameters(), SimulinkMamboParameters()}) {
    const EulerRateModel model(params, ModelOptions{});
    EulerRateModel::State x = EulerRateModel::State::Zero();
    x.head<3>() << 0.3, -1.2, 2.0;  // anywhere, at rest, level
    EulerRateModel::State xdot;
    const auto in = model.PrepareInput(Vec4(params.mass * params.gravity, 0, 0, 0));
    model.Derivative(x, in, Vec6::Zero(), xdot);
    // Only rounding of m g / m - g remains: a few ulps of g.
    EXPECT_TRUE(NearMax(xdot, EulerRateModel::State::Zero(), 8 * 9.81 * 2.3e-16));
  }
}

TEST(EulerRateModel, LiteralPlusGravityDoublesTheFall) {
  // docs/model.md §13 item 1: with "+g", hover thrust accelerates the vehicle up by 2 g.
  const VehicleParameters p = PaperTable1Parameters();
  ModelOptions o;
  o.gravity = GravitySign::kPaperLiteral;
  const EulerRateModel model(p, o);
  EulerRateModel::State x = EulerRateModel::State::Zero(), xdot;
  model.Derivative(x, model.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0)), Vec6::Zero(), xdot);
  EXPECT_NEAR(xdot[8], 2 * p.gravity, 1e-12);
}

TEST(EulerRateModel, EachTermHasTheSpecSign) {
  const VehicleParameters p = PaperTable1Parameters();
  const EulerRateModel model(p, ModelOptions{});
  EulerRateModel::State x = EulerRateModel::State::Zero(), xdot;
  // Positive u2 rolls positive, u3 pitches positive, u4 yaws positive (docs/model.md §2 rows 4-6).
  model.Derivative(x, model.PrepareInput(Vec4(p.mass * p.gravity, 1e-4, 1e-4, 1e-6)), Vec6::Zero(),
                   xdot);
  EXPECT_NEAR(xdot[9], p.arm_length / p.inertia_x * 1e-4, 1e-9);
  EXPECT_NEAR(xdot[10], p.arm_length / p.inertia_y * 1e-4, 1e-9);
  EXPECT_NEAR(xdot[11], 1e-6 / p.inertia_z, 1e-9);
  // A small positive pitch with level roll tilts thrust towards +x (docs/model.md §1 thrust
  // direction).
  x[4] = 0.1;
  model.Derivative(x, model.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0)), Vec6::Zero(), xdot);
  EXPECT_NEAR(xdot[6], p.gravity * std::sin(0.1), 1e-12);
  // Drag opposes velocity: -(r/m) v (docs/model.md §2).
  x.setZero();
  x[6] = 1.0;
  model.Derivative(x, model.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0)), Vec6::Zero(), xdot);
  EXPECT_NEAR(xdot[6], -p.drag[0] / p.mass, 1e-12);
}

TEST(EulerRateModel, YawDragFormsDifferByTheArmLength) {
  const VehicleParameters p = PaperTable1Parameters();
  ModelOptions with_arm;
  with_arm.yaw_drag = YawDragForm::kWithArm;
  EulerRateModel::State x = EulerRateModel::State::Zero(), a, b;
  x[11] = 1.0;
  const EulerRateModel m1(p, ModelOptions{}), m2(p, with_arm);
  const Vec4 u(p.mass * p.gravity, 0, 0, 0);
  m1.Derivative(x, m1.PrepareInput(u), Vec6::Zero(), a);
  m2.Derivative(x, m2.PrepareInput(u), Vec6::Zero(), b);
  EXPECT_NEAR(a[11], -106.0, 0.01);   // r6/I_z = 106 1/s (docs/model.md §9)
  EXPECT_NEAR(b[11], -6.625, 0.001);  // r6 l/I_z = 6.625 1/s
}

TEST(EulerRateModel, GyroscopicSignsOpposeBetweenRollAndPitch) {
  // docs/model.md §2: -(Jr/Ix) q w in roll and +(Jr/Iy) p w in pitch (physical default).
  const VehicleParameters p = PaperTable1Parameters();
  const EulerRateModel model(p, ModelOptions{});
  const Vec4 u(p.mass * p.gravity, 0, 0, 1e-6);  // yaw torque: w != 0
  const auto in = model.PrepareInput(u);
  ASSERT_NE(in.omega, 0.0);
  EulerRateModel::State x = EulerRateModel::State::Zero(), base, with_q, with_p;
  model.Derivative(x, in, Vec6::Zero(), base);
  x[10] = 0.01;
  model.Derivative(x, in, Vec6::Zero(), with_q);
  const double roll_gyro = with_q[9] - base[9];
  EXPECT_NEAR(roll_gyro, -p.rotor_inertia / p.inertia_x * 0.01 * in.omega, 1e-12);
  x.setZero();
  x[9] = 0.01;
  model.Derivative(x, in, Vec6::Zero(), with_p);
  EXPECT_NEAR(with_p[10] - base[10], p.rotor_inertia / p.inertia_y * 0.01 * in.omega, 1e-12);
}

TEST(EulerRateModel, GeneralizedForceDisturbanceIsDividedByMassAndInertia) {
  const VehicleParameters p = PaperTable1Parameters();
  ModelOptions o;
  o.disturbance_mode = DisturbanceMode::kGeneralizedForce;
  const EulerRateModel accel(p, ModelOptions{}), force(p, o);
  EulerRateModel::State x = EulerRateModel::State::Zero(), a, f;
  const Vec4 u(p.mass * p.gravity, 0, 0, 0);
  Vec6 d;
  d << 0.01, 0.02, 0.03, 1e-6, 2e-6, 3e-6;
  accel.Derivative(x, accel.PrepareInput(u), d, a);
  force.Derivative(x, force.PrepareInput(u), d, f);
  EXPECT_NEAR(a[6], 0.01, 1e-15);
  EXPECT_NEAR(f[6], 0.01 / p.mass, 1e-12);
  EXPECT_NEAR(f[9], 1e-6 / p.inertia_x, 1e-12);
  EXPECT_NEAR(f[11], 3e-6 / p.inertia_z, 1e-12);
}

TEST(Mixer, InverseInvertsTheForwardMap) {
  for (MixerPattern pattern : {MixerPattern::kSpecPlus, MixerPattern::kBouabdallah}) {
    MixerOptions o;
    o.pattern = pattern;
    const Mixer mixer(PaperTable1Parameters(), o);
    for (int trial = 0; trial < 100; ++trial) {
      const Vec4 w2(Uniform(0, 50), Uniform(0, 50), Uniform(0, 50), Uniform(0, 50));
      const Vec4 u = mixer.InputsFromSquaredSpeeds(w2);
      // The 4x4 inverse loses a few digits to the matrix's conditioning (b / a ~ 2e2).
      EXPECT_TRUE(NearMax(mixer.SquaredSpeedsFromInputs(u), w2, 1e-11));
      EXPECT_TRUE(
          NearMax(mixer.InputsFromSquaredSpeeds(mixer.SquaredSpeedsFromInputs(u)), u, 1e-12));
    }
  }
}

TEST(Mixer, SpecConventionRowsAndSignedSum) {
  const VehicleParameters p = PaperTable1Parameters();
  const Mixer mixer(p, MixerOptions{});
  // Rotor 1 alone: thrust b, roll +b, no pitch, yaw +a (docs/model.md §3).
  const Vec4 u = mixer.InputsFromSquaredSpeeds(Vec4(1, 0, 0, 0));
  EXPECT_TRUE(
      NearMax(u, Vec4(p.thrust_coefficient, p.thrust_coefficient, 0, p.torque_coefficient), 1e-18));
  EXPECT_DOUBLE_EQ(mixer.SignedSpeedSum(Vec4(1, 2, 3, 4)), -1 + 2 - 3 + 4);
  // Hover: four equal speeds sqrt(m g / 4 b) = 3.74 rad/s (docs/model.md §9).
  const Vec4 w = mixer.RotorSpeedsFromInputs(Vec4(p.mass * p.gravity, 0, 0, 0));
  EXPECT_NEAR(w[0], 3.74, 0.005);
  EXPECT_NEAR(mixer.SignedSpeedSum(w), 0.0, 1e-12);
}

TEST(Mixer, NegativeSquaresAreClampedAtZero) {
  const Mixer mixer(PaperTable1Parameters(), MixerOptions{});
  // A roll command larger than the thrust asks rotor 3 for a negative square.
  const Vec4 w2 = mixer.SquaredSpeedsFromInputs(Vec4(0.1, 0.2, 0, 0));
  EXPECT_EQ(w2[2], 0.0);
  EXPECT_GT(w2[0], 0.0);
  MixerOptions raw;
  raw.clamp_negative_squares = false;
  EXPECT_LT(Mixer(PaperTable1Parameters(), raw).SquaredSpeedsFromInputs(Vec4(0.1, 0.2, 0, 0))[2],
            0.0);
}

TEST(VehicleParameters, PresetsAreValid) {
  for (const std::string& name : VehicleParameterPresetNames()) {
    const auto p = VehicleParametersPreset(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_NO_THROW(p->Validate()) << name;
  }
  EXPECT_FALSE(VehicleParametersPreset("no-such-preset").has_value());
  const VehicleParameters t1 = PaperTable1Parameters();  // Table 1 as printed (docs/model.md §9)
  EXPECT_EQ(t1.mass, 0.0627);
  EXPECT_EQ(t1.inertia_x, 0.0569e-3);
  EXPECT_EQ(t1.thrust_coefficient, 0.0110);
}

void ExpectRejected(const VehicleParameters& p, const std::string& field) {
  try {
    p.Validate();
    FAIL() << "accepted an invalid " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(VehicleParameters, RejectsOutOfDomainValuesNamingTheField) {
  VehicleParameters p;
  p.mass = -0.06;
  ExpectRejected(p, "vehicle.mass");
  p = {};
  p.inertia_y = 0.0;
  ExpectRejected(p, "vehicle.inertia_y");
  p = {};
  p.arm_length = std::nan("");
  ExpectRejected(p, "vehicle.arm_length");
  p = {};
  p.thrust_coefficient = INFINITY;
  ExpectRejected(p, "vehicle.thrust_coefficient");
  p = {};
  p.drag[4] = -1;
  ExpectRejected(p, "vehicle.drag[4]");
}

}  // namespace
}  // namespace quadsmc
