#pragma once
// The cases of the equivalence tests: the scenario matrix (every controller, integrator, timing
// and docs/model.md §13 option whose code path the optimised step loop touches), 24 randomised
// flights, and unit cases of the model, controller and disturbance evaluator on fixed seeded
// inputs. Shared by the golden generator (golden_generate.cpp) and the tests, so both compute
// exactly the same values. Every checksum of a run goes through RunChecksum.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::perf_testing {

struct GoldenCase {
  std::string name;
  SimulationConfig sim;
  ControllerConfig controller;
};

/// FNV-1a over raw bytes: the checksum of a run is over the bit patterns of its values.
class Fnv1a {
 public:
  void Bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      hash_ ^= b[i];
      hash_ *= 1099511628211ULL;
    }
  }
  void Double(double v) { Bytes(&v, sizeof v); }
  void Size(std::size_t v) {
    const auto u = static_cast<std::uint64_t>(v);
    Bytes(&u, sizeof u);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ULL;
};

/// Uniform draws in [lo, hi) from a seeded mt19937_64: the values libstdc++'s
/// std::uniform_real_distribution<double> gives on the same stream, computed here because the
/// engine is specified exactly by the standard and the distributions are not, so every standard
/// library draws the same cases.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : rng_(seed) {}
  double operator()(double lo, double hi) {
    double canonical = static_cast<double>(rng_()) * 0x1p-64;
    if (canonical >= 1.0) canonical = std::nextafter(1.0, 0.0);
    return canonical * (hi - lo) + lo;
  }
  /// Component 2 first, then 1, then 0: the order in which GCC evaluated the arguments of
  /// Vec3(draw, draw, draw) in the test the randomised cases come from, so they are its flights.
  Vec3 Vector(const Vec3& lo, const Vec3& hi) {
    Vec3 v;
    for (int i = 2; i >= 0; --i) v[i] = (*this)(lo[i], hi[i]);
    return v;
  }
  Vec3 Vector(double lo, double hi) { return Vector(Vec3::Constant(lo), Vec3::Constant(hi)); }

 private:
  std::mt19937_64 rng_;
};

/// Checksum of everything a run reports but its divergence message and spectral shares (their FFT
/// changed its rounding: HfShares, compared with a tolerance): status, reason, end time, steps,
/// every logged value and every other metric.
inline std::uint64_t RunChecksum(const RunResult& r) {
  Fnv1a h;
  h.Size(static_cast<std::size_t>(r.status));
  h.Size(static_cast<std::size_t>(r.reason));
  h.Double(r.end_time);
  h.Size(r.steps);
  h.Size(r.log.size());
  std::vector<double> flat(static_cast<std::size_t>(r.layout->size()));
  for (const LogRow& row : r.log) {
    r.layout->Flatten(row, flat.data());
    h.Bytes(flat.data(), flat.size() * sizeof(double));
  }
  for (const WindowMetrics& w : r.metrics.windows) {
    h.Size(w.samples);
    h.Double(w.covered_until);
    for (const AxisMetrics& a : w.axes)
      for (double v : {a.rmse, a.iae, a.itae, a.max_abs}) h.Double(v);
    for (const InputMetrics& i : w.inputs)
      for (double v : {i.effort, i.total_variation_rate}) h.Double(v);
  }
  const StepMetrics& s = r.metrics.z_step;
  h.Size(s.applicable ? 1 : 0);
  h.Size(s.settled ? 1 : 0);
  h.Double(s.settling_time);
  h.Double(s.overshoot_percent);
  return h.value();
}

/// The spectral shares of a run, window by window, input by input.
inline std::vector<double> HfShares(const RunResult& r) {
  std::vector<double> v;
  for (const WindowMetrics& w : r.metrics.windows)
    for (const InputMetrics& i : w.inputs) v.push_back(i.hf_power_share);
  return v;
}

/// Twenty-four 8 s flights around the paper's, drawn from one seeded stream: plant mass and
/// inertias, initial state, disturbance onset and scale, and each axis's slope and gains; the
/// reference, integrator, timing and law cycle with the draw's index.
inline void AddRandomisedCases(std::vector<GoldenCase>& cases) {
  SeededUniform uniform(20240606);
  for (int draw = 0; draw < 24; ++draw) {
    SimulationConfig s;
    s.duration = 8.0;
    s.plant.mass *= uniform(0.8, 1.2);
    s.plant.inertia_x *= uniform(0.8, 1.2);
    s.plant.inertia_z *= uniform(0.8, 1.2);
    s.plant.rotor_inertia *= uniform(0.5, 1.5);
    s.initial.position = uniform.Vector(Vec3(-0.5, -0.5, 0.0), Vec3(0.5, 0.5, 0.5));
    s.initial.euler = uniform.Vector(Vec3(-0.2, -0.2, -1.0), Vec3(0.2, 0.2, 1.0));
    s.initial.euler_rates = uniform.Vector(-0.5, 0.5);
    s.disturbance = PaperDisturbance(draw % 2 == 1, uniform(0.0, 4.0));
    s.disturbance.scale = uniform(-2.0, 2.0);
    if (draw % 3 == 1) s.reference = HelixReference{Vec3(0, 0, 1), 1.0, 0.8, 0.05, 0.3, 0.2};
    if (draw % 3 == 2) s.reference = FigureEightReference{Vec3(0, 0, 1), 1.5, 1.0, 0.7, -0.3};
    s.integrator = draw % 4 == 3 ? IntegratorKind::kRk4 : IntegratorKind::kOde3;
    s.timing = draw % 5 == 4 ? ControllerTiming::kContinuous : ControllerTiming::kSampled;
    ControllerConfig c = draw % 6 == 0 ? SosmcTable2() : AsosmcTable2();
    for (int i = 0; i < kNumAxes; ++i) {
      c.surface_slope[i] *= uniform(0.7, 1.3);
      c.alpha[i] *= uniform(0.7, 1.3);
      c.beta[i] *= uniform(0.7, 1.3);
      c.gamma[i] *= uniform(0.7, 1.3);
    }
    char index[8];
    std::snprintf(index, sizeof index, "%02d", draw);
    cases.push_back({"randomised-" + std::string(index) + "-" + ReferenceKindName(s.reference) +
                         "-" + std::string(IntegratorName(s.integrator)) +
                         (s.timing == ControllerTiming::kSampled ? "-sampled/" : "-continuous/") +
                         c.name,
                     s, c});
  }
}

inline std::vector<GoldenCase> GoldenCases() {
  std::vector<GoldenCase> cases;
  std::vector<ControllerConfig> laws = {CsmcTable2(), SosmcTable2(), AsosmcTable2(),
                                        AsosmcTable2(AsosmcGainMapping::kBetaK32)};
  laws[3].name = "asosmc-beta-k32";
  auto add = [&cases](std::string name, const SimulationConfig& s, const ControllerConfig& c) {
    cases.push_back({std::move(name) + "/" + c.name, s, c});
  };
  // The paper flight (every default), each law, each integrator and timing.
  for (const ControllerConfig& c : laws) {
    for (IntegratorKind k : {IntegratorKind::kOde3, IntegratorKind::kRk4, IntegratorKind::kEuler})
      for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
        SimulationConfig s;
        s.integrator = k;
        s.timing = timing;
        if (timing == ControllerTiming::kContinuous || k != IntegratorKind::kOde3)
          s.duration = 40.0;  // past the onset; keeps the matrix's run time moderate
        add(std::string("paper-") + std::string(IntegratorName(k)) +
                (timing == ControllerTiming::kSampled ? "-sampled" : "-continuous"),
            s, c);
      }
  }
  // Without a log (metrics online), with a thinned log, with a longer control period.
  for (const ControllerConfig& c : laws) {
    SimulationConfig s;
    s.keep_log = false;
    add("paper-no-log", s, c);
    s.keep_log = true;
    s.log_every = 7;
    add("paper-log-every-7", s, c);
    s = {};
    s.step = 0.001;
    s.control_period = 0.005;
    s.duration = 35.0;
    add("paper-h1ms-ts5ms", s, c);
  }
  // Disturbance variants (docs/model.md §10, §13 items 15-17).
  {
    SimulationConfig s;
    s.disturbance = PaperDisturbance(true, 20.0);
    s.duration = 35.0;
    add("disturbance-shifted-onset20", s, AsosmcTable2());
    s = {};
    s.model.disturbance_mode = DisturbanceMode::kGeneralizedForce;
    s.disturbance.scale = 1e-4;
    s.duration = 35.0;
    add("disturbance-generalized-force", s, AsosmcTable2());
    s = {};
    s.disturbance.scale = -1.5;
    s.disturbance.components.push_back(
        {kY, DisturbanceShape::kStep, -0.6, 1.0, 0.0, 5.0, 6.0, false});
    s.disturbance.components.push_back(
        {kRoll, DisturbanceShape::kSinusoid, 0.1, 3.0, 0.25, 2.0, 12.5, true});
    s.disturbance.components.push_back(
        {kX, DisturbanceShape::kSinusoid, 0.2, 0.5, 0.0, 31.0, 33.0, false});
    s.duration = 35.0;
    add("disturbance-mixed", s, AsosmcTable2());
    s = {};
    s.disturbance.components.clear();
    s.duration = 20.0;
    add("disturbance-none", s, AsosmcTable2());
    s.disturbance = PaperDisturbance(false, 0.0);
    add("disturbance-from-0", s, SosmcTable2());
  }
  // Other references (docs/model.md §11).
  {
    SimulationConfig s;
    s.duration = 20.0;
    s.reference = HoverReference{Vec3(0.5, -0.25, 1.0), 0.3};
    add("hover-yaw", s, AsosmcTable2());
    s.reference = HelixReference{Vec3(0, 0, 1), 1.5, 0.7, 0.1, 0.2, -0.4};
    add("helix", s, AsosmcTable2());
    s.reference = FigureEightReference{Vec3(0.5, 0, 1), 2.0, 1.5, 0.6, 0.1};
    add("figure-eight", s, AsosmcTable2());
    s.timing = ControllerTiming::kContinuous;
    add("figure-eight-continuous", s, AsosmcTable2());
  }
  // Controller options (docs/model.md §13 items 6, 9-14, 24, 25).
  {
    SimulationConfig s;
    s.duration = 35.0;
    ControllerConfig c = AsosmcTable2();
    c.desired_derivative = DesiredAngleDerivative::kCommandFilter;
    add("command-filter", s, c);
    c = AsosmcTable2();
    c.desired_derivative = DesiredAngleDerivative::kZero;
    add("derivative-zero", s, c);
    c = AsosmcTable2();
    c.thrust_angles = ThrustAngles::kDesired;
    add("thrust-desired", s, c);
    c.thrust_angles = ThrustAngles::kNorm;
    add("thrust-norm", s, c);
    c = AsosmcTable2();
    c.angle_limits = AngleLimitMode::kSaturate;
    c.max_desired_tilt = 0.05;
    add("tilt-saturated", s, c);
    c = AsosmcTable2();
    c.error_term = EquivalentErrorTerm::kPaperLiteral;
    add("error-literal", s, c);
    c = AsosmcTable2();
    c.mu1_form = Mu1Form::kNonInverted;
    c.mu2_form = Mu2Form::kOverEpsilon;
    c.mu_shape = {2.0, 1.5};
    add("mu-forms-shape", s, c);
    c = AsosmcTable2();
    c.mu2_form = Mu2Form::kUnity;
    c.guards.enabled = false;
    add("mu2-unity-no-guards", s, c);
    c = AsosmcTable2();
    c.yaw_drag = YawDragForm::kWithArm;
    SimulationConfig arm = s;
    arm.model.yaw_drag = YawDragForm::kWithArm;
    add("yaw-drag-arm", arm, c);
  }
  // Plant options and mismatch (docs/model.md §13 items 1-5; plant != nominal); diverging runs.
  {
    SimulationConfig s;
    s.duration = 35.0;
    s.plant.mass *= 1.2;
    s.plant.inertia_x *= 0.9;
    s.plant.drag[3] *= 2.0;
    s.model.pitch_gyro = PitchGyroSign::kPaperLiteral;
    s.model.mixer.pattern = MixerPattern::kBouabdallah;
    s.model.mixer.clamp_negative_squares = false;
    s.model.yaw_input_coefficient = 0.8;
    s.initial.position = Vec3(0.3, -0.2, 0.1);
    s.initial.euler = Vec3(0.05, -0.03, 0.2);
    s.initial.euler_rates = Vec3(0.1, 0.0, -0.1);
    add("plant-mismatch", s, AsosmcTable2());
    s = {};
    s.model.gravity = GravitySign::kPaperLiteral;  // docs/model.md §12: breaks every controller
    add("gravity-literal", s, AsosmcTable2());
    s = {};
    s.duration = 5.0;
    s.model.yaw_drag = YawDragForm::kWithArm;  // mismatch: diverges within a second
    add("yaw-drag-mismatch", s, AsosmcTable2());
    s = {};
    s.limits.max_position = 2.5;
    add("position-limit", s, AsosmcTable2());
    s = {};
    s.plant = SimulinkMamboParameters();
    s.nominal = SimulinkMamboParameters();
    s.duration = 35.0;
    add("simulink-mambo", s, AsosmcTable2());
  }
  // Metric windows and step options.
  {
    SimulationConfig s;
    s.metrics.windows = {{"early", 0.0, 7.3}, {"mid", 7.3, 41.1}, {"tail", 41.1, 60.0}};
    s.metrics.hf_cutoff_hz = 3.0;
    s.metrics.settling_band = 0.05;
    add("metric-windows", s, AsosmcTable2());
  }
  AddRandomisedCases(cases);
  return cases;
}

// Unit cases: the model's right-hand side, the controller and the disturbance evaluator on fixed
// seeded inputs, each summarised by one checksum of its outputs.

/// Model options whose right-hand sides differ in every optional term.
struct ModelCase {
  std::string name;
  ModelOptions options;
};

inline std::vector<ModelCase> ModelCases() {
  std::vector<ModelCase> v = {{"rhs/default", {}},
                              {"rhs/generalized-force-pitch-gyro-literal", {}},
                              {"rhs/gravity-literal-arm-bouabdallah", {}}};
  v[1].options.disturbance_mode = DisturbanceMode::kGeneralizedForce;
  v[1].options.pitch_gyro = PitchGyroSign::kPaperLiteral;
  v[2].options.gravity = GravitySign::kPaperLiteral;
  v[2].options.yaw_drag = YawDragForm::kWithArm;
  v[2].options.mixer.pattern = MixerPattern::kBouabdallah;
  return v;
}

struct ModelSample {
  EulerRateModel::State x;
  Vec4 u;
  Vec6 disturbance;
};

/// 2000 states, inputs and disturbances around hover and well beyond it.
inline std::vector<ModelSample> ModelSamples() {
  SeededUniform uniform(20240607);
  std::vector<ModelSample> v(2000);
  for (ModelSample& m : v) {
    for (int j = 0; j < EulerRateModel::kStateSize; ++j) m.x[j] = uniform(-2, 2);
    m.u[0] = uniform(0, 1.5);
    for (int j = 1; j < 3; ++j) m.u[j] = uniform(-0.01, 0.01);
    m.u[3] = uniform(-1e-4, 1e-4);
    for (int j = 0; j < 6; ++j) m.disturbance[j] = uniform(-1, 1);
  }
  return v;
}

/// Checksum of the right-hand side (the overload that computes its own trigonometry) over
/// ModelSamples, for the paper's vehicle with the case's options.
inline std::uint64_t ModelChecksum(const ModelCase& c) {
  const EulerRateModel model(PaperTable1Parameters(), c.options);
  Fnv1a h;
  EulerRateModel::State xdot;
  for (const ModelSample& m : ModelSamples()) {
    model.Derivative(m.x, model.PrepareInput(m.u), m.disturbance, xdot);
    h.Bytes(xdot.data(), sizeof(double) * EulerRateModel::kStateSize);
  }
  return h.value();
}

/// Every law, and the AsOSMC options that take other branches of the cascade.
inline std::vector<ControllerConfig> ControllerCases() {
  std::vector<ControllerConfig> configs = {CsmcTable2(), SosmcTable2(), AsosmcTable2()};
  ControllerConfig c = AsosmcTable2();
  c.name = "asosmc-desired-saturated-command-filter";
  c.thrust_angles = ThrustAngles::kDesired;
  c.angle_limits = AngleLimitMode::kSaturate;
  c.max_desired_tilt = 0.2;
  c.desired_derivative = DesiredAngleDerivative::kCommandFilter;
  configs.push_back(c);
  c = AsosmcTable2();
  c.name = "asosmc-norm-literal-shape";
  c.thrust_angles = ThrustAngles::kNorm;
  c.error_term = EquivalentErrorTerm::kPaperLiteral;
  c.mu_shape = {1.5, 0.7};
  configs.push_back(c);
  return configs;
}

struct ControllerSample {
  double t;
  VehicleMeasurement m;
  ReferenceSample ref;
};

/// 500 samples 5 ms apart on the paper's trajectory, with random measurements and reference yaw
/// (exactly +0 and -0 in two of five: the zero-yaw fast path).
inline std::vector<ControllerSample> ControllerSamples() {
  SeededUniform uniform(20240608);
  std::vector<ControllerSample> v(500);
  for (std::size_t i = 0; i < v.size(); ++i) {
    ControllerSample& s = v[i];
    s.t = 0.005 * static_cast<double>(i);
    s.m.position = uniform.Vector(Vec3(-1, -1, -1), Vec3(1, 1, 2));
    s.m.velocity = uniform.Vector(-1, 1);
    s.m.euler = uniform.Vector(Vec3(-0.5, -0.5, -4), Vec3(0.5, 0.5, 4));
    s.m.euler_rates = uniform.Vector(-1, 1);
    s.m.trig = EulerTrigOf(s.m.euler[0], s.m.euler[1], s.m.euler[2]);
    s.ref = SampleReference(PaperTrajectory{}, s.t);
    s.ref.yaw = i % 5 == 0 ? 0.0 : i % 5 == 1 ? -0.0 : uniform(-1, 1);
    s.ref.yaw_rate = uniform(-0.1, 0.1);
  }
  return v;
}

/// Every value a controller step reports.
inline void HashControlOutput(Fnv1a& h, const ControlOutput& o) {
  const ControllerTelemetry& t = o.telemetry;
  h.Bytes(o.u.data(), sizeof(double) * 4);
  for (const Vec6* v : {&o.integral_rate, &t.sliding, &t.integral, &t.mu1, &t.mu2})
    h.Bytes(v->data(), sizeof(double) * 6);
  for (const Vec3* v : {&t.desired_euler, &t.virtual_inputs})
    h.Bytes(v->data(), sizeof(double) * 3);
  for (const DerivativeEstimate* d : {&t.roll_derivative, &t.pitch_derivative}) {
    h.Double(d->first);
    h.Double(d->second);
  }
}

/// Checksum of the outputs of one controller (nominal: the paper's vehicle, yaw input
/// coefficient 0.9) stepped through ControllerSamples with the sampled timing (Ts = 5 ms), so the
/// differentiator memories and integral states carry from sample to sample.
inline std::uint64_t ControllerChecksum(const ControllerConfig& config) {
  CascadeController controller(config, PaperTable1Parameters(), 0.9);
  Fnv1a h;
  ControlOutput out;
  for (const ControllerSample& s : ControllerSamples()) {
    controller.SampledStep(s.t, 0.005, s.m, s.ref, out);
    HashControlOutput(h, out);
  }
  return h.value();
}

struct DisturbanceCase {
  std::string name;
  DisturbanceSpec spec;
};

/// The paper's disturbance gated and shifted, none, a mixture with steps and two waves on one axis,
/// and more distinct waves than the evaluator shares.
inline std::vector<DisturbanceCase> DisturbanceCases() {
  std::vector<DisturbanceCase> cases = {
      {"disturbance/paper", PaperDisturbance()},
      {"disturbance/paper-shifted-3", PaperDisturbance(true, 3.0)},
      {"disturbance/none", {}}};
  DisturbanceSpec mixed = PaperDisturbance(false, 1.0);
  mixed.scale = -0.7;
  mixed.components.push_back({kY, DisturbanceShape::kStep, -0.6, 1.0, 0.0, 2.0, 3.0, false});
  mixed.components.push_back(
      {kRoll, DisturbanceShape::kSinusoid, 0.1, kPi, 0.5 * kPi, 2.5, 4.0, true});
  mixed.components.push_back(
      {kRoll, DisturbanceShape::kSinusoid, 0.3, kPi, 0.5 * kPi, 1.0, 9.0, false});
  cases.push_back({"disturbance/mixed", mixed});
  DisturbanceSpec many;
  for (int i = 0; i < 40; ++i)
    many.components.push_back({static_cast<Axis>(i % 6), DisturbanceShape::kSinusoid, 0.01 * i,
                               0.1 * i, 0.05 * i, 0.02 * i, 50.0, i % 2 == 0});
  cases.push_back({"disturbance/many-waves", many});
  return cases;
}

/// 4001 instants: a 10 ms grid over [0, 40] s (past the paper's onset), every seventh replaced by
/// a random instant.
inline std::vector<double> DisturbanceTimes() {
  SeededUniform uniform(20240609);
  std::vector<double> v;
  for (int i = 0; i <= 4000; ++i) v.push_back(i % 7 == 0 ? uniform(0, 40) : 0.01 * i);
  return v;
}

/// Checksum of the step loop's evaluator over DisturbanceTimes.
inline std::uint64_t DisturbanceChecksum(const DisturbanceCase& c) {
  const DisturbanceEvaluator evaluator(c.spec);
  Fnv1a h;
  for (double t : DisturbanceTimes()) {
    const Vec6 d = evaluator.Evaluate(t);
    h.Bytes(d.data(), sizeof(double) * 6);
  }
  return h.value();
}

/// Every unit case's name and checksum, in the order golden_values.inc lists them.
struct UnitChecksum {
  std::string name;
  std::uint64_t checksum;
};
inline std::vector<UnitChecksum> UnitChecksums() {
  std::vector<UnitChecksum> v;
  for (const ModelCase& c : ModelCases()) v.push_back({c.name, ModelChecksum(c)});
  for (const ControllerConfig& c : ControllerCases())
    v.push_back({"controller/" + c.name, ControllerChecksum(c)});
  for (const DisturbanceCase& c : DisturbanceCases()) v.push_back({c.name, DisturbanceChecksum(c)});
  return v;
}

}  // namespace quadsmc::perf_testing
