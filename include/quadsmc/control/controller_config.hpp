#pragma once
/// @file Configuration of the cascaded sliding-mode controller (docs/model.md §4-7, §9 Table 2,
/// §13).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/model/model_options.hpp"

namespace quadsmc {

enum class ReachingLaw {
  kCsmc,               ///< conventional SMC, R = -K11 sgn(s)
  kSosmc,              ///< second-order (super-twisting) SMC
  kAsosmc,             ///< the paper's advanced SOSMC, Eq. 11
  kCsmcBoundaryLayer,  ///< CSMC with R = -K sat(s / Phi) (docs/baselines.md §3)
  kNtsmc,  ///< nonsingular terminal SMC: its own surface and equivalent control (docs/baselines.md
           ///< §4)
};

/// docs/model.md §13 item 6.
enum class EquivalentErrorTerm {
  kRateError,     ///< -c e' (default; makes s' = R)
  kPaperLiteral,  ///< -c e as printed
};

/// docs/model.md §13 item 13: how phi_d', phi_d'', theta_d', theta_d'' are obtained.
enum class DesiredAngleDerivative {
  kBackwardDifference,  ///< Simulink Derivative block, initial output 0, cascaded (default)
  kCommandFilter,       ///< critically damped 2nd-order filter, natural frequency w_n
  kZero,                ///< treated as disturbance
};

/// docs/model.md §13 item 14: the angles used in u1 = u_z / (c phi c theta).
enum class ThrustAngles {
  kActual,   ///< measured phi, theta (default)
  kDesired,  ///< phi_d, theta_d
  kNorm,     ///< u1 = |(u_x, u_y, u_z)|
};

/// docs/model.md §13 item 11.
enum class AsosmcGainMapping {
  kBetaK33,  ///< alpha = K31, gamma = K32, beta = K33 (default)
  kBetaK32,  ///< alpha = K31, beta = K32, gamma = K33
};

/// docs/model.md §13 item 24.
enum class AngleLimitMode {
  kArctanRange,  ///< desired roll/pitch in the arctan range (-90, 90) deg (default)
  kSaturate,     ///< desired roll/pitch saturated at +-max_desired_tilt
};

/// docs/model.md §4 implementation guards (§13 item 25).
struct ControllerGuards {
  bool enabled = true;
  double min_vertical_thrust_ratio = 0.01;  ///< u_z >= ratio * m g
  double min_tilt_cosine = 0.1;             ///< c phi c theta >= this in u1
};

/// One controller of a comparison: the reaching law, its gains and every §13 option.
/// Gains are in acceleration units, inside the brackets of Eq. 8 (docs/model.md §9, §13 item 12).
struct ControllerConfig {
  std::string name = "asosmc";
  ReachingLaw law = ReachingLaw::kAsosmc;
  AxisArray surface_slope = {2.5, 2.5, 2.5, 2.5, 2.5, 2.5};  ///< c_i [1/s]
  /// K of R = -K sgn(s) (CSMC K11), of -K sat(s / Phi) (boundary layer) and of NTSMC's
  /// -K sgn(s).
  AxisArray switching_gain = {0, 0, 0, 0, 0, 0};
  AxisArray alpha = {0, 0, 0, 0, 0, 0};  ///< square-root gain (SOSMC K21, ASOSMC K31)
  AxisArray beta = {0, 0, 0, 0, 0, 0};   ///< ASOSMC linear gain with mu1 (K33 by default)
  AxisArray gamma = {0, 0, 0, 0, 0, 0};  ///< integral gain (SOSMC K22, ASOSMC K32 by default)
  AxisArray epsilon = {0.65, 0.65, 0.65, 0.5, 0.5, 0.5};  ///< ASOSMC eps_i in (0, 1)
  /// Phi_i > 0, the boundary layer's half-width in s units (kCsmcBoundaryLayer only).
  AxisArray boundary_layer = {0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
  /// NTSMC surface s = e + sig(e')^{p/q} / beta_i (kNtsmc only): beta_i > 0 and odd integers
  /// p > q with 1 < p/q < 2 (docs/baselines.md §4).
  AxisArray terminal_beta = {1, 1, 1, 1, 1, 1};
  int terminal_p = 5;
  int terminal_q = 3;
  Mu1Form mu1_form = Mu1Form::kInverted;
  Mu2Form mu2_form = Mu2Form::kRatio;
  MuShape mu_shape = {};
  EquivalentErrorTerm error_term = EquivalentErrorTerm::kRateError;
  DesiredAngleDerivative desired_derivative = DesiredAngleDerivative::kBackwardDifference;
  double filter_natural_frequency = 50.0;  ///< w_n [rad/s] of the command filter
  ThrustAngles thrust_angles = ThrustAngles::kActual;
  YawDragForm yaw_drag =
      YawDragForm::kControlLaw;  ///< must match the plant (docs/model.md §13 item 4)
  ControllerGuards guards = {};
  AngleLimitMode angle_limits = AngleLimitMode::kArctanRange;
  double max_desired_tilt = 1.5707963267948966;  ///< [rad], with kSaturate

  /// p / q of the NTSMC surface.
  double TerminalRatio() const { return static_cast<double>(terminal_p) / terminal_q; }

  /// Throws ValidationError naming "<name>.<field>[i]"; epsilon must be in (0, 1) for ASOSMC.
  void Validate() const;
};

/// Table 2 presets (docs/model.md §9).
ControllerConfig CsmcTable2();
ControllerConfig SosmcTable2();
ControllerConfig AsosmcTable2(AsosmcGainMapping mapping = AsosmcGainMapping::kBetaK33);

/// The baseline sliding-mode laws on the paper's vehicle (docs/baselines.md §3-4).
ControllerConfig CsmcBoundaryLayerPreset();
ControllerConfig NtsmcPreset();

/// "csmc", "sosmc", "asosmc", "asosmc-beta-k32", "csmc-bl", "ntsmc".
std::vector<std::string> ControllerPresetNames();
std::optional<ControllerConfig> ControllerPreset(std::string_view name);

std::string_view ReachingLawName(ReachingLaw law);

}  // namespace quadsmc
