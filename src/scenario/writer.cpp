// Scenario -> effective TOML text (every default filled in) and the docs/model.md §13 option list.
#include <sstream>

#include "controller_fields.hpp"
#include "internal.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/scenario/names.hpp"
#include "realism_fields.hpp"

namespace quadsmc::scenario {
namespace {

// A TOML float that reads back as the same double (shortest round-trip digits).
std::string Float(double v) {
  std::string s = FormatDouble(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "60" -> "60.0"; inf/nan kept
  return s;
}

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7F) {
          static constexpr char kHex[] = "0123456789ABCDEF";
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 15];
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

template <class Array>
std::string Floats(const Array& a) {
  std::string out = "[";
  for (std::size_t i = 0; i < static_cast<std::size_t>(a.size()); ++i)
    out += (i ? ", " : "") + Float(a[static_cast<decltype(a.size())>(i)]);
  return out + "]";
}

std::string Vec(const Vec3& v) {
  return "[" + Float(v.x()) + ", " + Float(v.y()) + ", " + Float(v.z()) + "]";
}
std::string Bool(bool b) { return b ? "true" : "false"; }
template <class E>
std::string Name(E e) {
  return Quote(EnumName(e));
}

class Writer {
 public:
  void Comment(std::string_view c) { os_ << "# " << c << "\n"; }
  void Table(std::string_view name) { os_ << "\n[" << name << "]\n"; }
  void ArrayTable(std::string_view name) { os_ << "\n[[" << name << "]]\n"; }
  void Key(std::string_view k, const std::string& v) { os_ << k << " = " << v << "\n"; }
  void Key(std::string_view k, double v) { Key(k, Float(v)); }
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

void WriteVehicle(Writer& w, const VehicleParameters& p) {
  w.Key("gravity", p.gravity);
  w.Key("arm_length", p.arm_length);
  w.Key("mass", p.mass);
  w.Key("inertia_x", p.inertia_x);
  w.Key("inertia_y", p.inertia_y);
  w.Key("inertia_z", p.inertia_z);
  w.Key("rotor_inertia", p.rotor_inertia);
  w.Key("drag", Floats(p.drag));
  w.Key("thrust_coefficient", p.thrust_coefficient);
  w.Key("torque_coefficient", p.torque_coefficient);
  if (p.inertia_xy != 0.0 || p.inertia_xz != 0.0 || p.inertia_yz != 0.0) {
    w.Key("inertia_xy", p.inertia_xy);
    w.Key("inertia_xz", p.inertia_xz);
    w.Key("inertia_yz", p.inertia_yz);
  }
}

bool SameVehicle(const VehicleParameters& a, const VehicleParameters& b) {
  return a.gravity == b.gravity && a.arm_length == b.arm_length && a.mass == b.mass &&
         a.inertia_x == b.inertia_x && a.inertia_y == b.inertia_y && a.inertia_z == b.inertia_z &&
         a.rotor_inertia == b.rotor_inertia && a.drag == b.drag &&
         a.thrust_coefficient == b.thrust_coefficient &&
         a.torque_coefficient == b.torque_coefficient && a.inertia_xy == b.inertia_xy &&
         a.inertia_xz == b.inertia_xz && a.inertia_yz == b.inertia_yz;
}

void WriteReference(Writer& w, const ReferenceSpec& spec) {
  w.Key("kind", Quote(ReferenceKindName(spec)));
  if (const auto* p = std::get_if<PaperTrajectory>(&spec)) {
    w.Key("amplitude", p->amplitude);
    w.Key("angular_frequency", p->angular_frequency);
    w.Key("step_height", p->step_height);
    w.Key("step_time", p->step_time);
    w.Key("yaw", p->yaw);
  } else if (const auto* h = std::get_if<HoverReference>(&spec)) {
    w.Key("position", Vec(h->position));
    w.Key("yaw", h->yaw);
  } else if (const auto* x = std::get_if<HelixReference>(&spec)) {
    w.Key("center", Vec(x->center));
    w.Key("radius", x->radius);
    w.Key("angular_frequency", x->angular_frequency);
    w.Key("climb_rate", x->climb_rate);
    w.Key("phase", x->phase);
    w.Key("yaw", x->yaw);
  } else if (const auto* f = std::get_if<FigureEightReference>(&spec)) {
    w.Key("center", Vec(f->center));
    w.Key("amplitude_x", f->amplitude_x);
    w.Key("amplitude_y", f->amplitude_y);
    w.Key("angular_frequency", f->angular_frequency);
    w.Key("yaw", f->yaw);
  }
}

// Each controller kind's own keys (one overload per registered kind), after name, kind and
// preset.
void WriteControllerFields(Writer& w, const ControllerConfig& c) {
  w.Key("law", Name(c.law));
  w.Key("surface_slope", Floats(c.surface_slope));
  w.Key("switching_gain", Floats(c.switching_gain));
  w.Key("alpha", Floats(c.alpha));
  w.Key("beta", Floats(c.beta));
  w.Key("gamma", Floats(c.gamma));
  w.Key("epsilon", Floats(c.epsilon));
  // The baseline laws' own keys are written only where they act, so that the paper's
  // effective scenarios keep their text.
  if (c.law == ReachingLaw::kCsmcBoundaryLayer) w.Key("boundary_layer", Floats(c.boundary_layer));
  if (c.law == ReachingLaw::kNtsmc) {
    w.Key("terminal_beta", Floats(c.terminal_beta));
    w.Key("terminal_p", std::to_string(c.terminal_p));
    w.Key("terminal_q", std::to_string(c.terminal_q));
  }
  w.Key("mu1_form", Name(c.mu1_form));
  w.Key("mu2_form", Name(c.mu2_form));
  w.Key("mu_shape", "{ alpha = " + Float(c.mu_shape.alpha) + ", p = " + Float(c.mu_shape.p) + " }");
  w.Key("error_term", Name(c.error_term));
  w.Key("desired_derivative", Name(c.desired_derivative));
  w.Key("filter_natural_frequency", c.filter_natural_frequency);
  w.Key("thrust_angles", Name(c.thrust_angles));
  w.Key("yaw_drag", Name(c.yaw_drag));
  w.Key("guards", "{ enabled = " + Bool(c.guards.enabled) +
                      ", min_vertical_thrust_ratio = " + Float(c.guards.min_vertical_thrust_ratio) +
                      ", min_tilt_cosine = " + Float(c.guards.min_tilt_cosine) + " }");
  w.Key("angle_limits", Name(c.angle_limits));
  w.Key("max_desired_tilt", c.max_desired_tilt);
}

std::string Value(double v) { return Float(v); }
std::string Value(const Vec3& v) { return Vec(v); }
std::string Value(bool v) { return Bool(v); }
std::string Value(int v) { return std::to_string(v); }
std::string Value(std::uint64_t v) { return std::to_string(v); }
template <class E>
requires std::is_enum_v<E>
std::string Value(E e) { return Name(e); }

// A value TOML spells as a finite number (or is not a number at all); inf and nan stand for
// "unset" in the realism sections and are left out (realism_fields.hpp).
bool Spelled(double v) { return std::isfinite(v); }
bool Spelled(const Vec3& v) { return v.allFinite(); }
template <class T>
bool Spelled(const T&) {
  return true;
}

// A realism section: its fields in list order, each that has a finite value.
template <class T>
void WriteSection(Writer& w, std::string_view table, const T& object) {
  w.Table(table);
  std::apply(
      [&](const auto&... field) {
        ((Spelled(object.*field.member) ? w.Key(field.key, Value(object.*field.member)) : void()),
         ...);
      },
      detail::FieldsOf(&object));
}

// The kinds whose keys are one field list (controller_fields.hpp), in its order.
template <detail::FlatControllerConfig K>
void WriteControllerFields(Writer& w, const K& c) {
  std::apply([&](const auto&... field) { (w.Key(field.key, Value(c.*field.member)), ...); },
             detail::FieldsOf(&c));
}

void WriteController(Writer& w, const AnyControllerConfig& config, const std::string& preset) {
  w.ArrayTable("controllers");
  w.Key("name", Quote(ControllerName(config)));
  w.Key("kind", Quote(std::string(ControllerKindName(config))));
  w.Key("preset", Quote(preset));
  std::visit([&](const auto& c) { WriteControllerFields(w, c); }, config);
}

}  // namespace

std::string ScenarioToToml(const Scenario& s) {
  const SimulationConfig& sim = s.simulation;
  Writer w;
  w.Comment(
      "Effective scenario: every default filled in (quadsmc check). `quadsmc run` accepts it.");
  w.Comment("Format: docs/scenarios.md. Units: SI (m, s, kg, rad).");
  if (s.has_sweep_table)
    w.Comment("The file's [sweep] table is not part of one run (quadsmc sweep reads it).");
  w.Key("name", Quote(s.name));
  w.Key("description", Quote(s.description));

  w.Table("vehicle");
  w.Key("preset", Quote(s.vehicle_preset));
  WriteVehicle(w, sim.nominal);
  w.Table("plant");
  w.Key("model", Quote(sim.plant_model));
  if (!SameVehicle(sim.plant, sim.nominal)) {
    w.Comment("the simulated vehicle differs from what the controllers assume ([vehicle])");
    WriteVehicle(w, sim.plant);
  }
  // The paper's plant has neither (it refuses them): its effective scenario stays as it was.
  if (sim.plant_model != EulerRateModel::kName) {
    WriteSection(w, "rotors", sim.rotors);
    WriteSection(w, "aero", sim.aero);
  }
  if (sim.sensors.enabled()) WriteSection(w, "sensors", sim.sensors);
  if (sim.wind.model != WindModel::kNone) WriteSection(w, "wind", sim.wind);

  w.Table("model");
  w.Key("gravity", Name(sim.model.gravity));
  w.Key("pitch_gyro", Name(sim.model.pitch_gyro));
  w.Key("yaw_input_coefficient", sim.model.yaw_input_coefficient);
  w.Key("yaw_drag", Name(sim.model.yaw_drag));
  w.Key("disturbance_mode", Name(sim.model.disturbance_mode));
  w.Table("model.mixer");
  w.Key("pattern", Name(sim.model.mixer.pattern));
  w.Key("clamp_negative_squares", Bool(sim.model.mixer.clamp_negative_squares));
  std::string m = "[";
  for (int i = 0; i < 4; ++i) {
    const Vec4 row = sim.model.mixer.custom_matrix.row(i).transpose();
    m += (i ? ", " : "") + Floats(row);
  }
  w.Key("matrix", m + "]");
  w.Key("spin", Floats(sim.model.mixer.custom_spin));

  w.Table("reference");
  WriteReference(w, sim.reference);

  w.Table("disturbance");
  w.Key("preset", Quote(s.disturbance.preset));
  w.Key("onset", s.disturbance.onset);
  w.Key("time_shifted", Bool(s.disturbance.time_shifted));
  w.Key("scale", s.disturbance.scale);
  for (const DisturbanceComponent& c : s.disturbance.components) {
    w.ArrayTable("disturbance.components");
    w.Key("axis", Name(c.axis));
    w.Key("shape", Name(c.shape));
    w.Key("amplitude", c.amplitude);
    w.Key("frequency", c.frequency);
    w.Key("phase", c.phase);
    w.Key("start_time", c.start_time);
    if (std::isfinite(c.end_time)) w.Key("end_time", c.end_time);
    w.Key("time_shifted", Bool(c.time_shifted));
  }

  w.Table("initial");
  w.Key("position", Vec(sim.initial.position));
  w.Key("velocity", Vec(sim.initial.velocity));
  w.Key("euler", Vec(sim.initial.euler));
  w.Key("euler_rates", Vec(sim.initial.euler_rates));
  if (sim.initial.body_rates) w.Key("body_rates", Vec(*sim.initial.body_rates));
  if (sim.initial.rotor_speeds) w.Key("rotor_speeds", Floats(*sim.initial.rotor_speeds));

  w.Table("simulation");
  w.Key("integrator", Name(sim.integrator));
  w.Key("step", sim.step);
  w.Key("duration", sim.duration);
  w.Key("timing", Name(sim.timing));
  w.Key("control_period", sim.control_period);

  w.Table("limits");
  w.Key("max_tilt", sim.limits.max_tilt);
  w.Key("max_position", sim.limits.max_position);

  w.Table("metrics");
  w.Key("hf_cutoff_hz", sim.metrics.hf_cutoff_hz);
  w.Key("settling_band", sim.metrics.settling_band);
  if (sim.metrics.windows.empty()) {
    std::string d;
    for (const MetricWindow& win : sim.EffectiveMetricWindows())
      d += (d.empty() ? "" : ", ") + win.name + " [" + FormatDouble(win.t_start) + ", " +
           FormatDouble(win.t_end) + ")";
    w.Comment("no [[metrics.windows]]: the default windows are in force: " + d);
  }
  for (const MetricWindow& win : sim.metrics.windows) {
    w.ArrayTable("metrics.windows");
    w.Key("name", Quote(win.name));
    w.Key("t_start", win.t_start);
    if (std::isfinite(win.t_end)) w.Key("t_end", win.t_end);
  }

  w.Table("output");
  w.Key("directory", Quote(s.output.directory));
  w.Key("csv", Bool(s.output.csv));
  w.Key("plot", Bool(s.output.plot));
  w.Key("formats", Quote(s.output.formats));
  w.Key("log_every", std::to_string(sim.log_every));
  w.Key("memory_limit_mib", s.output.memory_limit_mib);

  for (std::size_t i = 0; i < s.controllers.size(); ++i)
    WriteController(w, s.controllers[i],
                    i < s.controller_presets.size() ? s.controller_presets[i]
                                                    : ControllerName(s.controllers[i]));
  return w.str();
}

toml::table ScenarioToTable(const Scenario& s) {
  return ParseScenarioText(ScenarioToToml(s), s.source.empty() ? "effective" : s.source);
}

std::vector<OptionEntry> SpecOptions(const Scenario& s) {
  const SimulationConfig& sim = s.simulation;
  std::vector<OptionEntry> o;
  auto add = [&o](std::string key, std::variant<std::string, double, bool> v, int item) {
    o.push_back({std::move(key), std::move(v), item});
  };
  auto name = [](auto e) { return std::string(EnumName(e)); };
  add("model.gravity", name(sim.model.gravity), 1);
  add("model.pitch_gyro", name(sim.model.pitch_gyro), 2);
  add("model.yaw_input_coefficient", sim.model.yaw_input_coefficient, 3);
  add("model.yaw_drag", name(sim.model.yaw_drag), 4);
  add("model.mixer.pattern", name(sim.model.mixer.pattern), 5);
  add("model.mixer.clamp_negative_squares", sim.model.mixer.clamp_negative_squares, 5);
  add("model.disturbance_mode", name(sim.model.disturbance_mode), 15);
  add("disturbance.preset", s.disturbance.preset, 16);
  add("disturbance.onset", s.disturbance.onset, 16);
  add("disturbance.time_shifted", s.disturbance.time_shifted, 16);
  add("disturbance.extra_components", static_cast<double>(s.disturbance.components.size()), 16);
  add("disturbance.scale", s.disturbance.scale, 17);
  add("reference.kind", ReferenceKindName(sim.reference), 18);
  if (const auto* p = std::get_if<PaperTrajectory>(&sim.reference)) {
    add("reference.angular_frequency", p->angular_frequency, 18);
    add("reference.step_time", p->step_time, 19);
  }
  const bool zero_ic = sim.initial.position.isZero(0) && sim.initial.velocity.isZero(0) &&
                       sim.initial.euler.isZero(0) && sim.initial.euler_rates.isZero(0);
  add("initial", zero_ic ? std::string("zero") : std::string("user"), 20);
  add("simulation.integrator", name(sim.integrator), 21);
  add("simulation.step", sim.step, 21);
  add("simulation.duration", sim.duration, 21);
  add("simulation.timing", name(sim.timing), 22);
  add("simulation.control_period", sim.control_period, 22);
  add("vehicle.preset", s.vehicle_preset, 26);
  add("plant.differs_from_vehicle", !SameVehicle(sim.plant, sim.nominal), 26);
  add("model.equations", std::string("euler-rate"), 27);
  // Fixed readings (no alternative offered), recorded so the report can list every §13 item.
  add("control.beta_term", std::string("beta mu1(s) s"), 7);
  add("control.gamma_term", std::string("integrated, z(0) = 0"), 8);
  add("control.gain_units", std::string("inside-brackets"), 12);
  add("control.sgn_zero", 0.0, 23);
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    // The §13 options are the sliding-mode cascade's; the other kinds have none.
    const auto* smc = std::get_if<ControllerConfig>(&s.controllers[i]);
    if (smc == nullptr) continue;
    const ControllerConfig& c = *smc;
    const std::string p = "controllers." + c.name + ".";
    add(p + "law", name(c.law), 0);
    add(p + "preset", i < s.controller_presets.size() ? s.controller_presets[i] : name(c.law), 11);
    add(p + "yaw_drag", name(c.yaw_drag), 4);
    add(p + "error_term", name(c.error_term), 6);
    if (c.law == ReachingLaw::kAsosmc) {
      add(p + "mu1_form", name(c.mu1_form), 9);
      add(p + "mu2_form", name(c.mu2_form), 10);
      add(p + "mu_shape.alpha", c.mu_shape.alpha, 9);
      add(p + "mu_shape.p", c.mu_shape.p, 9);
    }
    add(p + "desired_derivative", name(c.desired_derivative), 13);
    if (c.desired_derivative == DesiredAngleDerivative::kCommandFilter)
      add(p + "filter_natural_frequency", c.filter_natural_frequency, 13);
    add(p + "thrust_angles", name(c.thrust_angles), 14);
    add(p + "angle_limits", name(c.angle_limits), 24);
    add(p + "guards.enabled", c.guards.enabled, 25);
  }
  return o;
}

}  // namespace quadsmc::scenario
