#pragma once
/// @file Rotor dynamics and aerodynamic settings of the rigid-body plant (docs/realism.md).
///
/// The paper's Euler-rate plant applies u instantly and has only its linear drag r_1..r_6; it
/// accepts these settings only at their defaults (is_default()).

#include <limits>
#include <string_view>

#include "quadsmc/common/types.hpp"

namespace quadsmc {

/// How each rotor's speed follows its command.
enum class RotorDynamics {
  kIdeal,       ///< the speed is the (clipped) command, instantly
  kFirstOrder,  ///< w_i' = (w_cmd,i - w_i) / tau
};

/// Rotor lag, speed limits and gyroscopic torque of the rigid-body plant.
struct RotorConfig {
  RotorDynamics dynamics = RotorDynamics::kIdeal;
  double time_constant = 0.05;  ///< tau [s], first-order lag of each rotor speed; finite, > 0
  double speed_min = 0.0;       ///< [rad/s], finite, >= 0
  double speed_max = std::numeric_limits<double>::infinity();  ///< [rad/s], > speed_min (inf: none)
  /// The rotors' gyroscopic torque -omega x (J_r Omega e3) on the body: on by default, as the
  /// paper's model always has it (its controllers cancel it through the nominal model).
  bool gyroscopic = true;

  /// Every field at its default (the paper plant accepts only this).
  bool is_default() const;
  /// Throws ValidationError naming "<prefix>.<field>", its value and the allowed range.
  void Validate(std::string_view prefix = "rotors") const;
};

/// Aerodynamic forces beyond the paper's linear drag, on the air-relative velocity
/// v_air = v - wind (docs/realism.md).
struct AeroConfig {
  /// Linear drag [N s/m] along body x, y, z: F = -R diag(body_drag) R^T v_air; each finite >= 0.
  Vec3 body_drag = Vec3::Zero();
  /// RotorPy's k_d [N s/m per rad/s]: in-plane drag of each rotor,
  /// F_i = -Omega_i diag(k_d, k_d, k_z) v_hub,i in body axes, v_hub,i = R^T v_air + omega x r_i.
  double rotor_drag_xy = 0.0;
  double rotor_drag_z = 0.0;  ///< RotorPy's k_z [N s/m per rad/s]; finite >= 0

  bool is_default() const;
  /// Throws ValidationError naming "<prefix>.<field>", its value and the allowed range.
  void Validate(std::string_view prefix = "aero") const;
};

/// The rotor settings of a vehicle preset ("mambo", "crazyflie"; any other name: the defaults).
RotorConfig RotorPresetOf(std::string_view vehicle_preset);
/// The aerodynamic settings of a vehicle preset ("crazyflie"; any other name: the defaults).
AeroConfig AeroPresetOf(std::string_view vehicle_preset);

}  // namespace quadsmc
