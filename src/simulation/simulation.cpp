#include "quadsmc/simulation/simulation.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "quadsmc/common/enum_names.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/simulation/closed_loop.hpp"
#include "quadsmc/simulation/registry.hpp"

namespace quadsmc {

// ---------------------------------------------------------------------------------------------
// Configuration

void SimulationConfig::Validate() const {
  bool known = false;
  for (const KindInfo& k : PlantModelKinds()) known = known || k.name == plant_model;
  if (!known) {
    std::string names;
    for (const KindInfo& k : PlantModelKinds())
      names += (names.empty() ? "" : ", ") + std::string(k.name);
    throw ValidationError("plant.model", plant_model, "one of: " + names);
  }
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

  rotors.Validate("rotors");
  aero.Validate("aero");
  wind.Validate("wind");
  sensors.Validate("sensors");
  if (initial.body_rates)
    for (int i = 0; i < 3; ++i)
      RequireFinite("initial.body_rates[" + std::to_string(i) + "]", (*initial.body_rates)[i]);
  if (initial.rotor_speeds)
    for (int i = 0; i < 4; ++i)
      RequireClosedInterval("initial.rotor_speeds[" + std::to_string(i) + "]",
                            (*initial.rotor_speeds)[i], rotors.speed_min, rotors.speed_max);
  // The paper's model applies u instantly through its own drag: what only a rigid body has is
  // refused there rather than silently ignored.
  if (plant_model == EulerRateModel::kName) {
    const std::string needs =
        "its default with plant.model = \"euler-rate\" (set plant.model = "
        "\"rigid-body\" for this)";
    if (!rotors.is_default()) throw ValidationError("rotors", "non-default settings", needs);
    if (!aero.is_default()) throw ValidationError("aero", "non-default settings", needs);
    if (initial.body_rates) throw ValidationError("initial.body_rates", "set", needs);
    if (initial.rotor_speeds) throw ValidationError("initial.rotor_speeds", "set", needs);
    for (const auto& [name, v] :
         {std::pair{"inertia_xy", plant.inertia_xy}, std::pair{"inertia_xz", plant.inertia_xz},
          std::pair{"inertia_yz", plant.inertia_yz}})
      if (v != 0.0)
        throw ValidationError(std::string("plant.") + name, FormatDouble(v), "0 " + needs);
  }
  // An explicit step follows a lag faster than itself only unstably (h / tau beyond the
  // tableau's stability interval, about 2 to 2.8): such a lag is refused, not flown to nan.
  if (plant_model != EulerRateModel::kName && rotors.dynamics == RotorDynamics::kFirstOrder &&
      rotors.time_constant < step)
    throw ValidationError("rotors.time_constant", FormatDouble(rotors.time_constant),
                          ">= simulation.step (" + FormatDouble(step) +
                              ") for the integrator to follow the motor lag");
  if (sensors.enabled() && timing != ControllerTiming::kSampled)
    throw ValidationError("sensors", "noise or delay with simulation.timing = \"continuous\"",
                          "sensor effects only in sampled timing (a sensor samples at the "
                          "control period)");
}

std::size_t SimulationConfig::StepCount() const {
  return static_cast<std::size_t>(std::llround(duration / step));
}

std::size_t SimulationConfig::LogRowCount() const {
  return keep_log ? StepCount() / static_cast<std::size_t>(log_every) + 1 : 0;
}

std::size_t SimulationConfig::StepsPerControlPeriod() const {
  return timing == ControllerTiming::kSampled
             ? static_cast<std::size_t>(std::llround(control_period / step))
             : 1;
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
// The closed loop's out-of-line helpers

/// Backs the 2 MiB-aligned interior of the buffer with transparent huge pages. The log is written
/// once, front to back, as the run goes; 4 KiB first-touch faults cost ~16 us each on the
/// benchmark VM (25 ms for the paper flight's 6.3 MB log) and ~1.5 us per 4 KiB as huge pages.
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

std::string DescribeDivergence(const Divergence& d) {
  const std::string name = d.quantity.empty() ? "?" : std::string(d.quantity);
  std::ostringstream o;
  if (d.reason == DivergenceReason::kNonFiniteState)
    o << name << " = " << FormatDouble(d.value);
  else
    o << '|' << name << "| = " << FormatDouble(std::abs(d.value)) << " > " << FormatDouble(d.limit);
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// Simulation: the pair chosen from the registry, behind one interface

struct Simulation::Impl {
  virtual ~Impl() = default;
  virtual void Reset(const InitialCondition& initial) = 0;
  virtual void Prepare() = 0;
  virtual bool Step() = 0;
  virtual void Run() = 0;
  virtual RunResult Finish() = 0;
  virtual bool finished() const = 0;
  virtual const LogRow& last_row() const = 0;
  virtual VehicleMeasurement measurement() const = 0;
  virtual std::span<const double> state() const = 0;
  virtual const LogLayout& layout() const = 0;
};

namespace {

template <PlantModel P, ControllerModel C>
struct LoopImpl final : Simulation::Impl {
  ClosedLoop<P, C> loop;
  mutable typename P::State state_copy;

  LoopImpl(SimulationConfig s, const typename C::Config& c, std::string name)
      : loop(s, MakePlant(std::type_identity<P>{}, s),
             MakeController(std::type_identity<C>{}, s, c), std::move(name)) {}

  void Reset(const InitialCondition& initial) override { loop.Reset(initial); }
  void Prepare() override { loop.Reset(); }
  bool Step() override { return loop.Step(); }
  void Run() override { loop.Run(); }
  RunResult Finish() override { return loop.Finish(); }
  bool finished() const override { return loop.finished(); }
  const LogRow& last_row() const override { return loop.last_row(); }
  VehicleMeasurement measurement() const override { return loop.measurement(); }
  std::span<const double> state() const override {
    state_copy = loop.state();
    return {state_copy.data(), static_cast<std::size_t>(state_copy.size())};
  }
  const LogLayout& layout() const override { return *loop.Layout(); }
};

}  // namespace

Simulation::Simulation(SimulationConfig config, const AnyControllerConfig& controller) {
  WithPlantModel(config.plant_model, [&](auto plant) {
    using P = typename decltype(plant)::type;
    VisitController(controller, [&](const auto& c, auto kind) {
      using C = typename decltype(kind)::type;
      impl_ = std::make_unique<LoopImpl<P, C>>(std::move(config), c, c.name);
    });
  });
}

Simulation::~Simulation() = default;

void Simulation::Prepare() { impl_->Prepare(); }
void Simulation::Reset(const InitialCondition& initial) { impl_->Reset(initial); }
bool Simulation::Step() { return impl_->Step(); }
void Simulation::Execute() { impl_->Run(); }
RunResult Simulation::Finish() { return impl_->Finish(); }
bool Simulation::finished() const { return impl_->finished(); }
double Simulation::time() const { return impl_->last_row().t; }
const LogRow& Simulation::last_row() const { return impl_->last_row(); }
VehicleMeasurement Simulation::measurement() const { return impl_->measurement(); }
std::span<const double> Simulation::state() const { return impl_->state(); }
const LogLayout& Simulation::layout() const { return impl_->layout(); }

RunResult Simulation::Run() {
  Prepare();
  Execute();
  return Finish();
}

RunResult Simulate(const SimulationConfig& config, const AnyControllerConfig& controller) {
  config.Validate();
  ValidateController(controller);
  Simulation sim(config, controller);
  return sim.Run();
}

}  // namespace quadsmc
