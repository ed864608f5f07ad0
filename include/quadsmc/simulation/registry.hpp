#pragma once
/// @file The registry of plant models and controllers: every kind declared once, here.
///
/// A kind's name and help line are its own (kName, kHelp); this file lists the kinds and says
/// how each is built from an experiment. The loader, `quadsmc list`, the simulator and the
/// conformance tests read these lists, so adding a kind is its own files plus one line in each
/// list below (docs/architecture.md).

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/open_loop.hpp"
#include "quadsmc/control/pid_cascade.hpp"
#include "quadsmc/control/se3_controller.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/model/rigid_body_model.hpp"
#include "quadsmc/simulation/concepts.hpp"
#include "quadsmc/simulation/simulation_config.hpp"

namespace quadsmc {

template <class... T>
struct TypeList {};

/// Every plant model. The first is the default.
using PlantModels = TypeList<EulerRateModel, RigidBodyModel>;
/// Every controller kind. The first is the default of a [[controllers]] table.
using ControllerModels =
    TypeList<CascadeController, PidCascadeController, Se3Controller, OpenLoopController>;

template <class... T>
constexpr bool AllPlantModels(TypeList<T...>) {
  return (PlantModel<T> && ...);
}
template <class... T>
constexpr bool AllControllerModels(TypeList<T...>) {
  return (ControllerModel<T> && ...);
}
static_assert(AllPlantModels(PlantModels{}), "a registered plant does not satisfy PlantModel");
static_assert(AllControllerModels(ControllerModels{}),
              "a registered controller does not satisfy ControllerModel");

/// Any registered controller's configuration: one alternative per kind, in registry order.
template <class... T>
std::variant<typename T::Config...> ConfigVariantOf(TypeList<T...>);
using AnyControllerConfig = decltype(ConfigVariantOf(ControllerModels{}));

namespace detail {
template <class Config, class... T>
constexpr std::size_t KindIndexOf(TypeList<T...>) {
  std::size_t i = 0, found = sizeof...(T);
  ((std::is_same_v<Config, typename T::Config> ? (found = i, ++i) : ++i), ...);
  return found;
}
template <std::size_t I, class... T>
using KindAt = std::tuple_element_t<I, std::tuple<T...>>;
template <class Config, class... T>
auto ControllerOfConfig(TypeList<T...> list) -> KindAt<KindIndexOf<Config>(TypeList<T...>{}), T...>;
}  // namespace detail

/// The controller kind whose Config is `Config`.
template <class Config>
using ControllerOf = decltype(detail::ControllerOfConfig<Config>(ControllerModels{}));

/// Calls fn(config, std::type_identity<C>{}) with the controller kind C that `config` holds.
template <class Fn>
decltype(auto) VisitController(const AnyControllerConfig& config, Fn&& fn) {
  return std::visit(
      [&](const auto& c) -> decltype(auto) {
        using C = ControllerOf<std::decay_t<decltype(c)>>;
        return fn(c, std::type_identity<C>{});
      },
      config);
}

/// The configuration's own name (the controller's name in a comparison).
inline const std::string& ControllerName(const AnyControllerConfig& config) {
  return std::visit([](const auto& c) -> const std::string& { return c.name; }, config);
}
/// The registered kind ("smc", "pid", ...) of a configuration.
inline std::string_view ControllerKindName(const AnyControllerConfig& config) {
  return VisitController(config, [](const auto&, auto kind) -> std::string_view {
    return decltype(kind)::type::kName;
  });
}
/// Throws ValidationError naming "<name>.<field>".
inline void ValidateController(const AnyControllerConfig& config) {
  std::visit([](const auto& c) { c.Validate(); }, config);
}

/// How each plant model is built from an experiment.
inline EulerRateModel MakePlant(std::type_identity<EulerRateModel>, const SimulationConfig& s) {
  return EulerRateModel(s.plant, s.model);
}
inline RigidBodyModel MakePlant(std::type_identity<RigidBodyModel>, const SimulationConfig& s) {
  return RigidBodyModel(s.plant, s.model, s.rotors, s.aero);
}

/// How each controller is built from an experiment and its configuration.
inline CascadeController MakeController(std::type_identity<CascadeController>,
                                        const SimulationConfig& s, const ControllerConfig& c) {
  return CascadeController(c, s.nominal, s.model.yaw_input_coefficient);
}

inline PidCascadeController MakeController(std::type_identity<PidCascadeController>,
                                           const SimulationConfig& s, const PidConfig& c) {
  return PidCascadeController(c, s.nominal, s.model.yaw_input_coefficient);
}

inline Se3Controller MakeController(std::type_identity<Se3Controller>, const SimulationConfig& s,
                                    const Se3Config& c) {
  return Se3Controller(c, s.nominal, s.model.yaw_input_coefficient);
}

inline OpenLoopController MakeController(std::type_identity<OpenLoopController>,
                                         const SimulationConfig& s, const OpenLoopConfig& c) {
  return OpenLoopController(c, s.nominal);
}

/// The named presets of each controller kind (`quadsmc list`, the conformance tests). Preset
/// names are unique across kinds.
inline std::vector<ControllerConfig> ControllerPresets(std::type_identity<CascadeController>) {
  std::vector<ControllerConfig> presets;
  for (const std::string& name : ControllerPresetNames())
    presets.push_back(*ControllerPreset(name));
  return presets;
}
/// PX4's default gains, the rate loop scaled by inertia (docs/baselines.md §1).
inline std::vector<PidConfig> ControllerPresets(std::type_identity<PidCascadeController>) {
  return {PidConfig{}};
}
/// RotorPy's gains (docs/baselines.md §2).
inline std::vector<Se3Config> ControllerPresets(std::type_identity<Se3Controller>) {
  return {Se3Config{}};
}
/// The hover thrust on every rotor: the bare plant (docs/realism.md).
inline std::vector<OpenLoopConfig> ControllerPresets(std::type_identity<OpenLoopController>) {
  return {OpenLoopConfig{}};
}

/// Every preset of every controller kind, in registry order (preset names are unique across
/// kinds: a [[controllers]] table may name one without its kind).
inline std::vector<AnyControllerConfig> AllControllerPresets() {
  std::vector<AnyControllerConfig> out;
  [&]<class... T>(TypeList<T...>) {
    (
        [&] {
          for (auto& c : ControllerPresets(std::type_identity<T>{})) out.emplace_back(std::move(c));
        }(),
        ...);
  }(ControllerModels{});
  return out;
}

/// The name and help line of one registered kind.
struct KindInfo {
  std::string_view name;
  std::string_view help;
};

namespace detail {
template <class... T>
std::vector<KindInfo> InfosOf(TypeList<T...>) {
  return {KindInfo{T::kName, T::kHelp}...};
}
template <class Fn, class... T>
decltype(auto) WithKind(std::string_view what, std::string_view name, Fn&& fn, TypeList<T...>) {
  using R = decltype(fn(std::type_identity<std::tuple_element_t<0, std::tuple<T...>>>{}));
  if constexpr (std::is_void_v<R>) {
    const bool found = ((T::kName == name ? (fn(std::type_identity<T>{}), true) : false) || ...);
    if (!found)
      throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "'");
  } else {
    std::optional<R> r;
    ((T::kName == name ? (r.emplace(fn(std::type_identity<T>{})), true) : false) || ...);
    if (!r)
      throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "'");
    return std::move(*r);
  }
}
}  // namespace detail

/// Every plant model and controller kind, in registry order.
inline std::vector<KindInfo> PlantModelKinds() { return detail::InfosOf(PlantModels{}); }
inline std::vector<KindInfo> ControllerKinds() { return detail::InfosOf(ControllerModels{}); }

/// Calls fn(std::type_identity<P>{}) for the plant model named `name` (one dispatch per run,
/// outside the step loop). Throws std::invalid_argument for an unknown name.
template <class Fn>
decltype(auto) WithPlantModel(std::string_view name, Fn&& fn) {
  return detail::WithKind("plant model", name, std::forward<Fn>(fn), PlantModels{});
}

/// Whether the named plant model reports rotor saturation (Metrics::rotor_saturation).
inline bool PlantReportsRotorSaturation(std::string_view plant_model) {
  return []<class... P>(TypeList<P...>, std::string_view name) {
    return ((P::kName == name && HasRotorSaturation<P>) || ...);
  }(PlantModels{}, plant_model);
}

}  // namespace quadsmc
