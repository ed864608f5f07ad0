#include "quadsmc/control/se3_controller.hpp"

#include "quadsmc/common/validation.hpp"

namespace quadsmc {

void Se3Config::Validate() const {
  const std::string p = name.empty() ? std::string("se3") : name;
  for (int i = 0; i < 3; ++i) {
    RequirePositive(p + ".position_gain[" + std::to_string(i) + "]", position_gain[i]);
    RequirePositive(p + ".velocity_gain[" + std::to_string(i) + "]", velocity_gain[i]);
  }
  RequirePositive(p + ".attitude_gain", attitude_gain);
  RequirePositive(p + ".rate_gain", rate_gain);
}

Mat3 DesiredRotation(const Vec3& force, double cos_yaw, double sin_yaw) {
  // Below these squared norms a direction is lost in rounding (F in N, b3d x b1c of unit
  // vectors): the fallbacks keep R_d a rotation instead of NaN.
  constexpr double kTinyForceSquared = 1e-24, kParallelSquared = 1e-20;
  const double f2 = force.squaredNorm();
  const Vec3 b3 = f2 > kTinyForceSquared ? Vec3(force / math::Sqrt(f2)) : Vec3::UnitZ();
  Vec3 b2 = b3.cross(Vec3(cos_yaw, sin_yaw, 0.0));
  double n2 = b2.squaredNorm();
  if (n2 < kParallelSquared) {  // b3d along the heading: b1d from the left axis
    const Vec3 b1 = Vec3(-sin_yaw, cos_yaw, 0.0).cross(b3);
    b2 = b3.cross(b1);
    n2 = b2.squaredNorm();
  }
  b2 /= math::Sqrt(n2);
  Mat3 rd;
  rd.col(0) = b2.cross(b3);
  rd.col(1) = b2;
  rd.col(2) = b3;
  return rd;
}

Se3AttitudeResult Se3AttitudeMoment(const Vec3& inertia, double attitude_gain, double rate_gain,
                                    const Mat3& r, const Vec3& omega, const Mat3& rd,
                                    const Vec3& omega_d, const Vec3& omega_d_dot) {
  Se3AttitudeResult a;
  const Mat3 rt_rd = r.transpose() * rd;
  a.e_R = AttitudeErrorVector(r, rd);
  const Vec3 omega_d_body = rt_rd * omega_d;  // Omega_d in the body frame
  a.e_Omega = omega - omega_d_body;
  const Vec3 j_omega = inertia.cwiseProduct(omega);
  const Vec3 alpha = -attitude_gain * a.e_R - rate_gain * a.e_Omega -
                     (omega.cross(omega_d_body) - rt_rd * omega_d_dot);
  a.moment = inertia.cwiseProduct(alpha) + omega.cross(j_omega);
  return a;
}

Se3Wrench Se3Law(const Se3Config& c, double mass, double gravity, const Vec3& inertia,
                 const Vec3& position, const Vec3& velocity, const Mat3& r, const Vec3& omega,
                 const ReferenceSample& ref, double cos_yaw, double sin_yaw) {
  Se3Wrench w;
  Se3Telemetry& tel = w.telemetry;
  tel.e_x = position - ref.position;
  tel.e_v = velocity - ref.velocity;
  tel.force =
      mass * (-c.position_gain.cwiseProduct(tel.e_x) - c.velocity_gain.cwiseProduct(tel.e_v) +
              ref.acceleration + gravity * Vec3::UnitZ());
  w.thrust = tel.force.dot(r.col(2));
  const Mat3 rd = DesiredRotation(tel.force, cos_yaw, sin_yaw);
  const Vec3 omega_d = ref.yaw_rate * rd.row(2).transpose();  // R_d^T e3 psi_d'
  const Vec3 omega_d_dot = ref.yaw_acceleration * rd.row(2).transpose();
  const Se3AttitudeResult a =
      Se3AttitudeMoment(inertia, c.attitude_gain, c.rate_gain, r, omega, rd, omega_d, omega_d_dot);
  w.moment = a.moment;
  tel.e_R = a.e_R;
  tel.e_Omega = a.e_Omega;
  tel.psi = AttitudeErrorFunction(r, rd);
  tel.desired_euler = EulerFromRotation(rd);
  return w;
}

Se3Controller::Se3Controller(const Se3Config& config, const VehicleParameters& nominal,
                             double yaw_input_coefficient)
    : config_(config),
      mass_(nominal.mass),
      gravity_(nominal.gravity),
      inertia_(nominal.inertia_x, nominal.inertia_y, nominal.inertia_z),
      inv_arm_(1.0 / nominal.arm_length),
      inv_yaw_input_(1.0 / yaw_input_coefficient) {}

void Se3Controller::Evaluate(double, const VehicleMeasurement& m, const ReferenceSample& ref,
                             const Integral&, Se3Output& out) const {
  const Mat3 r = RotationFromEuler(m.trig);
  const Vec3 omega = BodyRatesFromEulerRates(m.trig, m.euler_rates);
  const Se3Wrench w = Se3Law(config_, mass_, gravity_, inertia_, m.position, m.velocity, r, omega,
                             ref, math::Cos(ref.yaw), math::Sin(ref.yaw));
  // docs/model.md §2: roll and pitch torques are l u2 and l u3, the yaw torque c u4.
  out.u =
      Vec4(w.thrust, w.moment[0] * inv_arm_, w.moment[1] * inv_arm_, w.moment[2] * inv_yaw_input_);
  out.telemetry = w.telemetry;
}

void Se3Controller::SampledStep(double t, double, const VehicleMeasurement& m,
                                const ReferenceSample& ref, Se3Output& out) {
  Evaluate(t, m, ref, Integral(), out);
}

}  // namespace quadsmc
