#pragma once
/// @file A six-degree-of-freedom quaternion rigid body with rotors that lag and saturate and
/// optional aerodynamic drag: the second plant of the closed loop (docs/realism.md).
///
/// Equations (world frame W z up, body frame B as docs/model.md §1; R = R_WB of the unit
/// quaternion q_WB; v_air = v - wind; w_i the actual rotor speeds):
///   p' = v
///   m v' = R (0, 0, T) - diag(r_1, r_2, r_3) v_air - R diag(c_b) R^T v_air + R F_rotor
///          + m g_signed e_z + d_F
///   q'   = 1/2 q (x) (0, omega)
///   J omega' = tau - omega x J omega + d_tau
///   tau  = (l u_2, l u_3, c u_4) - diag(r_4 l, r_5 l, r_6 [l]) omega
///          - omega x (0, 0, J_r Omega) + sum_i r_i x F_i
///   w_i' = (w_cmd,i - w_i) / tau_m   (first-order rotors; ideal rotors: w_i = w_cmd,i)
/// with (T, u_2, u_3, u_4) = M w^2 the mixer's forward map (docs/model.md §3), so at small angles
/// and rates the right-hand side is the paper's (docs/model.md §2) up to second-order terms.
/// Omega = -w1 + w2 - w3 + w4 is the signed rotor-speed sum, the rotors' gyroscopic torque
/// -omega x (0, 0, J_r Omega) has the paper's physical signs (-J_r q Omega, +J_r p Omega, 0),
/// F_i = -w_i diag(k_d, k_d, k_z) (R^T v_air + omega x r_i) is RotorPy's rotor drag at hub r_i.
/// The disturbance d enters as in docs/model.md §10: accelerations added to v' and omega', or
/// generalized forces d_F, d_tau.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/math/rotation.hpp"
#include "quadsmc/math/scalar.hpp"
#include "quadsmc/model/mixer.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/rotor_config.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/simulation/divergence.hpp"
#include "quadsmc/simulation/log.hpp"

namespace quadsmc {

/// The quaternion rigid-body plant. It satisfies the PlantModel concept
/// (quadsmc/simulation/concepts.hpp). Const after construction; every member is pure and
/// allocation-free.
class RigidBodyModel {
 public:
  static constexpr std::string_view kName = "rigid-body";
  static constexpr std::string_view kHelp =
      "a quaternion rigid body with the full inertia matrix, rotors that lag and saturate, "
      "gyroscopic and aerodynamic rotor effects and the air-relative drag (docs/realism.md)";
  static constexpr int kStateSize = 17;
  /// [x y z vx vy vz qw qx qy qz p q r w1 w2 w3 w4]: world position and velocity (z up), the
  /// body-to-world unit quaternion, the body rates [rad/s] and the rotor speeds [rad/s].
  using State = Eigen::Matrix<double, kStateSize, 1>;
  static constexpr std::array<std::string_view, kStateSize> kStateNames = {
      "x",  "y", "z", "vx", "vy", "vz", "qw", "qx", "qy",
      "qz", "p", "q", "r",  "w1", "w2", "w3", "w4"};
  /// Its own log columns: the attitude quaternion.
  static constexpr std::array<std::string_view, 4> kLogColumns = {"qw", "qx", "qy", "qz"};

  /// Inputs held over an integration step, with what the mixer derives from them once.
  struct Input {
    Vec4 u = Vec4::Zero();                 ///< the controller's (u1, u2, u3, u4)
    Vec4 commanded_speeds = Vec4::Zero();  ///< mixer inverse, clipped to [speed_min, speed_max]
    std::array<bool, 4> saturated{};       ///< which commands were clipped at a limit
    /// What ideal rotors realise: u1 and (l u2, l u3, c u4) exactly where no command is clipped,
    /// else the mixer's forward map of the clipped speeds. Exact pass-through keeps a hover
    /// that the controller balances exactly at rest: the round trip u -> w -> M w^2 would leave
    /// a rounding residue that a sign() law then chatters on.
    double thrust = 0.0;         ///< [N]
    Vec3 torque = Vec3::Zero();  ///< [N m], body frame
    Vec3 wind = Vec3::Zero();    ///< world-frame wind velocity [m/s], held over the step
  };

  /// Throws ValidationError when the parameters, options or settings are out of their domains.
  RigidBodyModel(const VehicleParameters& params, const ModelOptions& options,
                 const RotorConfig& rotors, const AeroConfig& aero);

  /// Mixer inverse w = sqrt(max(M^-1 u, 0)) clipped to the speed limits (docs/model.md §3).
  Input PrepareInput(const Vec4& u) const;

  /// X' = f(X, u, d) of the file comment. Pure, no allocation.
  [[gnu::always_inline]] void Derivative(const State& x, const Input& input,
                                         const Vec6& disturbance, State& xdot) const {
    const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
    const double p = x[10], q = x[11], r = x[12];
    const Vec3 omega(p, q, r);
    const Vec4 speeds = first_order_ ? Vec4(x.segment<4>(13)) : input.commanded_speeds;
    double thrust = input.thrust;
    Vec3 tau = input.torque;
    if (first_order_) {  // the mixer's forward map of the actual speeds
      const Vec4 squares = speeds.cwiseProduct(speeds);
      thrust = thrust_row_.dot(squares);
      tau = torque_map_ * squares;
    }
    const Mat3 rot = RotationOf(qw, qx, qy, qz);
    const Vec3 v_air = x.segment<3>(3) - input.wind;

    // Translational: thrust along body z, the paper's world-axis drag, gravity, disturbance.
    Vec3 acc = rot.col(2) * (thrust * inv_mass_) - lin_drag_over_mass_.cwiseProduct(v_air);
    acc[2] += gravity_signed_;
    for (int i = 0; i < 3; ++i) acc[i] += disturbance[i] * translational_disturbance_gain_;

    // Torques: the mixer's (l u2, l u3, c u4), the paper's rotational drag, the rotors'.
    tau -= rot_drag_.cwiseProduct(omega);
    if (gyroscopic_) {
      const double h = rotor_inertia_ * mixer_.SignedSpeedSum(speeds);  // J_r Omega
      tau[0] -= q * h;
      tau[1] += p * h;
    }
    if (has_body_drag_ || has_rotor_drag_) {
      const Vec3 v_body = rot.transpose() * v_air;
      Vec3 force = -body_drag_.cwiseProduct(v_body);
      if (has_rotor_drag_) {
        for (int i = 0; i < 4; ++i) {
          const Vec3 v_hub = v_body + omega.cross(rotor_position_[i]);
          const Vec3 f = -speeds[i] * rotor_drag_.cwiseProduct(v_hub);
          force += f;
          tau += rotor_position_[i].cross(f);
        }
      }
      acc += rot * (force * inv_mass_);
    }
    tau -= omega.cross(inertia_ * omega);
    const Vec3 d_rot = disturbance.segment<3>(3);
    Vec3 omega_dot;
    if (disturbance_is_torque_) {
      omega_dot = inverse_inertia_ * (tau + d_rot);
    } else {
      omega_dot = inverse_inertia_ * tau + d_rot;
    }

    xdot.segment<3>(0) = x.segment<3>(3);
    xdot.segment<3>(3) = acc;
    // q' = 1/2 q (x) (0, omega), Hamilton product.
    xdot[6] = -0.5 * (qx * p + qy * q + qz * r);
    xdot[7] = 0.5 * (qw * p + qy * r - qz * q);
    xdot[8] = 0.5 * (qw * q + qz * p - qx * r);
    xdot[9] = 0.5 * (qw * r + qx * q - qy * p);
    xdot.segment<3>(10) = omega_dot;
    if (first_order_) {
      xdot.segment<4>(13) = (input.commanded_speeds - speeds) * inv_time_constant_;
    } else {
      xdot.segment<4>(13).setZero();
    }
  }
  /// The same X' at the state whose measurement is m (= Measure(x)); the quaternion state
  /// needs none of its trigonometry.
  [[gnu::always_inline]] void Derivative(const State& x, const VehicleMeasurement& /*m*/,
                                         const Input& input, const Vec6& disturbance,
                                         State& xdot) const {
    Derivative(x, input, disturbance, xdot);
  }

  /// R_WB of a unit quaternion (w, x, y, z).
  [[gnu::always_inline]] static Mat3 RotationOf(double w, double x, double y, double z) {
    const double xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
    const double wx = w * x, wy = w * y, wz = w * z;
    Mat3 r;
    r << 1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),  //
        2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx),   //
        2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy);
    return r;
  }
  static Mat3 RotationOf(const State& x) { return RotationOf(x[6], x[7], x[8], x[9]); }

  /// Z-Y-X Euler angles of the quaternion and their rates W(eta)^-1 omega of the body rates
  /// (docs/model.md §1), so every controller flies this plant unchanged.
  VehicleMeasurement Measure(const State& x) const;
  /// The state of an initial condition: q from the Euler angles, omega = c.body_rates or
  /// W(eta) c.euler_rates, the rotor speeds c.rotor_speeds or HoverSpeeds().
  State StateFrom(const InitialCondition& c) const;

  /// The first non-finite state, else |phi| or |theta| (Z-Y-X, from the quaternion) beyond the
  /// tilt limit, else the first position coordinate beyond its bound.
  static Divergence Check(const State& x, const DivergenceLimits& limits);

  /// Renormalises the quaternion after each integration step.
  void PostStep(State& x) const {
    const double n = math::Sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    x.segment<4>(6) /= n;
  }

  /// The actual rotor speeds (the state's for first-order rotors, the command for ideal ones),
  /// the body rates p, q, r in place of the Euler rates (for this plant the log's p, q, r are
  /// body rates) and the quaternion as the plant's columns.
  [[gnu::always_inline]] void LogTo(const State& x, const Input& input, LogRow& row) const {
    for (int i = 0; i < 4; ++i)
      row.rotor_speeds[i] = first_order_ ? x[13 + i] : input.commanded_speeds[i];
    for (int i = 0; i < 3; ++i) row.euler_rates[i] = x[10 + i];
    for (int i = 0; i < 4; ++i) row.plant[i] = x[6 + i];
  }

  const Mixer& mixer() const { return mixer_; }
  const VehicleParameters& parameters() const { return params_; }
  const RotorConfig& rotors() const { return rotors_; }
  const AeroConfig& aero() const { return aero_; }
  /// Each rotor's speed for thrust m g with no torque, clipped to the limits [rad/s].
  Vec4 HoverSpeeds() const { return hover_speeds_; }

 private:
  VehicleParameters params_;
  ModelOptions options_;
  RotorConfig rotors_;
  AeroConfig aero_;
  Mixer mixer_;

  // Precomputed once (docs/realism.md): the right-hand side only multiplies and adds.
  double inv_mass_ = 0.0;
  double gravity_signed_ = 0.0;
  Vec3 lin_drag_over_mass_ = Vec3::Zero();
  Vec4 thrust_row_ = Vec4::Zero();          ///< T = thrust_row . w^2
  Eigen::Matrix<double, 3, 4> torque_map_;  ///< diag(l, l, c) rows 2-4 of M
  Vec3 torque_map_scale_ = Vec3::Zero();     ///< (l, l, c): torques of (u2, u3, u4)
  Vec3 rot_drag_ = Vec3::Zero();            ///< r_4 l, r_5 l, r_6 (or r_6 l)
  Mat3 inertia_ = Mat3::Identity(), inverse_inertia_ = Mat3::Identity();
  double translational_disturbance_gain_ = 1.0;  ///< 1, or 1/m (docs/model.md §10)
  bool disturbance_is_torque_ = false;           ///< d_rot in N m, through J^-1
  bool first_order_ = false;
  double inv_time_constant_ = 0.0;
  bool gyroscopic_ = false;
  double rotor_inertia_ = 0.0;
  bool has_body_drag_ = false, has_rotor_drag_ = false;
  Vec3 body_drag_ = Vec3::Zero();
  Vec3 rotor_drag_ = Vec3::Zero();        ///< (k_d, k_d, k_z)
  std::array<Vec3, 4> rotor_position_{};  ///< hubs r_i in body axes [m]
  double speed_min_ = 0.0, speed_max_ = 0.0;
  Vec4 hover_speeds_ = Vec4::Zero();
};

}  // namespace quadsmc
