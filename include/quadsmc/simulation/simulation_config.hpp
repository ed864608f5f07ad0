#pragma once
/// @file One experiment without its controller, and the outcome of one flight.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/environment/wind.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/rotor_config.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/sensors/sensor_model.hpp"
#include "quadsmc/simulation/divergence.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc {

/// docs/model.md §13 item 22.
enum class ControllerTiming {
  kSampled,     ///< zero-order hold at Ts, forward-Euler integral states (default)
  kContinuous,  ///< evaluated at every integrator stage; integral states are ODE states
};

/// One experiment without its controller: plant, reference, disturbance, wind, sensors, solver,
/// timing.
struct SimulationConfig {
  std::string plant_model = "euler-rate";  ///< a name of the plant registry (registry.hpp)
  VehicleParameters plant = PaperTable1Parameters();    ///< the simulated vehicle
  VehicleParameters nominal = PaperTable1Parameters();  ///< what the controller assumes
  ModelOptions model = {};
  RotorConfig rotors = {};  ///< rotor lag and limits (the rigid-body plant; docs/realism.md)
  AeroConfig aero = {};     ///< drag beyond the paper's (the rigid-body plant)
  ReferenceSpec reference = PaperTrajectory{};
  DisturbanceSpec disturbance = PaperDisturbance();
  WindConfig wind = {};        ///< acts through the drag on the air-relative velocity
  SensorConfig sensors = {};   ///< what the controller sees (sampled timing only)
  InitialCondition initial = {};  ///< all zero (docs/model.md §11)
  IntegratorKind integrator = IntegratorKind::kOde3;
  double step = 0.005;     ///< h [s]
  double duration = 60.0;  ///< [s]
  ControllerTiming timing = ControllerTiming::kSampled;
  double control_period = 0.005;  ///< Ts [s], a whole multiple of h (sampled timing)
  DivergenceLimits limits = {};
  bool keep_log = true;  ///< false: metrics accumulated online, no log kept
  int log_every = 1;     ///< keep every k-th major step in the log
  MetricsConfig metrics = {};

  /// Throws ValidationError: h, duration, Ts > 0; h divides duration and Ts; log_every >= 1;
  /// rotor, aero and rigid-body initial settings only with a plant that has them; sensors only
  /// in sampled timing...
  void Validate() const;
  std::size_t StepCount() const;    ///< duration / h
  std::size_t LogRowCount() const;  ///< rows a completed run logs
  /// Major steps per control period: Ts / h in sampled timing, 1 in continuous timing.
  std::size_t StepsPerControlPeriod() const;
  /// Metric windows in force (config's, or the defaults from the disturbance onset).
  std::vector<MetricWindow> EffectiveMetricWindows() const;
  /// The z step judged by the step metrics (enabled for the paper trajectory only).
  StepSpec EffectiveStepSpec() const;
};

enum class RunStatus { kCompleted, kDiverged };

std::string_view RunStatusName(RunStatus s);
std::string_view DivergenceReasonName(DivergenceReason r);

/// The outcome of one flight: status, the log up to the end (or divergence), metrics.
struct RunResult {
  std::string controller;
  RunStatus status = RunStatus::kCompleted;
  DivergenceReason reason = DivergenceReason::kNone;
  double end_time = 0.0;  ///< last simulated instant (the divergence time for diverged runs)
  std::size_t steps = 0;  ///< major steps taken
  std::shared_ptr<const LogLayout> layout;  ///< the log's columns (plant and controller's own)
  std::vector<LogRow> log;
  Metrics metrics;

  bool completed() const { return status == RunStatus::kCompleted; }
  /// "completed" or "diverged at t = 12.345 s: attitude beyond limit (|theta| = 1.62 rad)".
  std::string Describe() const;
  std::string detail;  ///< the offending value, for Describe()
};

}  // namespace quadsmc
