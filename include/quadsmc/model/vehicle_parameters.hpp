#pragma once
/// @file Physical parameters of the vehicle (docs/model.md §9, Table 1) and their presets.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/common/types.hpp"

namespace quadsmc {

/// Rigid-body and rotor parameters, SI units. Validated once, then const.
struct VehicleParameters {
  double gravity = 9.800;            ///< g [m/s^2]
  double arm_length = 0.0625;        ///< l [m], rotor centre to body centre
  double mass = 0.0627;              ///< m [kg]
  double inertia_x = 0.0569e-3;      ///< I_x [kg m^2]
  double inertia_y = 0.0717e-3;      ///< I_y [kg m^2]
  double inertia_z = 0.1000e-3;      ///< I_z [kg m^2]
  double rotor_inertia = 0.0988e-3;  ///< J_r [kg m^2]
  /// Products of inertia [kg m^2], the off-diagonal entries of the body inertia matrix
  /// J = [[I_x, I_xy, I_xz], [I_xy, I_y, I_yz], [I_xz, I_yz, I_z]] as they appear in it (not the
  /// integrals of x y dm, which enter J with a minus sign). Only the rigid-body plant uses them.
  double inertia_xy = 0.0;
  double inertia_xz = 0.0;
  double inertia_yz = 0.0;
  /// r_1..r_6: translational drag [N s/m] for x, y, z and rotational drag for roll, pitch, yaw
  /// (docs/model.md §2; the paper's k_i in Eq. 8 are these, docs/model.md §6 item 2).
  AxisArray drag = {0.0106, 0.0106, 0.0106, 0.0106, 0.0106, 0.0106};
  double thrust_coefficient = 0.0110;     ///< b [N s^2], u = b * omega^2 (docs/model.md §3)
  double torque_coefficient = 0.0569e-3;  ///< a [N m s^2], yaw reaction torque coefficient

  /// The inertia matrix J above.
  Eigen::Matrix3d InertiaMatrix() const;

  /// Throws ValidationError naming the field when a value is out of its domain:
  /// mass, inertias, arm length, b, a, g finite and > 0; drag and J_r finite and >= 0; the
  /// products of inertia finite, with J positive definite (a failure names the product whose
  /// leading minor, or the determinant, is not positive).
  /// Field names are prefixed with `prefix` ("vehicle.mass", or "plant.mass" for the plant).
  void Validate(std::string_view prefix = "vehicle") const;
  bool operator==(const VehicleParameters&) const = default;
};

/// Table 1 exactly as printed in the paper (the default preset, docs/model.md §9).
VehicleParameters PaperTable1Parameters();
/// The MathWorks Parrot Mambo (Simulink) parameters, for comparison only (docs/model.md §9).
VehicleParameters SimulinkMamboParameters();

/// The Crazyflie 2.x of RotorPy's crazyflie_params.py (docs/realism.md).
VehicleParameters CrazyflieParameters();

/// Preset names accepted by VehicleParametersPreset: "paper", "simulink-mambo", "mambo" (the
/// same vehicle as "simulink-mambo", named for RotorPresetOf / AeroPresetOf), "crazyflie".
std::vector<std::string> VehicleParameterPresetNames();
/// The named preset, or nullopt for an unknown name.
std::optional<VehicleParameters> VehicleParametersPreset(std::string_view name);

}  // namespace quadsmc
