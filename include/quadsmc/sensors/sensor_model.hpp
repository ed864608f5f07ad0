#pragma once
/// @file What the controller's sensors report: the truth plus Gaussian noise, a gyro bias that
/// walks, and a delay of whole control periods (docs/realism.md).

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"

namespace quadsmc {

/// The largest SensorConfig::delay [control periods].
inline constexpr int kMaxSensorDelay = 1000;

struct SensorConfig {
  double position_noise = 0.0;  ///< std dev [m] of additive Gaussian noise per axis
  double velocity_noise = 0.0;  ///< [m/s] per axis
  /// [rad] on each Euler angle; a yaw the truth has in [-pi, pi) is wrapped back into it.
  double attitude_noise = 0.0;
  /// [rad/s] on each measured Euler-angle rate (near hover these equal the body rates a gyro
  /// measures, so the noise and bias stand for the gyro's).
  double rate_noise = 0.0;
  /// [rad/s/sqrt(s)]: the rate bias is a random walk starting at 0,
  /// bias += gyro_bias_walk sqrt(Ts) eta at each control sample after the first.
  double gyro_bias_walk = 0.0;
  /// Whole control periods between the truth and what the controller sees, in
  /// [0, kMaxSensorDelay].
  int delay = 0;
  std::uint64_t seed = 1;

  /// Any noise, walk or delay.
  bool enabled() const;
  /// Throws ValidationError naming "<prefix>.<field>", the value and the allowed range.
  void Validate(std::string_view prefix = "sensors") const;
};

/// The sensors of one flight. Every draw is a pure function of (seed, channel, sample index), so
/// the j-th measurement is the same in every run on every platform. The delay ring is allocated
/// by the constructor; Sense() allocates nothing.
class SensorModel {
 public:
  /// control_period Ts [s]: finite and > 0. Throws ValidationError for an invalid config or
  /// period.
  SensorModel(const SensorConfig& config, double control_period);

  /// Back to the first sample: the same draws again, the bias at 0, the delay ring empty.
  void Reset();
  /// What the controller sees at its j-th sample (j-th call since construction or Reset) given
  /// the truth then: truth + noise (+ rate bias), delayed by `delay` samples (before `delay`
  /// samples exist, the first sample's measurement is repeated), its trig consistent with its
  /// Euler angles. With a disabled config the truth is returned bit for bit.
  VehicleMeasurement Sense(const VehicleMeasurement& truth);
  bool enabled() const { return enabled_; }

 private:
  /// Channels: position x y z, velocity x y z, Euler angles, Euler rates, then the bias walk's
  /// three increments.
  static constexpr int kNoiseChannels = 12;
  static constexpr int kChannels = kNoiseChannels + 3;

  VehicleMeasurement Noisy(const VehicleMeasurement& truth, std::uint64_t j);

  SensorConfig config_;
  bool enabled_ = false;
  double bias_step_ = 0.0;  ///< gyro_bias_walk sqrt(Ts)
  std::array<std::uint64_t, kChannels> streams_{};
  Vec3 bias_ = Vec3::Zero();
  std::uint64_t j_ = 0;                   ///< the next sample's index
  std::vector<VehicleMeasurement> ring_;  ///< delay + 1 slots; sample j in slot j % (delay + 1)
};

}  // namespace quadsmc
