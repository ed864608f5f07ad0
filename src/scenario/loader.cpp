// toml::table -> validated Scenario: the strict schema of docs/scenarios.md.
#include <algorithm>
#include <cmath>
#include <set>

#include "controller_fields.hpp"
#include "realism_fields.hpp"
#include "internal.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/scenario/number_domain.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "strict_reader.hpp"

namespace quadsmc::scenario {
namespace {

using detail::Field;
using detail::MakeError;
using detail::ValueText;
using Reader = detail::StrictReader;

using Domain = NumberDomain;  // the set a number must lie in (every number is finite)
constexpr Domain kFinite{Domain::kFinite};
constexpr Domain kPositive{Domain::kPositive};
constexpr Domain kNonNegative{Domain::kNonNegative};
constexpr Domain Open(double lo, double hi) { return {Domain::kOpen, lo, hi}; }
constexpr Domain Closed(double lo, double hi) { return {Domain::kClosed, lo, hi}; }
constexpr Domain Greater(double lo) { return {Domain::kGreater, lo, 0.0}; }
constexpr Domain LeftOpen(double lo, double hi) { return {Domain::kLeftOpen, lo, hi}; }
constexpr Domain RightOpen(double lo, double hi) { return {Domain::kRightOpen, lo, hi}; }

// Every number has a range that keeps the flight finite: values near +-1e300 (or near 0 where a
// key divides) overflow what the model derives from them at the first step. The bounds are
// wide (a vehicle of a milligram to a thousand tonnes, gains far above any tuning) and are
// checked by tests/cli/numeric_ranges_test.cpp at their ends.
constexpr Domain kGain = Closed(0.0, 1e4);           // reaching gains [m/s^2, rad/s^2 units]
constexpr Domain kSlope = LeftOpen(0.0, 1e3);        // surface slopes c [1/s]
constexpr Domain kRate = Closed(-1e3, 1e3);          // angular frequencies, rates [rad/s]
constexpr Domain kInertia = Closed(1e-12, 1e6);      // [kg m^2]
constexpr Domain kInertiaProduct = Closed(-1e6, 1e6);  // products of inertia [kg m^2]
constexpr Domain kCoefficient = Closed(1e-15, 1e3);  // rotor thrust and torque coefficients
constexpr Domain kLength = Closed(-1e6, 1e6);        // positions and amplitudes [m]
constexpr Domain kPositiveLength = LeftOpen(0.0, 1e6);
constexpr Domain kSpeed = Closed(-1e4, 1e4);  // velocities [m/s]

bool IsSafeName(std::string_view s) {
  if (s.empty() || s.size() > 64 || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}
constexpr const char* kSafeNameRule = "1 to 64 characters from A-Z a-z 0-9 _ - . (a file name)";

void ReadVehicleFields(Reader& r, VehicleParameters& p) {
  using V = VehicleParameters;
  r.Fields(p, Field{"gravity", &V::gravity, LeftOpen(0.0, 1e3)},
           Field{"arm_length", &V::arm_length, LeftOpen(0.0, 100.0)},
           Field{"mass", &V::mass, Closed(1e-6, 1e6)}, Field{"inertia_x", &V::inertia_x, kInertia},
           Field{"inertia_y", &V::inertia_y, kInertia}, Field{"inertia_z", &V::inertia_z, kInertia},
           Field{"rotor_inertia", &V::rotor_inertia, Closed(0.0, 1.0)},
           Field{"drag", &V::drag, Closed(0.0, 1e3)},
           Field{"thrust_coefficient", &V::thrust_coefficient, kCoefficient},
           Field{"torque_coefficient", &V::torque_coefficient, kCoefficient},
           Field{"inertia_xy", &V::inertia_xy, kInertiaProduct},
           Field{"inertia_xz", &V::inertia_xz, kInertiaProduct},
           Field{"inertia_yz", &V::inertia_yz, kInertiaProduct});
}

// The fields of a realism section (realism_fields.hpp), then its unknown keys refused.
template <class T>
void ReadSection(Reader r, T& object) {
  std::apply([&](const auto&... field) { r.Fields(object, field...); }, detail::FieldsOf(&object));
  r.Finish();
}

VehicleParameters PresetOrFail(Reader& r, std::string_view key, const std::string& def,
                               std::string* chosen) {
  const std::string name = r.Choice(key, def, VehicleParameterPresetNames());
  if (chosen != nullptr) *chosen = name;
  return *VehicleParametersPreset(name);
}

ModelOptions ReadModel(Reader r) {
  using O = ModelOptions;
  ModelOptions m;
  r.Fields(m, Field{"gravity", &O::gravity}, Field{"pitch_gyro", &O::pitch_gyro},
           Field{"yaw_input_coefficient", &O::yaw_input_coefficient});
  // u4 is divided by it (docs/model.md §6): its size is bounded away from 0 as well as above.
  if (!(std::abs(m.yaw_input_coefficient) >= 1e-6 && std::abs(m.yaw_input_coefficient) <= 1e6))
    r.Fail(r.table().get("yaw_input_coefficient"), r.Key("yaw_input_coefficient"),
           FormatDouble(m.yaw_input_coefficient),
           "non-zero (u4 must act on yaw), with 1e-06 <= |c| <= 1e+06");
  r.Fields(m, Field{"yaw_drag", &O::yaw_drag}, Field{"disturbance_mode", &O::disturbance_mode});
  Reader mx = r.Sub("mixer");
  using X = decltype(m.mixer);
  mx.Fields(m.mixer, Field{"pattern", &X::pattern},
            Field{"clamp_negative_squares", &X::clamp_negative_squares});
  if (const toml::node* n = mx.Get("matrix")) {
    const auto* a = n->as_array();
    const std::string allowed = "a 4x4 array of finite numbers [[...], [...], [...], [...]]";
    if (a == nullptr || a->size() != 4) mx.Fail(n, mx.Key("matrix"), ValueText(*n), allowed);
    for (std::size_t i = 0; i < 4; ++i) {
      const toml::node* row = a->get(i);
      const std::string rk = mx.Key("matrix") + "[" + std::to_string(i) + "]";
      if (!row->is_array() || row->as_array()->size() != 4)
        mx.Fail(row, rk, ValueText(*row), "an array of 4 finite numbers");
      for (std::size_t j = 0; j < 4; ++j)
        m.mixer.custom_matrix(static_cast<int>(i), static_cast<int>(j)) =
            mx.NumberOf(*row->as_array()->get(j), rk + "[" + std::to_string(j) + "]", kFinite);
    }
  }
  const auto spin = mx.Numbers<4>("spin",
                                  {m.mixer.custom_spin[0], m.mixer.custom_spin[1],
                                   m.mixer.custom_spin[2], m.mixer.custom_spin[3]},
                                  kFinite);
  for (std::size_t i = 0; i < 4; ++i) {
    if (spin[i] != 1.0 && spin[i] != -1.0)
      mx.Fail(mx.table().get("spin"), mx.Key("spin") + "[" + std::to_string(i) + "]",
              FormatDouble(spin[i]), "1 or -1 (spin direction about body +z)");
    m.mixer.custom_spin[static_cast<int>(i)] = spin[i];
  }
  mx.Finish();
  r.Finish();
  return m;
}

ReferenceSpec ReadReference(Reader r) {
  const std::string kind = r.Choice("kind", "paper", ReferenceKindNames());
  ReferenceSpec spec;
  if (kind == "paper") {
    using P = PaperTrajectory;
    PaperTrajectory p;
    r.Fields(p, Field{"amplitude", &P::amplitude, kLength},
             Field{"angular_frequency", &P::angular_frequency, kRate},
             Field{"step_height", &P::step_height, kLength},
             Field{"step_time", &P::step_time, kNonNegative}, Field{"yaw", &P::yaw});
    spec = p;
  } else if (kind == "hover") {
    using H = HoverReference;
    HoverReference h;
    r.Fields(h, Field{"position", &H::position, kLength}, Field{"yaw", &H::yaw});
    spec = h;
  } else if (kind == "helix") {
    using H = HelixReference;
    HelixReference h;
    r.Fields(h, Field{"center", &H::center, kLength}, Field{"radius", &H::radius, kPositiveLength},
             Field{"angular_frequency", &H::angular_frequency, kRate},
             Field{"climb_rate", &H::climb_rate, kSpeed}, Field{"phase", &H::phase},
             Field{"yaw", &H::yaw});
    spec = h;
  } else {
    using F = FigureEightReference;
    FigureEightReference f;
    r.Fields(f, Field{"center", &F::center, kLength},
             Field{"amplitude_x", &F::amplitude_x, kPositiveLength},
             Field{"amplitude_y", &F::amplitude_y, kPositiveLength},
             Field{"angular_frequency", &F::angular_frequency, kRate}, Field{"yaw", &F::yaw});
    spec = f;
  }
  r.Finish();
  return spec;
}

DisturbanceSource ReadDisturbance(Reader r) {
  DisturbanceSource d;
  d.preset = r.Choice("preset", d.preset,
                      {std::string(kDisturbancePresetPaper), std::string(kDisturbancePresetNone)});
  using S = DisturbanceSource;
  r.Fields(d, Field{"onset", &S::onset, kNonNegative}, Field{"time_shifted", &S::time_shifted},
           Field{"scale", &S::scale, Closed(-1e3, 1e3)});
  if (const toml::array* a = r.TableArray("components")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      Reader c(*a->get(i)->as_table(), r.Key("components") + "[" + std::to_string(i) + "]",
               r.source());
      DisturbanceComponent comp;
      if (!c.Has("axis"))
        c.Fail(a->get(i), c.Key("axis"), "(missing)", EnumAllowed<Axis>(),
               "missing key (one of " + EnumAllowed<Axis>() + ")");
      using C = DisturbanceComponent;
      c.Fields(comp, Field{"axis", &C::axis}, Field{"shape", &C::shape},
               Field{"amplitude", &C::amplitude, Closed(-1e3, 1e3)},
               Field{"frequency", &C::frequency, kRate}, Field{"phase", &C::phase},
               Field{"start_time", &C::start_time, kNonNegative});
      if (auto end = c.OptionalNumber("end_time", Greater(comp.start_time))) comp.end_time = *end;
      c.Fields(comp, Field{"time_shifted", &C::time_shifted});
      c.Finish();
      d.components.push_back(comp);
    }
  }
  r.Finish();
  return d;
}

// Each controller kind's own keys of a [[controllers]] table (one overload per registered
// kind): `k` holds the preset's values, the name and the kind's defaults from the experiment.
void ReadControllerFields(Reader& c, ControllerConfig& k, const SimulationConfig& sim) {
  k.yaw_drag = sim.model.yaw_drag;  // the controller assumes the plant's form unless told otherwise
  if (c.Has("law")) k.law = c.Enum("law", k.law);
  using K = ControllerConfig;
  c.Fields(k, Field{"surface_slope", &K::surface_slope, kSlope},
           Field{"switching_gain", &K::switching_gain, kGain}, Field{"alpha", &K::alpha, kGain},
           Field{"beta", &K::beta, kGain}, Field{"gamma", &K::gamma, kGain},
           Field{"epsilon", &K::epsilon, Open(0.0, 1.0)}, Field{"mu1_form", &K::mu1_form},
           Field{"mu2_form", &K::mu2_form},
           Field{"boundary_layer", &K::boundary_layer, LeftOpen(0.0, 1e3)},
           Field{"terminal_beta", &K::terminal_beta, LeftOpen(0.0, 1e3)});
  // docs/baselines.md §4: odd q >= 3 and odd p in (q, 2q), so the range of p follows q's.
  k.terminal_q = static_cast<int>(c.Integer("terminal_q", k.terminal_q, 3, 999, " (odd)"));
  k.terminal_p = static_cast<int>(
      c.Integer("terminal_p", k.terminal_p, k.terminal_q + 2, 2 * k.terminal_q - 1,
                " (odd, between terminal_q = " + std::to_string(k.terminal_q) + " and twice it)"));
  {
    Reader s = c.Sub("mu_shape");
    using M = decltype(k.mu_shape);
    s.Fields(k.mu_shape, Field{"alpha", &M::alpha, kPositive}, Field{"p", &M::p, kPositive});
    s.Finish();
  }
  c.Fields(k, Field{"error_term", &K::error_term},
           Field{"desired_derivative", &K::desired_derivative},
           Field{"filter_natural_frequency", &K::filter_natural_frequency, kPositive},
           Field{"thrust_angles", &K::thrust_angles}, Field{"yaw_drag", &K::yaw_drag});
  // The command filter is advanced by forward Euler over the time between evaluations (Ts
  // sampled, at most h continuous): stable only for w_n dt < 2.
  const double dt = sim.timing == ControllerTiming::kSampled ? sim.control_period : sim.step;
  if (k.desired_derivative == DesiredAngleDerivative::kCommandFilter &&
      !(k.filter_natural_frequency * dt < 2.0))
    c.Fail(c.table().get("filter_natural_frequency") != nullptr
               ? c.table().get("filter_natural_frequency")
               : &c.table(),
           c.Key("filter_natural_frequency"), FormatDouble(k.filter_natural_frequency),
           "in the open interval (0, " + FormatDouble(2.0 / dt) +
               ") (2 / the time between evaluations, " + FormatDouble(dt) +
               " s: the command filter's forward-Euler step is stable below it)");
  {
    Reader g = c.Sub("guards");
    using G = decltype(k.guards);
    g.Fields(k.guards, Field{"enabled", &G::enabled},
             Field{"min_vertical_thrust_ratio", &G::min_vertical_thrust_ratio, Open(0.0, 1.0)},
             Field{"min_tilt_cosine", &G::min_tilt_cosine, Open(0.0, 1.0)});
    g.Finish();
  }
  c.Fields(k, Field{"angle_limits", &K::angle_limits},
           Field{"max_desired_tilt", &K::max_desired_tilt, LeftOpen(0.0, 0.5 * kPi)});
}

// The kinds whose keys are one field list (controller_fields.hpp).
template <detail::FlatControllerConfig K>
void ReadControllerFields(Reader& c, K& k, const SimulationConfig&) {
  std::apply([&](const auto&... field) { c.Fields(k, field...); }, detail::FieldsOf(&k));
}

// The preset a [[controllers]] table starts from: `preset`, or the kind's default (the SMC
// kind's is the one named after its law).
struct ChosenPreset {
  std::string name;
  AnyControllerConfig config;
};

ChosenPreset ChoosePreset(Reader& c) {
  std::vector<std::string> kinds;
  for (const KindInfo& k : ControllerKinds()) kinds.emplace_back(k.name);
  const std::vector<AnyControllerConfig> presets = AllControllerPresets();
  std::vector<std::string> names;
  for (const auto& p : presets) names.push_back(ControllerName(p));
  const std::optional<std::string> kind =
      c.Has("kind") ? std::optional(c.Choice("kind", kinds.front(), kinds)) : std::nullopt;
  if (!kind) c.Get("kind");
  if (c.Has("law") && kind && *kind != CascadeController::kName)
    c.Fail(c.table().get("law"), c.Key("law"), c.Text(*c.table().get("law")),
           "absent: `law` belongs to kind \"" + std::string(CascadeController::kName) +
               "\", this controller is kind \"" + *kind + "\"");
  std::string def;
  if (!kind || *kind == CascadeController::kName) {
    def = std::string(
        EnumName(c.Has("law") ? c.Enum("law", ReachingLaw::kAsosmc) : ReachingLaw::kAsosmc));
  } else {
    for (const auto& p : presets)
      if (ControllerKindName(p) == *kind) {
        def = ControllerName(p);
        break;
      }
  }
  const std::string name = c.Choice("preset", def, names);
  const auto it = std::find_if(presets.begin(), presets.end(),
                               [&](const auto& p) { return ControllerName(p) == name; });
  if (kind && ControllerKindName(*it) != *kind)
    c.Fail(c.table().get("preset"), c.Key("preset"), "\"" + name + "\"",
           "a preset of kind \"" + *kind + "\" (\"" + name + "\" is a \"" +
               std::string(ControllerKindName(*it)) + "\" controller)");
  return {name, *it};
}

void ReadControllers(Reader& root, Scenario& s) {
  const toml::array* a = root.TableArray("controllers");
  const std::string_view src = s.source;
  if (a == nullptr) {  // the paper's comparison (docs/model.md §9 Table 2)
    for (const char* p : {"csmc", "sosmc", "asosmc"}) {
      ControllerConfig k = *ControllerPreset(p);
      k.yaw_drag = s.simulation.model.yaw_drag;
      s.controllers.push_back(k);
      s.controller_presets.emplace_back(p);
    }
    return;
  }
  if (a->empty())
    root.Fail(root.table().get("controllers"), "controllers", "[]", "",
              "at least one [[controllers]] table is needed");
  std::set<std::string> names;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *a->get(i)->as_table();
    Reader c(t, "controllers[" + std::to_string(i) + "]", src);
    ChosenPreset preset = ChoosePreset(c);
    const std::string name = c.String("name", ControllerName(preset.config));
    if (!IsSafeName(name)) c.Fail(t.get("name"), c.Key("name"), "\"" + name + "\"", kSafeNameRule);
    if (!names.insert(name).second)
      c.Fail(t.get("name") != nullptr ? t.get("name") : &t, c.Key("name"), "\"" + name + "\"",
             "unique among the controllers (two are named \"" + name + "\")");
    c.set_path("controllers." + name);
    std::visit(
        [&](auto& k) {
          k.name = name;
          ReadControllerFields(c, k, s.simulation);
        },
        preset.config);
    c.Finish();
    s.controllers.push_back(std::move(preset.config));
    s.controller_presets.push_back(preset.name);
  }
}

std::vector<MetricWindow> ReadWindows(Reader& m, double duration) {
  std::vector<MetricWindow> out;
  const toml::array* a = m.TableArray("windows");
  if (a == nullptr) return out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *a->get(i)->as_table();
    Reader w(t, m.Key("windows") + "[" + std::to_string(i) + "]", m.source());
    MetricWindow win;
    win.name = w.String("name", "");
    if (!IsSafeName(win.name))
      w.Fail(t.get("name"), w.Key("name"), "\"" + win.name + "\"", kSafeNameRule);
    if (!names.insert(win.name).second)
      w.Fail(t.get("name"), w.Key("name"), "\"" + win.name + "\"", "unique among the windows");
    win.t_start = w.Number("t_start", 0.0, Closed(0.0, duration));
    if (auto end = w.OptionalNumber("t_end", Greater(win.t_start))) win.t_end = *end;
    w.Finish();
    out.push_back(win);
  }
  return out;
}

// Maps a core ValidationError field back to the scenario's key path.
std::string KeyPathOfField(const Scenario& s, const std::string& field) {
  for (const AnyControllerConfig& c : s.controllers)
    if (field.rfind(ControllerName(c) + ".", 0) == 0) return "controllers." + field;
  const std::string comp = "disturbance.components[";
  if (field.rfind(comp, 0) == 0) {
    const std::size_t close = field.find(']', comp.size());
    const std::size_t i = std::stoul(field.substr(comp.size(), close - comp.size()));
    const std::size_t preset_count =
        BuildDisturbance(s.disturbance).components.size() - s.disturbance.components.size();
    if (i < preset_count) return "disturbance.preset";
    return comp + std::to_string(i - preset_count) + field.substr(close);
  }
  return field;
}

}  // namespace

bool IsFigureFormatList(std::string_view text) {
  if (text == "none") return true;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string_view f = text.substr(start, end - start);
    if (f != "png" && f != "pdf" && f != "svg") return false;
    if (end == text.size()) return true;
    start = end + 1;
  }
}

std::filesystem::path Scenario::OutputDirectory() const {
  return output.directory.empty() ? std::filesystem::path("out") / name
                                  : std::filesystem::path(output.directory);
}

std::uint64_t Scenario::LogBytes() const {
  return static_cast<std::uint64_t>(simulation.LogRowCount()) * sizeof(LogRow) *
         static_cast<std::uint64_t>(controllers.size());
}

std::uint64_t Scenario::MetricsBytes() const {
  return MetricsAccumulator::PeakBytes(simulation.StepCount() + 1);
}

DisturbanceSpec BuildDisturbance(const DisturbanceSource& source) {
  DisturbanceSpec d;
  if (source.preset == kDisturbancePresetPaper)
    d = PaperDisturbance(source.time_shifted, source.onset);
  d.scale = source.scale;
  d.components.insert(d.components.end(), source.components.begin(), source.components.end());
  return d;
}

Scenario ScenarioFromTable(const toml::table& table, std::string_view source_name) {
  Scenario s;
  s.source = std::string(source_name);
  Reader root(table, "", s.source);

  std::string default_name = std::filesystem::path(s.source).stem().string();
  if (!IsSafeName(default_name)) default_name = "scenario";
  s.name = root.String("name", default_name);
  if (!IsSafeName(s.name))
    root.Fail(table.get("name"), "name", "\"" + s.name + "\"", kSafeNameRule);
  s.description = root.String("description", "");

  SimulationConfig& sim = s.simulation;
  {
    Reader v = root.Sub("vehicle");
    sim.nominal = PresetOrFail(v, "preset", "paper", &s.vehicle_preset);
    ReadVehicleFields(v, sim.nominal);
    v.Finish();
  }
  sim.plant = sim.nominal;
  if (root.Has("plant")) {
    Reader p = root.Sub("plant");
    std::vector<std::string> models;
    for (const KindInfo& k : PlantModelKinds()) models.emplace_back(k.name);
    sim.plant_model = p.Choice("model", models.front(), models);
    if (p.Has("preset"))
      sim.plant = PresetOrFail(p, "preset", "paper", &s.plant_preset);
    else
      p.Get("preset");
    ReadVehicleFields(p, sim.plant);
    p.Finish();
  } else {
    root.Get("plant");
  }
  // A vehicle preset brings its rotors and aerodynamics to a plant that has them (the paper's
  // model has neither); the sections' keys override them.
  if (sim.plant_model != EulerRateModel::kName) {
    const std::string& preset = s.plant_preset.empty() ? s.vehicle_preset : s.plant_preset;
    sim.rotors = RotorPresetOf(preset);
    sim.aero = AeroPresetOf(preset);
  }
  ReadSection(root.Sub("rotors"), sim.rotors);
  ReadSection(root.Sub("aero"), sim.aero);
  ReadSection(root.Sub("sensors"), sim.sensors);
  ReadSection(root.Sub("wind"), sim.wind);
  sim.model = ReadModel(root.Sub("model"));
  sim.reference = ReadReference(root.Sub("reference"));
  s.disturbance = ReadDisturbance(root.Sub("disturbance"));
  sim.disturbance = BuildDisturbance(s.disturbance);
  {
    Reader r = root.Sub("initial");
    using I = decltype(sim.initial);
    r.Fields(sim.initial, Field{"position", &I::position, kLength},
             Field{"velocity", &I::velocity, kSpeed}, Field{"euler", &I::euler, Closed(-kPi, kPi)},
             Field{"euler_rates", &I::euler_rates, kRate});
    if (r.Has("body_rates")) sim.initial.body_rates = r.Vector3("body_rates", Vec3::Zero(), kRate);
    r.Get("body_rates");
    if (r.Has("rotor_speeds")) {
      const auto w = r.Numbers<4>("rotor_speeds", {}, Closed(0.0, 1e6));
      sim.initial.rotor_speeds = Vec4(w[0], w[1], w[2], w[3]);
    }
    r.Get("rotor_speeds");
    r.Finish();
  }
  {
    Reader r = root.Sub("simulation");
    using C = SimulationConfig;
    r.Fields(sim, Field{"integrator", &C::integrator}, Field{"step", &C::step, kPositive},
             Field{"duration", &C::duration, kPositive}, Field{"timing", &C::timing},
             Field{"control_period", &C::control_period, kPositive});
    // docs/model.md §11: a fixed step that divides the duration and the control period. A rule
    // between two keys points at the one the user wrote (the first one when both or neither).
    auto blame = [&r](const char* first, const char* second) {
      return r.Has(first) || !r.Has(second) ? std::string(first) : std::string(second);
    };
    auto fail = [&r](const std::string& k, double v, const std::string& allowed) {
      r.Fail(r.table().get(k), r.Key(k), FormatDouble(v), allowed);
    };
    const std::string step = FormatDouble(sim.step), duration = FormatDouble(sim.duration);
    const double n = sim.duration / sim.step;
    if (!(std::abs(n - std::round(n)) <= 1e-9 * std::max(1.0, n) && std::round(n) >= 1.0)) {
      if (blame("step", "duration") == "step")
        fail("step", sim.step, "a whole divisor of simulation.duration (" + duration + ")");
      fail("duration", sim.duration, "a whole multiple of simulation.step (" + step + ")");
    }
    if (n > 1e9) {
      if (blame("step", "duration") == "step")
        fail("step", sim.step,
             "at least simulation.duration / 1e9 = " + FormatDouble(sim.duration / 1e9) +
                 " (at most 1e9 steps in simulation.duration = " + duration + ")");
      fail("duration", sim.duration,
           "at most 1e9 x simulation.step = " + FormatDouble(sim.step * 1e9) +
               " (at most 1e9 steps of simulation.step = " + step + ")");
    }
    const double k = sim.control_period / sim.step;
    if (sim.timing == ControllerTiming::kSampled &&
        (!(k >= 1.0 - 1e-9) || !(std::abs(k - std::round(k)) <= 1e-9 * k))) {
      if (blame("control_period", "step") == "control_period")
        fail("control_period", sim.control_period,
             "a whole multiple of simulation.step (" + step + ")");
      fail("step", sim.step,
           "a whole divisor of simulation.control_period (" + FormatDouble(sim.control_period) +
               ")");
    }
    r.Finish();
  }
  {
    Reader r = root.Sub("limits");
    using L = decltype(sim.limits);
    r.Fields(sim.limits, Field{"max_tilt", &L::max_tilt, Open(0.0, kPi)},
             Field{"max_position", &L::max_position, kPositive});
    r.Finish();
  }
  {
    Reader r = root.Sub("metrics");
    using M = decltype(sim.metrics);
    r.Fields(sim.metrics, Field{"hf_cutoff_hz", &M::hf_cutoff_hz, kPositive},
             Field{"settling_band", &M::settling_band, Open(0.0, 1.0)});
    sim.metrics.windows = ReadWindows(r, sim.duration);
    r.Finish();
  }
  {
    Reader r = root.Sub("output");
    using O = OutputOptions;
    r.Fields(s.output, Field{"directory", &O::directory}, Field{"csv", &O::csv},
             Field{"plot", &O::plot}, Field{"formats", &O::formats});
    if (!IsFigureFormatList(s.output.formats))
      r.FailAt(r.table().get("formats"), "formats", kFigureFormatsAllowed);
    sim.log_every = static_cast<int>(r.Integer("log_every", sim.log_every, 1, 1000000));
    r.Fields(s.output, Field{"memory_limit_mib", &O::memory_limit_mib, kPositive});
    r.Finish();
  }
  sim.keep_log = s.output.csv;
  // [sweep] belongs to `quadsmc sweep` (src/sweep validates it); a single run ignores it.
  if (const toml::node* sweep = root.Get("sweep")) {
    if (!sweep->is_table()) root.Fail(sweep, "sweep", ValueText(*sweep), "a table ([sweep])");
    s.has_sweep_table = true;
  }
  // [tune] belongs to `quadsmc tune` (src/tune validates it); a single run ignores it.
  if (const toml::node* tune = root.Get("tune")) {
    if (!tune->is_table()) root.Fail(tune, "tune", ValueText(*tune), "a table ([tune])");
  }
  ReadControllers(root, s);
  root.Finish();

  // The core's own checks, as a second line; their field names map back to key paths.
  try {
    sim.Validate();
    for (const AnyControllerConfig& c : s.controllers) ValidateController(c);
  } catch (const ValidationError& e) {
    const std::string key = KeyPathOfField(s, e.field());
    throw MakeError(s.source, detail::LocateNode(table, key), key, e.value(), e.allowed());
  }

  // A run whose buffers would not fit the memory limit is an error up front: every buffer that
  // grows with the run's length counts, the logs and the metrics' history alike.
  constexpr double kMiB = 1024.0 * 1024.0;
  const double log_mib = static_cast<double>(s.LogBytes()) / kMiB;
  const double metrics_mib = static_cast<double>(s.MetricsBytes()) / kMiB;
  const double need_mib = log_mib + metrics_mib;
  if (need_mib > s.output.memory_limit_mib) {
    const toml::node* where = detail::LocateNode(table, "output.memory_limit_mib");
    std::string detail = ">= " + FormatDouble(std::ceil(need_mib)) + " MiB, what the run needs (";
    if (sim.keep_log)
      detail += "logs " + FormatDouble(std::ceil(log_mib)) +
                " MiB: " + std::to_string(sim.LogRowCount()) + " rows x " +
                std::to_string(sizeof(LogRow)) + " bytes x " +
                std::to_string(s.controllers.size()) + " controllers; ";
    detail += "metrics " + FormatDouble(std::ceil(metrics_mib)) + " MiB: the spectral share's " +
              "history and FFT of " + std::to_string(sim.StepCount() + 1) + " steps); or " +
              (sim.keep_log ? "raise output.log_every, " : "") +
              "shorten simulation.duration, lengthen simulation.step" +
              (sim.keep_log ? ", or set output.csv = false" : "");
    throw MakeError(s.source, where, "output.memory_limit_mib",
                    FormatDouble(s.output.memory_limit_mib), detail);
  }
  return s;
}

Scenario LoadScenario(const std::filesystem::path& path,
                      const std::vector<std::string>& overrides) {
  toml::table t = ReadScenarioFile(path);
  for (const std::string& o : overrides) ApplyOverrideAssignment(t, o);
  return ScenarioFromTable(t, path.string());
}

}  // namespace quadsmc::scenario
