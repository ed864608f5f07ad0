// The enum tables of quadsmc/common/enum_names.hpp: each spelling of the core's enum values.
#include "quadsmc/common/enum_names.hpp"

namespace quadsmc {

#define QUADSMC_ENUM_TABLE(E, ...)                          \
  template <>                                               \
  std::span<const EnumEntry<E>> EnumTable() {               \
    static constexpr EnumEntry<E> kTable[] = {__VA_ARGS__}; \
    return kTable;                                          \
  }

// docs/model.md §13 item 1.
QUADSMC_ENUM_TABLE(GravitySign, {GravitySign::kZUp, "z-up", "z'' = ... - g, world z up (default)"},
                   {GravitySign::kPaperLiteral, "paper-literal",
                    "z'' = ... + g as printed (breaks every controller, docs/model.md §12)"})
// docs/model.md §13 item 2.
QUADSMC_ENUM_TABLE(PitchGyroSign,
                   {PitchGyroSign::kPhysical, "physical", "+(J_r/I_y) p omega (default)"},
                   {PitchGyroSign::kPaperLiteral, "paper-literal", "-(J_r/I_y) p omega"})
// docs/model.md §13 item 4.
QUADSMC_ENUM_TABLE(YawDragForm, {YawDragForm::kControlLaw, "control-law", "r6 / I_z (default)"},
                   {YawDragForm::kWithArm, "with-arm", "r6 l / I_z"})
// docs/model.md §13 item 15.
QUADSMC_ENUM_TABLE(DisturbanceMode,
                   {DisturbanceMode::kAcceleration, "acceleration",
                    "d added to the second derivatives, m/s^2 and rad/s^2 (default)"},
                   {DisturbanceMode::kGeneralizedForce, "generalized-force",
                    "d in N and N m, divided by m or I"})
// docs/model.md §13 item 5.
QUADSMC_ENUM_TABLE(
    MixerPattern,
    {MixerPattern::kSpecPlus, "spec-plus",
     "yaw row (a, -a, a, -a), rotors 2 and 4 spin about +z (default, docs/model.md §3)"},
    {MixerPattern::kBouabdallah, "bouabdallah", "yaw row (-a, a, -a, a), spin directions reversed"},
    {MixerPattern::kCustom, "custom", "model.mixer.matrix and model.mixer.spin"})
QUADSMC_ENUM_TABLE(
    ReachingLaw, {ReachingLaw::kAsosmc, "asosmc", "the paper's advanced SOSMC, Eq. 11"},
    {ReachingLaw::kSosmc, "sosmc", "standard super-twisting SMC"},
    {ReachingLaw::kCsmc, "csmc", "conventional SMC, R = -K11 sgn(s)"},
    {ReachingLaw::kCsmcBoundaryLayer, "csmc-bl", "CSMC with a boundary layer, R = -K sat(s / Phi)"},
    {ReachingLaw::kNtsmc, "ntsmc", "nonsingular terminal SMC, s = e + sig(e')^(p/q) / beta"})
// docs/model.md §13 item 6.
QUADSMC_ENUM_TABLE(EquivalentErrorTerm,
                   {EquivalentErrorTerm::kRateError, "rate-error", "-c e' (default)"},
                   {EquivalentErrorTerm::kPaperLiteral, "paper-literal", "-c e as printed"})
// docs/model.md §13 item 13.
QUADSMC_ENUM_TABLE(DesiredAngleDerivative,
                   {DesiredAngleDerivative::kBackwardDifference, "backward-difference",
                    "Simulink Derivative block, initial output 0 (default)"},
                   {DesiredAngleDerivative::kCommandFilter, "command-filter",
                    "critically damped 2nd-order filter, filter_natural_frequency"},
                   {DesiredAngleDerivative::kZero, "zero", "treated as disturbance"})
// docs/model.md §13 item 14.
QUADSMC_ENUM_TABLE(ThrustAngles,
                   {ThrustAngles::kActual, "actual", "u1 = u_z / (c phi c theta), measured angles"},
                   {ThrustAngles::kDesired, "desired", "u1 with phi_d, theta_d"},
                   {ThrustAngles::kNorm, "norm", "u1 = |(u_x, u_y, u_z)|"})
// docs/model.md §13 item 24.
QUADSMC_ENUM_TABLE(AngleLimitMode,
                   {AngleLimitMode::kArctanRange, "arctan-range",
                    "desired roll/pitch in the arctan range (-90, 90) deg (default)"},
                   {AngleLimitMode::kSaturate, "saturate",
                    "desired roll/pitch saturated at max_desired_tilt"})
// docs/model.md §13 item 9.
QUADSMC_ENUM_TABLE(Mu1Form,
                   {Mu1Form::kInverted, "inverted", "[eps + (1 - eps) e^{-|s|}]^-1 (default)"},
                   {Mu1Form::kNonInverted, "non-inverted", "eps + (1 - eps) e^{-|s|}"})
// docs/model.md §13 item 10.
QUADSMC_ENUM_TABLE(Mu2Form,
                   {Mu2Form::kRatio, "ratio",
                    "(1 - e^{-|s|}) / [eps + (1 - eps) e^{-|s|}] (default)"},
                   {Mu2Form::kOverEpsilon, "over-epsilon", "(1 - e^{-|s|}) / eps"},
                   {Mu2Form::kUnity, "unity", "1 (plain super-twisting integral gain)"},
                   {Mu2Form::kPaperLiteral, "paper-literal",
                    "[eps + (eps - 1) e^{-|s|}]^-1, singular at eps = 0.5 (unsafe)"})
// docs/model.md §13 item 21.
QUADSMC_ENUM_TABLE(IntegratorKind,
                   {IntegratorKind::kOde3, "ode3", "Bogacki-Shampine 3, fixed step (default)"},
                   {IntegratorKind::kRk4, "rk4", "classical Runge-Kutta 4"},
                   {IntegratorKind::kEuler, "euler", "explicit Euler"})
// docs/model.md §13 item 22.
QUADSMC_ENUM_TABLE(ControllerTiming,
                   {ControllerTiming::kSampled, "sampled",
                    "zero-order hold at control_period, forward-Euler integrals (default)"},
                   {ControllerTiming::kContinuous, "continuous",
                    "evaluated at every integrator stage (Simulink continuous-in-loop)"})
QUADSMC_ENUM_TABLE(DisturbanceShape,
                   {DisturbanceShape::kSinusoid, "sinusoid", "amplitude sin(frequency t + phase)"},
                   {DisturbanceShape::kStep, "step", "amplitude, from start_time to end_time"})
// The axis names are kAxisNames (common/types.hpp), which the CSV and metric columns use too.
QUADSMC_ENUM_TABLE(Axis, {kX, kAxisNames[kX], "x [m]"}, {kY, kAxisNames[kY], "y [m]"},
                   {kZ, kAxisNames[kZ], "z [m]"}, {kRoll, kAxisNames[kRoll], "phi [rad]"},
                   {kPitch, kAxisNames[kPitch], "theta [rad]"},
                   {kYaw, kAxisNames[kYaw], "psi [rad]"})
QUADSMC_ENUM_TABLE(RunStatus, {RunStatus::kCompleted, "completed", ""},
                   {RunStatus::kDiverged, "diverged", ""})
QUADSMC_ENUM_TABLE(DivergenceReason, {DivergenceReason::kNone, "none", ""},
                   {DivergenceReason::kNonFiniteState, "non_finite_state",
                    "a state became nan/inf"},
                   {DivergenceReason::kAttitudeLimit, "attitude_limit",
                    "|phi| or |theta| beyond limits.max_tilt"},
                   {DivergenceReason::kPositionLimit, "position_limit",
                    "a position coordinate beyond limits.max_position"})

// docs/realism.md: rotors and wind.
QUADSMC_ENUM_TABLE(RotorDynamics,
                   {RotorDynamics::kIdeal, "ideal", "each rotor at its (clipped) command (default)"},
                   {RotorDynamics::kFirstOrder, "first-order",
                    "each rotor speed lags its command: w' = (w_cmd - w) / time_constant"})
QUADSMC_ENUM_TABLE(WindModel, {WindModel::kNone, "none", "still air (default)"},
                   {WindModel::kConstant, "constant", "the mean wind only"},
                   {WindModel::kDryden, "dryden",
                    "the mean wind plus Dryden turbulence (MIL-HDBK-1797 low altitude)"})

#undef QUADSMC_ENUM_TABLE

}  // namespace quadsmc
