#pragma once
/// @file The cascade shared by every reaching law (docs/model.md §4-7, per-step order of §14).

#include <array>
#include <cstring>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/angle_differentiator.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/control/desired_attitude.hpp"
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
  const T a_rest = math::Select(a_ratio > 0.0, a * a / a_ratio, T(0.0));
  s = e + a_ratio * sg / beta;
  term = reach(s);
  return -(beta / ratio) * a_rest * sg + feedforward + term.r;
}

/// The reaching term of channel i for the law chosen at compile time (§7), for scalar T.
template <ReachingLaw kLaw, class T>
inline ReachingTermT<T> ReachOfLaw(const ControllerConfig& c, const AsosmcChannel& a, int i,
                                   const T& s, const T& z) {
  if constexpr (kLaw == ReachingLaw::kCsmc) {
    return CsmcReaching(s, c.switching_gain[i]);
  } else if constexpr (kLaw == ReachingLaw::kSosmc) {
    return SuperTwistingReaching(s, z, c.alpha[i], c.gamma[i]);
  } else if constexpr (kLaw == ReachingLaw::kCsmcBoundaryLayer) {
    return BoundaryLayerReaching(s, c.switching_gain[i], c.boundary_layer[i]);
  } else if constexpr (kLaw == ReachingLaw::kNtsmc) {
    return CsmcReaching(s, c.switching_gain[i]);
  } else {
    return AsosmcReaching(s, z, a);
  }
}

/// Wraps every lane of an angle to [-pi, pi) (docs/model.md §1): WrapAngle for double, lane by
/// lane for a batch (a fmod a lane; the yaw error is one per evaluation).
inline double WrapAngleOf(double a) { return WrapAngle(a); }
template <class T>
inline T WrapAngleOf(const T& a) {
  T r = a;
  for (int l = 0; l < T::kLanes; ++l) r.set(l, WrapAngle(a[l]));
  return r;
}

/// z <- z + Ts z' when every component of the result is finite (§14 step 6, PX4 habit), for
/// scalar T: a batch commits lane by lane.
template <class T, class Z, class R>
inline void CommitIntegral(Z& integral, double control_period, const R& rate) {
  T next[kNumAxes];
  auto finite = math::IsFinite(next[0] = integral[0] + control_period * rate[0]);
  for (int i = 1; i < kNumAxes; ++i)
    finite = finite & math::IsFinite(next[i] = integral[i] + control_period * rate[i]);
  for (int i = 0; i < kNumAxes; ++i) integral[i] = math::Select(finite, next[i], T(integral[i]));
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

  /// The law's evaluation for scalar T (double here; a SIMD batch where samples fly in lanes,
  /// with their own differentiators and integral states, and this controller's constants).
  /// `m` has position, velocity, euler, euler_rates (indexable) and trig (EulerTrigT<T>); `out`
  /// has u, integral_rate and the telemetry fields of ControlOutput, all indexable. Pure but for
  /// the yaw-trigonometry cache; no allocation.
  template <ReachingLaw kLaw, class T, class M, class Z, class O>
  [[gnu::always_inline]] inline void EvaluateLawT(double t, const M& m, const ReferenceSample& ref,
                                                  const Z& integral, O& out,
                                                  const AngleDifferentiatorT<T>& roll_diff,
                                                  const AngleDifferentiatorT<T>& pitch_diff) const;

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
};

template <ReachingLaw kLaw, class T, class M, class Z, class O>
inline void CascadeController::EvaluateLawT(double t, const M& m, const ReferenceSample& ref,
                                            const Z& integral, O& out,
                                            const AngleDifferentiatorT<T>& roll_diff,
                                            const AngleDifferentiatorT<T>& pitch_diff) const {
  const ControllerConfig& c = config_;
  auto& tel = out.telemetry;
  for (int i = 0; i < kNumAxes; ++i) tel.integral[i] = integral[i];
  const bool literal_error = c.error_term == EquivalentErrorTerm::kPaperLiteral;
  const double terminal_ratio = c.TerminalRatio();

  // One channel of §6, with its telemetry.
  auto channel = [&](int i, const T& e, const T& edot, const T& feedforward) {
    T s;
    ReachingTermT<T> r;
    const T z = integral[i];
    const auto reach = [&](const T& si) { return ReachOfLaw<kLaw, T>(c, asosmc_[i], i, si, z); };
    T bracket;
    if constexpr (kLaw == ReachingLaw::kNtsmc)
      bracket = TerminalSlidingChannel(c.terminal_beta[i], terminal_ratio, e, edot, feedforward,
                                       reach, s, r);
    else
      bracket =
          SlidingChannel(c.surface_slope[i], literal_error, e, edot, feedforward, reach, s, r);
    tel.sliding[i] = s;
    tel.mu1[i] = r.mu1;
    tel.mu2[i] = r.mu2;
    out.integral_rate[i] = r.integral_rate;
    return bracket;
  };

  // 1-2. Position channels -> virtual inputs (§14 steps 1-2).
  const double mass = nominal_.mass;
  T uv[3];
  for (int i = 0; i < 3; ++i) {
    const T e = m.position[i] - ref.position[i];
    const T edot = m.velocity[i] - ref.velocity[i];
    const T ff = ref.acceleration[i] + k_.drag_per_mass[i] * m.velocity[i] +
                 (i == kZ ? nominal_.gravity : 0.0);
    uv[i] = mass * channel(i, e, edot, ff);
  }
  uv[2] = math::Max(uv[2], T(min_uz_));  // §4 guard: u_z > 0 before the arctangents
  for (int i = 0; i < 3; ++i) tel.virtual_inputs[i] = uv[i];

  // 3. Desired attitude (Eq. 4), theta_d first, and its derivatives.
  const double psi_d = ref.yaw;
  double cos_yaw_d, sin_yaw_d;
  yaw_trig_.Get(psi_d, cos_yaw_d, sin_yaw_d);
  T roll_d, pitch_d;
  DesiredTiltWithYawTrig(uv, cos_yaw_d, sin_yaw_d, roll_d, pitch_d);
  if (c.angle_limits == AngleLimitMode::kSaturate) {
    roll_d = math::Clamp(roll_d, -c.max_desired_tilt, c.max_desired_tilt);
    pitch_d = math::Clamp(pitch_d, -c.max_desired_tilt, c.max_desired_tilt);
  }
  tel.desired_euler[0] = roll_d;
  tel.desired_euler[1] = pitch_d;
  tel.desired_euler[2] = psi_d;
  tel.roll_derivative = roll_diff.Estimate(roll_d, t);
  tel.pitch_derivative = pitch_diff.Estimate(pitch_d, t);

  // 4. Thrust u1 = u_z / (c phi c theta) (§4, §13 item 14).
  T u1;
  if (c.thrust_angles == ThrustAngles::kNorm) {
    u1 = math::Sqrt(uv[0] * uv[0] + uv[1] * uv[1] + uv[2] * uv[2]);
  } else {
    T cc = c.thrust_angles == ThrustAngles::kDesired ? T(math::Cos(roll_d) * math::Cos(pitch_d))
                                                     : T(m.trig.cos_phi * m.trig.cos_theta);
    if (c.guards.enabled) cc = math::Max(cc, T(c.guards.min_tilt_cosine));
    u1 = uv[2] / cc;
  }

  // 5. Attitude channels -> u2, u3, u4 (§6 rows roll, pitch, yaw).
  const T p = m.euler_rates[0], q = m.euler_rates[1], r = m.euler_rates[2];
  const T u2 = k_.roll_scale *
               channel(kRoll, m.euler[0] - roll_d, p - tel.roll_derivative.first,
                       tel.roll_derivative.second - k_.roll_coupling * q * r + k_.roll_drag * p);
  const T u3 = k_.pitch_scale *
               channel(kPitch, m.euler[1] - pitch_d, q - tel.pitch_derivative.first,
                       tel.pitch_derivative.second - k_.pitch_coupling * p * r + k_.pitch_drag * q);
  const T u4 =
      k_.yaw_scale * channel(kYaw, WrapAngleOf(m.euler[2] - psi_d), r - ref.yaw_rate,
                             ref.yaw_acceleration - k_.yaw_coupling * p * q + k_.yaw_drag * r);
  out.u[0] = u1;
  out.u[1] = u2;
  out.u[2] = u3;
  out.u[3] = u4;
}

}  // namespace quadsmc
