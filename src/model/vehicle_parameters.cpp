#include "quadsmc/model/vehicle_parameters.hpp"

#include <Eigen/LU>
#include <string>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {

void VehicleParameters::Validate(std::string_view prefix) const {
  const std::string p(prefix);
  RequirePositive(p + ".gravity", gravity);
  RequirePositive(p + ".arm_length", arm_length);
  RequirePositive(p + ".mass", mass);
  RequirePositive(p + ".inertia_x", inertia_x);
  RequirePositive(p + ".inertia_y", inertia_y);
  RequirePositive(p + ".inertia_z", inertia_z);
  RequireNonNegative(p + ".rotor_inertia", rotor_inertia);
  for (int i = 0; i < kNumAxes; ++i)
    RequireNonNegative(p + ".drag[" + std::to_string(i) + "]", drag[i]);
  RequirePositive(p + ".thrust_coefficient", thrust_coefficient);
  RequirePositive(p + ".torque_coefficient", torque_coefficient);
  RequireFinite(p + ".inertia_xy", inertia_xy);
  RequireFinite(p + ".inertia_xz", inertia_xz);
  RequireFinite(p + ".inertia_yz", inertia_yz);
  // Positive definite by Sylvester's criterion on every 2x2 principal minor and the determinant
  // (the diagonal is positive above). A failing minor names its product; the determinant names
  // the last non-zero product.
  const std::string allowed =
      "such that the inertia matrix [[I_x, I_xy, I_xz], [I_xy, I_y, I_yz], [I_xz, I_yz, I_z]] is "
      "positive definite";
  const auto require_minor = [&](const char* field, double product, double a, double b) {
    if (!(a * b - product * product > 0))
      throw ValidationError(p + "." + field, FormatDouble(product), allowed);
  };
  require_minor("inertia_xy", inertia_xy, inertia_x, inertia_y);
  require_minor("inertia_xz", inertia_xz, inertia_x, inertia_z);
  require_minor("inertia_yz", inertia_yz, inertia_y, inertia_z);
  if (!(InertiaMatrix().determinant() > 0)) {
    const char* field = inertia_yz != 0   ? "inertia_yz"
                        : inertia_xz != 0 ? "inertia_xz"
                                          : "inertia_xy";
    const double value = inertia_yz != 0 ? inertia_yz : inertia_xz != 0 ? inertia_xz : inertia_xy;
    throw ValidationError(p + "." + field, FormatDouble(value), allowed);
  }
}

Eigen::Matrix3d VehicleParameters::InertiaMatrix() const {
  Eigen::Matrix3d j;
  j << inertia_x, inertia_xy, inertia_xz,  //
      inertia_xy, inertia_y, inertia_yz,   //
      inertia_xz, inertia_yz, inertia_z;
  return j;
}

VehicleParameters PaperTable1Parameters() { return VehicleParameters{}; }

VehicleParameters SimulinkMamboParameters() {
  // docs/model.md §9: MathWorks vehicleVars.m / startVars.m values (no aerodynamic drag in that
  // model).
  VehicleParameters p;
  p.gravity = 9.81;
  p.arm_length = 0.0624;
  p.mass = 0.063;
  p.inertia_x = 5.82857e-5;
  p.inertia_y = 7.16914e-5;
  p.inertia_z = 1.0e-4;
  p.rotor_inertia = 1.021e-7;
  p.drag = {0, 0, 0, 0, 0, 0};
  p.thrust_coefficient = 4.72e-8;
  p.torque_coefficient = 1.139e-10;
  return p;
}

VehicleParameters CrazyflieParameters() {
  // docs/realism.md: RotorPy crazyflie_params.py (mass, principal inertias, arm, k_eta, k_m).
  VehicleParameters p;
  p.gravity = 9.81;
  p.arm_length = 0.043;
  p.mass = 0.03;
  p.inertia_x = 1.43e-5;
  p.inertia_y = 1.43e-5;
  p.inertia_z = 2.89e-5;
  // RotorPy gives no rotor inertia: the Mambo's 1.021e-7 kg m^2 scaled by the square of the
  // propeller radii, (0.0231 m / 0.033 m)^2 = 0.49, for blades of similar mass (docs/realism.md).
  p.rotor_inertia = 5.0e-8;
  p.drag = {0, 0, 0, 0, 0, 0};
  p.thrust_coefficient = 2.3e-8;
  p.torque_coefficient = 7.8e-10;
  return p;
}

std::vector<std::string> VehicleParameterPresetNames() {
  return {"paper", "simulink-mambo", "mambo", "crazyflie"};
}

std::optional<VehicleParameters> VehicleParametersPreset(std::string_view name) {
  if (name == "paper") return PaperTable1Parameters();
  if (name == "simulink-mambo" || name == "mambo") return SimulinkMamboParameters();
  if (name == "crazyflie") return CrazyflieParameters();
  return std::nullopt;
}

}  // namespace quadsmc
