// What each enum is called in `quadsmc list` and in messages: the scenario key it sets. The
// spellings of the values are the core's (quadsmc/common/enum_names.hpp).
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::scenario {

#define QUADSMC_ENUM_TITLE(E, title) \
  template <>                        \
  std::string_view EnumTitle<E>() {  \
    return title;                    \
  }

QUADSMC_ENUM_TITLE(GravitySign, "model.gravity (docs/model.md §13 item 1)")
QUADSMC_ENUM_TITLE(PitchGyroSign, "model.pitch_gyro (docs/model.md §13 item 2)")
QUADSMC_ENUM_TITLE(YawDragForm, "model.yaw_drag / controllers.yaw_drag (docs/model.md §13 item 4)")
QUADSMC_ENUM_TITLE(DisturbanceMode, "model.disturbance_mode (docs/model.md §13 item 15)")
QUADSMC_ENUM_TITLE(MixerPattern, "model.mixer.pattern (docs/model.md §13 item 5)")
QUADSMC_ENUM_TITLE(ReachingLaw, "controllers.law")
QUADSMC_ENUM_TITLE(EquivalentErrorTerm, "controllers.error_term (docs/model.md §13 item 6)")
QUADSMC_ENUM_TITLE(DesiredAngleDerivative,
                   "controllers.desired_derivative (docs/model.md §13 item 13)")
QUADSMC_ENUM_TITLE(ThrustAngles, "controllers.thrust_angles (docs/model.md §13 item 14)")
QUADSMC_ENUM_TITLE(AngleLimitMode, "controllers.angle_limits (docs/model.md §13 item 24)")
QUADSMC_ENUM_TITLE(Mu1Form, "controllers.mu1_form (docs/model.md §13 item 9)")
QUADSMC_ENUM_TITLE(Mu2Form, "controllers.mu2_form (docs/model.md §13 item 10)")
QUADSMC_ENUM_TITLE(IntegratorKind, "simulation.integrator (docs/model.md §13 item 21)")
QUADSMC_ENUM_TITLE(ControllerTiming, "simulation.timing (docs/model.md §13 item 22)")
QUADSMC_ENUM_TITLE(DisturbanceShape, "disturbance.components.shape")
QUADSMC_ENUM_TITLE(Axis, "axis")
QUADSMC_ENUM_TITLE(RunStatus, "run status")
QUADSMC_ENUM_TITLE(DivergenceReason, "divergence reason")

#undef QUADSMC_ENUM_TITLE

}  // namespace quadsmc::scenario
