#include "quadsmc/control/pid_cascade.hpp"

#include <string>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {

namespace {

void RequireVec3(const std::string& field, const Vec3& v, bool strictly_positive) {
  for (int i = 0; i < 3; ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    if (strictly_positive)
      RequirePositive(f, v[i]);
    else
      RequireNonNegative(f, v[i]);
  }
}

/// Below this squared norm a vector has no direction at double precision (unit-free: used on
/// unit vectors and on accelerations of order g).
constexpr double kTinySquared = 1e-24;

}  // namespace

void PidConfig::Validate() const {
  const std::string p = name.empty() ? std::string("pid") : name;
  RequireVec3(p + ".position_gain", position_gain, true);
  RequireVec3(p + ".velocity_p", velocity_p, true);
  RequireVec3(p + ".velocity_i", velocity_i, false);
  RequireVec3(p + ".velocity_d", velocity_d, false);
  RequirePositive(p + ".velocity_integral_limit", velocity_integral_limit);
  RequirePositive(p + ".max_horizontal_speed", max_horizontal_speed);
  RequirePositive(p + ".max_climb_rate", max_climb_rate);
  RequirePositive(p + ".max_descent_rate", max_descent_rate);
  RequireOpenInterval(p + ".tilt_limit_deg", tilt_limit_deg, 0.0, 90.0);
  RequireFinite(p + ".thrust_to_weight", thrust_to_weight);
  if (!(thrust_to_weight > 1.0))
    throw ValidationError(p + ".thrust_to_weight", FormatDouble(thrust_to_weight),
                          "> 1 (the vehicle must lift itself)");
  RequireFinite(p + ".min_thrust_fraction", min_thrust_fraction);
  if (!(min_thrust_fraction >= 0.0 && min_thrust_fraction * thrust_to_weight < 1.0))
    throw ValidationError(p + ".min_thrust_fraction", FormatDouble(min_thrust_fraction),
                          "in [0, 1/thrust_to_weight) (below the hover thrust)");
  RequireFinite(p + ".horizontal_thrust_margin", horizontal_thrust_margin);
  if (!(horizontal_thrust_margin >= 0.0 && horizontal_thrust_margin < 1.0))
    throw ValidationError(p + ".horizontal_thrust_margin", FormatDouble(horizontal_thrust_margin),
                          "in [0, 1)");
  RequireVec3(p + ".attitude_gain", attitude_gain, true);
  RequireFinite(p + ".yaw_weight", yaw_weight);
  if (!(yaw_weight > 0.0 && yaw_weight <= 1.0))
    throw ValidationError(p + ".yaw_weight", FormatDouble(yaw_weight), "in (0, 1]");
  RequireVec3(p + ".rate_limit_deg_s", rate_limit_deg_s, true);
  RequireVec3(p + ".rate_p", rate_p, false);
  RequireVec3(p + ".rate_i", rate_i, false);
  RequireVec3(p + ".rate_d", rate_d, false);
  RequireVec3(p + ".rate_integral_limit", rate_integral_limit, true);
  RequireVec3(p + ".torque_authority", torque_authority, true);
}

Vec3 LimitTilt(const Vec3& body_z, double cos_max, double sin_max) {
  const double c = body_z.z();
  if (c >= cos_max) return body_z;
  Vec3 rejection(body_z.x(), body_z.y(), 0.0);  // body_z - (body_z . e3) e3
  const double n2 = rejection.squaredNorm();
  if (n2 < kTinySquared) {  // straight down: PX4 tilts towards +x
    rejection = Vec3::UnitX();
  } else {
    rejection /= math::Sqrt(n2);
  }
  return cos_max * Vec3::UnitZ() + sin_max * rejection;
}

Mat3 AttitudeFromBodyZ(const Vec3& body_z, double cos_yaw, double sin_yaw) {
  Vec3 x = Vec3(-sin_yaw, cos_yaw, 0.0).cross(body_z);
  if (body_z.z() < 0.0) x = -x;  // keep the nose to the front while inverted
  // A horizontal thrust axis leaves the heading undefined: PX4 points x up.
  if (math::Abs(body_z.z()) < 1e-6) x = Vec3::UnitZ();
  x /= math::Sqrt(x.squaredNorm());
  Mat3 r;
  r.col(0) = x;
  r.col(1) = body_z.cross(x);
  r.col(2) = body_z;
  return r;
}

Vec3 AttitudeErrorPx4(const Quat& q, const Quat& qd, double yaw_weight) {
  // Reduced attitude: the shortest turn of the measured thrust axis onto the desired one,
  // applied in the world frame to q.
  const Vec3 ez = q.toRotationMatrix().col(2), ezd = qd.toRotationMatrix().col(2);
  Quat qd_red = ShortestArc(ez, ezd);
  // PX4's corner case (thrust axes opposite): the full attitude, which then commands no yaw.
  constexpr double kOpposite = 1.0 - 1e-5;
  if (math::Abs(qd_red.x()) > kOpposite || math::Abs(qd_red.y()) > kOpposite) {
    qd_red = qd;
  } else {
    qd_red = qd_red * q;
  }
  // The remaining rotation is about the desired thrust axis: keep yaw_weight of its angle.
  // PX4 writes cos(w acos(qm_w)), sin(w asin(qm_z)); with qm_w >= 0 both equal the half angle
  // atan2(qm_z, qm_w).
  const Quat q_mix = Canonical(qd_red.conjugate() * qd);
  const double half = yaw_weight * math::Atan2(q_mix.z(), q_mix.w());
  const Quat qd_mixed = qd_red * Quat(math::Cos(half), 0.0, 0.0, math::Sin(half));
  const Quat qe = Canonical(q.conjugate() * qd_mixed);
  return 2.0 * qe.vec();
}

PidCascadeController::PidCascadeController(const PidConfig& config,
                                           const VehicleParameters& nominal,
                                           double yaw_input_coefficient)
    : config_(config), mass_(nominal.mass), gravity_(nominal.gravity) {
  // docs/model.md §2: roll and pitch torques are l u2 and l u3, the yaw torque c u4.
  const Vec3 inertia(nominal.inertia_x, nominal.inertia_y, nominal.inertia_z);
  const Vec3 input_arm(nominal.arm_length, nominal.arm_length, yaw_input_coefficient);
  torque_scale_ = inertia.cwiseProduct(config.torque_authority).cwiseQuotient(input_arm);
  const double tilt = config.tilt_limit_deg * kPi / 180.0;
  cos_tilt_ = math::Cos(tilt);
  sin_tilt_ = math::Sin(tilt);
  max_thrust_ = config.thrust_to_weight * mass_ * gravity_;
  min_thrust_ = config.min_thrust_fraction * max_thrust_;
  xy_margin_ = config.horizontal_thrust_margin * max_thrust_;
  attitude_gain_ = config.attitude_gain;
  attitude_gain_[2] /= config.yaw_weight;  // PX4: the yaw weight would otherwise scale yaw down
  rate_limit_ = config.rate_limit_deg_s * (kPi / 180.0);
  integral_limit_ << Vec3::Constant(config.velocity_integral_limit), config.rate_integral_limit;
  Reset();
}

void PidCascadeController::Reset() {
  primed_ = false;
  t_mem_ = 0.0;
  velocity_mem_.setZero();
  rates_mem_.setZero();
  integral_.setZero();
}

namespace {

/// z' for one axis with conditional integration: none while z sits at its limit and z' would
/// push it further.
inline double ConditionalRate(double z, double rate, double limit) {
  return (z >= limit && rate > 0.0) || (z <= -limit && rate < 0.0) ? 0.0 : rate;
}

}  // namespace

void PidCascadeController::Evaluate(double t, const VehicleMeasurement& m,
                                    const ReferenceSample& ref, const Vec6& integral,
                                    PidOutput& out) const {
  const PidConfig& c = config_;
  PidTelemetry& tel = out.telemetry;
  tel.velocity = m.velocity;
  tel.body_rates = BodyRatesFromEulerRates(m.trig, m.euler_rates);
  // Backward differences since the last committed major step (0 before the first).
  const double dt = t - t_mem_;
  const bool differentiate = primed_ && dt > 0.0;
  const Vec3 accel = differentiate ? Vec3((m.velocity - velocity_mem_) / dt) : Vec3::Zero();
  const Vec3 angular_accel =
      differentiate ? Vec3((tel.body_rates - rates_mem_) / dt) : Vec3::Zero();
  Vec6 z;  // the integral states as used: within their limits
  for (int i = 0; i < 6; ++i)
    z[i] = math::Clamp(integral[i], -integral_limit_[i], integral_limit_[i]);
  tel.velocity_integral = z.head<3>();
  tel.rate_integral = z.tail<3>();

  // Position P with velocity feed-forward, then PX4's velocity limits.
  Vec3 vsp = c.position_gain.cwiseProduct(ref.position - m.position) + ref.velocity;
  const double vxy2 = vsp.head<2>().squaredNorm();
  if (vxy2 > c.max_horizontal_speed * c.max_horizontal_speed)
    vsp.head<2>() *= c.max_horizontal_speed / math::Sqrt(vxy2);
  vsp.z() = math::Clamp(vsp.z(), -c.max_descent_rate, c.max_climb_rate);
  tel.velocity_setpoint = vsp;

  // Velocity PID, D on the measured acceleration, acceleration feed-forward.
  Vec3 ev = vsp - m.velocity;
  const Vec3 asp = ref.acceleration + c.velocity_p.cwiseProduct(ev) + tel.velocity_integral -
                   c.velocity_d.cwiseProduct(accel);
  tel.acceleration_setpoint = asp;

  // Acceleration -> thrust vector [N] (PositionControl::_accelerationControl): the thrust axis
  // along the specific force, tilt-limited; the vertical thrust m (g + a_z) kept by the
  // projection; at least the minimum thrust.
  Vec3 body_z(asp.x(), asp.y(), gravity_ + asp.z());
  const double bz2 = body_z.squaredNorm();
  body_z = bz2 > kTinySquared ? Vec3(body_z / math::Sqrt(bz2)) : Vec3::UnitZ();
  body_z = LimitTilt(body_z, cos_tilt_, sin_tilt_);
  const double collective = math::Max(mass_ * (gravity_ + asp.z()) / body_z.z(), min_thrust_);
  Vec3 thrust = body_z * collective;

  // Vertical anti-windup: no integration that would push a saturated thrust further.
  if ((thrust.z() <= min_thrust_ && ev.z() <= 0.0) || (thrust.z() >= max_thrust_ && ev.z() >= 0.0))
    ev.z() = 0.0;

  // Thrust limits with vertical priority, keeping a horizontal margin.
  const double txy = math::Sqrt(thrust.head<2>().squaredNorm());
  const double allocated_xy = txy < xy_margin_ ? txy : xy_margin_;
  const double tz_max2 = max_thrust_ * max_thrust_ - allocated_xy * allocated_xy;
  const double tz_max = math::Sqrt(tz_max2);  // > 0: the margin is below T_max
  if (thrust.z() > tz_max) thrust.z() = tz_max;
  const double txy_max2 = max_thrust_ * max_thrust_ - thrust.z() * thrust.z();
  const double txy_max = txy_max2 > 0.0 ? math::Sqrt(txy_max2) : 0.0;
  if (txy > txy_max) thrust.head<2>() *= txy_max / txy;

  // Horizontal tracking anti-windup (Rundqwist): while the produced acceleration falls short of
  // the setpoint, feed the shortfall back into the integrator with gain 2 / K_p. PX4 uses the
  // x gain for both axes; per axis is the same with equal gains.
  const Eigen::Vector2d a_xy = asp.head<2>();
  const Eigen::Vector2d a_produced = thrust.head<2>() / mass_;
  const Eigen::Vector2d a_limited =
      a_xy.squaredNorm() > a_produced.squaredNorm() ? a_produced : a_xy;
  for (int i = 0; i < 2; ++i) ev[i] -= 2.0 / c.velocity_p[i] * (a_xy[i] - a_limited[i]);

  // Attitude setpoint (ControlMath::thrustToAttitude) and the collective thrust.
  const double t2 = thrust.squaredNorm();
  const double u1 = math::Sqrt(t2);
  const Vec3 thrust_axis = t2 > kTinySquared ? Vec3(thrust / u1) : Vec3::UnitZ();
  const Mat3 rd = AttitudeFromBodyZ(thrust_axis, math::Cos(ref.yaw), math::Sin(ref.yaw));
  tel.desired_euler = EulerFromRotation(rd);

  // Attitude P on the quaternion error, yaw-rate feed-forward about the world vertical, rate
  // limits (AttitudeControl::update).
  const Mat3 r = RotationFromEuler(m.trig);
  const Quat q = QuaternionFromRotation(r);
  const Quat qd = QuaternionFromRotation(rd);
  tel.attitude_error = AttitudeErrorPx4(q, qd, c.yaw_weight);
  Vec3 wsp = attitude_gain_.cwiseProduct(tel.attitude_error) +
             ref.yaw_rate * r.row(2).transpose();  // R^T e3 psi_d'
  for (int i = 0; i < 3; ++i) wsp[i] = math::Clamp(wsp[i], -rate_limit_[i], rate_limit_[i]);
  tel.rate_setpoint = wsp;

  // Rate PID, D on the measured angular acceleration (RateControl::update), normalised torque.
  const Vec3 ew = wsp - tel.body_rates;
  const Vec3 torque_n =
      c.rate_p.cwiseProduct(ew) + tel.rate_integral - c.rate_d.cwiseProduct(angular_accel);
  out.u = Vec4(u1, torque_n[0] * torque_scale_[0], torque_n[1] * torque_scale_[1],
               torque_n[2] * torque_scale_[2]);

  // Integral rates. The rate integrator's I factor reduces the gain at large rate errors (PX4:
  // 1 - (e / 400 deg/s)^2, at least 0), against the bounce-back after a flip.
  constexpr double kIFactorRate = 400.0 * kPi / 180.0;
  for (int i = 0; i < 3; ++i) {
    const double f = ew[i] / kIFactorRate;
    const double i_factor = math::Max(0.0, 1.0 - f * f);
    out.integral_rate[i] =
        ConditionalRate(integral[i], c.velocity_i[i] * ev[i], integral_limit_[i]);
    out.integral_rate[3 + i] =
        ConditionalRate(integral[3 + i], i_factor * c.rate_i[i] * ew[i], integral_limit_[3 + i]);
  }
}

void PidCascadeController::CommitMajorStep(double t, const PidOutput& out) {
  primed_ = true;
  t_mem_ = t;
  velocity_mem_ = out.telemetry.velocity;
  rates_mem_ = out.telemetry.body_rates;
}

void PidCascadeController::SampledStep(double t, double control_period, const VehicleMeasurement& m,
                                       const ReferenceSample& ref, PidOutput& out) {
  Evaluate(t, m, ref, integral_, out);
  CommitMajorStep(t, out);
  // Forward Euler after use, clamped to the limits; committed only when finite (PX4 habit).
  Vec6 next = integral_ + control_period * out.integral_rate;
  for (int i = 0; i < 6; ++i)
    next[i] = math::Clamp(next[i], -integral_limit_[i], integral_limit_[i]);
  if (next.allFinite()) integral_ = next;
}

}  // namespace quadsmc
