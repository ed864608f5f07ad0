// Sensor noise, gyro bias walk and delay (docs/realism.md).
#include "quadsmc/sensors/sensor_model.hpp"

#include <cmath>
#include <iterator>
#include <string>

#include "quadsmc/common/random.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/desired_attitude.hpp"

namespace quadsmc {
namespace {

// One stream per channel, named so that adding a channel never moves another's draws.
constexpr const char* kChannelNames[] = {
    "sensors.position.x", "sensors.position.y", "sensors.position.z", "sensors.velocity.x",
    "sensors.velocity.y", "sensors.velocity.z", "sensors.euler.roll", "sensors.euler.pitch",
    "sensors.euler.yaw",  "sensors.rate.roll",  "sensors.rate.pitch", "sensors.rate.yaw",
    "sensors.bias.roll",  "sensors.bias.pitch", "sensors.bias.yaw"};

}  // namespace

bool SensorConfig::enabled() const {
  return position_noise > 0 || velocity_noise > 0 || attitude_noise > 0 || rate_noise > 0 ||
         gyro_bias_walk > 0 || delay > 0;
}

void SensorConfig::Validate(std::string_view prefix) const {
  const std::string p = std::string(prefix) + ".";
  RequireNonNegative(p + "position_noise", position_noise);
  RequireNonNegative(p + "velocity_noise", velocity_noise);
  RequireNonNegative(p + "attitude_noise", attitude_noise);
  RequireNonNegative(p + "rate_noise", rate_noise);
  RequireNonNegative(p + "gyro_bias_walk", gyro_bias_walk);
  if (delay < 0 || delay > kMaxSensorDelay)
    throw ValidationError(p + "delay", std::to_string(delay),
                          "an integer in [0, " + std::to_string(kMaxSensorDelay) + "]");
}

SensorModel::SensorModel(const SensorConfig& config, double control_period) : config_(config) {
  config_.Validate();
  RequirePositive("control_period", control_period);
  enabled_ = config_.enabled();
  bias_step_ = config_.gyro_bias_walk * std::sqrt(control_period);
  static_assert(std::size(kChannelNames) == kChannels);
  for (int c = 0; c < kChannels; ++c) streams_[c] = StreamOfName(kChannelNames[c]);
  ring_.resize(static_cast<std::size_t>(config_.delay) + 1);
}

void SensorModel::Reset() {
  bias_ = Vec3::Zero();
  j_ = 0;
}

VehicleMeasurement SensorModel::Noisy(const VehicleMeasurement& truth, std::uint64_t j) {
  VehicleMeasurement m = truth;
  // A zero-noise channel is left alone (adding 0 eta would turn -0 into +0).
  auto add = [&](Vec3& v, int first, double sd) {
    if (!(sd > 0)) return;
    for (int i = 0; i < 3; ++i)
      v[i] += sd * NormalFromCounter(config_.seed, streams_[first + i], j);
  };
  add(m.position, 0, config_.position_noise);
  add(m.velocity, 3, config_.velocity_noise);
  if (config_.attitude_noise > 0) {
    const bool wrapped = truth.euler[2] >= -kPi && truth.euler[2] < kPi;
    add(m.euler, 6, config_.attitude_noise);
    // A plant that keeps yaw in [-pi, pi) sees it there; one that lets yaw run keeps its
    // continuity.
    if (wrapped) m.euler[2] = WrapAngle(m.euler[2]);
    m.trig = EulerTrigOf(m.euler[0], m.euler[1], m.euler[2]);
  }
  add(m.euler_rates, 9, config_.rate_noise);
  // The bias at sample j has j increments (0 at the first sample): variance walk^2 j Ts.
  if (bias_step_ > 0 && j > 0) {
    for (int i = 0; i < 3; ++i)
      bias_[i] += bias_step_ * NormalFromCounter(config_.seed, streams_[kNoiseChannels + i], j);
    m.euler_rates += bias_;
  }
  return m;
}

VehicleMeasurement SensorModel::Sense(const VehicleMeasurement& truth) {
  if (!enabled_) return truth;
  const std::uint64_t j = j_++;
  if (config_.delay == 0) return Noisy(truth, j);
  const std::uint64_t slots = ring_.size();
  ring_[j % slots] = Noisy(truth, j);
  const std::uint64_t delay = static_cast<std::uint64_t>(config_.delay);
  return ring_[j < delay ? 0 : (j - delay) % slots];
}

}  // namespace quadsmc
