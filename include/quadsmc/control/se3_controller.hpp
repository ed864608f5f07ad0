#pragma once
/// @file Geometric tracking control on SE(3): Lee, Leok and McClamroch, "Geometric tracking
/// control of a quadrotor UAV on SE(3)", IEEE CDC 2010.
///
/// Translation: F = m(-K_p e_x - K_v e_v + a_d + g e3), thrust f = F . R e3, desired frame from
/// b3d = F/|F| and the reference yaw. Attitude: e_R = 1/2 (R_d^T R - R^T R_d)^vee,
/// e_Omega = Omega - R^T R_d Omega_d, M = J(-k_R e_R - k_Omega e_Omega) + Omega x J Omega
/// - J(Hat(Omega) R^T R_d Omega_d - R^T R_d Omega_d'). The gains are normalised by the mass and
/// the inertia, so one set of gains suits every vehicle. Frames and Euler angles: docs/model.md
/// §1; the plant's inputs: §2 (torque l u2, l u3 and c u4).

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

/// The gains of the SE(3) controller. The defaults are RotorPy's (`se3_control.py`): the
/// attitude loop has omega_n = sqrt(k_R) = 23.3 rad/s and zeta = k_Omega / (2 omega_n) = 1.0.
/// They are continuous-time gains: RotorPy's Crazyflie flies them well damped with the
/// controller sampled at 2 ms, about neutral at 5 ms, and diverges at 10 ms.
struct Se3Config {
  std::string name = "se3";
  Vec3 position_gain = Vec3(6.5, 6.5, 15.0);  ///< K_p [1/s^2], per unit mass
  Vec3 velocity_gain = Vec3(4.0, 4.0, 9.0);   ///< K_v [1/s], per unit mass
  double attitude_gain = 544.0;               ///< k_R [1/s^2], per unit inertia
  double rate_gain = 46.64;                   ///< k_Omega [1/s], per unit inertia

  /// Throws ValidationError naming "<name>.<field>": every gain finite and > 0.
  void Validate() const;
};

/// Psi(R, R_d) = 1/2 tr(I - R_d^T R), in [0, 2]: 0 at R = R_d, 2 at a half turn.
inline double AttitudeErrorFunction(const Mat3& r, const Mat3& rd) {
  return 0.5 * (3.0 - (rd.transpose() * r).trace());
}

/// e_R = 1/2 (R_d^T R - R^T R_d)^vee: the left-trivialised gradient of Psi, d/de Psi(R exp(e
/// Hat(xi)), R_d) at e = 0 equals e_R . xi.
inline Vec3 AttitudeErrorVector(const Mat3& r, const Mat3& rd) {
  const Mat3 a = rd.transpose() * r;
  return 0.5 * Vee(a - a.transpose());
}

/// R_d = [b1d b2d b3d] with b3d = F/|F|, b2d = b3d x b1c / |b3d x b1c|, b1d = b2d x b3d and
/// b1c = (cos psi_d, sin psi_d, 0). Where F vanishes b3d is e3; where b3d is parallel to b1c the
/// heading axis is taken from (-sin psi_d, cos psi_d, 0) instead.
Mat3 DesiredRotation(const Vec3& force, double cos_yaw, double sin_yaw);
inline Mat3 DesiredRotation(const Vec3& force, double yaw) {
  return DesiredRotation(force, math::Cos(yaw), math::Sin(yaw));
}

/// The attitude part of the law, for a rigid body with inertia diag(J).
struct Se3AttitudeResult {
  Vec3 moment = Vec3::Zero();   ///< M [N m], body frame
  Vec3 e_R = Vec3::Zero();      ///< attitude error [-]
  Vec3 e_Omega = Vec3::Zero();  ///< rate error [rad/s], body frame
};
/// M = J(-k_R e_R - k_Omega e_Omega) + Omega x J Omega - J(Hat(Omega) R^T R_d Omega_d -
/// R^T R_d Omega_d'), with Omega, Omega_d, Omega_d' in their body frames [rad/s, rad/s^2].
Se3AttitudeResult Se3AttitudeMoment(const Vec3& inertia, double attitude_gain, double rate_gain,
                                    const Mat3& r, const Vec3& omega, const Mat3& rd,
                                    const Vec3& omega_d, const Vec3& omega_d_dot);

/// What one evaluation reports (logged every step).
struct Se3Telemetry {
  Vec3 e_R = Vec3::Zero();            ///< attitude error [-]
  Vec3 e_Omega = Vec3::Zero();        ///< rate error [rad/s]
  Vec3 e_x = Vec3::Zero();            ///< position error p - p_d [m]
  Vec3 e_v = Vec3::Zero();            ///< velocity error v - v_d [m/s]
  Vec3 force = Vec3::Zero();          ///< F [N], world frame
  double psi = 0.0;                   ///< Psi(R, R_d) [-]
  Vec3 desired_euler = Vec3::Zero();  ///< Z-Y-X Euler angles of R_d [rad]
};

/// The whole law on a rigid-body state: thrust, moment and telemetry.
struct Se3Wrench {
  double thrust = 0.0;         ///< f [N] along body z (negative where F points below the disc)
  Vec3 moment = Vec3::Zero();  ///< M [N m], body frame
  Se3Telemetry telemetry;
};
/// The law of the file comment at p [m], v [m/s], R, Omega [rad/s] (body), for a vehicle of the
/// given mass, gravity and inertia. Omega_d = R_d^T e3 psi_d' and Omega_d' = R_d^T e3 psi_d'':
/// the reference's yaw rate and acceleration about the world vertical (it provides no jerk, so
/// the rotation of R_d itself is not fed forward).
Se3Wrench Se3Law(const Se3Config& config, double mass, double gravity, const Vec3& inertia,
                 const Vec3& position, const Vec3& velocity, const Mat3& r, const Vec3& omega,
                 const ReferenceSample& ref, double cos_yaw, double sin_yaw);

struct Se3Output {
  using Integral = Eigen::Matrix<double, 0, 1>;
  Vec4 u = Vec4::Zero();  ///< u1 [N], u2 [N], u3 [N], u4 [N m] (docs/model.md §2)
  Integral integral_rate;
  Se3Telemetry telemetry;
};

/// Se3Law on the measured vehicle: R from the Z-Y-X Euler angles, Omega = W(eta) eta' (exact
/// kinematics), u = (f, M_x / l, M_y / l, M_z / c). Memoryless and without integral states: the
/// law depends on the current measurement and reference only. It satisfies the ControllerModel
/// concept (quadsmc/simulation/concepts.hpp).
class Se3Controller final {
 public:
  static constexpr std::string_view kName = "se3";
  static constexpr std::string_view kHelp =
      "geometric tracking on SE(3) (Lee, Leok, McClamroch 2010): thrust along F, attitude error "
      "on the rotation group, RotorPy's gains";
  using Config = Se3Config;
  using Output = Se3Output;
  using Integral = Se3Output::Integral;
  static constexpr int kIntegralStates = 0;
  static constexpr std::array<std::string_view, 16> kLogColumns = {
      "eR_x", "eR_y", "eR_z", "eW_x", "eW_y", "eW_z", "ex_x", "ex_y",
      "ex_z", "ev_x", "ev_y", "ev_z", "F_x",  "F_y",  "F_z",  "Psi"};

  /// `config` must be valid; `nominal` is what the controller assumes of the vehicle (mass,
  /// gravity, inertia, arm length); `yaw_input_coefficient` is c of docs/model.md §2 row 6.
  Se3Controller(const Se3Config& config, const VehicleParameters& nominal,
                double yaw_input_coefficient = 1.0);

  void Reset() {}
  /// The law at time t; changes no state. `m.trig` must be the trigonometry of m.euler.
  void Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                const Integral& integral, Se3Output& out) const;
  void CommitMajorStep(double, const Se3Output&) {}
  void SampledStep(double t, double control_period, const VehicleMeasurement& m,
                   const ReferenceSample& ref, Se3Output& out);

  [[gnu::always_inline]] static void LogTo(const Se3Output& out, LogRow& row) {
    const Se3Telemetry& tel = out.telemetry;
    for (int i = 0; i < 3; ++i) {
      row.desired_euler[i] = tel.desired_euler[i];
      row.controller[i] = tel.e_R[i];
      row.controller[3 + i] = tel.e_Omega[i];
      row.controller[6 + i] = tel.e_x[i];
      row.controller[9 + i] = tel.e_v[i];
      row.controller[12 + i] = tel.force[i];
    }
    row.controller[15] = tel.psi;
  }

  const Se3Config& config() const { return config_; }

 private:
  Se3Config config_;
  double mass_, gravity_;
  Vec3 inertia_;
  double inv_arm_, inv_yaw_input_;
};

}  // namespace quadsmc
