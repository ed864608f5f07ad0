#include "quadsmc/model/euler_rate_coefficients.hpp"

namespace quadsmc {

EulerRateCoefficients EulerRateCoefficientsOf(const VehicleParameters& p, const ModelOptions& o,
                                              YawDragForm yaw_drag) {
  EulerRateCoefficients k;
  k.inv_mass = 1.0 / p.mass;
  k.gravity_signed = o.gravity == GravitySign::kZUp ? -p.gravity : p.gravity;
  k.lin_drag_over_mass = Vec3(p.drag[0], p.drag[1], p.drag[2]) * k.inv_mass;
  k.roll_coupling = (p.inertia_y - p.inertia_z) / p.inertia_x;
  k.pitch_coupling = (p.inertia_z - p.inertia_x) / p.inertia_y;
  k.yaw_coupling = (p.inertia_x - p.inertia_y) / p.inertia_z;
  k.roll_gyro = -p.rotor_inertia / p.inertia_x;
  // Physical +J_r/I_y (default) or the paper-literal minus.
  k.pitch_gyro =
      (o.pitch_gyro == PitchGyroSign::kPhysical ? 1.0 : -1.0) * p.rotor_inertia / p.inertia_y;
  k.roll_input = p.arm_length / p.inertia_x;
  k.pitch_input = p.arm_length / p.inertia_y;
  k.yaw_input = o.yaw_input_coefficient / p.inertia_z;
  k.roll_drag = p.drag[3] * p.arm_length / p.inertia_x;
  k.pitch_drag = p.drag[4] * p.arm_length / p.inertia_y;
  k.yaw_drag = p.drag[5] * (yaw_drag == YawDragForm::kWithArm ? p.arm_length : 1.0) / p.inertia_z;
  if (o.disturbance_mode == DisturbanceMode::kAcceleration) {
    k.disturbance_gain.setOnes();
  } else {  // generalized forces, divided by m or I (§10)
    k.disturbance_gain << k.inv_mass, k.inv_mass, k.inv_mass, 1.0 / p.inertia_x, 1.0 / p.inertia_y,
        1.0 / p.inertia_z;
  }
  k.drag_per_mass = Vec3(p.drag[0], p.drag[1], p.drag[2]) / p.mass;
  k.roll_scale = p.inertia_x / p.arm_length;
  k.pitch_scale = p.inertia_y / p.arm_length;
  k.yaw_scale = p.inertia_z / o.yaw_input_coefficient;
  return k;
}

}  // namespace quadsmc
