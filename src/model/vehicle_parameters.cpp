#include "quadsmc/model/vehicle_parameters.hpp"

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

std::vector<std::string> VehicleParameterPresetNames() { return {"paper", "simulink-mambo"}; }

std::optional<VehicleParameters> VehicleParametersPreset(std::string_view name) {
  if (name == "paper") return PaperTable1Parameters();
  if (name == "simulink-mambo") return SimulinkMamboParameters();
  return std::nullopt;
}

}  // namespace quadsmc
