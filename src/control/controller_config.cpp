#include "quadsmc/control/controller_config.hpp"

#include <string>

#include "quadsmc/common/enum_names.hpp"
#include "quadsmc/common/validation.hpp"

namespace quadsmc {
namespace {

void RequireAxisArray(const std::string& prefix, const AxisArray& v, bool strictly_positive) {
  for (int i = 0; i < kNumAxes; ++i) {
    const std::string f = prefix + "[" + std::to_string(i) + "]";
    if (strictly_positive)
      RequirePositive(f, v[i]);
    else
      RequireNonNegative(f, v[i]);
  }
}

// docs/baselines.md §4: p > q > 0 odd, 1 < p/q < 2, so that sig(e')^{p/q} and
// sig(e')^{2 - p/q} are real, odd and non-singular.
void ValidateTerminalExponents(const std::string& prefix, int p, int q) {
  const std::string odd = "an odd positive integer";
  if (q <= 0 || q % 2 == 0) throw ValidationError(prefix + ".terminal_q", std::to_string(q), odd);
  if (p <= 0 || p % 2 == 0) throw ValidationError(prefix + ".terminal_p", std::to_string(p), odd);
  if (!(p > q && p < 2 * q))
    throw ValidationError(
        prefix + ".terminal_p", std::to_string(p),
        "an odd integer with q < p < 2q (q = terminal_q = " + std::to_string(q) + ")");
}

}  // namespace

void ControllerConfig::Validate() const {
  const std::string p = name.empty() ? std::string("controller") : name;
  RequireAxisArray(p + ".surface_slope", surface_slope, true);
  switch (law) {
    case ReachingLaw::kCsmc:
      RequireAxisArray(p + ".switching_gain", switching_gain, false);
      break;
    case ReachingLaw::kSosmc:
      RequireAxisArray(p + ".alpha", alpha, false);
      RequireAxisArray(p + ".gamma", gamma, false);
      break;
    case ReachingLaw::kAsosmc:
      RequireAxisArray(p + ".alpha", alpha, false);
      RequireAxisArray(p + ".beta", beta, false);
      RequireAxisArray(p + ".gamma", gamma, false);
      for (int i = 0; i < kNumAxes; ++i)
        RequireOpenInterval(p + ".epsilon[" + std::to_string(i) + "]", epsilon[i], 0.0, 1.0);
      RequirePositive(p + ".mu_shape.alpha", mu_shape.alpha);
      RequirePositive(p + ".mu_shape.p", mu_shape.p);
      break;
    case ReachingLaw::kCsmcBoundaryLayer:
      RequireAxisArray(p + ".switching_gain", switching_gain, false);
      RequireAxisArray(p + ".boundary_layer", boundary_layer, true);
      break;
    case ReachingLaw::kNtsmc:
      RequireAxisArray(p + ".switching_gain", switching_gain, false);
      RequireAxisArray(p + ".terminal_beta", terminal_beta, true);
      ValidateTerminalExponents(p, terminal_p, terminal_q);
      break;
  }
  if (desired_derivative == DesiredAngleDerivative::kCommandFilter)
    RequirePositive(p + ".filter_natural_frequency", filter_natural_frequency);
  if (guards.enabled) {
    RequireOpenInterval(p + ".guards.min_vertical_thrust_ratio", guards.min_vertical_thrust_ratio,
                        0.0, 1.0);
    RequireOpenInterval(p + ".guards.min_tilt_cosine", guards.min_tilt_cosine, 0.0, 1.0);
  }
  if (angle_limits == AngleLimitMode::kSaturate)
    RequireOpenInterval(p + ".max_desired_tilt", max_desired_tilt, 0.0, 0.5 * kPi);
}

ControllerConfig CsmcTable2() {
  ControllerConfig c;
  c.name = "csmc";
  c.law = ReachingLaw::kCsmc;
  c.switching_gain = {0.05, 0.05, 0.10, 0.001, 0.001, 0.050};  // K11, docs/model.md §9 Table 2
  return c;
}

ControllerConfig SosmcTable2() {
  ControllerConfig c;
  c.name = "sosmc";
  c.law = ReachingLaw::kSosmc;
  c.alpha = {0.05, 0.05, 1.00, 0.001, 0.001, 0.001};  // K21
  c.gamma = {0.05, 0.05, 15, 0.4, 0.4, 0.01};         // K22
  return c;
}

ControllerConfig AsosmcTable2(AsosmcGainMapping mapping) {
  ControllerConfig c;
  c.name = "asosmc";
  c.law = ReachingLaw::kAsosmc;
  const AxisArray k31 = {0.05, 0.05, 1, 0.001, 0.001, 0.001};
  const AxisArray k32 = {0.05, 0.05, 15, 0.4, 0.4, 0.01};
  const AxisArray k33 = {0.05, 0.05, 12, 12, 12, 12};
  c.alpha = k31;  // docs/model.md §9: alpha = K31 (high confidence)
  if (mapping == AsosmcGainMapping::kBetaK33) {
    c.beta = k33;  // recommended mapping, docs/model.md §13 item 11
    c.gamma = k32;
  } else {
    c.beta = k32;
    c.gamma = k33;
  }
  c.epsilon = {0.65, 0.65, 0.65, 0.50, 0.50, 0.50};
  return c;
}

std::vector<std::string> ControllerPresetNames() {
  return {"csmc", "sosmc", "asosmc", "asosmc-beta-k32", "csmc-bl", "ntsmc"};
}

std::optional<ControllerConfig> ControllerPreset(std::string_view name) {
  if (name == "csmc") return CsmcTable2();
  if (name == "sosmc") return SosmcTable2();
  if (name == "asosmc") return AsosmcTable2(AsosmcGainMapping::kBetaK33);
  if (name == "asosmc-beta-k32") {
    ControllerConfig c = AsosmcTable2(AsosmcGainMapping::kBetaK32);
    c.name = "asosmc-beta-k32";
    return c;
  }
  if (name == "csmc-bl") return CsmcBoundaryLayerPreset();
  if (name == "ntsmc") return NtsmcPreset();
  return std::nullopt;
}

// The textbook design rule K >= D + eta (docs/baselines.md §3): D is the paper disturbance's
// amplitude per channel (0.5 m/s^2, 0.25 rad/s^2, docs/model.md §10); K leaves a margin eta of
// 0.5 for the rest of the model error (the unmodelled desired-angle derivatives, the coupling
// of the position channels through the tilt).
constexpr AxisArray kSwitchingGainForPaperDisturbance = {1.0, 1.0, 1.0, 0.75, 0.75, 0.75};

ControllerConfig CsmcBoundaryLayerPreset() {
  ControllerConfig c;
  c.name = "csmc-bl";
  c.law = ReachingLaw::kCsmcBoundaryLayer;
  c.switching_gain = kSwitchingGainForPaperDisturbance;
  // Phi / c = 0.02 m (rad): the ultimate error bound the layer allows, with the surface slope
  // c = 2.5 of Table 2.
  c.boundary_layer = {0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
  return c;
}

ControllerConfig NtsmcPreset() {
  ControllerConfig c;
  c.name = "ntsmc";
  c.law = ReachingLaw::kNtsmc;
  c.switching_gain = kSwitchingGainForPaperDisturbance;
  // p/q = 5/3 (Feng, Yu and Man's example range); beta = 1 puts the surface's time to zero
  // from a 1 m error at p / (beta^{q/p} (p - q)) = 2.5 s.
  c.terminal_beta = {1, 1, 1, 1, 1, 1};
  c.terminal_p = 5;
  c.terminal_q = 3;
  // The position channels' -K sgn(s) makes the desired tilt jump by about atan(K / g) at each
  // switch; the backward difference turns each jump into a spike of phi_d' and phi_d'' that the
  // terminal attitude surface (whose equivalent control damps e' only as |e'|^{1/3}) cannot
  // absorb: with it every tried gain diverged within 15 s (docs/baselines.md §4). The command
  // filter gives bounded derivatives.
  c.desired_derivative = DesiredAngleDerivative::kCommandFilter;
  c.filter_natural_frequency = 50.0;
  return c;
}

std::string_view ReachingLawName(ReachingLaw law) { return EnumName(law); }

}  // namespace quadsmc
