#pragma once
// The batched closed loop: N experiments of the Euler-rate plant and the sliding-mode cascade in
// the lanes of math::Batch<N>, in sampled timing. Every computation is the one ClosedLoop makes
// (closed_loop.hpp, docs/model.md §14), in the same order, through the same templates (the
// plant's right-hand side, the mixer, the controller's law, the differentiators, the disturbance
// evaluator, the Runge-Kutta step) instantiated on the batch instead of double: a lane's flight
// is the same flight flown alone, bit for bit (tests/core/lanes_test.cpp).
//
// Included by one source file per instruction set (lanes_sse2.cpp, lanes_avx.cpp); batch.hpp
// comes first so that the kernels' math calls see its overloads.

#include "quadsmc/math/batch.hpp"
// (batch.hpp first: see above)
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/closed_loop.hpp"
#include "quadsmc/simulation/simulation_config.hpp"

namespace quadsmc::lanes {
inline namespace QUADSMC_SIMD_ISA {

/// EulerRateCoefficients with one value per lane: the fields the right-hand side reads.
template <class T>
struct LaneCoefficients {
  T inv_mass, gravity_signed;
  std::array<T, 3> lin_drag_over_mass;
  T roll_coupling, pitch_coupling, yaw_coupling;
  T roll_gyro, pitch_gyro;
  T roll_input, pitch_input, yaw_input;
  T roll_drag, pitch_drag, yaw_drag;
  std::array<T, 6> disturbance_gain;
};

/// The mixer's inverse with one matrix per lane, indexable as inverse(i, j).
template <class T>
struct LaneMatrix4 {
  std::array<T, 16> a;
  const T& operator()(int i, int j) const { return a[static_cast<std::size_t>(4 * i + j)]; }
};

/// VehicleMeasurement with one value per lane.
template <class T>
struct LaneMeasurement {
  std::array<T, 3> position, velocity, euler, euler_rates;
  EulerTrigT<T> trig;
};

/// ControlOutput with one value per lane.
template <class T>
struct LaneTelemetry {
  std::array<T, 6> sliding, integral, mu1, mu2;
  std::array<T, 3> desired_euler;
  DerivativeEstimateT<T> roll_derivative, pitch_derivative;
  std::array<T, 3> virtual_inputs;
};
template <class T>
struct LaneControlOutput {
  std::array<T, 4> u;
  std::array<T, 6> integral_rate;
  LaneTelemetry<T> telemetry;
};

/// EulerRateModel::Input with one value per lane (no wind: lanes fly without it).
template <class T>
struct LaneInput {
  std::array<T, 4> u, rotor_speeds;
  T omega;
};

template <int N>
class LaneLoop {
 public:
  using T = math::Batch<N>;
  static constexpr int kStateSize = EulerRateModel::kStateSize;
  using State = std::array<T, kStateSize>;

  /// `experiments`: N valid, eligible, matching experiments (lanes.cpp checks).
  LaneLoop(const SimulationConfig* experiments, const ControllerConfig& controller)
      : controller_(controller, experiments[0].nominal, experiments[0].model.yaw_input_coefficient),
        roll_diff_(controller.desired_derivative, controller.filter_natural_frequency),
        pitch_diff_(controller.desired_derivative, controller.filter_natural_frequency),
        law_(controller.law),
        name_(controller.name) {
    std::vector<DisturbanceSpec> specs;
    for (int l = 0; l < N; ++l) {
      cfg_.push_back(experiments[l]);
      plants_.emplace_back(experiments[l].plant, experiments[l].model);
      specs.push_back(experiments[l].disturbance);
    }
    disturbance_ = DisturbanceEvaluatorT<T>(specs.data());
    for (int l = 0; l < N; ++l) {
      Pack(l);
      max_tilt_.set(l, experiments[l].limits.max_tilt);
      max_position_.set(l, experiments[l].limits.max_position);
    }
  }

  /// Flies every lane to its end or its divergence; one result per lane.
  std::vector<RunResult> Run() {
    WithTableau(cfg_[0].integrator, [&](auto tableau) {
      using Tableau = decltype(tableau);
      switch (law_) {
        case ReachingLaw::kCsmc:
          return Fly<ReachingLaw::kCsmc, Tableau>();
        case ReachingLaw::kSosmc:
          return Fly<ReachingLaw::kSosmc, Tableau>();
        case ReachingLaw::kAsosmc:
          return Fly<ReachingLaw::kAsosmc, Tableau>();
        case ReachingLaw::kCsmcBoundaryLayer:
          return Fly<ReachingLaw::kCsmcBoundaryLayer, Tableau>();
        case ReachingLaw::kNtsmc:
          return Fly<ReachingLaw::kNtsmc, Tableau>();
      }
    });
    std::vector<RunResult> out;
    for (int l = 0; l < N; ++l) {
      results_[l].metrics = metrics_[static_cast<std::size_t>(l)].Finish();
      out.push_back(std::move(results_[l]));
    }
    return out;
  }

 private:
  // Lane l's plant coefficients and mixer into the batches.
  void Pack(int l) {
    const EulerRateCoefficients& k = plants_[static_cast<std::size_t>(l)].coefficients();
    auto set = [l](T& dst, double v) { dst.set(l, v); };
    set(k_.inv_mass, k.inv_mass);
    set(k_.gravity_signed, k.gravity_signed);
    for (int i = 0; i < 3; ++i) set(k_.lin_drag_over_mass[i], k.lin_drag_over_mass[i]);
    set(k_.roll_coupling, k.roll_coupling);
    set(k_.pitch_coupling, k.pitch_coupling);
    set(k_.yaw_coupling, k.yaw_coupling);
    set(k_.roll_gyro, k.roll_gyro);
    set(k_.pitch_gyro, k.pitch_gyro);
    set(k_.roll_input, k.roll_input);
    set(k_.pitch_input, k.pitch_input);
    set(k_.yaw_input, k.yaw_input);
    set(k_.roll_drag, k.roll_drag);
    set(k_.pitch_drag, k.pitch_drag);
    set(k_.yaw_drag, k.yaw_drag);
    for (int i = 0; i < 6; ++i) set(k_.disturbance_gain[i], k.disturbance_gain[i]);
    const Mixer& mixer = plants_[static_cast<std::size_t>(l)].mixer();
    for (int i = 0; i < 4; ++i) {
      set(spin_[i], mixer.spin()[i]);
      for (int j = 0; j < 4; ++j)
        set(inverse_.a[static_cast<std::size_t>(4 * i + j)], mixer.inverse()(i, j));
    }
  }

  static LaneMeasurement<T> Measure(const State& x) {
    LaneMeasurement<T> m;
    for (int i = 0; i < 3; ++i) {
      m.position[i] = x[i];
      m.euler[i] = x[3 + i];
      m.velocity[i] = x[6 + i];
      m.euler_rates[i] = x[9 + i];
    }
    m.trig = EulerTrigOf(x[3], x[4], x[5]);
    return m;
  }

  [[gnu::always_inline]] void Derivative(const State& x, const EulerTrigT<T>& trig,
                                         const std::array<T, 6>& d, State& xdot) const {
    static const std::array<T, 3> kNoWind = {T(0.0), T(0.0), T(0.0)};
    EulerRateRightHandSide(k_, x, trig, input_.u, input_.omega, d, kNoWind, xdot);
  }

  template <ReachingLaw kLaw, class Tableau>
  void Fly() {
    const std::size_t n = cfg_[0].StepCount(), hold = cfg_[0].StepsPerControlPeriod();
    const double h = cfg_[0].step, ts = cfg_[0].control_period;
    for (int l = 0; l < N; ++l) {
      const SimulationConfig& c = cfg_[static_cast<std::size_t>(l)];
      metrics_.emplace_back(c.EffectiveMetricWindows(), c.metrics, c.EffectiveStepSpec(), c.step,
                            c.duration, c.StepCount() + 1);
      results_[l].controller = name_;
      results_[l].layout = ClosedLoop<EulerRateModel, CascadeController>::Layout(LogExtras{});
      const EulerRateModel::State x0 = plants_[static_cast<std::size_t>(l)].StateFrom(c.initial);
      for (int i = 0; i < kStateSize; ++i) x_[i].set(l, x0[i]);
      active_[l] = true;
    }
    std::size_t k = 0, countdown = 0;
    // Major step k at t: the controller (every hold steps), then the record.
    auto major_step = [&](double t) {
      const ReferenceSample ref = SampleReference(cfg_[0].reference, t);
      if (countdown == 0) {
        controller_.template EvaluateLawT<kLaw, T>(t, m_, ref, integral_, out_, roll_diff_,
                                                   pitch_diff_);
        roll_diff_.Commit(out_.telemetry.desired_euler[0], t, out_.telemetry.roll_derivative);
        pitch_diff_.Commit(out_.telemetry.desired_euler[1], t, out_.telemetry.pitch_derivative);
        CommitIntegral<T>(integral_, ts, out_.integral_rate);
        input_.u = out_.u;
        RotorSpeedsAndSum(inverse_, spin_, input_.u, input_.rotor_speeds, input_.omega);
        countdown = hold;
      }
      --countdown;
      d_ = disturbance_.Evaluate(t);
      for (int l = 0; l < N; ++l)
        if (active_[l]) Record(l, t, k, ref);
    };
    m_ = Measure(x_);
    major_step(0.0);

    RkWorkspace<Tableau, State> ws;
    bool first_stage = true;
    auto f = [&](double t, const State& xs, State& xdot) {
      if (first_stage) {  // (t_k, x_k)
        first_stage = false;
        Derivative(xs, m_.trig, d_, xdot);
      } else {
        Derivative(xs, EulerTrigOf(xs[3], xs[4], xs[5]), disturbance_.Evaluate(t), xdot);
      }
    };
    int running = N;
    while (k < n && running > 0) {
      first_stage = true;
      ExplicitRkStep<Tableau>(f, static_cast<double>(k) * h, h, x_, ws);
      const double t = static_cast<double>(k + 1) * h;
      if (running < N) ParkStoppedLanes();
      if (MaybeDiverged()) {
        for (int l = 0; l < N; ++l)
          if (active_[l] && Diverged(l, t)) --running;
        if (running > 0 && running < N) ParkStoppedLanes();
      }
      ++k;
      m_ = Measure(x_);
      major_step(t);
    }
  }

  // Gives every stopped lane the state of a running one. A stopped lane still computes (its
  // results are no longer read), and left alone its state grows without bound: every elementary
  // function then takes its slow path for huge or non-finite arguments (SLEEF's vector sine
  // reduces |x| > 15 by a longer method, for all lanes when one needs it), and the vector test
  // below fires every step. Lanes never mix, so the running lanes' bits do not change.
  void ParkStoppedLanes() {
    int live = 0;
    while (live < N && !active_[live]) ++live;
    if (live == N) return;
    for (int l = 0; l < N; ++l)
      if (!active_[l])
        for (int i = 0; i < kStateSize; ++i) x_[i].set(l, x_[i][live]);
  }

  // Whether any lane's state may be beyond its limits (non-finite, a tilt or a position beyond
  // them): one vector test a step; the lane-by-lane check of EulerRateModel::Check runs only then.
  bool MaybeDiverged() const {
    auto beyond = !math::IsFinite(x_[0]);
    for (int i = 1; i < kStateSize; ++i) beyond = beyond | !math::IsFinite(x_[i]);
    for (int i : {3, 4}) beyond = beyond | (max_tilt_ < math::Abs(x_[i]));
    for (int i = 0; i < 3; ++i) beyond = beyond | (max_position_ < math::Abs(x_[i]));
    return beyond.any();
  }

  // ClosedLoop::Stop for lane l: masks the lane from t on when its state is beyond the limits.
  bool Diverged(int l, double t) {
    EulerRateModel::State x;
    for (int i = 0; i < kStateSize; ++i) x[i] = x_[i][l];
    const Divergence d = EulerRateModel::Check(x, cfg_[static_cast<std::size_t>(l)].limits);
    if (!d.diverged()) return false;
    RunResult& r = results_[l];
    r.status = RunStatus::kDiverged;
    r.reason = d.reason;
    r.end_time = t;
    r.detail = DescribeDivergence(d);
    active_[l] = false;
    return true;
  }

  // ClosedLoop::RecordMajorStep for lane l: the fields of its row that the metrics read (t, the
  // errors, u and z: MetricsAccumulator::Add; a lane keeps no log), computed as the row's.
  void Record(int l, double t, std::size_t k, const ReferenceSample& ref) {
    LogRow& row = row_;
    row.t = t;
    for (int i = 0; i < 3; ++i) {
      row.position[i] = m_.position[i][l];
      row.error[i] = row.position[i] - ref.position[i];
    }
    const LaneTelemetry<T>& tel = out_.telemetry;
    row.error[3] = m_.euler[0][l] - tel.desired_euler[0][l];
    row.error[4] = m_.euler[1][l] - tel.desired_euler[1][l];
    row.error[5] = WrapAngle(m_.euler[2][l] - tel.desired_euler[2][l]);
    for (int i = 0; i < 4; ++i) row.u[i] = out_.u[i][l];
    metrics_[static_cast<std::size_t>(l)].Add(row);
    results_[l].steps = k;
    results_[l].end_time = t;
  }

  std::vector<SimulationConfig> cfg_;
  std::vector<EulerRateModel> plants_;
  CascadeController controller_;  // the constants of the law (config, nominal model)
  AngleDifferentiatorT<T> roll_diff_, pitch_diff_;
  ReachingLaw law_;
  std::string name_;
  LaneCoefficients<T> k_;
  LaneMatrix4<T> inverse_;
  std::array<T, 4> spin_;
  DisturbanceEvaluatorT<T> disturbance_;
  T max_tilt_, max_position_;  // each lane's divergence limits

  std::vector<MetricsAccumulator> metrics_;
  RunResult results_[N];
  bool active_[N] = {};
  State x_;
  LaneMeasurement<T> m_;
  LaneControlOutput<T> out_{};
  LaneInput<T> input_{};
  std::array<T, 6> d_;
  std::array<T, kNumAxes> integral_ = {};
  LogRow row_;
};

/// FlyInLanes for one batch of `lanes` (2, 4 or 8) on this instruction set.
inline std::vector<RunResult> FlyBatch(int lanes, const SimulationConfig* experiments,
                                       const ControllerConfig& controller) {
  switch (lanes) {
    case 2:
      return LaneLoop<2>(experiments, controller).Run();
    case 4:
      return LaneLoop<4>(experiments, controller).Run();
    default:
      return LaneLoop<8>(experiments, controller).Run();
  }
}

}  // namespace QUADSMC_SIMD_ISA
}  // namespace quadsmc::lanes
