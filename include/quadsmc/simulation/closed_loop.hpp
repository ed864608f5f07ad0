#pragma once
/// @file ClosedLoop<Plant, Controller>: one plant flown by one controller, step by step.
///
/// The order of every computation follows docs/model.md §14. Major step k is at t_k = k h. The
/// controller runs at t_k when k is a multiple of Ts/h (sampled timing, zero-order hold) or at
/// every integrator stage (continuous timing, integral states integrated with the plant's).
/// In continuous timing each stage measures the state once and shares the measurement between
/// the controller and the plant's right-hand side; the first stage of each step is (t_k, x_k),
/// where the major step has already measured the state and evaluated d(t_k): the stage reuses
/// both. The other stages of the sampled timing need no measurement: the plant evaluates what its
/// right-hand side needs itself.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "quadsmc/control/desired_attitude.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/environment/wind.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/sensors/sensor_model.hpp"
#include "quadsmc/simulation/concepts.hpp"
#include "quadsmc/simulation/simulation_config.hpp"

namespace quadsmc {

/// Asks the kernel to back a large fresh buffer (the log) with transparent huge pages. Advice
/// only: no effect on results, ignored where unsupported (docs/performance.md).
void AdviseHugePages(const void* data, std::size_t bytes);

/// The detail of a divergence for RunResult::Describe ("|x| = 100.007 > 100").
std::string DescribeDivergence(const Divergence& d);

template <PlantModel Plant, ControllerModel Controller>
class ClosedLoop {
 public:
  using State = typename Plant::State;

  /// `config` must be valid (SimulationConfig::Validate); `name` labels the result.
  ClosedLoop(SimulationConfig config, Plant plant, Controller controller, std::string name)
      : cfg_(std::move(config)),
        plant_(std::move(plant)),
        controller_(std::move(controller)),
        disturbance_(cfg_.disturbance),
        wind_(cfg_.wind, cfg_.step),
        sensors_(cfg_.sensors, cfg_.control_period),
        wind_on_(wind_.enabled()),
        sensors_on_(cfg_.sensors.enabled()),
        name_(std::move(name)) {}

  /// The columns of this pair's log with the given optional blocks (one shared instance each).
  static const std::shared_ptr<const LogLayout>& Layout(LogExtras extras) {
    static const std::array<std::shared_ptr<const LogLayout>, 4> layouts = [] {
      std::array<std::shared_ptr<const LogLayout>, 4> l;
      for (int i = 0; i < 4; ++i)
        l[i] = std::make_shared<const LogLayout>(Controller::kLogColumns, Plant::kLogColumns,
                                                 LogExtras{(i & 1) != 0, (i & 2) != 0});
      return l;
    }();
    return layouts[(extras.wind ? 1 : 0) + (extras.sensed ? 2 : 0)];
  }
  /// The columns of this experiment's log.
  const std::shared_ptr<const LogLayout>& Layout() const {
    return Layout(LogExtras{wind_on_, sensors_on_});
  }

  /// Back to t = 0 at `initial`: the controller reset, the log and metrics allocated for the
  /// whole flight, the controller evaluated at t = 0 and that instant recorded.
  void Reset(const InitialCondition& initial) {
    controller_.Reset();
    result_ = RunResult{};
    result_.controller = name_;
    result_.layout = Layout();
    result_.log.reserve(cfg_.LogRowCount());
    AdviseHugePages(result_.log.data(), result_.log.capacity() * sizeof(LogRow));
    metrics_.emplace(cfg_.EffectiveMetricWindows(), cfg_.metrics, cfg_.EffectiveStepSpec(),
                     cfg_.step, cfg_.duration, cfg_.StepCount() + 1);
    divergence_ = {};
    wind_.Reset();
    sensors_.Reset();
    saturated_steps_ = {};
    k_ = 0;
    n_ = cfg_.StepCount();
    hold_ = cfg_.StepsPerControlPeriod();
    control_countdown_ = 0;
    log_countdown_ = 0;
    finished_ = false;
    if (cfg_.timing == ControllerTiming::kSampled) {
      x_ = plant_.StateFrom(initial);
      out_ = {};
      m_ = plant_.Measure(x_);
      SampledMajorStep(0.0);
    } else {
      xa_.template head<Plant::kStateSize>() = plant_.StateFrom(initial);
      xa_.template tail<kIntegralStates>().setZero();
      ContinuousMajorStep(0.0);
    }
    prepared_ = true;
  }
  void Reset() { Reset(cfg_.initial); }

  /// Advances one control period (Ts in sampled timing, h in continuous timing), or less where
  /// the flight ends. Returns false once it has ended (completed or diverged).
  bool Step() { return Advance(hold_); }

  /// Flies to the end (or to the divergence).
  void Run() { Advance(static_cast<std::size_t>(-1)); }

  /// The metrics and the result; flies to the end first if it has not ended. The loop is then
  /// unprepared: the next Step or Run starts again from the configured initial condition.
  RunResult Finish() {
    if (!finished()) Run();
    result_.metrics = metrics_->Finish();
    if constexpr (HasRotorSaturation<Plant>) {
      const double n = static_cast<double>(k_ + 1);  // major steps recorded, t_0 included
      result_.metrics.rotor_saturation.resize(4);
      for (int i = 0; i < 4; ++i)
        result_.metrics.rotor_saturation[i] = static_cast<double>(saturated_steps_[i]) / n;
    }
    if (result_.status == RunStatus::kDiverged) result_.detail = DescribeDivergence(divergence_);
    prepared_ = false;
    return std::move(result_);
  }

  bool finished() const { return prepared_ && finished_; }
  double time() const { return row_.t; }               ///< t of the last recorded instant
  const LogRow& last_row() const { return row_; }      ///< the last recorded instant
  const RunResult& result() const { return result_; }  ///< the result so far (no metrics)
  const Divergence& divergence() const { return divergence_; }
  /// The plant's state at time().
  State state() const {
    return cfg_.timing == ControllerTiming::kSampled
               ? x_
               : State(xa_.template head<Plant::kStateSize>());
  }
  /// The true measurement of the state at time() (what the metrics see).
  VehicleMeasurement measurement() const { return m_; }
  /// What the controller saw at its last sample (the true measurement without sensor effects).
  const VehicleMeasurement& sensed() const { return sensors_on_ ? sensed_ : m_; }
  const SimulationConfig& config() const { return cfg_; }
  const Plant& plant() const { return plant_; }
  const Controller& controller() const { return controller_; }

 private:
  static constexpr int kIntegralStates = Controller::kIntegralStates;
  using Augmented = Eigen::Matrix<double, Plant::kStateSize + kIntegralStates, 1>;
  using Output = typename Controller::Output;
  using Input = typename Plant::Input;

  /// At most `steps` major steps, one dispatch on the integrator and timing for all of them.
  bool Advance(std::size_t steps) {
    if (!prepared_) Reset();
    if (finished_) return false;
    WithTableau(cfg_.integrator, [&](auto tableau) {
      using Tableau = decltype(tableau);
      if (cfg_.timing == ControllerTiming::kSampled)
        AdvanceSampled<Tableau>(steps);
      else
        AdvanceContinuous<Tableau>(steps);
    });
    return !finished_;
  }

  /// The end of major step k at t: d(t_k), the row (metrics, log) and the progress so far.
  /// d(t_k) is kept for stage 1 of the next step.
  [[gnu::always_inline]] void RecordMajorStep(double t, const VehicleMeasurement& m,
                                              const ReferenceSample& ref, const Output& out,
                                              const Input& input, const State& x) {
    d_ = disturbance_.Evaluate(t);
    LogRow& row = row_;
    row.t = t;
    for (int i = 0; i < 3; ++i) {
      row.position[i] = m.position[i];
      row.euler[i] = m.euler[i];
      row.velocity[i] = m.velocity[i];
      row.euler_rates[i] = m.euler_rates[i];
      row.ref_position[i] = ref.position[i];
      row.ref_velocity[i] = ref.velocity[i];
    }
    Controller::LogTo(out, row);
    for (int i = 0; i < 3; ++i) row.error[i] = m.position[i] - ref.position[i];
    row.error[3] = m.euler[0] - row.desired_euler[0];
    row.error[4] = m.euler[1] - row.desired_euler[1];
    row.error[5] = WrapAngle(m.euler[2] - row.desired_euler[2]);
    for (int i = 0; i < 4; ++i) row.u[i] = out.u[i];
    plant_.LogTo(x, input, row);
    for (int i = 0; i < 6; ++i) row.disturbance[i] = d_[i];
    if (wind_on_)
      for (int i = 0; i < 3; ++i) row.wind[i] = input.wind[i];
    if (sensors_on_) {
      for (int i = 0; i < 3; ++i) {
        row.sensed[i] = sensed_.position[i];
        row.sensed[3 + i] = sensed_.euler[i];
        row.sensed[6 + i] = sensed_.velocity[i];
        row.sensed[9 + i] = sensed_.euler_rates[i];
      }
    }
    if constexpr (HasRotorSaturation<Plant>)
      for (int i = 0; i < 4; ++i) saturated_steps_[i] += input.saturated[i] ? 1 : 0;
    metrics_->Add(row);
    if (log_countdown_ == 0) {
      if (cfg_.keep_log) result_.log.push_back(row);  // capacity reserved by Reset
      log_countdown_ = static_cast<std::size_t>(cfg_.log_every);
    }
    --log_countdown_;
    result_.steps = k_;
    result_.end_time = t;
    if (k_ == n_) finished_ = true;
  }

  /// The wind at t_k, held over the step from t_k (the wind field advances once per major step).
  [[gnu::always_inline]] void AdvanceWind() {
    if (wind_on_) wind_now_ = wind_.Next();
  }

  /// Major step k of the sampled timing; m_ is the measurement of x_k. The controller sees it
  /// through the sensor model; the metrics and the log's common columns see the truth.
  [[gnu::always_inline]] void SampledMajorStep(double t) {
    const ReferenceSample ref = SampleReference(cfg_.reference, t);
    AdvanceWind();
    if (control_countdown_ == 0) {
      if (sensors_on_) sensed_ = sensors_.Sense(m_);
      controller_.SampledStep(t, cfg_.control_period, sensors_on_ ? sensed_ : m_, ref, out_);
      input_ = plant_.PrepareInput(out_.u);
      control_countdown_ = hold_;
    }
    input_.wind = wind_now_;
    --control_countdown_;
    RecordMajorStep(t, m_, ref, out_, input_, x_);
  }

  template <class Tableau>
  void AdvanceSampled(std::size_t steps) {
    const double h = cfg_.step;
    RkWorkspace<Tableau, State> ws;
    bool first_stage = true;
    auto f = [&](double t, const State& xs, State& xdot) {
      if (first_stage) {  // (t_k, x_k)
        first_stage = false;
        plant_.Derivative(xs, m_, input_, d_, xdot);
      } else {
        plant_.Derivative(xs, input_, disturbance_.Evaluate(t), xdot);
      }
    };
    for (std::size_t i = 0; i < steps && !finished_; ++i) {
      first_stage = true;
      ExplicitRkStep<Tableau>(f, static_cast<double>(k_) * h, h, x_, ws);
      if constexpr (HasPostStep<Plant>) plant_.PostStep(x_);
      const double t = static_cast<double>(k_ + 1) * h;
      if (Stop(x_, t)) return;
      ++k_;
      m_ = plant_.Measure(x_);
      SampledMajorStep(t);
    }
  }

  /// Major step k of the continuous timing: the controller evaluated at (t_k, x_k).
  [[gnu::always_inline]] void ContinuousMajorStep(double t) {
    const State xk = xa_.template head<Plant::kStateSize>();
    m_ = plant_.Measure(xk);
    const ReferenceSample ref = SampleReference(cfg_.reference, t);
    AdvanceWind();
    controller_.Evaluate(t, m_, ref, xa_.template tail<kIntegralStates>(), out_);
    input_ = plant_.PrepareInput(out_.u);
    input_.wind = wind_now_;
    RecordMajorStep(t, m_, ref, out_, input_, xk);
  }

  template <class Tableau>
  void AdvanceContinuous(std::size_t steps) {
    const double h = cfg_.step;
    RkWorkspace<Tableau, Augmented> ws;
    bool first_stage = true;
    auto f = [&](double t, const Augmented& xs, Augmented& xdot) {
      const State xp = xs.template head<Plant::kStateSize>();
      State xd;
      if (first_stage) {  // stage 1 is (t_k, x_k): reuse the major-step evaluation
        first_stage = false;
        plant_.Derivative(xp, m_, input_, d_, xd);
        Stack(xd, out_.integral_rate, xdot);
      } else {
        const VehicleMeasurement m = plant_.Measure(xp);
        const ReferenceSample ref = SampleReference(cfg_.reference, t);
        controller_.Evaluate(t, m, ref, xs.template tail<kIntegralStates>(), stage_);
        stage_input_ = plant_.PrepareInput(stage_.u);
        stage_input_.wind = wind_now_;
        plant_.Derivative(xp, m, stage_input_, disturbance_.Evaluate(t), xd);
        Stack(xd, stage_.integral_rate, xdot);
      }
    };
    for (std::size_t i = 0; i < steps && !finished_; ++i) {
      const double tk = static_cast<double>(k_) * h;
      controller_.CommitMajorStep(tk, out_);
      first_stage = true;
      ExplicitRkStep<Tableau>(f, tk, h, xa_, ws);
      if constexpr (HasPostStep<Plant>) {
        State xp = xa_.template head<Plant::kStateSize>();
        plant_.PostStep(xp);
        xa_.template head<Plant::kStateSize>() = xp;
      }
      const double t = static_cast<double>(k_ + 1) * h;
      if (Stop(xa_.template head<Plant::kStateSize>(), t)) return;
      ++k_;
      ContinuousMajorStep(t);
    }
  }

  static void Stack(const State& xd, const typename Controller::Integral& zd, Augmented& xdot) {
    xdot.template head<Plant::kStateSize>() = xd;
    if constexpr (kIntegralStates > 0) xdot.template tail<kIntegralStates>() = zd;
  }

  bool Stop(const State& x, double t) {
    divergence_ = plant_.Check(x, cfg_.limits);
    if (!divergence_.diverged()) return false;
    result_.status = RunStatus::kDiverged;
    result_.reason = divergence_.reason;
    result_.end_time = t;
    finished_ = true;
    return true;
  }

  SimulationConfig cfg_;
  Plant plant_;
  Controller controller_;
  DisturbanceEvaluator disturbance_;
  WindField wind_;
  SensorModel sensors_;
  bool wind_on_, sensors_on_;  // sensors only in sampled timing (SimulationConfig::Validate)
  std::string name_;

  // The flight so far.
  std::optional<MetricsAccumulator> metrics_;
  RunResult result_;
  Divergence divergence_;
  State x_ = State::Zero();           // x_k (sampled timing)
  Augmented xa_ = Augmented::Zero();  // (x_k, z_k) (continuous timing)
  VehicleMeasurement m_;              // of x_k
  Output out_{};                      // the held output (sampled) or the major step's
  Input input_{};                     // out_.u prepared by the plant
  Output stage_{};                    // an intermediate stage's output (continuous)
  Input stage_input_{};
  Vec6 d_ = Vec6::Zero();  // d(t_k)
  Vec3 wind_now_ = Vec3::Zero();  // the wind at t_k
  VehicleMeasurement sensed_;     // what the controller saw at its last sample
  std::array<std::size_t, 4> saturated_steps_{};  // recorded steps with each rotor clipped
  LogRow row_;
  std::size_t k_ = 0, n_ = 0, hold_ = 1;
  std::size_t control_countdown_ = 0;  // major steps until the next controller sample
  std::size_t log_countdown_ = 0;      // major steps until the next logged one (log_every)
  bool prepared_ = false, finished_ = false;
};

}  // namespace quadsmc
