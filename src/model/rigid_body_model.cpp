#include "quadsmc/model/rigid_body_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "quadsmc/model/euler_rate_coefficients.hpp"
#include "quadsmc/simulation/concepts.hpp"

namespace quadsmc {

static_assert(PlantModel<RigidBodyModel>);
static_assert(HasPostStep<RigidBodyModel>);

RigidBodyModel::RigidBodyModel(const VehicleParameters& params, const ModelOptions& options,
                               const RotorConfig& rotors, const AeroConfig& aero)
    : params_(params),
      options_(options),
      rotors_(rotors),
      aero_(aero),
      mixer_(params, options.mixer),
      torque_map_(Eigen::Matrix<double, 3, 4>::Zero()) {
  params.Validate("plant");
  rotors.Validate();
  aero.Validate();
  // Gravity sign, translational drag and disturbance gain exactly as the paper plant has them
  // (docs/model.md §2, §10), so the two models agree at small angles.
  const EulerRateCoefficients k = EulerRateCoefficientsOf(params, options);
  inv_mass_ = k.inv_mass;
  gravity_signed_ = k.gravity_signed;
  lin_drag_over_mass_ = k.lin_drag_over_mass;
  translational_disturbance_gain_ = k.disturbance_gain[0];
  disturbance_is_torque_ = options.disturbance_mode == DisturbanceMode::kGeneralizedForce;

  // u = M w^2; the paper's roll_input l/I_x, pitch_input l/I_y and yaw_input c/I_z mean the
  // torques (l u2, l u3, c u4) (docs/model.md §2, §3).
  const Mat4& m = mixer_.matrix();
  thrust_row_ = m.row(0).transpose();
  const double l = params.arm_length, c = options.yaw_input_coefficient;
  torque_map_.row(0) = l * m.row(1);
  torque_map_.row(1) = l * m.row(2);
  torque_map_.row(2) = c * m.row(3);
  torque_map_scale_ = Vec3(l, l, c);
  // The paper's rotational drag torques r_4 l p, r_5 l q and r_6 r (or r_6 l r, docs/model.md
  // §13 item 4) on the body rates.
  rot_drag_ = Vec3(params.drag[3] * l, params.drag[4] * l,
                   params.drag[5] * (options.yaw_drag == YawDragForm::kWithArm ? l : 1.0));

  inertia_ = params.InertiaMatrix();
  inverse_inertia_ = inertia_.inverse();

  first_order_ = rotors.dynamics == RotorDynamics::kFirstOrder;
  inv_time_constant_ = 1.0 / rotors.time_constant;
  gyroscopic_ = rotors.gyroscopic;
  rotor_inertia_ = params.rotor_inertia;
  speed_min_ = rotors.speed_min;
  speed_max_ = rotors.speed_max;

  body_drag_ = aero.body_drag;
  rotor_drag_ = Vec3(aero.rotor_drag_xy, aero.rotor_drag_xy, aero.rotor_drag_z);
  has_body_drag_ = !aero.body_drag.isZero(0.0);
  has_rotor_drag_ = aero.rotor_drag_xy != 0.0 || aero.rotor_drag_z != 0.0;
  // The "+" layout of docs/model.md §3 (rotor 1 on +y, 2 on +x, 3 on -y, 4 on -x); every mixer
  // pattern, a custom one included, places the hubs there.
  rotor_position_ = {Vec3(0, l, 0), Vec3(l, 0, 0), Vec3(0, -l, 0), Vec3(-l, 0, 0)};

  const Vec4 hover = mixer_.inverse() * Vec4(params.mass * params.gravity, 0, 0, 0);
  hover_speeds_ = hover.cwiseMax(0.0).cwiseSqrt().cwiseMax(speed_min_).cwiseMin(speed_max_);
}

RigidBodyModel::Input RigidBodyModel::PrepareInput(const Vec4& u) const {
  Input in;
  in.u = u;
  const Vec4 squares = mixer_.inverse() * u;
  // Without the mixer's clamp (docs/model.md §3) ideal rotors reverse: a negative square is
  // realised as asked, as the paper's model applies any u. Lagging rotors never reverse.
  const bool reversible = !first_order_ && !options_.mixer.clamp_negative_squares;
  bool clipped = false;
  for (int i = 0; i < 4; ++i) {
    const bool negative = squares[i] < 0.0 || !(squares[i] >= 0.0);
    // A negative square asks for thrust a rotor cannot give: clipped at its lowest speed too.
    const bool below = reversible ? !negative && squares[i] < speed_min_ * speed_min_
                                  : negative || squares[i] < speed_min_ * speed_min_;
    in.saturated[i] = below || squares[i] > speed_max_ * speed_max_;
    in.commanded_speeds[i] =
        math::Clamp(math::Sqrt(std::max(squares[i], 0.0)), speed_min_, speed_max_);
    clipped = clipped || in.saturated[i];
  }
  if (clipped) {
    Vec4 realised = in.commanded_speeds.cwiseProduct(in.commanded_speeds);
    for (int i = 0; i < 4; ++i)
      if (reversible && squares[i] < 0.0) realised[i] = squares[i];
    in.thrust = thrust_row_.dot(realised);
    in.torque = torque_map_ * realised;
  } else {
    in.thrust = u[0];
    in.torque = Vec3(torque_map_scale_[0] * u[1], torque_map_scale_[1] * u[2],
                     torque_map_scale_[2] * u[3]);
  }
  return in;
}

VehicleMeasurement RigidBodyModel::Measure(const State& x) const {
  const Vec3 euler = EulerFromRotation(RotationOf(x));
  VehicleMeasurement m =
      VehicleMeasurement::Of(x.segment<3>(0), x.segment<3>(3), euler, Vec3::Zero());
  // eta' = W(eta)^-1 omega, the inverse of BodyRatesFromEulerRates.
  const EulerTrig& e = m.trig;
  const double p = x[10], q = x[11], r = x[12];
  const double s = e.sin_phi * q + e.cos_phi * r;
  m.euler_rates =
      Vec3(p + s * e.sin_theta / e.cos_theta, e.cos_phi * q - e.sin_phi * r, s / e.cos_theta);
  return m;
}

RigidBodyModel::State RigidBodyModel::StateFrom(const InitialCondition& c) const {
  const EulerTrig e = EulerTrigOf(c.euler[0], c.euler[1], c.euler[2]);
  const Quat q = QuaternionFromRotation(RotationFromEuler(e));
  const Vec3 omega = c.body_rates ? *c.body_rates : BodyRatesFromEulerRates(e, c.euler_rates);
  const Vec4 speeds = c.rotor_speeds ? *c.rotor_speeds : hover_speeds_;
  State x;
  x << c.position, c.velocity, q.w(), q.x(), q.y(), q.z(), omega, speeds;
  return x;
}

Divergence RigidBodyModel::Check(const State& x, const DivergenceLimits& limits) {
  for (int i = 0; i < kStateSize; ++i)
    if (!std::isfinite(x[i])) return {DivergenceReason::kNonFiniteState, kStateNames[i], x[i], 0.0};
  // Roll and pitch of EulerFromRotation from the quaternion's third row of R.
  const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const double r20 = 2.0 * (qx * qz - qw * qy), r21 = 2.0 * (qy * qz + qw * qx);
  const double r22 = 1.0 - 2.0 * (qx * qx + qy * qy);
  const double phi = math::Atan2(r21, r22);
  if (std::abs(phi) > limits.max_tilt)
    return {DivergenceReason::kAttitudeLimit, "phi", phi, limits.max_tilt};
  const double theta = math::Atan2(-r20, math::Sqrt(r21 * r21 + r22 * r22));
  if (std::abs(theta) > limits.max_tilt)
    return {DivergenceReason::kAttitudeLimit, "theta", theta, limits.max_tilt};
  for (int i = 0; i < 3; ++i)
    if (std::abs(x[i]) > limits.max_position)
      return {DivergenceReason::kPositionLimit, kStateNames[i], x[i], limits.max_position};
  return {};
}

}  // namespace quadsmc
