#include "quadsmc/model/rotor_config.hpp"

#include <cmath>
#include <string>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {

bool RotorConfig::is_default() const {
  const RotorConfig d;
  return dynamics == d.dynamics && time_constant == d.time_constant && speed_min == d.speed_min &&
         speed_max == d.speed_max && gyroscopic == d.gyroscopic;
}

void RotorConfig::Validate(std::string_view prefix) const {
  const std::string p(prefix);
  RequirePositive(p + ".time_constant", time_constant);
  RequireNonNegative(p + ".speed_min", speed_min);
  // +inf is the default "no upper limit"; nan and anything not above speed_min are rejected.
  if (!(speed_max > speed_min))
    throw ValidationError(p + ".speed_max", FormatDouble(speed_max),
                          "> " + p + ".speed_min = " + FormatDouble(speed_min));
}

bool AeroConfig::is_default() const {
  return body_drag.isZero(0.0) && rotor_drag_xy == 0.0 && rotor_drag_z == 0.0;
}

void AeroConfig::Validate(std::string_view prefix) const {
  const std::string p(prefix);
  for (int i = 0; i < 3; ++i)
    RequireNonNegative(p + ".body_drag[" + std::to_string(i) + "]", body_drag[i]);
  RequireNonNegative(p + ".rotor_drag_xy", rotor_drag_xy);
  RequireNonNegative(p + ".rotor_drag_z", rotor_drag_z);
}

RotorConfig RotorPresetOf(std::string_view vehicle_preset) {
  RotorConfig c;
  if (vehicle_preset == "mambo") {
    // docs/realism.md: MathWorks vehicleVars.m maps the motor command to w^2 with the gain
    // 13840.8 over the command range 10..500, so w = sqrt(13840.8 cmd) spans 372.0..2630.7 rad/s.
    // It gives no motor time constant; 0.05 s is that of the Crazyflie-class coreless motors
    // (RotorPy measures 0.072 s on the Crazyflie's 7 mm motors, Flightmare and PX4 SIH use
    // 0.05 s), the Mambo's 8.5 mm coreless motors being of the same kind and size.
    c.dynamics = RotorDynamics::kFirstOrder;
    c.time_constant = 0.05;
    c.speed_min = std::sqrt(13840.8 * 10.0);
    c.speed_max = std::sqrt(13840.8 * 500.0);
  } else if (vehicle_preset == "crazyflie") {
    // docs/realism.md: RotorPy crazyflie_params.py (tau_m, rotor_speed_min/max).
    c.dynamics = RotorDynamics::kFirstOrder;
    c.time_constant = 0.072;
    c.speed_min = 0.0;
    c.speed_max = 2500.0;
  }
  return c;
}

AeroConfig AeroPresetOf(std::string_view vehicle_preset) {
  AeroConfig a;
  if (vehicle_preset == "crazyflie") {
    // docs/realism.md: RotorPy crazyflie_params.py k_d, k_z.
    a.rotor_drag_xy = 1.03e-6;
    a.rotor_drag_z = 7.55e-7;
  }
  return a;  // the MathWorks Mambo model has no drag (Cdx = Cdy = 0)
}

}  // namespace quadsmc
