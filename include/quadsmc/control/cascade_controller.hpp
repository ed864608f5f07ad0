#pragma once
/// @file The cascade shared by every reaching law (docs/model.md §4-7, per-step order of §14).

#include <array>
#include <cstring>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/angle_differentiator.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/model/euler_rate_coefficients.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc {

/// What a controller reports at each evaluation (logged every step).
struct ControllerTelemetry {
  Vec6 sliding = Vec6::Zero();        ///< s_1..s_6 (§5)
  Vec6 integral = Vec6::Zero();       ///< integral states z_i used in this evaluation
  Vec6 mu1 = Vec6::Ones();            ///< mu1(s_i) (1 for CSMC/SOSMC)
  Vec6 mu2 = Vec6::Ones();            ///< mu2(s_i) (1 for CSMC/SOSMC)
  Vec3 desired_euler = Vec3::Zero();  ///< (phi_d, theta_d, psi_d) [rad]
  DerivativeEstimate roll_derivative, pitch_derivative;  ///< phi_d', phi_d'', theta_d', theta_d''
  Vec3 virtual_inputs = Vec3::Zero();                    ///< (u_x, u_y, u_z) [N] of Eq. 3
};

struct ControlOutput {
  Vec4 u = Vec4::Zero();              ///< u1 [N], u2 [N], u3 [N], u4 [N m] (Eq. 8)
  Vec6 integral_rate = Vec6::Zero();  ///< z_i'
  ControllerTelemetry telemetry;
};

/// One channel of §6 for scalar T: the sliding variable s = c e + e' (§5), the reaching term of
/// `reach(s)`, and the bracket -c e' (or -c e, §13 item 6) + feedforward + R, in acceleration
/// units (§9).
template <class T, class Reach>
inline T SlidingChannel(double slope, bool literal_error, const T& e, const T& edot,
                        const T& feedforward, Reach&& reach, T& s, ReachingTermT<T>& term) {
  s = slope * e + edot;
  term = reach(s);
  return -slope * (literal_error ? e : edot) + feedforward + term.r;
}

/// One channel of the nonsingular terminal surface (docs/baselines.md §4) for scalar T:
/// s = e + sig(e')^{p/q} / beta and the bracket -beta (q/p) sig(e')^{2 - p/q} + feedforward + R,
/// which cancels e' in s' and leaves s' = (p/q) |e'|^{p/q - 1} R / beta. `ratio` is p/q.
template <class T, class Reach>
inline T TerminalSlidingChannel(double beta, double ratio, const T& e, const T& edot,
                                const T& feedforward, Reach&& reach, T& s, ReachingTermT<T>& term) {
  // One power per channel: |e'|^{2 - p/q} = e'^2 / |e'|^{p/q} (0 where |e'|^{p/q} underflows,
  // the limit, as 2 - p/q > 0).
  const T a = math::Abs(edot), sg = Sgn(edot);
  const T a_ratio = math::Pow(a, ratio);
  const T a_rest = a_ratio > 0.0 ? a * a / a_ratio : T(0.0);
  s = e + a_ratio * sg / beta;
  term = reach(s);
  return -(beta / ratio) * a_rest * sg + feedforward + term.r;
}

/// Position sliding surfaces -> u_x, u_y, u_z -> desired roll and pitch (Eq. 4) and thrust u1 ->
/// attitude sliding surfaces -> u2, u3, u4. The reaching law is a switch taken once per
/// evaluation: plain inlinable arithmetic, no virtual call in the step loop. It satisfies the
/// ControllerModel concept (quadsmc/simulation/concepts.hpp).
///
/// The controller's model knowledge (`nominal`) is separate from the plant's parameters so that
/// robustness studies can perturb the plant alone.
class CascadeController {
 public:
  static constexpr std::string_view kName = "smc";
  static constexpr std::string_view kHelp =
      "the paper's cascaded sliding-mode controller, with the reaching law CSMC, SOSMC "
      "(super-twisting) or ASOSMC (docs/model.md §4-7)";
  using Config = ControllerConfig;
  using Output = ControlOutput;
  static constexpr int kIntegralStates = kNumAxes;  ///< z_1..z_6
  using Integral = Vec6;
  /// s_i, z_i, mu1(s_i), mu2(s_i) for i = 1..6, in this order.
  static constexpr std::array<std::string_view, 24> kLogColumns = {
      "s1",    "s2",    "s3",    "s4",    "s5",    "s6",    "int1",  "int2",
      "int3",  "int4",  "int5",  "int6",  "mu1_1", "mu1_2", "mu1_3", "mu1_4",
      "mu1_5", "mu1_6", "mu2_1", "mu2_2", "mu2_3", "mu2_4", "mu2_5", "mu2_6"};
  /// Where each group of kLogColumns starts in LogRow::controller.
  static constexpr int kSlidingColumn = 0, kIntegralColumn = 6, kMu1Column = 12, kMu2Column = 18;

  CascadeController(const ControllerConfig& config, const VehicleParameters& nominal,
                    double yaw_input_coefficient = 1.0);

  /// Back to t = 0: integral states and differentiator memories cleared (§11).
  void Reset();

  /// Evaluates the control law at time t with the given integral states and the committed
  /// differentiator memories; changes no state. `m.trig` must be the trigonometry of m.euler
  /// (VehicleMeasurement::Of and every plant's Measure guarantee it). No allocation.
  void Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                const Vec6& integral, ControlOutput& out) const;

  /// Commits the differentiator memories of a major step evaluated at time t.
  void CommitMajorStep(double t, const ControlOutput& out);

  /// Sampled timing (§14): evaluate with the held integral states, commit the memories, then
  /// z <- z + Ts z' (forward Euler after use, only if finite: PX4 habit).
  void SampledStep(double t, double control_period, const VehicleMeasurement& m,
                   const ReferenceSample& ref, ControlOutput& out);

  /// The desired attitude and the controller's columns (kLogColumns) of an output.
  [[gnu::always_inline]] static void LogTo(const ControlOutput& out, LogRow& row) {
    const ControllerTelemetry& tel = out.telemetry;
    for (int i = 0; i < 3; ++i) row.desired_euler[i] = tel.desired_euler[i];
    for (int i = 0; i < kNumAxes; ++i) {
      row.controller[kSlidingColumn + i] = tel.sliding[i];
      row.controller[kIntegralColumn + i] = tel.integral[i];
      row.controller[kMu1Column + i] = tel.mu1[i];
      row.controller[kMu2Column + i] = tel.mu2[i];
    }
  }

  const Vec6& integral() const { return integral_; }
  const ControllerConfig& config() const { return config_; }

 private:
  /// cos and sin of the reference yaw, recomputed only when its bits change (the yaw of every
  /// reference kind is a constant: one sincos a run instead of one per evaluation). A cache of
  /// a pure function of its argument, hence mutable in the const Evaluate.
  class YawTrigCache {
   public:
    void Get(double yaw, double& c, double& s) {
      if (!valid_ || std::memcmp(&yaw, &yaw_, sizeof yaw) != 0) {
        yaw_ = yaw;
        cos_ = math::Cos(yaw);
        sin_ = math::Sin(yaw);
        valid_ = true;
      }
      c = cos_;
      s = sin_;
    }

   private:
    bool valid_ = false;
    double yaw_ = 0.0, cos_ = 1.0, sin_ = 0.0;
  };

  ControllerConfig config_;
  VehicleParameters nominal_;
  EulerRateCoefficients k_;  // of the nominal vehicle, under the controller's yaw-drag form
  AngleDifferentiator roll_diff_, pitch_diff_;
  Vec6 integral_ = Vec6::Zero();
  AsosmcChannel asosmc_[kNumAxes];
  double min_uz_;
  mutable YawTrigCache yaw_trig_;

  // The law's evaluation, one instance per reaching law (the switch on the law is taken once
  // per evaluation, not once per channel).
  template <ReachingLaw kLaw>
  void EvaluateLaw(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                   const Vec6& integral, ControlOutput& out) const;
};

}  // namespace quadsmc
