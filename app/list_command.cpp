#include "list_command.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <ostream>

#include "output_writers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/registry.hpp"

namespace quadsmc::cli {
namespace {

using nlohmann::json;
namespace sc = quadsmc::scenario;

template <class E>
void AddEnum(json& j, std::ostream* out) {
  json entries = json::array();
  for (const auto& e : sc::EnumTable<E>())
    entries.push_back({{"name", std::string(e.name)}, {"doc", std::string(e.doc)}});
  j[std::string(sc::EnumTitle<E>())] = entries;
  if (out == nullptr) return;
  *out << "\n" << sc::EnumTitle<E>() << "\n";
  bool first = true;
  for (const auto& e : sc::EnumTable<E>()) {
    std::string label = std::string(e.name) + (first ? " (default)" : "");
    label.resize(std::max<std::size_t>(label.size() + 1, 26), ' ');
    *out << "  " << label << e.doc << "\n";
    first = false;
  }
}

/// The kinds of one registry list, with their help lines.
void AddKinds(json& j, std::ostream* out, const char* key, const char* title,
              const std::vector<KindInfo>& kinds) {
  json entries = json::array();
  if (out) *out << title << "\n";
  bool first = true;
  for (const KindInfo& k : kinds) {
    entries.push_back({{"name", std::string(k.name)}, {"doc", std::string(k.help)}});
    if (out) {
      std::string label = std::string(k.name) + (first ? " (default)" : "");
      label.resize(std::max<std::size_t>(label.size() + 1, 26), ' ');
      *out << "  " << label << k.help << "\n";
    }
    first = false;
  }
  j[key] = entries;
}

}  // namespace

void PrintList(std::ostream& out, bool json_mode) {
  json j;
  std::ostream* text = json_mode ? nullptr : &out;
  AddKinds(j, text, "plant models", "plant models ([plant] model)", PlantModelKinds());
  if (text) *text << "\n";
  AddKinds(j, text, "controller kinds", "controller kinds", ControllerKinds());
  if (text) *text << "\n";
  json vehicles = json::array();
  if (text) *text << "vehicle presets ([vehicle] preset, [plant] preset)\n";
  for (const std::string& name : VehicleParameterPresetNames()) {
    const VehicleParameters p = *VehicleParametersPreset(name);
    vehicles.push_back({{"name", name},
                        {"mass", p.mass},
                        {"arm_length", p.arm_length},
                        {"inertia", {p.inertia_x, p.inertia_y, p.inertia_z}},
                        {"gravity", p.gravity}});
    if (text)
      *text << "  " << name << ": m = " << FormatDouble(p.mass)
            << " kg, l = " << FormatDouble(p.arm_length) << " m, I = (" << FormatDouble(p.inertia_x)
            << ", " << FormatDouble(p.inertia_y) << ", " << FormatDouble(p.inertia_z)
            << ") kg m^2, g = " << FormatDouble(p.gravity) << " m/s^2\n";
  }
  j["vehicle presets"] = vehicles;
  json controllers = json::array();
  if (text)
    *text << "\ncontroller presets ([[controllers]] preset; docs/model.md §9 Table 2, "
             "docs/baselines.md)\n";
  for (const AnyControllerConfig& c : AllControllerPresets()) {
    const std::string kind(ControllerKindName(c));
    const std::string law = LawLabel(c);
    controllers.push_back({{"name", ControllerName(c)}, {"kind", kind}, {"law", law}});
    if (text) *text << "  " << ControllerName(c) << ": kind " << kind << ", law " << law << "\n";
  }
  j["controller presets"] = controllers;
  json refs = json::array();
  if (text) *text << "\nreference kinds ([reference] kind)\n";
  for (const std::string& name : ReferenceKindNames()) {
    refs.push_back(name);
    if (text) *text << "  " << name << "\n";
  }
  j["reference kinds"] = refs;
  j["disturbance presets"] = {std::string(sc::kDisturbancePresetPaper),
                              std::string(sc::kDisturbancePresetNone)};
  if (text)
    *text << "\ndisturbance presets ([disturbance] preset)\n"
          << "  paper    0.5 sin(0.5 t) on x, y, z and 0.25 cos(pi t) on roll, pitch, yaw from "
             "onset (docs/model.md §10)\n"
          << "  none     no preset components (only [[disturbance.components]])\n";
  AddEnum<ReachingLaw>(j, text);
  AddEnum<IntegratorKind>(j, text);
  AddEnum<ControllerTiming>(j, text);
  AddEnum<DisturbanceShape>(j, text);
  AddEnum<Axis>(j, text);
  AddEnum<GravitySign>(j, text);
  AddEnum<PitchGyroSign>(j, text);
  AddEnum<YawDragForm>(j, text);
  AddEnum<MixerPattern>(j, text);
  AddEnum<DisturbanceMode>(j, text);
  AddEnum<EquivalentErrorTerm>(j, text);
  AddEnum<Mu1Form>(j, text);
  AddEnum<Mu2Form>(j, text);
  AddEnum<DesiredAngleDerivative>(j, text);
  AddEnum<ThrustAngles>(j, text);
  AddEnum<AngleLimitMode>(j, text);
  if (json_mode)
    out << j.dump(2) << "\n";
  else
    out << "\nEvery key, unit and default: docs/scenarios.md\n";
}

}  // namespace quadsmc::cli
