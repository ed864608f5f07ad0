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
  return {"csmc", "sosmc", "asosmc", "asosmc-beta-k32"};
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
  return std::nullopt;
}

std::string_view ReachingLawName(ReachingLaw law) { return EnumName(law); }

}  // namespace quadsmc
