#include "quadsmc/control/cascade_controller.hpp"

#include <algorithm>
#include <cmath>

#include "quadsmc/control/desired_attitude.hpp"
#include "quadsmc/control/reaching_laws.hpp"

namespace quadsmc {

namespace {

ModelOptions WithYawInput(double yaw_input_coefficient) {
  ModelOptions o;
  o.yaw_input_coefficient = yaw_input_coefficient;
  return o;
}

}  // namespace

CascadeController::CascadeController(const ControllerConfig& config,
                                     const VehicleParameters& nominal, double yaw_input_coefficient)
    : config_(config),
      nominal_(nominal),
      // docs/model.md §6: the equivalent control inverts the nominal model; its yaw-drag form
      // is the controller's own option (it must match the plant's, §13 item 4).
      k_(EulerRateCoefficientsOf(nominal, WithYawInput(yaw_input_coefficient), config.yaw_drag)),
      roll_diff_(config.desired_derivative, config.filter_natural_frequency),
      pitch_diff_(config.desired_derivative, config.filter_natural_frequency) {
  for (int i = 0; i < kNumAxes; ++i)
    asosmc_[i] = {config.alpha[i], config.beta[i],  config.gamma[i], config.epsilon[i],
                  config.mu1_form, config.mu2_form, config.mu_shape};
  min_uz_ = config.guards.enabled
                ? config.guards.min_vertical_thrust_ratio * nominal.mass * nominal.gravity
                : 0.0;
  Reset();
}

void CascadeController::Reset() {
  integral_.setZero();  // §11: integral states start at 0
  roll_diff_.Reset();
  pitch_diff_.Reset();
}

namespace {

/// The reaching term of channel i for the law chosen at compile time (§7).
template <ReachingLaw kLaw>
inline ReachingTerm Reach(const ControllerConfig& c, const AsosmcChannel& a, int i, double s,
                          double z) {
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

}  // namespace

void CascadeController::Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                                 const Vec6& integral, ControlOutput& out) const {
  switch (config_.law) {
    case ReachingLaw::kCsmc:
      return EvaluateLaw<ReachingLaw::kCsmc>(t, m, ref, integral, out);
    case ReachingLaw::kSosmc:
      return EvaluateLaw<ReachingLaw::kSosmc>(t, m, ref, integral, out);
    case ReachingLaw::kAsosmc:
      return EvaluateLaw<ReachingLaw::kAsosmc>(t, m, ref, integral, out);
    case ReachingLaw::kCsmcBoundaryLayer:
      return EvaluateLaw<ReachingLaw::kCsmcBoundaryLayer>(t, m, ref, integral, out);
    case ReachingLaw::kNtsmc:
      return EvaluateLaw<ReachingLaw::kNtsmc>(t, m, ref, integral, out);
  }
}

template <ReachingLaw kLaw>
void CascadeController::EvaluateLaw(double t, const VehicleMeasurement& m,
                                    const ReferenceSample& ref, const Vec6& integral,
                                    ControlOutput& out) const {
  const ControllerConfig& c = config_;
  ControllerTelemetry& tel = out.telemetry;
  tel.integral = integral;
  const bool literal_error = c.error_term == EquivalentErrorTerm::kPaperLiteral;
  const double terminal_ratio = c.TerminalRatio();

  // One channel of §6, with its telemetry.
  auto channel = [&](int i, double e, double edot, double feedforward) {
    double s;
    ReachingTerm r;
    const auto reach = [&](double si) { return Reach<kLaw>(c, asosmc_[i], i, si, integral[i]); };
    double bracket;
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
  Vec3 uv;
  for (int i = 0; i < 3; ++i) {
    const double e = m.position[i] - ref.position[i];
    const double edot = m.velocity[i] - ref.velocity[i];
    const double ff = ref.acceleration[i] + k_.drag_per_mass[i] * m.velocity[i] +
                      (i == kZ ? nominal_.gravity : 0.0);
    uv[i] = mass * channel(i, e, edot, ff);
  }
  uv[2] = math::Max(uv[2], min_uz_);  // §4 guard: u_z > 0 before the arctangents
  tel.virtual_inputs = uv;

  // 3. Desired attitude (Eq. 4), theta_d first, and its derivatives.
  const double psi_d = ref.yaw;
  double cos_yaw_d, sin_yaw_d;
  yaw_trig_.Get(psi_d, cos_yaw_d, sin_yaw_d);
  double roll_d, pitch_d;
  DesiredTiltWithYawTrig(uv, cos_yaw_d, sin_yaw_d, roll_d, pitch_d);
  if (c.angle_limits == AngleLimitMode::kSaturate) {
    roll_d = math::Clamp(roll_d, -c.max_desired_tilt, c.max_desired_tilt);
    pitch_d = math::Clamp(pitch_d, -c.max_desired_tilt, c.max_desired_tilt);
  }
  tel.desired_euler = Vec3(roll_d, pitch_d, psi_d);
  tel.roll_derivative = roll_diff_.Estimate(roll_d, t);
  tel.pitch_derivative = pitch_diff_.Estimate(pitch_d, t);

  // 4. Thrust u1 = u_z / (c phi c theta) (§4, §13 item 14).
  double u1;
  if (c.thrust_angles == ThrustAngles::kNorm) {
    u1 = uv.norm();
  } else {
    double cc = c.thrust_angles == ThrustAngles::kDesired ? math::Cos(roll_d) * math::Cos(pitch_d)
                                                          : m.trig.cos_phi * m.trig.cos_theta;
    if (c.guards.enabled) cc = math::Max(cc, c.guards.min_tilt_cosine);
    u1 = uv[2] / cc;
  }

  // 5. Attitude channels -> u2, u3, u4 (§6 rows roll, pitch, yaw).
  const double p = m.euler_rates[0], q = m.euler_rates[1], r = m.euler_rates[2];
  const double u2 =
      k_.roll_scale *
      channel(kRoll, m.euler[0] - roll_d, p - tel.roll_derivative.first,
              tel.roll_derivative.second - k_.roll_coupling * q * r + k_.roll_drag * p);
  const double u3 =
      k_.pitch_scale *
      channel(kPitch, m.euler[1] - pitch_d, q - tel.pitch_derivative.first,
              tel.pitch_derivative.second - k_.pitch_coupling * p * r + k_.pitch_drag * q);
  const double u4 =
      k_.yaw_scale * channel(kYaw, WrapAngle(m.euler[2] - psi_d), r - ref.yaw_rate,
                             ref.yaw_acceleration - k_.yaw_coupling * p * q + k_.yaw_drag * r);
  out.u = Vec4(u1, u2, u3, u4);
}

void CascadeController::CommitMajorStep(double t, const ControlOutput& out) {
  roll_diff_.Commit(out.telemetry.desired_euler[0], t, out.telemetry.roll_derivative);
  pitch_diff_.Commit(out.telemetry.desired_euler[1], t, out.telemetry.pitch_derivative);
}

void CascadeController::SampledStep(double t, double control_period, const VehicleMeasurement& m,
                                    const ReferenceSample& ref, ControlOutput& out) {
  Evaluate(t, m, ref, integral_, out);
  CommitMajorStep(t, out);
  // §14 step 6: forward Euler after use; committed only when finite (PX4 habit).
  const Vec6 next = integral_ + control_period * out.integral_rate;
  if (next.allFinite()) integral_ = next;
}

}  // namespace quadsmc
