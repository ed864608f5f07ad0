// The PX4 cascade: its pure pieces against formulas written here, its anti-windup under a
// saturation held for a long time, its rejection of a steady disturbance, and flights of the
// paper's plant.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flight_helpers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/pid_cascade.hpp"
#include "quadsmc/simulation/concepts.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::NearMax;
using testing::TimingName;
using testing::Uniform;

static_assert(ControllerModel<PidCascadeController>);

constexpr double kDeg = kPi / 180.0;
constexpr int kVelocityIntegralColumn = 0, kRateIntegralColumn = 3;

Vec3 RandomUnit() { return Vec3(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1)).normalized(); }

TEST(PidPieces, TiltLimitKeepsTheAzimuthAndCapsTheAngle) {
  const double limit = 45.0 * kDeg;
  for (int k = 0; k < 100; ++k) {
    const Vec3 z = RandomUnit();
    const Vec3 out = LimitTilt(z, std::cos(limit), std::sin(limit));
    EXPECT_NEAR(out.norm(), 1.0, 1e-15);
    const double tilt = std::acos(std::clamp(z.z(), -1.0, 1.0));
    if (tilt <= limit) {
      EXPECT_TRUE(NearMax(out, z, 0.0));
    } else {
      EXPECT_NEAR(std::acos(out.z()), limit, 1e-12);
      // Same vertical plane: the horizontal parts are parallel and point the same way.
      EXPECT_NEAR(out.x() * z.y() - out.y() * z.x(), 0.0, 1e-15);
      EXPECT_GT(out.x() * z.x() + out.y() * z.y(), 0.0);
    }
  }
}

TEST(PidPieces, AttitudeFromThrustAxisHasItAndTheHeading) {
  for (int k = 0; k < 100; ++k) {
    Vec3 z = RandomUnit();
    z.z() = std::abs(z.z()) + 0.1;
    z.normalize();
    const double yaw = Uniform(-kPi, kPi);
    const Mat3 r = AttitudeFromBodyZ(z, std::cos(yaw), std::sin(yaw));
    EXPECT_TRUE(NearMax(r.transpose() * r, Mat3::Identity(), 1e-14));
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    EXPECT_TRUE(NearMax(r.col(2), z, 1e-15));
    // x lies in the vertical plane of the heading: orthogonal to the heading's left axis.
    EXPECT_NEAR(r.col(0).dot(Vec3(-std::sin(yaw), std::cos(yaw), 0)), 0.0, 1e-14);
    EXPECT_GT(r.col(0).dot(Vec3(std::cos(yaw), std::sin(yaw), 0)), 0.0);
  }
}

TEST(PidPieces, AttitudeErrorSplitsTiltAndWeightedYaw) {
  const double w = 0.4;
  for (int k = 0; k < 50; ++k) {
    const Quat q(Eigen::AngleAxisd(Uniform(0, kPi), RandomUnit()));
    // A pure tilt about a horizontal axis of the body: the full error, whatever the weight.
    const Vec3 axis = Vec3(Uniform(-1, 1), Uniform(-1, 1), 0).normalized();
    const double a = Uniform(0.0, 2.5);
    const Quat q_tilt = q * Quat(Eigen::AngleAxisd(a, axis));
    EXPECT_TRUE(NearMax(AttitudeErrorPx4(q, q_tilt, w), 2 * std::sin(a / 2) * axis, 1e-12));
    // A pure yaw about the body's z axis: the weighted part only, 2 sin(w a / 2) e3.
    const double y = Uniform(-3.0, 3.0);
    const Quat q_yaw = q * Quat(Eigen::AngleAxisd(y, Vec3::UnitZ()));
    EXPECT_TRUE(
        NearMax(AttitudeErrorPx4(q, q_yaw, w), 2 * std::sin(w * y / 2) * Vec3::UnitZ(), 1e-12));
    // Weight 1: the full quaternion error 2 sgn(qe_w) qe_vec.
    const Quat qd(Eigen::AngleAxisd(Uniform(0, 2.5), RandomUnit()));
    const Quat qd_abs = q * qd;
    const Quat qe = q.conjugate() * qd_abs;
    EXPECT_TRUE(
        NearMax(AttitudeErrorPx4(q, qd_abs, 1.0), (qe.w() < 0 ? -2.0 : 2.0) * qe.vec(), 1e-12));
  }
}

TEST(PidPieces, TorqueAuthorityIsThatOfTheSihVehicle) {
  // A unit normalised roll torque moves each rotor by 1/sqrt(2) of 5 N at 0.2 m: 2.83 N m on
  // 0.025 kg m^2. Yaw: each rotor's 0.1 N m on 0.03 kg m^2.
  EXPECT_NEAR(kPx4SihRollAuthority, 4 * 0.2 * 5 / std::sqrt(2.0) / 0.025, 1e-12);
  EXPECT_NEAR(kPx4SihRollAuthority, 113.137, 1e-3);
  EXPECT_NEAR(kPx4SihYawAuthority, 13.333, 1e-3);
}

TEST(PidConfig, ValidateNamesTheField) {
  PidConfig c;
  c.Validate();
  c.rate_p[2] = -0.1;
  try {
    c.Validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "pid.rate_p[2]");
  }
  c = {};
  c.tilt_limit_deg = 95.0;
  EXPECT_THROW(c.Validate(), ValidationError);
  c = {};
  c.min_thrust_fraction = 0.6;  // above the hover thrust at T/W 2
  EXPECT_THROW(c.Validate(), ValidationError);
  c = {};
  c.yaw_weight = 0.0;
  EXPECT_THROW(c.Validate(), ValidationError);
}

// ---------------------------------------------------------------------------------------------
// Flights of the paper's plant.

RunResult Fly(const SimulationConfig& cfg, const PidConfig& c = {}) {
  return testing::FlyPaperPlant<PidCascadeController>(cfg, c);
}

SimulationConfig Hover(ControllerTiming timing, double duration) {
  return testing::HoverExperiment(timing, duration);
}

DisturbanceComponent Step(Axis axis, double amplitude, double start, double end = INFINITY) {
  DisturbanceComponent d;
  d.axis = axis;
  d.shape = DisturbanceShape::kStep;
  d.amplitude = amplitude;
  d.start_time = start;
  d.end_time = end;
  return d;
}

TEST(PidFlight, HoverIsAnEquilibriumUnderBothTimings) {
  // Rounding only: the hover thrust m g and level attitude are exact.
  testing::ExpectHoverIsAnEquilibrium<PidCascadeController>(1e-12);
}

TEST(PidFlight, AntiWindupFreezesTheVerticalIntegralUnderThrustSaturation) {
  // From 1 s to 21 s a downward 3 g that the thrust (T/W 2) cannot hold: the vehicle falls,
  // the thrust sits at T_max for 20 s. The vertical integral stops once the thrust saturates:
  // from 3 s on it does not move, and it never reaches its limit; every integral stays within
  // its limit.
  const PidConfig c;
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    SimulationConfig cfg = Hover(timing, 21.0);
    cfg.limits.max_position = 1e5;  // it falls about 2 km
    cfg.disturbance.components = {Step(kZ, -3.0 * cfg.plant.gravity, 1.0)};
    const RunResult r = Fly(cfg, c);
    ASSERT_TRUE(r.completed()) << r.Describe();
    double frozen = NAN;
    for (const LogRow& row : r.log) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(std::abs(row.controller[kVelocityIntegralColumn + i]), c.velocity_integral_limit);
        ASSERT_LE(std::abs(row.controller[kRateIntegralColumn + i]), c.rate_integral_limit[i]);
      }
      const double vz = row.controller[kVelocityIntegralColumn + 2];
      if (row.t < 3.0) continue;
      if (std::isnan(frozen)) frozen = vz;
      ASSERT_EQ(vz, frozen) << TimingName(timing) << " t " << row.t;
      // At the thrust limit the whole vertical thrust is saturated: u1 = T_max.
      ASSERT_NEAR(row.u[0], c.thrust_to_weight * cfg.nominal.mass * cfg.nominal.gravity, 1e-12);
    }
    std::printf("  %s: vertical integral frozen at %.4g m/s^2 (limit %.4g)\n", TimingName(timing),
                frozen, c.velocity_integral_limit);
    EXPECT_LT(std::abs(frozen), c.velocity_integral_limit);
  }
}

TEST(PidFlight, IntegralsStayWithinTheirLimitsUnderTiltSaturation) {
  // From 1 s to 21 s a sideways 2 g, beyond what the 45 deg tilt limit can hold (1 g): the
  // tilt limit is active for 20 s and the vehicle drifts 2 km. The desired tilt never exceeds
  // the limit and every integral stays within its limit; 20 s after the push ends the vehicle
  // flies back towards the point at no more than its speed limit.
  const PidConfig c;
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    SimulationConfig cfg = Hover(timing, 41.0);
    cfg.limits.max_position = 1e5;
    cfg.disturbance.components = {Step(kX, 2.0 * cfg.plant.gravity, 1.0, 21.0)};
    const RunResult r = Fly(cfg, c);
    ASSERT_TRUE(r.completed()) << r.Describe();
    for (const LogRow& row : r.log) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(std::abs(row.controller[kVelocityIntegralColumn + i]), c.velocity_integral_limit);
        ASSERT_LE(std::abs(row.controller[kRateIntegralColumn + i]), c.rate_integral_limit[i]);
      }
      const Mat3 rd = RotationFromEuler(
          EulerTrigOf(row.desired_euler[0], row.desired_euler[1], row.desired_euler[2]));
      ASSERT_LE(std::acos(rd(2, 2)), c.tilt_limit_deg * kDeg + 1e-9) << row.t;
    }
    const LogRow& end = r.log.back();
    EXPECT_LT(end.velocity[0], -0.9 * c.max_horizontal_speed);
    // Speed limit: on v_sp; the measured speed overshoots it by the velocity loop's lag only.
    EXPECT_LT(std::hypot(end.velocity[0], end.velocity[1]), 1.01 * c.max_horizontal_speed);
  }
}

TEST(PidFlight, RejectsASteadyDisturbanceWithZeroSteadyStateError) {
  // Constant pushes on all six axes from 2 s on. The velocity integral cancels the forces and
  // the rate integral the torques, so position and attitude errors go to zero: below 1e-4 over
  // the last 30 s of 180 s. The slowest mode is yaw's: the plant's yaw drag r6/I_z = 106 /s
  // (docs/model.md §2 row 6) dwarfs the yaw rate loop (P alpha_ref = 2.7 /s), and the yaw
  // error decays about as e^{-0.04 t} (1e-3 at 40 s, 2e-5 at 150 s).
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    SimulationConfig cfg = Hover(timing, 180.0);
    cfg.disturbance.components = {Step(kX, 0.5, 2.0),      Step(kY, -0.4, 2.0),
                                  Step(kZ, 0.3, 2.0),      Step(kRoll, 0.5, 2.0),
                                  Step(kPitch, -0.5, 2.0), Step(kYaw, 0.2, 2.0)};
    const RunResult r = Fly(cfg);
    ASSERT_TRUE(r.completed()) << r.Describe();
    double worst = 0.0, peak = 0.0;
    for (const LogRow& row : r.log)
      for (double e : row.error) {
        peak = std::max(peak, std::abs(e));
        if (row.t >= 150.0) worst = std::max(worst, std::abs(e));
      }
    std::printf("  %s: peak |e| %.3g, worst |e| over the last 30 s %.3g\n", TimingName(timing),
                peak, worst);
    EXPECT_GT(peak, 1e-2);  // the pushes do move it
    EXPECT_LT(worst, 1e-4);
  }
}

TEST(PidFlight, TracksTheHelixUnderBothTimings) {
  // Helix of radius 1 m at 0.5 rad/s climbing 0.2 m/s, from the origin, with velocity and
  // acceleration feed-forward. What is left is the drag the cascade does not model (0.09 m/s^2
  // at 0.54 m/s, turning with the velocity, so the integral lags it) through the soft PX4
  // loops: quasi-statically 0.09 / (1.8 * 0.95) = 5.3 cm; measured 4.1 cm after 20 s; bound
  // 6 cm.
  testing::ExpectTracksUnderBothTimings<PidCascadeController>(testing::HelixExperiment(40.0), 20.0,
                                                              0.06, "helix");
}

TEST(PidFlight, FliesThePaperFlight) {
  // The paper's 60 s flight with its disturbance (docs/model.md §10, §11) completes under both
  // timings and stays within 0.75 m of the reference after 10 s. What the feed-forward leaves:
  // the unmodelled drag at 2 m/s (0.34 m/s^2) and the disturbance (0.5 m/s^2), together
  // 0.84 m/s^2, through the soft PX4 loops: quasi-statically 0.84 / (1.8 * 0.95) = 0.49 m,
  // somewhat more at the reference's 1 rad/s (measured: 0.54 m).
  testing::ExpectTracksUnderBothTimings<PidCascadeController>(SimulationConfig{}, 10.0, 0.75,
                                                              "paper flight");
}

}  // namespace
}  // namespace quadsmc
