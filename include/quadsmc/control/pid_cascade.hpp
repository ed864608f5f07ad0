#pragma once
/// @file The PX4 multicopter cascade (PX4 `mc_pos_control/PositionControl`,
/// `mc_att_control/AttitudeControl`, `lib/rate_control/RateControl`), in the world frame of
/// docs/model.md §1 (z up) instead of PX4's NED, in physical units.
///
/// position P -> velocity setpoint -> velocity PID -> acceleration setpoint -> thrust vector
/// (tilt limit, thrust limits with vertical priority, anti-windup) -> attitude setpoint ->
/// attitude P on the quaternion error (reduced attitude and yaw weight) -> body-rate setpoint ->
/// rate PID (D on the measured rate, integrator limit) -> normalised torque -> physical torque.
///
/// Units. The velocity loop works in m/s^2 per m/s, so its gains carry over physically:
/// thrust = m (a_sp + g e3) projected on the attitude setpoint (PX4 divides by the hover thrust
/// instead, the same thing when thrust is linear in the command). The rate loop outputs PX4's
/// normalised torque tau_n; the physical torque is tau = J alpha_ref tau_n (per axis), with
/// alpha_ref the angular acceleration that tau_n = 1 gives PX4's SIH reference quadrotor, for
/// which the default gains are tuned (PidConfig::torque_authority). So every vehicle flies the
/// loop dynamics of that reference vehicle, whatever its size.

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/math/rotation.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc {

/// PX4's SIH quadrotor (mass 1 kg, I = (0.025, 0.025, 0.03) kg m^2, T_max = 5 N per rotor,
/// Q_max = 0.1 N m per rotor, moment arm L = 0.2 m): the angular acceleration of a unit
/// normalised torque. PX4 normalises the allocation matrix so that a unit roll or pitch torque
/// moves each of the four rotors by 1/sqrt(2) of its range and a unit yaw torque by its whole
/// range: tau_x = 4 L T_max / sqrt(2) = 2.83 N m, tau_z = 4 Q_max = 0.4 N m.
inline constexpr double kPx4SihRollAuthority = 4.0 * 0.2 * 5.0 / 1.4142135623730951 / 0.025;
inline constexpr double kPx4SihYawAuthority = 4.0 * 0.1 / 0.03;

/// Gains and limits of the PX4 cascade. Defaults: PX4's parameters (name in brackets).
struct PidConfig {
  std::string name = "pid";
  /// [MPC_XY_P, MPC_XY_P, MPC_Z_P] [1/s]: v_sp = K (p_d - p) + v_d.
  Vec3 position_gain = Vec3(0.95, 0.95, 1.0);
  Vec3 velocity_p = Vec3(1.8, 1.8, 4.0);  ///< [MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC] [1/s]
  Vec3 velocity_i = Vec3(0.4, 0.4, 2.0);  ///< [MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC] [1/s^2]
  Vec3 velocity_d = Vec3(0.2, 0.2, 0.0);  ///< [MPC_XY_VEL_D_ACC, MPC_Z_VEL_D_ACC] [-]
  /// |velocity integral| <= this on each axis [m/s^2] (PX4 clamps its vertical one to 1 g).
  double velocity_integral_limit = 9.80665;
  double max_horizontal_speed = 12.0;  ///< [MPC_XY_VEL_MAX] [m/s], |v_sp| horizontally
  double max_climb_rate = 3.0;         ///< [MPC_Z_VEL_MAX_UP] [m/s]
  double max_descent_rate = 1.5;       ///< [MPC_Z_VEL_MAX_DN] [m/s]
  double tilt_limit_deg = 45.0;        ///< [MPC_TILTMAX_AIR] [deg], in (0, 90)
  /// Maximum thrust over weight, T_max / (m g): 2 is PX4's hover thrust MPC_THR_HOVER = 0.5.
  double thrust_to_weight = 2.0;
  double min_thrust_fraction = 0.12;                  ///< [MPC_THR_MIN] of T_max
  double horizontal_thrust_margin = 0.3;              ///< [MPC_THR_XY_MARG] of T_max kept for x, y
  Vec3 attitude_gain = Vec3(4.0, 4.0, 2.8);           ///< [MC_ROLL_P, MC_PITCH_P, MC_YAW_P] [1/s]
  double yaw_weight = 0.4;                            ///< [MC_YAW_WEIGHT] in (0, 1]
  Vec3 rate_limit_deg_s = Vec3(220.0, 220.0, 200.0);  ///< [MC_*RATE_MAX] [deg/s]
  Vec3 rate_p = Vec3(0.15, 0.15, 0.2);    ///< [MC_ROLLRATE_P, ...] [s/rad], normalised torque
  Vec3 rate_i = Vec3(0.2, 0.2, 0.1);      ///< [MC_ROLLRATE_I, ...] [1/rad]
  Vec3 rate_d = Vec3(0.003, 0.003, 0.0);  ///< [MC_ROLLRATE_D, ...] [s^2/rad]
  Vec3 rate_integral_limit = Vec3(0.3, 0.3, 0.3);  ///< [MC_RR_INT_LIM, ...] normalised torque
  /// alpha_ref [rad/s^2]: tau = J alpha_ref tau_n (file comment, kPx4SihRollAuthority).
  Vec3 torque_authority = Vec3(kPx4SihRollAuthority, kPx4SihRollAuthority, kPx4SihYawAuthority);

  /// Throws ValidationError naming "<name>.<field>" (e.g. "pid.rate_p[2]"): gains finite and
  /// >= 0 (position, velocity P and attitude gains > 0), limits > 0, tilt limit in (0, 90) deg,
  /// thrust_to_weight > 1, min_thrust_fraction in [0, 1/thrust_to_weight), margin in [0, 1),
  /// yaw weight in (0, 1].
  void Validate() const;
};

/// body_z tilted at most acos(cos_max) from the world vertical (PX4 ControlMath::limitTilt):
/// beyond it, the vector of that tilt in the same vertical plane. `body_z` is a unit vector.
Vec3 LimitTilt(const Vec3& body_z, double cos_max, double sin_max);

/// The attitude whose body z is the unit vector `body_z` and whose x axis points along the
/// heading yaw (PX4 ControlMath::bodyzToAttitude): x = (-sin yaw, cos yaw, 0) x z normalised,
/// y = z x x, x flipped when z points down.
Mat3 AttitudeFromBodyZ(const Vec3& body_z, double cos_yaw, double sin_yaw);

/// PX4's attitude error: the reduced attitude (the shortest turn of the thrust axis) completed
/// by a fraction yaw_weight of the remaining yaw, then e = 2 sgn(qe_w) qe_vec with qe = q^-1 qd.
/// Body frame, [rad] for small errors.
Vec3 AttitudeErrorPx4(const Quat& q, const Quat& qd, double yaw_weight);

/// What one evaluation reports (logged every step) and what the memories commit.
struct PidTelemetry {
  Vec3 velocity_integral = Vec3::Zero();      ///< the clamped integral used [m/s^2]
  Vec3 rate_integral = Vec3::Zero();          ///< the clamped integral used [normalised torque]
  Vec3 attitude_error = Vec3::Zero();         ///< e of AttitudeErrorPx4 [rad]
  Vec3 rate_setpoint = Vec3::Zero();          ///< w_sp [rad/s], body frame
  Vec3 velocity_setpoint = Vec3::Zero();      ///< v_sp [m/s]
  Vec3 acceleration_setpoint = Vec3::Zero();  ///< a_sp [m/s^2] before the limits
  Vec3 desired_euler = Vec3::Zero();          ///< Z-Y-X Euler angles of the setpoint [rad]
  Vec3 velocity = Vec3::Zero();               ///< measured v [m/s] (differentiated)
  Vec3 body_rates = Vec3::Zero();             ///< measured w [rad/s] (differentiated)
};

struct PidOutput {
  Vec4 u = Vec4::Zero();  ///< u1 [N], u2 [N], u3 [N], u4 [N m] (docs/model.md §2)
  /// Rates of the integral states (velocity integral, rate integral): zero on an axis whose
  /// integral sits at its limit and would grow past it (conditional integration).
  Vec6 integral_rate = Vec6::Zero();
  PidTelemetry telemetry;
};

/// The PX4 cascade on the measured vehicle: R and q from the Z-Y-X Euler angles, body rates
/// w = W(eta) eta' (exact kinematics); u = (|thrust|, tau_x / l, tau_y / l, tau_z / c). Six
/// integral states (velocity, then body rate); the D terms act on the measured acceleration and
/// angular acceleration, backward differences since the last committed major step. It satisfies
/// the ControllerModel concept (quadsmc/simulation/concepts.hpp).
class PidCascadeController final {
 public:
  static constexpr std::string_view kName = "pid";
  static constexpr std::string_view kHelp =
      "the PX4 multicopter cascade: position P, velocity PID, quaternion attitude P, body-rate "
      "PID, PX4's default gains";
  using Config = PidConfig;
  using Output = PidOutput;
  using Integral = Vec6;
  static constexpr int kIntegralStates = 6;
  static constexpr std::array<std::string_view, 18> kLogColumns = {
      "vint_x", "vint_y", "vint_z", "rint_x", "rint_y", "rint_z", "eq_x",  "eq_y",  "eq_z",
      "wsp_x",  "wsp_y",  "wsp_z",  "vsp_x",  "vsp_y",  "vsp_z",  "asp_x", "asp_y", "asp_z"};

  /// `config` must be valid; `nominal` is what the controller assumes of the vehicle (mass,
  /// gravity, inertia, arm length); `yaw_input_coefficient` is c of docs/model.md §2 row 6.
  PidCascadeController(const PidConfig& config, const VehicleParameters& nominal,
                       double yaw_input_coefficient = 1.0);

  /// Back to t = 0: integrals and derivative memories cleared.
  void Reset();
  /// The law at time t with the given integral states and the committed derivative memories;
  /// changes no state. `m.trig` must be the trigonometry of m.euler. No allocation.
  void Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                const Vec6& integral, PidOutput& out) const;
  /// Commits the derivative memories of a major step evaluated at time t.
  void CommitMajorStep(double t, const PidOutput& out);
  /// Evaluate with the held integrals, commit, then z <- clamp(z + Ts z') (only if finite).
  void SampledStep(double t, double control_period, const VehicleMeasurement& m,
                   const ReferenceSample& ref, PidOutput& out);

  [[gnu::always_inline]] static void LogTo(const PidOutput& out, LogRow& row) {
    const PidTelemetry& tel = out.telemetry;
    for (int i = 0; i < 3; ++i) {
      row.desired_euler[i] = tel.desired_euler[i];
      row.controller[i] = tel.velocity_integral[i];
      row.controller[3 + i] = tel.rate_integral[i];
      row.controller[6 + i] = tel.attitude_error[i];
      row.controller[9 + i] = tel.rate_setpoint[i];
      row.controller[12 + i] = tel.velocity_setpoint[i];
      row.controller[15 + i] = tel.acceleration_setpoint[i];
    }
  }

  const Vec6& integral() const { return integral_; }
  const PidConfig& config() const { return config_; }

 private:
  PidConfig config_;
  double mass_, gravity_;
  Vec3 torque_scale_;  // J alpha_ref divided by (l, l, c): normalised torque -> u2, u3, u4
  double cos_tilt_, sin_tilt_, max_thrust_, min_thrust_, xy_margin_;
  Vec3 attitude_gain_;  // with the yaw gain divided by the yaw weight (PX4)
  Vec3 rate_limit_;     // [rad/s]
  Vec6 integral_limit_;

  // Derivative memories of the last committed major step.
  bool primed_ = false;
  double t_mem_ = 0.0;
  Vec3 velocity_mem_ = Vec3::Zero(), rates_mem_ = Vec3::Zero();
  Vec6 integral_ = Vec6::Zero();  // held integral states (sampled timing)
};

}  // namespace quadsmc
