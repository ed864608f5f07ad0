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

void CascadeController::Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref,
                                 const Vec6& integral, ControlOutput& out) const {
  switch (config_.law) {
    case ReachingLaw::kCsmc:
      return EvaluateLawT<ReachingLaw::kCsmc, double>(t, m, ref, integral, out, roll_diff_,
                                                      pitch_diff_);
    case ReachingLaw::kSosmc:
      return EvaluateLawT<ReachingLaw::kSosmc, double>(t, m, ref, integral, out, roll_diff_,
                                                       pitch_diff_);
    case ReachingLaw::kAsosmc:
      return EvaluateLawT<ReachingLaw::kAsosmc, double>(t, m, ref, integral, out, roll_diff_,
                                                        pitch_diff_);
    case ReachingLaw::kCsmcBoundaryLayer:
      return EvaluateLawT<ReachingLaw::kCsmcBoundaryLayer, double>(t, m, ref, integral, out,
                                                                   roll_diff_, pitch_diff_);
    case ReachingLaw::kNtsmc:
      return EvaluateLawT<ReachingLaw::kNtsmc, double>(t, m, ref, integral, out, roll_diff_,
                                                       pitch_diff_);
  }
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
  CommitIntegral<double>(integral_, control_period, out.integral_rate);
}

}  // namespace quadsmc
