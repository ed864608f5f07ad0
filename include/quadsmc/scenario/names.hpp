#pragma once
/// @file The stable lowercase names of every enum in the scenario format (docs/scenarios.md).
///
/// The spellings are the core's tables (quadsmc/common/enum_names.hpp), the one place where a
/// scenario-file spelling maps to a library enum: the loader, the writer, `quadsmc list`, the
/// manifest's "options" and the error messages all read them, so a name can never mean two
/// things. This header adds what the scenario format calls each enum (EnumTitle).

#include <string_view>

#include "quadsmc/common/enum_names.hpp"

namespace quadsmc::scenario {

using quadsmc::EnumAllowed;
using quadsmc::EnumEntry;
using quadsmc::EnumFromName;
using quadsmc::EnumName;
using quadsmc::EnumTable;

/// What an enum is called in `quadsmc list` and in messages ("model.gravity (docs/model.md §13 item
/// 1)").
template <class E>
std::string_view EnumTitle();

#define QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(E) \
  template <>                                  \
  std::string_view EnumTitle<E>();
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(GravitySign)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(PitchGyroSign)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(YawDragForm)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(DisturbanceMode)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(MixerPattern)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(ReachingLaw)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(EquivalentErrorTerm)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(DesiredAngleDerivative)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(ThrustAngles)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(AngleLimitMode)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(Mu1Form)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(Mu2Form)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(IntegratorKind)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(ControllerTiming)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(DisturbanceShape)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(Axis)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(RunStatus)
QUADSMC_SCENARIO_DECLARE_ENUM_TITLE(DivergenceReason)
#undef QUADSMC_SCENARIO_DECLARE_ENUM_TITLE

/// Disturbance presets of the scenario format: "paper" (docs/model.md §10) and "none".
inline constexpr std::string_view kDisturbancePresetPaper = "paper";
inline constexpr std::string_view kDisturbancePresetNone = "none";

}  // namespace quadsmc::scenario
