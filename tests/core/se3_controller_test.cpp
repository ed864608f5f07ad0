// The geometric SE(3) controller and the rotation helpers it shares with the PID cascade, checked
// against quantities the test computes itself: finite differences of the attitude error
// function, a rigid body integrated here (ideal torques, then rotors that cannot reverse), and
// flights of the paper's plant.
#include "quadsmc/control/se3_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "flight_helpers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/simulation/concepts.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::NearMax;
using testing::Uniform;

static_assert(ControllerModel<Se3Controller>);
static_assert(Se3Controller::kIntegralStates == 0);

constexpr double kDeg = kPi / 180.0;

/// R = exp(Hat(w)) by Rodrigues' formula, written here independently of the code under test.
Mat3 Exp(const Vec3& w) {
  const double a = w.norm();
  Mat3 k;
  k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  if (a < 1e-12) return Mat3::Identity() + k;
  k /= a;
  return Mat3::Identity() + std::sin(a) * k + (1.0 - std::cos(a)) * k * k;
}

Vec3 RandomUnit() {
  Vec3 v(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
  return v.normalized();
}
Mat3 RandomRotation() { return Exp(RandomUnit() * Uniform(0.0, kPi)); }

// ---------------------------------------------------------------------------------------------
// Rotation helpers (quadsmc/math/rotation.hpp).

TEST(Rotation, EulerMatrixIsTheZyxProductAndInvertsBack) {
  for (int k = 0; k < 50; ++k) {
    const Vec3 eta(Uniform(-3, 3), Uniform(-1.5, 1.5), Uniform(-3, 3));
    const Mat3 expected =
        (Eigen::AngleAxisd(eta[2], Vec3::UnitZ()) * Eigen::AngleAxisd(eta[1], Vec3::UnitY()) *
         Eigen::AngleAxisd(eta[0], Vec3::UnitX()))
            .toRotationMatrix();
    const Mat3 r = RotationFromEuler(EulerTrigOf(eta[0], eta[1], eta[2]));
    // Both are a few products of values rounded once: 1e-15 is several ulps of 1.
    EXPECT_TRUE(NearMax(r, expected, 1e-15));
    // |theta| < 1.5 rad keeps away from the gimbal lock, where the inverse loses digits.
    EXPECT_TRUE(NearMax(EulerFromRotation(r), eta, 1e-12));
  }
}

TEST(Rotation, BodyRatesAreTheVeeOfRTransposeRDot) {
  // Hat(w) = R^T R' with R' from a central difference of R(eta + s eta'): O(s^2) = 1e-10, and
  // rounding 1e-16 / s = 1e-11.
  constexpr double s = 1e-5, kTol = 1e-9;
  for (int k = 0; k < 50; ++k) {
    const Vec3 eta(Uniform(-3, 3), Uniform(-1.4, 1.4), Uniform(-3, 3));
    const Vec3 rates(Uniform(-2, 2), Uniform(-2, 2), Uniform(-2, 2));
    auto rot = [](const Vec3& e) { return RotationFromEuler(EulerTrigOf(e[0], e[1], e[2])); };
    const Mat3 rdot = (rot(eta + s * rates) - rot(eta - s * rates)) / (2 * s);
    const Mat3 w_hat = rot(eta).transpose() * rdot;
    const Vec3 w = BodyRatesFromEulerRates(EulerTrigOf(eta[0], eta[1], eta[2]), rates);
    EXPECT_TRUE(NearMax(Hat(w), w_hat, kTol));
  }
}

TEST(Rotation, QuaternionOfAMatrixRotatesLikeIt) {
  for (int k = 0; k < 200; ++k) {
    // Angles up to pi exercise every pivot of Shepperd's method.
    const Mat3 r = RandomRotation();
    const Quat q = QuaternionFromRotation(r);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_TRUE(NearMax(q.toRotationMatrix(), r, 1e-14));
  }
}

TEST(Rotation, ShortestArcTurnsOneVectorOntoTheOther) {
  for (int k = 0; k < 100; ++k) {
    const Vec3 a = RandomUnit(), b = RandomUnit();
    const Quat q = ShortestArc(a, b);
    EXPECT_TRUE(NearMax(q * a, b, 1e-14));
    // The shortest arc turns about a x b: its axis is orthogonal to both.
    EXPECT_NEAR(q.vec().dot(a), 0.0, 1e-14);
  }
  const Vec3 a = RandomUnit();
  EXPECT_TRUE(NearMax(ShortestArc(a, -a) * a, -a, 1e-14));
}

// ---------------------------------------------------------------------------------------------
// The attitude error (Lee et al. 2010, Prop. 1).

TEST(Se3Attitude, ErrorVectorIsTheGradientOfTheErrorFunction) {
  // d/de Psi(R exp(e Hat(xi)), R_d) at e = 0, central difference with step s: truncation
  // O(s^2) = 1e-12, rounding eps / s = 2e-10.
  constexpr double s = 1e-6, kTol = 1e-8;
  for (int k = 0; k < 200; ++k) {
    const Mat3 r = RandomRotation(), rd = RandomRotation();
    const Vec3 xi = RandomUnit() * Uniform(0.1, 2.0);
    const double dpsi =
        (AttitudeErrorFunction(r * Exp(s * xi), rd) - AttitudeErrorFunction(r * Exp(-s * xi), rd)) /
        (2 * s);
    EXPECT_NEAR(dpsi, AttitudeErrorVector(r, rd).dot(xi), kTol);
  }
}

TEST(Se3Attitude, ErrorFunctionIsOneMinusCosineOfTheAngle) {
  for (int k = 0; k < 50; ++k) {
    const Mat3 rd = RandomRotation();
    const Vec3 n = RandomUnit();
    const double a = Uniform(0.0, kPi);
    const Mat3 r = rd * Exp(a * n);
    EXPECT_NEAR(AttitudeErrorFunction(r, rd), 1.0 - std::cos(a), 1e-14);
    EXPECT_TRUE(NearMax(AttitudeErrorVector(r, rd), std::sin(a) * n, 1e-14));
  }
}

TEST(Se3Attitude, DesiredFrameHasThrustAxisAndHeading) {
  for (int k = 0; k < 50; ++k) {
    const Vec3 f(Uniform(-3, 3), Uniform(-3, 3), Uniform(0.2, 3));
    const double yaw = Uniform(-kPi, kPi);
    const Mat3 rd = DesiredRotation(f, yaw);
    EXPECT_TRUE(NearMax(rd.transpose() * rd, Mat3::Identity(), 1e-14));
    EXPECT_NEAR(rd.determinant(), 1.0, 1e-14);
    EXPECT_TRUE(NearMax(rd.col(2), f.normalized(), 1e-14));
    // b1d is the heading b1c projected onto the disc: b2d is orthogonal to b1c, b1d leans on it.
    const Vec3 b1c(std::cos(yaw), std::sin(yaw), 0);
    EXPECT_NEAR(rd.col(1).dot(b1c), 0.0, 1e-14);
    EXPECT_GT(rd.col(0).dot(b1c), 0.0);
  }
  EXPECT_TRUE(NearMax(DesiredRotation(Vec3::Zero(), 0.0), Mat3::Identity(), 0.0));
  EXPECT_TRUE(DesiredRotation(Vec3(1, 0, 0), 0.0).allFinite());  // thrust along the heading
}

// ---------------------------------------------------------------------------------------------
// A rigid body integrated in the test: p' = v, m v' = f R e3 - m g e3, q' = 1/2 q (0, w),
// J w' = M - w x J w, classical RK4, q renormalised after each step.

struct Body {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 w = Vec3::Zero();
};
struct BodyRate {
  Vec3 p, v;
  Eigen::Vector4d q;  // (w, x, y, z)'
  Vec3 w;
};
/// The wrench acting on the body in state `b`.
using Actuation = std::function<void(const Body& b, double& thrust, Vec3& moment)>;

BodyRate Derivative(const Body& b, const VehicleParameters& veh, const Actuation& act) {
  double f;
  Vec3 m;
  act(b, f, m);
  BodyRate d;
  const Vec3 j(veh.inertia_x, veh.inertia_y, veh.inertia_z);
  d.p = b.v;
  d.v = f / veh.mass * (b.q * Vec3::UnitZ()) - veh.gravity * Vec3::UnitZ();
  const Quat dq = b.q * Quat(0.0, b.w.x(), b.w.y(), b.w.z());
  d.q = 0.5 * Eigen::Vector4d(dq.w(), dq.x(), dq.y(), dq.z());
  d.w = (m - b.w.cross(j.cwiseProduct(b.w))).cwiseQuotient(j);
  return d;
}

Body Advance(const Body& b, const BodyRate& d, double h) {
  Body o;
  o.p = b.p + h * d.p;
  o.v = b.v + h * d.v;
  o.q =
      Quat(b.q.w() + h * d.q[0], b.q.x() + h * d.q[1], b.q.y() + h * d.q[2], b.q.z() + h * d.q[3]);
  o.w = b.w + h * d.w;
  return o;
}

void Rk4Step(Body& b, double h, const VehicleParameters& veh, const Actuation& act) {
  const BodyRate k1 = Derivative(b, veh, act);
  const BodyRate k2 = Derivative(Advance(b, k1, h / 2), veh, act);
  const BodyRate k3 = Derivative(Advance(b, k2, h / 2), veh, act);
  const BodyRate k4 = Derivative(Advance(b, k3, h), veh, act);
  BodyRate s;
  s.p = (k1.p + 2 * k2.p + 2 * k3.p + k4.p) / 6;
  s.v = (k1.v + 2 * k2.v + 2 * k3.v + k4.v) / 6;
  s.q = (k1.q + 2 * k2.q + 2 * k3.q + k4.q) / 6;
  s.w = (k1.w + 2 * k2.w + 2 * k3.w + k4.w) / 6;
  b = Advance(b, s, h);
  b.q.normalize();
}

Vec3 InertiaOf(const VehicleParameters& v) { return Vec3(v.inertia_x, v.inertia_y, v.inertia_z); }

TEST(Se3Attitude, ConvergesFrom170DegreesWithIdealTorques) {
  // Lee's almost-global attitude result needs torques free of the thrust's sign: here M acts
  // exactly. With Omega(0) = 0 the law reduces to Omega' = -k_R e_R - k_Omega Omega about a
  // fixed axis, a pendulum damped at zeta >= 1, so Psi falls monotonically.
  const VehicleParameters veh = PaperTable1Parameters();
  const Se3Config c;
  // A step of 1 ms resolves the attitude loop (omega_n = 23 rad/s): omega_n h = 0.023.
  constexpr double h = 1e-3, kDuration = 3.0;
  // Psi near 3 - tr(...) loses a few ulps of 3 per evaluation: a rise below this is rounding.
  constexpr double kPsiRounding = 1e-14;
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3 rd = RandomRotation();
    Body b;
    b.q = Quat(rd * Exp(170.0 * kDeg * RandomUnit()));
    const Actuation ideal = [&](const Body& s, double& f, Vec3& m) {
      f = veh.mass * veh.gravity;
      m = Se3AttitudeMoment(InertiaOf(veh), c.attitude_gain, c.rate_gain, s.q.toRotationMatrix(),
                            s.w, rd, Vec3::Zero(), Vec3::Zero())
              .moment;
    };
    double psi = AttitudeErrorFunction(b.q.toRotationMatrix(), rd);
    EXPECT_NEAR(psi, 1.0 - std::cos(170.0 * kDeg), 1e-12);
    for (double t = 0.0; t < kDuration; t += h) {
      Rk4Step(b, h, veh, ideal);
      const double next = AttitudeErrorFunction(b.q.toRotationMatrix(), rd);
      ASSERT_LE(next, psi + kPsiRounding) << "trial " << trial << " t " << t;
      psi = next;
    }
    EXPECT_LT(AttitudeErrorVector(b.q.toRotationMatrix(), rd).norm(), 1e-6) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------
// Rotors that cannot reverse. The plus mixer of docs/model.md §3 in rotor thrusts T_i = b s_i^2:
// u1 = T1 + T2 + T3 + T4, u2 = T1 - T3, u3 = T4 - T2, u4 = (a/b)(T1 - T2 + T3 - T4). The
// rotor thrusts come from its inverse, each clipped to [0, T_max], and act at once (no motor
// lag: RotorPy's Crazyflie, whose motors lag by 72 ms, recovers from less).

/// Thrust-to-weight ratio of the rotor-limited vehicle (T_max per rotor = 2 m g / 4), about
/// that of RotorPy's Crazyflie (4 k_eta w_max^2 / (m g) = 1.95).
constexpr double kThrustToWeight = 2.0;

std::array<double, 4> RotorThrusts(const VehicleParameters& veh, double f, const Vec3& m) {
  const double l = veh.arm_length, k = veh.torque_coefficient / veh.thrust_coefficient;
  const double t_max = kThrustToWeight * veh.mass * veh.gravity / 4.0;
  const double u2 = m.x() / l, u3 = m.y() / l, y = m.z() / k;
  const double s13 = 0.5 * (f + y), s24 = 0.5 * (f - y);
  std::array<double, 4> t = {0.5 * (s13 + u2), 0.5 * (s24 - u3), 0.5 * (s13 - u2),
                             0.5 * (s24 + u3)};
  for (double& ti : t) ti = std::clamp(ti, 0.0, t_max);
  return t;
}

void WrenchOfRotorThrusts(const VehicleParameters& veh, const std::array<double, 4>& t, double& f,
                          Vec3& m) {
  const double l = veh.arm_length, k = veh.torque_coefficient / veh.thrust_coefficient;
  f = t[0] + t[1] + t[2] + t[3];
  m = Vec3(l * (t[0] - t[2]), l * (t[3] - t[1]), k * (t[0] - t[1] + t[2] - t[3]));
}

/// Whether the SE(3) law, hovering at the origin, recovers from an initial roll [rad]: after
/// 5 s the vehicle is back within 5 cm of the point and 1 deg of level. A tumble or a fall
/// (thrust clipped to zero) ends far from both.
bool RecoversFromRoll(double roll, bool print) {
  const VehicleParameters veh = PaperTable1Parameters();
  const Se3Config c;
  const ReferenceSample ref;  // hover at the origin, yaw 0
  constexpr double h = 1e-3, kDuration = 5.0;
  Body b;
  b.q = Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
  const Actuation rotors = [&](const Body& s, double& f, Vec3& m) {
    const Se3Wrench w = Se3Law(c, veh.mass, veh.gravity, InertiaOf(veh), s.p, s.v,
                               s.q.toRotationMatrix(), s.w, ref, 1.0, 0.0);
    WrenchOfRotorThrusts(veh, RotorThrusts(veh, w.thrust, w.moment), f, m);
  };
  double lowest = 0.0;
  for (double t = 0.0; t < kDuration; t += h) {
    Rk4Step(b, h, veh, rotors);
    lowest = std::min(lowest, b.p.z());
  }
  const double tilt = std::acos(std::clamp((b.q * Vec3::UnitZ()).z(), -1.0, 1.0));
  const bool ok = b.p.norm() < 0.05 && tilt < 1.0 * kDeg;
  if (print)
    std::printf("  roll %5.1f deg: %s (end |p| = %.3g m, tilt %.3g deg, lowest z %.3g m)\n",
                roll / kDeg, ok ? "recovers" : "does not recover", b.p.norm(), tilt / kDeg, lowest);
  return ok;
}

TEST(Se3RotorLimits, LargestRecoveredRollIsMeasured) {
  // Scan in 10 deg steps up to the first failure.
  double largest = 0.0;
  for (int deg = 10; deg <= 170; deg += 10) {
    if (!RecoversFromRoll(deg * kDeg, true)) break;
    largest = deg;
  }
  std::printf("SE(3), rotors in [0, T_max], T/W %.1f: largest initial roll recovered %.0f deg\n",
              kThrustToWeight, largest);
  // Beyond 90 deg the thrust F . R e3 is negative, but one rotor pair still delivers the large
  // roll moment while the other clips to zero, so recovery reaches past 90 deg; at 170 deg
  // |e_R| = sin 170 deg is small, the negative thrust wins, every rotor clips to zero and it
  // falls. Measured: 130 deg (recovered, 2.5 m lower), 140 deg falls. The band: [100, 160] deg.
  EXPECT_GE(largest, 100.0);
  EXPECT_LE(largest, 160.0);
  EXPECT_FALSE(RecoversFromRoll(170.0 * kDeg, false));
}

// ---------------------------------------------------------------------------------------------
// Flights of the paper's plant.

TEST(Se3Flight, HoverIsAnEquilibriumUnderBothTimings) {
  // Rounding only: F = m g e3, R_d = I and the hover thrust are exact.
  testing::ExpectHoverIsAnEquilibrium<Se3Controller>(1e-12);
}

TEST(Se3Flight, TracksTheHelixUnderBothTimings) {
  // Helix of radius 1 m at 0.5 rad/s climbing 0.2 m/s, from the origin (1.4 m off the start of
  // the reference). The law does not model the plant's drag (r/m = 0.17 /s): at the helix's
  // 0.54 m/s that is 0.09 m/s^2, which the position loop (K_p = 6.5 /s^2) turns into 1.4 cm of
  // lag. After 5 s (10 time constants of that loop, poles -2 +- 1.6i /s), every axis stays within
  // 3 cm (measured: 1.1 cm).
  testing::ExpectTracksUnderBothTimings<Se3Controller>(testing::HelixExperiment(30.0), 5.0, 0.03,
                                                       "helix");
}

TEST(Se3Flight, FliesThePaperFlight) {
  // The paper's 60 s flight with its disturbance (docs/model.md §10, §11): completes under both
  // timings and stays within 15 cm of the reference after the first 5 s. Through K_p = 6.5 /s^2,
  // the disturbance's 0.5 m/s^2 costs 7.7 cm and the unmodelled drag at 2 m/s (0.34 m/s^2)
  // 5.2 cm: 12.9 cm at worst (measured: 9.6 cm).
  testing::ExpectTracksUnderBothTimings<Se3Controller>(SimulationConfig{}, 5.0, 0.15,
                                                       "paper flight");
}

TEST(Se3Config, ValidateNamesTheField) {
  Se3Config c;
  c.Validate();
  c.rate_gain = -1.0;
  try {
    c.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "se3.rate_gain");
  }
  c = {};
  c.position_gain[2] = std::nan("");
  EXPECT_THROW(c.Validate(), ValidationError);
}

}  // namespace
}  // namespace quadsmc
