#pragma once
/// @file Options of the paper's model where the text is ambiguous (docs/model.md §13 items 1-5,
/// 15).

#include "quadsmc/common/types.hpp"

namespace quadsmc {

/// docs/model.md §13 item 1: the sign of gravity in the z equation.
enum class GravitySign {
  kZUp,           ///< z'' = ... - g (default; z up, docs/model.md §1)
  kPaperLiteral,  ///< z'' = ... + g as printed (breaks every controller, docs/model.md §12)
};

/// docs/model.md §13 item 2: sign of the pitch gyroscopic term.
enum class PitchGyroSign {
  kPhysical,      ///< +(J_r/I_y) p omega (default)
  kPaperLiteral,  ///< -(J_r/I_y) p omega
};

/// docs/model.md §13 item 4: form of the yaw drag, in the plant and (separately) in the controller.
enum class YawDragForm {
  kControlLaw,  ///< r_6 / I_z (default)
  kWithArm,     ///< r_6 l / I_z
};

/// docs/model.md §13 item 15: how the disturbance enters the dynamics (docs/model.md §10).
enum class DisturbanceMode {
  kAcceleration,      ///< d added to the second derivatives, m/s^2 and rad/s^2 (default)
  kGeneralizedForce,  ///< d in N and N m, divided by m or I
};

/// docs/model.md §13 item 5: rotor sign pattern of the mixer (docs/model.md §3).
enum class MixerPattern {
  kSpecPlus,     ///< yaw row (a, -a, a, -a); rotors 2, 4 spin about +z (default)
  kBouabdallah,  ///< yaw row (-a, a, -a, a); spin directions reversed
  kCustom,       ///< user matrix and spin directions
};

struct MixerOptions {
  MixerPattern pattern = MixerPattern::kSpecPlus;
  bool clamp_negative_squares = true;  ///< clamp omega_i^2 at 0 before the root (docs/model.md §3)
  Mat4 custom_matrix = Mat4::Identity();  ///< used with kCustom: u = M * omega^2
  Vec4 custom_spin = Vec4(-1, 1, -1, 1);  ///< used with kCustom: spin of each rotor about +z
};

/// Everything about the plant's equations that the paper leaves ambiguous.
struct ModelOptions {
  GravitySign gravity = GravitySign::kZUp;
  PitchGyroSign pitch_gyro = PitchGyroSign::kPhysical;
  double yaw_input_coefficient = 1.0;  ///< c in psi'' = ... + (c/I_z) u4 (docs/model.md §13 item 3)
  YawDragForm yaw_drag = YawDragForm::kControlLaw;
  DisturbanceMode disturbance_mode = DisturbanceMode::kAcceleration;
  MixerOptions mixer;

  void Validate() const;
};

}  // namespace quadsmc
