// The sensor model against its definition (docs/realism.md): per-channel Gaussian noise of the
// configured std, a gyro bias whose variance grows as walk^2 n Ts, an exact delay, and the truth
// untouched when nothing is configured.
#include "quadsmc/sensors/sensor_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {
namespace {

VehicleMeasurement Truth() {
  return VehicleMeasurement::Of(Vec3(1.0, -2.0, 3.0), Vec3(0.5, 0.25, -0.125), Vec3(0.1, -0.2, 0.3),
                                Vec3(-0.01, 0.02, 0.03));
}

/// Truth() with position x = j: sample j is recognisable after a delay.
VehicleMeasurement Ramp(int j) {
  VehicleMeasurement m = Truth();
  m.position[0] = j;
  return m;
}

/// The 12 channels of a measurement: position, velocity, Euler angles, Euler rates.
std::array<double, 12> Channels(const VehicleMeasurement& m) {
  std::array<double, 12> c{};
  for (int i = 0; i < 3; ++i) {
    c[i] = m.position[i];
    c[3 + i] = m.velocity[i];
    c[6 + i] = m.euler[i];
    c[9 + i] = m.euler_rates[i];
  }
  return c;
}

bool BitEqual(const VehicleMeasurement& a, const VehicleMeasurement& b) {
  const auto ca = Channels(a), cb = Channels(b);
  const std::array<double, 6> ta = {a.trig.sin_phi,   a.trig.cos_phi, a.trig.sin_theta,
                                    a.trig.cos_theta, a.trig.sin_psi, a.trig.cos_psi};
  const std::array<double, 6> tb = {b.trig.sin_phi,   b.trig.cos_phi, b.trig.sin_theta,
                                    b.trig.cos_theta, b.trig.sin_psi, b.trig.cos_psi};
  return std::memcmp(ca.data(), cb.data(), sizeof ca) == 0 &&
         std::memcmp(ta.data(), tb.data(), sizeof ta) == 0;
}

// n = 1e5 independent samples: a sample std's relative std is 1/sqrt(2 n) = 0.22 %, so 2 % is
// far outside chance; the sample mean's std is sd / sqrt(n), bounded at five of them.
TEST(SensorModel, NoiseHasTheConfiguredStdPerChannel) {
  SensorConfig c;
  c.position_noise = 0.1;
  c.velocity_noise = 0.2;
  c.attitude_noise = 0.01;
  c.rate_noise = 0.05;
  c.seed = 3;
  SensorModel sensors(c, 0.005);
  const std::array<double, 4> sd = {c.position_noise, c.velocity_noise, c.attitude_noise,
                                    c.rate_noise};
  const VehicleMeasurement truth = Truth();
  const auto t = Channels(truth);
  const int n = 100'000;
  std::array<double, 12> sum{}, sum2{};
  double cross = 0.0;  // position x against position y: independent channels
  for (int j = 0; j < n; ++j) {
    const VehicleMeasurement m = sensors.Sense(truth);
    const auto e = Channels(m);
    for (int i = 0; i < 12; ++i) {
      sum[i] += e[i] - t[i];
      sum2[i] += (e[i] - t[i]) * (e[i] - t[i]);
    }
    cross += (e[0] - t[0]) * (e[1] - t[1]);
    if (j < 100) {
      const EulerTrig trig = EulerTrigOf(m.euler[0], m.euler[1], m.euler[2]);
      ASSERT_EQ(m.trig.sin_psi, trig.sin_psi);
      ASSERT_EQ(m.trig.cos_phi, trig.cos_phi);
      ASSERT_EQ(m.trig.sin_theta, trig.sin_theta);
    }
  }
  for (int i = 0; i < 12; ++i) {
    const double s = sd[i / 3];
    EXPECT_NEAR(sum[i] / n, 0.0, 5.0 * s / std::sqrt(n)) << "channel " << i;
    const double ratio = std::sqrt(sum2[i] / n) / s;
    EXPECT_NEAR(ratio, 1.0, 0.02) << "channel " << i;
    RecordProperty("std_ratio_channel" + std::to_string(i), std::to_string(ratio));
  }
  EXPECT_NEAR(cross / n / (sd[0] * sd[0]), 0.0, 5.0 / std::sqrt(n));
}

// With no rate noise the measured rate minus the truth is the bias: 0 at sample 0, then
// increments of std walk sqrt(Ts). Across 4000 seeds the variance at sample n = 50 is
// walk^2 n Ts = 1e-4 * 50 * 0.004 = 2e-5 (rad/s)^2, estimated to sqrt(2 / 4000) = 2.2 %.
TEST(SensorModel, GyroBiasIsARandomWalk) {
  SensorConfig c;
  c.gyro_bias_walk = 0.01;
  const double ts = 0.004;
  const int n = 50, seeds = 4000;
  const VehicleMeasurement truth = Truth();
  double sum2 = 0.0, increments2 = 0.0;
  int increments = 0;
  for (int s = 0; s < seeds; ++s) {
    c.seed = 100 + static_cast<std::uint64_t>(s);
    SensorModel sensors(c, ts);
    double previous = 0.0;
    for (int j = 0; j <= n; ++j) {
      const VehicleMeasurement m = sensors.Sense(truth);
      if (j == 0) {
        ASSERT_TRUE(BitEqual(m, truth));  // the bias starts at 0
        ASSERT_EQ(m.position, truth.position);
      }
      const double bias = m.euler_rates[1] - truth.euler_rates[1];
      if (j > 0) {
        increments2 += (bias - previous) * (bias - previous);
        ++increments;
      }
      previous = bias;
      if (j == n) sum2 += bias * bias;
    }
  }
  const double expected = c.gyro_bias_walk * c.gyro_bias_walk * n * ts;
  EXPECT_NEAR(sum2 / seeds / expected, 1.0, 0.1);
  // 2e5 increments: their variance walk^2 Ts to 0.3 %.
  EXPECT_NEAR(increments2 / increments / (c.gyro_bias_walk * c.gyro_bias_walk * ts), 1.0, 0.02);
  RecordProperty("bias_variance_ratio", std::to_string(sum2 / seeds / expected));
}

TEST(SensorModel, DelayIsExactlyDelaySamples) {
  SensorConfig c;
  c.delay = 3;
  SensorModel delayed(c, 0.01);
  for (int j = 0; j < 20; ++j) {
    const VehicleMeasurement m = delayed.Sense(Ramp(j));
    EXPECT_EQ(m.position[0], std::max(j - 3, 0)) << "sample " << j;
  }
  // With noise: the delayed stream is the undelayed one shifted by `delay` samples, bit for bit.
  c.position_noise = 0.1;
  c.attitude_noise = 0.01;
  c.gyro_bias_walk = 0.02;
  SensorConfig now = c;
  now.delay = 0;
  SensorModel a(c, 0.01), b(now, 0.01);
  std::vector<VehicleMeasurement> undelayed;
  for (int j = 0; j < 50; ++j) {
    undelayed.push_back(b.Sense(Ramp(j)));
    ASSERT_TRUE(BitEqual(a.Sense(Ramp(j)), undelayed[static_cast<std::size_t>(std::max(j - 3, 0))]))
        << "sample " << j;
  }
}

TEST(SensorModel, DisabledIsTheTruthBitForBit) {
  SensorConfig c;
  EXPECT_FALSE(c.enabled());
  SensorModel sensors(c, 0.01);
  EXPECT_FALSE(sensors.enabled());
  VehicleMeasurement truth = Truth();
  truth.position[1] = -0.0;
  truth.euler_rates[2] = -0.0;
  for (int j = 0; j < 5; ++j) EXPECT_TRUE(BitEqual(sensors.Sense(truth), truth));
  for (auto set :
       {+[](SensorConfig& s) { s.position_noise = 1e-3; },
        +[](SensorConfig& s) { s.velocity_noise = 1e-3; },
        +[](SensorConfig& s) { s.attitude_noise = 1e-3; },
        +[](SensorConfig& s) { s.rate_noise = 1e-3; },
        +[](SensorConfig& s) { s.gyro_bias_walk = 1e-3; }, +[](SensorConfig& s) { s.delay = 1; }}) {
    SensorConfig e;
    set(e);
    EXPECT_TRUE(e.enabled());
  }
  // A noise-free channel stays the truth bit for bit when another channel is noisy.
  c.velocity_noise = 0.1;
  SensorModel noisy(c, 0.01);
  const VehicleMeasurement m = noisy.Sense(truth);
  EXPECT_TRUE(std::signbit(m.position[1]));
  EXPECT_TRUE(std::signbit(m.euler_rates[2]));
  EXPECT_NE(m.velocity, truth.velocity);
}

TEST(SensorModel, YawStaysWhereTheTruthKeepsIt) {
  SensorConfig c;
  c.attitude_noise = 0.1;
  SensorModel sensors(c, 0.01);
  VehicleMeasurement truth = Truth();
  truth.euler[2] = kPi - 1e-3;
  bool crossed = false;
  for (int j = 0; j < 1000; ++j) {
    const double yaw = sensors.Sense(truth).euler[2];
    ASSERT_GE(yaw, -kPi);
    ASSERT_LT(yaw, kPi);
    crossed = crossed || yaw < 0;
  }
  EXPECT_TRUE(crossed);  // the noise carried yaw past pi and it was wrapped back
  // A plant that lets yaw run past pi keeps a continuous measured yaw.
  truth.euler[2] = 4.0;
  for (int j = 0; j < 1000; ++j) ASSERT_NEAR(sensors.Sense(truth).euler[2], 4.0, 1.0);
}

TEST(SensorModel, ReproducibleAndResettable) {
  SensorConfig c;
  c.position_noise = 0.1;
  c.rate_noise = 0.01;
  c.gyro_bias_walk = 0.01;
  c.delay = 2;
  SensorModel a(c, 0.01), b(c, 0.01);
  std::vector<VehicleMeasurement> first;
  for (int j = 0; j < 200; ++j) {
    first.push_back(a.Sense(Ramp(j)));
    ASSERT_TRUE(BitEqual(first.back(), b.Sense(Ramp(j))));
  }
  a.Reset();
  for (int j = 0; j < 200; ++j) {
    ASSERT_TRUE(BitEqual(first[static_cast<std::size_t>(j)], a.Sense(Ramp(j))));
  }
  c.seed = 2;
  SensorModel d(c, 0.01);
  int same = 0;
  for (int j = 0; j < 200; ++j) {
    same += d.Sense(Ramp(j)).position == first[static_cast<std::size_t>(j)].position;
  }
  EXPECT_EQ(same, 0);
}

void ExpectRejected(const SensorConfig& c, const std::string& field) {
  try {
    c.Validate();
    ADD_FAILURE() << "expected ValidationError naming " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(SensorConfig, ValidateNamesTheField) {
  EXPECT_NO_THROW(SensorConfig{}.Validate());
  // Each noise field: negative, infinite or NaN is rejected under its own name.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (double bad : {-1e-3, kInf, std::numeric_limits<double>::quiet_NaN()}) {
    for (auto [field, member] : {std::pair{"position_noise", &SensorConfig::position_noise},
                                 std::pair{"velocity_noise", &SensorConfig::velocity_noise},
                                 std::pair{"attitude_noise", &SensorConfig::attitude_noise},
                                 std::pair{"rate_noise", &SensorConfig::rate_noise},
                                 std::pair{"gyro_bias_walk", &SensorConfig::gyro_bias_walk}}) {
      SensorConfig c;
      c.*member = bad;
      ExpectRejected(c, std::string("sensors.") + field);
    }
  }
  SensorConfig c;
  c.delay = -1;
  ExpectRejected(c, "sensors.delay");
  c.delay = kMaxSensorDelay + 1;
  ExpectRejected(c, "sensors.delay");
  try {
    c.Validate("scenario.sensors");
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "scenario.sensors.delay");
    EXPECT_EQ(e.value(), "1001");
  }
  c.delay = kMaxSensorDelay;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_THROW(SensorModel(SensorConfig{}, 0.0), ValidationError);
  EXPECT_THROW(SensorModel(SensorConfig{}, std::numeric_limits<double>::quiet_NaN()),
               ValidationError);
}

}  // namespace
}  // namespace quadsmc
