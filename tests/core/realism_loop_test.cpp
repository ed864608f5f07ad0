// The realism effects in the closed loop (docs/realism.md), each against a reference that does
// not come from the code under test: the open-loop hover and climb against Newton's law, the
// rotor saturation fraction against limits chosen around the hover speed sqrt(m g / (4 b)), the
// wind against the closed-form solution of v' = -(r_1 / m)(v - W), the sensor delay against the
// true columns of the same log, the noise against its configured std, and the rigid body
// against the paper's model on a gentle flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc {
namespace {

constexpr const char* kEulerRate = "euler-rate";
constexpr const char* kRigidBody = "rigid-body";

/// Hover at (0, 0, 1) m, started there at rest, without disturbance, for `duration` seconds.
SimulationConfig Hover(const char* plant, double duration) {
  SimulationConfig cfg;
  cfg.plant_model = plant;
  cfg.reference = HoverReference{};
  cfg.disturbance = {};
  cfg.initial.position = Vec3(0, 0, 1);
  cfg.duration = duration;
  return cfg;
}

OpenLoopConfig OpenLoop(double thrust_to_weight) {
  OpenLoopConfig c;
  c.thrust_to_weight = thrust_to_weight;
  return c;
}

RunResult Fly(const SimulationConfig& cfg, const AnyControllerConfig& c) {
  RunResult r = Simulate(cfg, c);
  EXPECT_TRUE(r.completed()) << r.Describe();
  return r;
}

/// max over the log of |position - start|.
double WorstDrift(const RunResult& r, const Vec3& start) {
  double worst = 0.0;
  for (const LogRow& row : r.log)
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(row.position[i] - start[i]));
  return worst;
}

/// The hover speed of each rotor of the paper's "+" mixer: 4 b w^2 = m g.
double HoverSpeed(const VehicleParameters& p) {
  return std::sqrt(p.mass * p.gravity / (4.0 * p.thrust_coefficient));
}

/// One column of every logged row, by name.
std::vector<double> Column(const RunResult& r, const std::string& name) {
  const int j = r.layout->IndexOf(name);
  EXPECT_GE(j, 0) << name;
  std::vector<double> flat(static_cast<std::size_t>(r.layout->size())), out;
  for (const LogRow& row : r.log) {
    r.layout->Flatten(row, flat.data());
    out.push_back(j >= 0 ? flat[static_cast<std::size_t>(j)] : 0.0);
  }
  return out;
}

bool SameLogs(const RunResult& a, const RunResult& b) {
  return a.log.size() == b.log.size() &&
         std::memcmp(a.log.data(), b.log.data(), a.log.size() * sizeof(LogRow)) == 0;
}

const WindowMetrics& Whole(const RunResult& r) {
  for (const WindowMetrics& w : r.metrics.windows)
    if (w.window.name == "whole") return w;
  ADD_FAILURE() << "no window \"whole\"";
  return r.metrics.windows.front();
}

// --- 1. Open-loop hover and climb -----------------------------------------------------------

TEST(RealismLoop, OpenLoopHoverOnTheRigidBodyStaysPut) {
  // Ideal rotors pass u1 = m g through unchanged (RigidBodyModel::Input): the only residue is
  // the rounding of (m g) (1 / m) - g, an acceleration of ~1e-15 m/s^2, which the drag bounds
  // at a speed of ~1e-14 m/s: 1e-12 m over 10 s is far above it and far below any real drift.
  const RunResult r = Fly(Hover(kRigidBody, 10.0), OpenLoop(1.0));
  EXPECT_LT(WorstDrift(r, Vec3(0, 0, 1)), 1e-12);

  // First-order rotors start at their hover speeds sqrt(M^-1 u) and are commanded the same, so
  // they never move. The four squares are equal, so the torque rows of M w^2 (differences of
  // squares) are exactly zero and no tilt can build up; the thrust row sums four squares that
  // round-trip sqrt to within an ulp: the same ~1e-15 m/s^2 residue as above, the same bound.
  SimulationConfig cfg = Hover(kRigidBody, 10.0);
  cfg.rotors.dynamics = RotorDynamics::kFirstOrder;
  const RunResult lag = Fly(cfg, OpenLoop(1.0));
  EXPECT_LT(WorstDrift(lag, Vec3(0, 0, 1)), 1e-12);
  for (const LogRow& row : lag.log)
    for (int i = 0; i < 4; ++i)
      ASSERT_NEAR(row.rotor_speeds[i], HoverSpeed(cfg.plant), 1e-12 * HoverSpeed(cfg.plant));
}

TEST(RealismLoop, OpenLoopClimbFollowsNewtonWithoutDrag) {
  // u1 = 1.1 m g with no drag: z'' = 0.1 g exactly, z(t) = z0 + 0.05 g t^2. Every Runge-Kutta
  // method of order >= 2 integrates a constant acceleration exactly, so only rounding
  // remains (~1e-16 of z per step, 2000 steps).
  for (const char* plant : {kEulerRate, kRigidBody}) {
    SimulationConfig cfg = Hover(plant, 10.0);
    cfg.plant.drag = {0, 0, 0, 0, 0, 0};
    const RunResult r = Fly(cfg, OpenLoop(1.1));
    double worst = 0.0;
    for (const LogRow& row : r.log) {
      const double z = 1.0 + 0.05 * cfg.plant.gravity * row.t * row.t;
      worst = std::max(worst, std::abs(row.position[2] - z) / z);
      ASSERT_EQ(row.position[0], 0.0) << plant;
      ASSERT_EQ(row.position[1], 0.0) << plant;
    }
    std::printf("  %s: climb, worst relative error of z = %.3g\n", plant, worst);
    EXPECT_LT(worst, 1e-12) << plant;
  }
}

// --- 2. Rotor saturation and the optional log columns ---------------------------------------

TEST(RealismLoop, RotorSaturationFractionCountsClippedSteps) {
  SimulationConfig cfg = Hover(kRigidBody, 1.0);
  const double w_hover = HoverSpeed(cfg.plant);
  // Twice the weight asks sqrt(2) w_hover of every rotor, above a limit of 1.2 w_hover: every
  // recorded step (t = 0 included) is clipped.
  cfg.rotors.speed_max = 1.2 * w_hover;
  const RunResult high = Fly(cfg, OpenLoop(2.0));
  ASSERT_EQ(high.metrics.rotor_saturation.size(), 4u);
  for (double f : high.metrics.rotor_saturation) EXPECT_EQ(f, 1.0);

  // The hover speed inside [0.8, 1.2] w_hover: never clipped.
  cfg.rotors.speed_min = 0.8 * w_hover;
  const RunResult hover = Fly(cfg, OpenLoop(1.0));
  ASSERT_EQ(hover.metrics.rotor_saturation.size(), 4u);
  for (double f : hover.metrics.rotor_saturation) EXPECT_EQ(f, 0.0);

  // The paper's model has no rotor limits: no saturation metrics at all.
  const RunResult paper = Fly(Hover(kEulerRate, 1.0), OpenLoop(1.0));
  EXPECT_TRUE(paper.metrics.rotor_saturation.empty());
}

TEST(RealismLoop, WindAndSensedColumnsOnlyWhenOn) {
  auto has = [](const RunResult& r, const char* name) {
    const auto& n = r.layout->names();
    return std::find(n.begin(), n.end(), name) != n.end();
  };
  for (const char* plant : {kEulerRate, kRigidBody}) {
    SimulationConfig cfg = Hover(plant, 0.1);
    const RunResult off = Fly(cfg, OpenLoop(1.0));
    EXPECT_FALSE(has(off, "wind_x")) << plant;
    EXPECT_FALSE(has(off, "x_meas")) << plant;

    cfg.wind.model = WindModel::kConstant;
    cfg.wind.mean = Vec3(1, 0, 0);
    const RunResult wind = Fly(cfg, OpenLoop(1.0));
    for (const char* c : {"wind_x", "wind_y", "wind_z"}) EXPECT_TRUE(has(wind, c)) << plant;
    EXPECT_FALSE(has(wind, "x_meas")) << plant;

    cfg.sensors.delay = 1;
    const RunResult both = Fly(cfg, OpenLoop(1.0));
    EXPECT_TRUE(has(both, "wind_x")) << plant;
    for (const char* c : {"x_meas", "y_meas", "z_meas", "phi_meas", "theta_meas", "psi_meas",
                          "vx_meas", "vy_meas", "vz_meas", "p_meas", "q_meas", "r_meas"})
      EXPECT_TRUE(has(both, c)) << plant << " " << c;
  }
}

// --- 3. Wind through the drag ---------------------------------------------------------------

TEST(RealismLoop, ConstantWindDragsTheVehicleToTheWindSpeed) {
  // Level, thrust = weight, drag r_1 on v - W: v_x' = -(r_1 / m)(v_x - W) from rest, so
  // v_x(t) = W (1 - exp(-k t)) and x(t) = W (t - (1 - exp(-k t)) / k), k = r_1 / m. The wind
  // is constant, so only ode3's error remains: ~(k h)^3 W ~ 1e-9 W over the flight at most.
  const double w = 2.0;
  for (const char* plant : {kEulerRate, kRigidBody}) {
    SimulationConfig cfg = Hover(plant, 10.0);
    cfg.wind.model = WindModel::kConstant;
    cfg.wind.mean = Vec3(w, 0, 0);
    const RunResult r = Fly(cfg, OpenLoop(1.0));
    const double k = cfg.plant.drag[0] / cfg.plant.mass;
    double worst_v = 0.0, worst_x = 0.0;
    for (const LogRow& row : r.log) {
      const double e = std::exp(-k * row.t);
      worst_v = std::max(worst_v, std::abs(row.velocity[0] - w * (1.0 - e)));
      worst_x = std::max(worst_x, std::abs(row.position[0] - w * (row.t - (1.0 - e) / k)));
      ASSERT_NEAR(row.velocity[1], 0.0, 1e-15) << plant;
      ASSERT_NEAR(row.position[2], 1.0, 1e-12) << plant;
    }
    std::printf("  %s: worst |v_x - W (1 - e^-kt)| = %.3g m/s, |x - x(t)| = %.3g m\n", plant,
                worst_v, worst_x);
    EXPECT_LT(worst_v, 1e-9 * w) << plant;
    EXPECT_LT(worst_x, 1e-8 * w) << plant;
    // By t = 10 s the vehicle has picked up 1 - exp(-1.69) = 82 % of the wind speed: the
    // comparison above is not of two near-zero numbers.
    EXPECT_GT(r.log.back().velocity[0], 0.8 * w) << plant;
    for (double v : Column(r, "wind_x")) ASSERT_EQ(v, w) << plant;
    for (double v : Column(r, "wind_y")) ASSERT_EQ(v, 0.0) << plant;
  }
}

// --- 4. Sensors in the loop -----------------------------------------------------------------

/// The paper's trajectory and disturbance-free flight of ASOSMC for `duration` seconds on the
/// paper's model, controller at every step (Ts = h).
SimulationConfig PaperFlight(double duration) {
  SimulationConfig cfg;
  cfg.plant_model = kEulerRate;
  cfg.disturbance = {};
  cfg.duration = duration;
  cfg.control_period = cfg.step;
  return cfg;
}

TEST(RealismLoop, SensorDelayShowsTheTruthOfDSamplesBefore) {
  // The Euler-rate plant: its logged p, q, r are the Euler rates, what the sensor measures (the
  // rigid body logs body rates there).
  constexpr int kDelay = 3;
  SimulationConfig cfg = PaperFlight(3.0);
  cfg.sensors.delay = kDelay;
  const RunResult r = Fly(cfg, AsosmcTable2());
  ASSERT_GT(r.log.size(), 100u);
  auto truth = [](const LogRow& row) {
    std::array<double, 12> t{};
    for (int i = 0; i < 3; ++i) {
      t[i] = row.position[i];
      t[3 + i] = row.euler[i];
      t[6 + i] = row.velocity[i];
      t[9 + i] = row.euler_rates[i];
    }
    return t;
  };
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    // Before D samples exist the first one is repeated (SensorModel::Sense).
    const std::size_t source = k >= kDelay ? k - kDelay : 0;
    const auto t = truth(r.log[source]);
    ASSERT_EQ(std::memcmp(t.data(), r.log[k].sensed.data(), sizeof t), 0) << "row " << k;
  }
  // The flight moves: the delayed measurement is not the current truth.
  const auto now = truth(r.log[200]);
  EXPECT_NE(std::memcmp(now.data(), r.log[200].sensed.data(), sizeof now), 0);
}

TEST(RealismLoop, SensorNoiseHasItsStdWhileMetricsSeeTheTruth) {
  // ASOSMC holding the hover point on noisy positions: 2001 rows x 3 axes of noise. A sample
  // std's relative std is 1/sqrt(2 n) = 0.9 %, so 5 % is beyond chance; the mean's std is
  // sd / sqrt(n) = 1.3e-4 m, bounded at five of them.
  constexpr double kStd = 0.01;
  SimulationConfig cfg = Hover(kEulerRate, 10.0);
  cfg.control_period = cfg.step;
  cfg.sensors.position_noise = kStd;
  const RunResult r = Fly(cfg, AsosmcTable2());
  double sum = 0.0, sum_sq = 0.0;
  std::size_t n = 0;
  for (const LogRow& row : r.log)
    for (int i = 0; i < 3; ++i) {
      const double e = row.sensed[i] - row.position[i];
      sum += e;
      sum_sq += e * e;
      ++n;
    }
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum_sq / static_cast<double>(n) - mean * mean);
  std::printf("  position noise: mean %.3g m, std %.4g m (configured %g)\n", mean, sd, kStd);
  EXPECT_NEAR(sd, kStd, 0.05 * kStd);
  EXPECT_LT(std::abs(mean), 5.0 * kStd / std::sqrt(static_cast<double>(n)));

  // The metrics' RMSE is that of the log's true error columns. The sensed error's mean square
  // exceeds it by the noise variance: the noise at sample k is independent of the true error at
  // k (which only earlier samples moved), so the cross term averages out; 2001 samples bound
  // the variance estimate to ~3 %, 15 % is beyond chance.
  const WindowMetrics& whole = Whole(r);
  ASSERT_EQ(whole.samples, r.log.size());
  const double rows = static_cast<double>(r.log.size());
  for (int a = 0; a < 3; ++a) {
    double true_sq = 0.0, sensed_sq = 0.0;
    for (const LogRow& row : r.log) {
      true_sq += row.error[a] * row.error[a];
      const double es = row.sensed[a] - row.ref_position[a];
      sensed_sq += es * es;
    }
    const double rmse = std::sqrt(true_sq / rows);
    std::printf("  axis %d: RMSE %.4g m, sensed %.4g m\n", a, whole.axes[a].rmse,
                std::sqrt(sensed_sq / rows));
    EXPECT_NEAR(whole.axes[a].rmse, rmse, 1e-12 * rmse) << "axis " << a;
    EXPECT_NEAR(sensed_sq / rows - whole.axes[a].rmse * whole.axes[a].rmse, kStd * kStd,
                0.15 * kStd * kStd)
        << "axis " << a;
  }
}

// --- 5. Determinism -------------------------------------------------------------------------

SimulationConfig WindyNoisyFlight() {
  SimulationConfig cfg = PaperFlight(3.0);
  cfg.plant_model = kRigidBody;
  cfg.rotors.dynamics = RotorDynamics::kFirstOrder;
  cfg.wind.model = WindModel::kDryden;
  cfg.wind.mean = Vec3(1.5, 0, 0);
  cfg.wind.wind_at_6m = 2.0;
  cfg.sensors.position_noise = 0.005;
  cfg.sensors.rate_noise = 0.005;
  cfg.sensors.gyro_bias_walk = 0.0005;
  cfg.sensors.delay = 2;
  return cfg;
}

TEST(RealismLoop, WindAndNoiseAreDeterministicPerSeed) {
  const SimulationConfig cfg = WindyNoisyFlight();
  const AnyControllerConfig c = Se3Config{};
  const RunResult a = Fly(cfg, c), b = Fly(cfg, c);
  EXPECT_TRUE(SameLogs(a, b)) << "a rerun differs";

  SimulationConfig other_wind = cfg;
  other_wind.wind.seed = 2;
  EXPECT_FALSE(SameLogs(a, Fly(other_wind, c))) << "wind.seed has no effect";
  SimulationConfig other_sensors = cfg;
  other_sensors.sensors.seed = 2;
  EXPECT_FALSE(SameLogs(a, Fly(other_sensors, c))) << "sensors.seed has no effect";

  RunResult t1, t2;
  std::thread first([&] { t1 = Simulate(cfg, c); });
  std::thread second([&] { t2 = Simulate(cfg, c); });
  first.join();
  second.join();
  EXPECT_TRUE(SameLogs(a, t1)) << "thread 1 differs";
  EXPECT_TRUE(SameLogs(a, t2)) << "thread 2 differs";
}

// --- 6. Validation --------------------------------------------------------------------------

/// The field of the ValidationError `cfg.Validate()` throws, or "" when it accepts.
std::string RejectedField(const SimulationConfig& cfg) {
  try {
    cfg.Validate();
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "";
}

TEST(RealismLoop, ValidationNamesTheRealismField) {
  SimulationConfig paper = Hover(kEulerRate, 1.0);
  paper.rotors.dynamics = RotorDynamics::kFirstOrder;
  EXPECT_EQ(RejectedField(paper), "rotors");
  paper.plant_model = kRigidBody;
  EXPECT_EQ(RejectedField(paper), "");

  SimulationConfig continuous = Hover(kEulerRate, 1.0);
  continuous.timing = ControllerTiming::kContinuous;
  continuous.sensors.position_noise = 0.01;
  EXPECT_EQ(RejectedField(continuous), "sensors");
  continuous.timing = ControllerTiming::kSampled;
  EXPECT_EQ(RejectedField(continuous), "");

  SimulationConfig speeds = Hover(kRigidBody, 1.0);
  speeds.rotors.speed_min = 1.0;
  speeds.rotors.speed_max = 10.0;
  speeds.initial.rotor_speeds = Vec4(5, 5, 5, 10.5);
  EXPECT_EQ(RejectedField(speeds), "initial.rotor_speeds[3]");
  speeds.initial.rotor_speeds = Vec4(5, 0.5, 5, 5);
  EXPECT_EQ(RejectedField(speeds), "initial.rotor_speeds[1]");
  speeds.initial.rotor_speeds = Vec4(1, 5, 5, 10);  // the limits themselves are allowed
  EXPECT_EQ(RejectedField(speeds), "");
}

// --- 7. The rigid body against the paper's model --------------------------------------------

TEST(RealismLoop, RigidBodyAgreesWithThePaperModelOnAGentleFlight) {
  // SE(3) brings the vehicle from (0.2, 0.2, 1.2) m back to the hover point (0, 0, 1) m, with
  // reversible ideal rotors on both plants (the mixer as the paper's model applies it). The
  // plants share thrust, drag, mixer and gyroscopic torque; they differ only in the attitude
  // kinematics: the paper's model applies the torques to the Euler angles' second derivatives,
  // the rigid body to the body rates (eta' = W(eta)^-1 omega, with omega x J omega). With roll
  // and pitch both moving the difference is second order in the angles and rates
  // (docs/realism.md): at a tilt below 0.15 rad it is below ~2 % (tilt^2) of the attitude
  // motion, and the position follows the attitude through two more integrations, so its RMSE
  // agrees to 2 % (measured: 8e-5). A single-axis move would not test this: about one axis the two
  // kinematics coincide.
  auto position_rmse = [](const RunResult& r) {
    const WindowMetrics& w = Whole(r);
    return std::hypot(w.axes[0].rmse, w.axes[1].rmse, w.axes[2].rmse);
  };
  double rmse[2] = {0.0, 0.0};
  int i = 0;
  for (const char* plant : {kEulerRate, kRigidBody}) {
    SimulationConfig cfg = Hover(plant, 10.0);
    cfg.initial.position = Vec3(0.2, 0.2, 1.2);
    cfg.model.mixer.clamp_negative_squares = false;
    const RunResult r = Fly(cfg, Se3Config{});
    double tilt = 0.0;
    for (const LogRow& row : r.log)
      tilt = std::max({tilt, std::abs(row.euler[0]), std::abs(row.euler[1])});
    EXPECT_LT(tilt, 0.15) << plant << ": not a gentle flight";
    EXPECT_GT(tilt, 0.01) << plant << ": roll and pitch hardly move";
    rmse[i++] = position_rmse(r);
  }
  std::printf("  position RMSE: euler-rate %.9g m, rigid-body %.9g m, relative difference %.3g\n",
              rmse[0], rmse[1], std::abs(rmse[1] - rmse[0]) / rmse[0]);
  EXPECT_GT(rmse[0], 0.01);  // a flight, not a hover
  EXPECT_LT(std::abs(rmse[1] - rmse[0]), 0.02 * rmse[0]);
}

}  // namespace
}  // namespace quadsmc
