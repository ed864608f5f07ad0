#pragma once
/// @file The one spelling of every enum value of the core library ("ode3", "asosmc",
/// "position_limit"), with a line of documentation each.
///
/// The tables (src/common/enum_names.cpp) are the only place a value is spelled: the core's own
/// name functions (IntegratorName, ReachingLawName, RunStatusName, ...), the scenario format
/// (quadsmc/scenario/names.hpp), the result files and `quadsmc list` all read them, so a name
/// can never mean two things.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc {

/// One spelling of one enum value, with a line of documentation for `quadsmc list`.
template <class E>
struct EnumEntry {
  E value;
  std::string_view name;
  std::string_view doc;
};

/// The table of an enum (specialised for every enum below); the first entry is the library
/// default.
template <class E>
std::span<const EnumEntry<E>> EnumTable();

#define QUADSMC_DECLARE_ENUM_TABLE(E) \
  template <>                         \
  std::span<const EnumEntry<E>> EnumTable();
QUADSMC_DECLARE_ENUM_TABLE(GravitySign)
QUADSMC_DECLARE_ENUM_TABLE(PitchGyroSign)
QUADSMC_DECLARE_ENUM_TABLE(YawDragForm)
QUADSMC_DECLARE_ENUM_TABLE(DisturbanceMode)
QUADSMC_DECLARE_ENUM_TABLE(MixerPattern)
QUADSMC_DECLARE_ENUM_TABLE(ReachingLaw)
QUADSMC_DECLARE_ENUM_TABLE(EquivalentErrorTerm)
QUADSMC_DECLARE_ENUM_TABLE(DesiredAngleDerivative)
QUADSMC_DECLARE_ENUM_TABLE(ThrustAngles)
QUADSMC_DECLARE_ENUM_TABLE(AngleLimitMode)
QUADSMC_DECLARE_ENUM_TABLE(Mu1Form)
QUADSMC_DECLARE_ENUM_TABLE(Mu2Form)
QUADSMC_DECLARE_ENUM_TABLE(IntegratorKind)
QUADSMC_DECLARE_ENUM_TABLE(ControllerTiming)
QUADSMC_DECLARE_ENUM_TABLE(DisturbanceShape)
QUADSMC_DECLARE_ENUM_TABLE(Axis)
QUADSMC_DECLARE_ENUM_TABLE(RunStatus)
QUADSMC_DECLARE_ENUM_TABLE(DivergenceReason)
QUADSMC_DECLARE_ENUM_TABLE(RotorDynamics)
QUADSMC_DECLARE_ENUM_TABLE(WindModel)
#undef QUADSMC_DECLARE_ENUM_TABLE

/// The name of an enum value ("?" for a value missing from its table: a programming error).
template <class E>
std::string_view EnumName(E value) {
  for (const auto& e : EnumTable<E>())
    if (e.value == value) return e.name;
  return "?";
}

/// The value spelled `name`, or nullopt.
template <class E>
std::optional<E> EnumFromName(std::string_view name) {
  for (const auto& e : EnumTable<E>())
    if (e.name == name) return e.value;
  return std::nullopt;
}

/// The allowed spellings for a message: "\"z-up\" or \"paper-literal\"".
template <class E>
std::string EnumAllowed() {
  std::string out;
  const auto table = EnumTable<E>();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i > 0) out += i + 1 == table.size() ? " or " : ", ";
    out += '"';
    out += table[i].name;
    out += '"';
  }
  return out;
}

}  // namespace quadsmc
