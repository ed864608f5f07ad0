#include "quadsmc/simulation/simulation.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "quadsmc/common/enum_names.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/desired_attitude.hpp"
#include "quadsmc/model/euler_rate_model.hpp"

namespace quadsmc {

// ---------------------------------------------------------------------------------------------
// Configuration

void SimulationConfig::Validate() const {
  plant.Validate("plant");
  nominal.Validate("vehicle");
  model.Validate();
  ValidateReference(reference);
  disturbance.Validate();
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    RequireFinite("initial.position" + idx, initial.position[i]);
    RequireFinite("initial.velocity" + idx, initial.velocity[i]);
    RequireFinite("initial.euler" + idx, initial.euler[i]);
    RequireFinite("initial.euler_rates" + idx, initial.euler_rates[i]);
  }
  RequirePositive("simulation.step", step);
  RequirePositive("simulation.duration", duration);
  const double n = duration / step;
  if (!(std::abs(n - std::round(n)) <= 1e-9 * std::max(1.0, n)))
    throw ValidationError(
        "simulation.step", FormatDouble(step),
        "a whole divisor of simulation.duration (" + FormatDouble(duration) + ")");
  if (timing == ControllerTiming::kSampled) {
    RequirePositive("simulation.control_period", control_period);
    const double k = control_period / step;
    if (!(k >= 1.0 - 1e-9) || !(std::abs(k - std::round(k)) <= 1e-9 * k))
      throw ValidationError("simulation.control_period", FormatDouble(control_period),
                            "a whole multiple of simulation.step (" + FormatDouble(step) + ")");
  }
  if (log_every < 1)
    throw ValidationError("output.log_every", std::to_string(log_every), "an integer >= 1");
  RequireOpenInterval("limits.max_tilt", limits.max_tilt, 0.0, kPi);
  RequirePositive("limits.max_position", limits.max_position);
  metrics.Validate(duration);
}

std::size_t SimulationConfig::StepCount() const {
  return static_cast<std::size_t>(std::llround(duration / step));
}

std::size_t SimulationConfig::LogRowCount() const {
  return keep_log ? StepCount() / static_cast<std::size_t>(log_every) + 1 : 0;
}

std::vector<MetricWindow> SimulationConfig::EffectiveMetricWindows() const {
  return metrics.windows.empty() ? DefaultMetricWindows(duration, disturbance.OnsetTime())
                                 : metrics.windows;
}

StepSpec SimulationConfig::EffectiveStepSpec() const {
  StepSpec s;
  if (const auto* p = std::get_if<PaperTrajectory>(&reference)) {
    if (p->step_height != 0.0 && p->step_time < duration) {
      s.enabled = true;
      s.time = p->step_time;
      s.height = p->step_height;
      const double onset = disturbance.OnsetTime();
      s.end = onset > p->step_time && onset < duration ? onset : duration + step;
    }
  }
  return s;
}

std::string_view RunStatusName(RunStatus s) { return EnumName(s); }

std::string_view DivergenceReasonName(DivergenceReason r) { return EnumName(r); }

std::string RunResult::Describe() const {
  if (status == RunStatus::kCompleted) return "completed";
  std::ostringstream o;
  o << "diverged at t = " << FormatDouble(end_time) << " s: ";
  switch (reason) {
    case DivergenceReason::kNonFiniteState:
      o << "non-finite state";
      break;
    case DivergenceReason::kAttitudeLimit:
      o << "attitude beyond its limit";
      break;
    case DivergenceReason::kPositionLimit:
      o << "position beyond its bound";
      break;
    case DivergenceReason::kNone:
      break;
  }
  if (!detail.empty()) o << " (" << detail << ")";
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// The run

namespace {

using Model = EulerRateModel;
using State = Model::State;

constexpr std::array<const char*, 12> kStateNames = {"x",  "y",  "z",  "phi", "theta", "psi",
                                                     "vx", "vy", "vz", "p",   "q",     "r"};

/// Where a run stopped and on which value (formatted after the loop: no allocation in it).
struct Divergence {
  DivergenceReason reason = DivergenceReason::kNone;
  int index = -1;
  double value = 0.0;
  double limit = 0.0;
};

Divergence CheckState(const State& x, const DivergenceLimits& limits) {
  for (int i = 0; i < Model::kStateSize; ++i)
    if (!std::isfinite(x[i])) return {DivergenceReason::kNonFiniteState, i, x[i], 0.0};
  for (int i : {3, 4})
    if (std::abs(x[i]) > limits.max_tilt)
      return {DivergenceReason::kAttitudeLimit, i, x[i], limits.max_tilt};
  for (int i = 0; i < 3; ++i)
    if (std::abs(x[i]) > limits.max_position)
      return {DivergenceReason::kPositionLimit, i, x[i], limits.max_position};
  return {};
}

template <std::size_t N>
void Put(std::array<double, N>& dst, const auto& src) {
  for (std::size_t i = 0; i < N; ++i) dst[i] = src[static_cast<Eigen::Index>(i)];
}

void FillRow(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
             const ControlOutput& out, const Model::Input& in, const Vec6& d, LogRow& row) {
  const ControllerTelemetry& tel = out.telemetry;
  row.t = t;
  Put(row.position, m.position);
  Put(row.euler, m.euler);
  Put(row.velocity, m.velocity);
  Put(row.euler_rates, m.euler_rates);
  Put(row.ref_position, ref.position);
  Put(row.ref_velocity, ref.velocity);
  Put(row.desired_euler, tel.desired_euler);
  for (int i = 0; i < 3; ++i) row.error[i] = m.position[i] - ref.position[i];
  row.error[3] = m.euler[0] - tel.desired_euler[0];
  row.error[4] = m.euler[1] - tel.desired_euler[1];
  row.error[5] = WrapAngle(m.euler[2] - tel.desired_euler[2]);
  Put(row.u, out.u);
  Put(row.rotor_speeds, in.rotor_speeds);
  Put(row.sliding, tel.sliding);
  Put(row.integral, tel.integral);
  Put(row.mu1, tel.mu1);
  Put(row.mu2, tel.mu2);
  Put(row.disturbance, d);
}

}  // namespace

/// Asks the kernel to back the 2 MiB-aligned interior of a large fresh buffer (the log: 6.3 MB for
/// the paper flight) with transparent huge pages. The log is written once, front to back, as the
/// run goes; 4 KiB first-touch faults cost ~16 us each on the benchmark VM (25 ms for that log)
/// and ~1.5 us per 4 KiB as huge pages. Advice only: no effect on results, ignored where
/// unsupported.
void AdviseHugePages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (data == nullptr || bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// cos and sin of the reference yaw, recomputed only when its bits change (the yaw of every
/// reference kind is a constant: one sincos a run instead of one per controller evaluation).
class YawTrigCache {
 public:
  void Fill(double yaw, ControllerTrig& trig) {
    if (!valid_ || std::memcmp(&yaw, &yaw_, sizeof yaw) != 0) {
      yaw_ = yaw;
      cos_ = std::cos(yaw);
      sin_ = std::sin(yaw);
      valid_ = true;
    }
    trig.cos_yaw_d = cos_;
    trig.sin_yaw_d = sin_;
  }

 private:
  bool valid_ = false;
  double yaw_ = 0.0, cos_ = 1.0, sin_ = 0.0;
};

struct Simulation::Impl {
  SimulationConfig cfg;
  ControllerConfig controller_cfg;
  Model plant;
  CascadeController controller;
  DisturbanceEvaluator disturbance;
  std::optional<MetricsAccumulator> metrics;
  RunResult result;
  Divergence divergence;
  YawTrigCache yaw_trig;
  std::size_t log_countdown = 0;  // major steps until the next logged one (log_every)
  bool prepared = false, executed = false;

  Impl(SimulationConfig c, ControllerConfig cc)
      : cfg(std::move(c)),
        controller_cfg(std::move(cc)),
        plant(cfg.plant, cfg.model),
        controller(controller_cfg, cfg.nominal, cfg.model.yaw_input_coefficient),
        disturbance(cfg.disturbance) {}

  /// Feeds the metrics with row k and logs it when k is a multiple of log_every.
  void Record(const LogRow& row) {
    metrics->Add(row);
    if (log_countdown == 0) {
      if (cfg.keep_log) result.log.push_back(row);  // capacity reserved by Prepare
      log_countdown = static_cast<std::size_t>(cfg.log_every);
    }
    --log_countdown;
  }

  /// The end of major step k at t, common to both timings: d(t_k), the row (metrics, log) and
  /// the progress so far. Returns d(t_k), which stage 1 of the step reuses. Inlined into the
  /// step loop as the code it replaced was (GCC's heuristics left it a call: +0.3 % instructions
  /// per flight, bench/instructions.sh).
  [[gnu::always_inline]] Vec6 RecordMajorStep(std::size_t k, double t, const VehicleMeasurement& m,
                                              const ReferenceSample& ref, const ControlOutput& out,
                                              const Model::Input& input, LogRow& row) {
    const Vec6 d = disturbance.Evaluate(t);
    FillRow(t, m, ref, out, input, d, row);
    Record(row);
    result.steps = k;
    result.end_time = t;
    return d;
  }

  /// The trigonometry the controller needs at a state whose Euler angles' trig is `attitude`.
  ControllerTrig TrigFor(const EulerTrig& attitude, const ReferenceSample& ref) {
    ControllerTrig trig;
    trig.attitude = attitude;
    yaw_trig.Fill(ref.yaw, trig);
    return trig;
  }

  /// Sampled timing (SPEC §14): controller at t_k = k h when k is a multiple of Ts/h, inputs held
  /// by zero-order hold over the integrator step.
  ///
  /// Issue 6: the first stage of each step is at (t_k, x_k), where the loop has already computed
  /// the sines and cosines of the Euler angles (for the controller's thrust) and d(t_k) (for the
  /// log): the stage reuses both. Every other stage computes its own once.
  template <class Tableau>
  void RunSampled() {
    const double h = cfg.step;
    const std::size_t n = cfg.StepCount();
    const auto hold = static_cast<std::size_t>(std::llround(cfg.control_period / h));
    State x = plant.StateFrom(cfg.initial);
    ControlOutput out;
    Model::Input input = plant.PrepareInput(Vec4::Zero());
    RkWorkspace<Tableau, State> ws;
    LogRow row;
    EulerTrig trig = Model::TrigOf(x);  // of x_k
    Vec6 d = Vec6::Zero();              // d(t_k)
    bool first_stage = true;
    auto f = [&](double t, const State& xs, State& xdot) {
      if (first_stage) {  // (t_k, x_k)
        first_stage = false;
        plant.Derivative(xs, trig, input, d, xdot);
      } else {
        plant.Derivative(xs, Model::TrigOf(xs), input, disturbance.Evaluate(t), xdot);
      }
    };
    std::size_t control_countdown = 0;  // major steps until the next controller sample
    for (std::size_t k = 0;; ++k) {
      const double t = static_cast<double>(k) * h;
      const VehicleMeasurement m = plant.Measure(x);
      const ReferenceSample ref = SampleReference(cfg.reference, t);
      if (control_countdown == 0) {
        controller.SampledStep(t, cfg.control_period, m, TrigFor(trig, ref), ref, out);
        input = plant.PrepareInput(out.u);
        control_countdown = hold;
      }
      --control_countdown;
      d = RecordMajorStep(k, t, m, ref, out, input, row);
      if (k == n) break;
      first_stage = true;
      ExplicitRkStep<Tableau>(f, t, h, x, ws);
      if (Stop(x, static_cast<double>(k + 1) * h)) break;
      trig = Model::TrigOf(x);
    }
  }

  /// Continuous-in-loop timing (SPEC §11 option): the controller is evaluated at every stage, the
  /// integral states are ODE states, the derivative memories are committed at major steps.
  /// At each stage the Euler angles' trigonometry is computed once for controller and plant.
  template <class Tableau>
  void RunContinuous() {
    using Augmented = Eigen::Matrix<double, Model::kStateSize + kNumAxes, 1>;
    const double h = cfg.step;
    const std::size_t n = cfg.StepCount();
    Augmented xa;
    xa << plant.StateFrom(cfg.initial), Vec6::Zero();
    ControlOutput major, stage;
    Model::Input major_input, stage_input;
    RkWorkspace<Tableau, Augmented> ws;
    LogRow row;
    EulerTrig major_trig;   // of x_k
    Vec6 d = Vec6::Zero();  // d(t_k)
    bool first_stage = true;
    auto f = [&](double t, const Augmented& xs, Augmented& xdot) {
      const State xp = xs.template head<Model::kStateSize>();
      State xd;
      if (first_stage) {  // stage 1 is (t_k, x_k): reuse the major-step evaluation
        first_stage = false;
        plant.Derivative(xp, major_trig, major_input, d, xd);
        xdot << xd, major.integral_rate;
      } else {
        const EulerTrig trig = Model::TrigOf(xp);
        const ReferenceSample ref = SampleReference(cfg.reference, t);
        controller.Evaluate(t, plant.Measure(xp), TrigFor(trig, ref), ref,
                            xs.template tail<kNumAxes>(), stage);
        stage_input = plant.PrepareInput(stage.u);
        plant.Derivative(xp, trig, stage_input, disturbance.Evaluate(t), xd);
        xdot << xd, stage.integral_rate;
      }
    };
    for (std::size_t k = 0;; ++k) {
      const double t = static_cast<double>(k) * h;
      const State xk = xa.template head<Model::kStateSize>();
      const VehicleMeasurement m = plant.Measure(xk);
      const ReferenceSample ref = SampleReference(cfg.reference, t);
      major_trig = Model::TrigOf(xk);
      controller.Evaluate(t, m, TrigFor(major_trig, ref), ref, xa.template tail<kNumAxes>(), major);
      major_input = plant.PrepareInput(major.u);
      d = RecordMajorStep(k, t, m, ref, major, major_input, row);
      if (k == n) break;
      controller.CommitDerivatives(t, major);
      first_stage = true;
      ExplicitRkStep<Tableau>(f, t, h, xa, ws);
      if (Stop(xa.template head<Model::kStateSize>(), static_cast<double>(k + 1) * h)) break;
    }
  }

  bool Stop(const State& x, double t) {
    divergence = CheckState(x, cfg.limits);
    if (divergence.reason == DivergenceReason::kNone) return false;
    result.status = RunStatus::kDiverged;
    result.reason = divergence.reason;
    result.end_time = t;
    return true;
  }
};

Simulation::Simulation(SimulationConfig config, ControllerConfig controller)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(controller))) {}

Simulation::~Simulation() = default;

void Simulation::Prepare() {
  Impl& s = *impl_;
  s.controller.Reset();
  s.result = RunResult{};
  s.result.controller = s.controller_cfg.name;
  s.result.log.reserve(s.cfg.LogRowCount());
  AdviseHugePages(s.result.log.data(), s.result.log.capacity() * sizeof(LogRow));
  s.metrics.emplace(s.cfg.EffectiveMetricWindows(), s.cfg.metrics, s.cfg.EffectiveStepSpec(),
                    s.cfg.step, s.cfg.duration, s.cfg.StepCount() + 1);
  s.log_countdown = 0;
  s.prepared = true;
}

void Simulation::Execute() {
  Impl& s = *impl_;
  if (!s.prepared) Prepare();
  WithTableau(s.cfg.integrator, [&s](auto tableau) {
    using Tableau = decltype(tableau);
    if (s.cfg.timing == ControllerTiming::kSampled)
      s.template RunSampled<Tableau>();
    else
      s.template RunContinuous<Tableau>();
  });
  s.executed = true;
}

RunResult Simulation::Finish() {
  Impl& s = *impl_;
  if (!s.executed) Execute();
  s.result.metrics = s.metrics->Finish();
  if (s.result.status == RunStatus::kDiverged) {
    const Divergence& d = s.divergence;
    const char* name = d.index >= 0 ? kStateNames[static_cast<std::size_t>(d.index)] : "?";
    std::ostringstream o;
    if (d.reason == DivergenceReason::kNonFiniteState)
      o << name << " = " << FormatDouble(d.value);
    else
      o << '|' << name << "| = " << FormatDouble(std::abs(d.value)) << " > "
        << FormatDouble(d.limit);
    s.result.detail = o.str();
  }
  s.prepared = s.executed = false;
  return std::move(s.result);
}

RunResult Simulation::Run() {
  Prepare();
  Execute();
  return Finish();
}

RunResult Simulate(const SimulationConfig& config, const ControllerConfig& controller) {
  config.Validate();
  controller.Validate();
  Simulation sim(config, controller);
  return sim.Run();
}

}  // namespace quadsmc
