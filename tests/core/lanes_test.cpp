// Flights in SIMD lanes equal the same flights flown alone, bit for bit: every law, every
// integrator, every lane count and every instruction set this CPU runs, with lanes that diverge
// beside lanes that complete.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "quadsmc/simulation/lanes.hpp"
#include "quadsmc/simulation/simulation.hpp"

// The allocation count of this program (tests/common/allocation_counter.hpp, included by
// conformance_test.cpp, counts every operator new; the same inline variable).
namespace quadsmc::testing {
inline std::atomic<long> g_allocations{0};
}  // namespace quadsmc::testing

namespace quadsmc {
namespace {

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// Every number of a result's metrics, in a fixed order.
std::vector<double> Flatten(const Metrics& m) {
  std::vector<double> v;
  for (const WindowMetrics& w : m.windows) {
    v.push_back(static_cast<double>(w.samples));
    v.push_back(w.covered_until);
    for (const AxisMetrics& a : w.axes) v.insert(v.end(), {a.rmse, a.iae, a.itae, a.max_abs});
    for (const InputMetrics& u : w.inputs)
      v.insert(v.end(), {u.effort, u.total_variation_rate, u.hf_power_share});
  }
  v.insert(v.end(), {m.z_step.settling_time, m.z_step.overshoot_percent,
                     m.z_step.settled ? 1.0 : 0.0});
  return v;
}

void ExpectSameResult(const RunResult& lane, const RunResult& alone, const std::string& what) {
  EXPECT_EQ(lane.status, alone.status) << what;
  EXPECT_EQ(lane.reason, alone.reason) << what;
  EXPECT_EQ(Bits(lane.end_time), Bits(alone.end_time)) << what << ": " << lane.end_time << " vs "
                                                       << alone.end_time;
  EXPECT_EQ(lane.steps, alone.steps) << what;
  EXPECT_EQ(lane.detail, alone.detail) << what;
  EXPECT_EQ(lane.controller, alone.controller) << what;
  const std::vector<double> a = Flatten(lane.metrics), b = Flatten(alone.metrics);
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(Bits(a[i]), Bits(b[i])) << what << ": metric " << i << ": " << a[i] << " vs " << b[i];
}

/// The paper's flight, shortened (the disturbance on from 2 s), with the plant, the disturbance
/// and the initial position perturbed per experiment as the robustness sweep perturbs them.
std::vector<SimulationConfig> Experiments(int count, double duration, IntegratorKind integrator) {
  std::vector<SimulationConfig> out;
  for (int i = 0; i < count; ++i) {
    SimulationConfig c;
    c.duration = duration;
    c.integrator = integrator;
    c.keep_log = false;
    c.disturbance = PaperDisturbance(false, 2.0);
    const double u = 0.37 * (i + 1) - static_cast<int>(0.37 * (i + 1));  // in [0, 1)
    c.plant.mass *= 0.8 + 0.4 * u;
    c.plant.inertia_x *= 1.2 - 0.4 * u;
    c.plant.inertia_z *= 0.9 + 0.2 * u;
    c.plant.drag[2] *= 0.5 + u;
    c.plant.drag[4] *= 1.5 - u;
    c.disturbance.scale = 0.5 + u;
    for (std::size_t k = 0; k < c.disturbance.components.size(); ++k)
      c.disturbance.components[k].phase = 6.28 * u * static_cast<double>(k + 1) / 6.0;
    c.initial.position = Vec3(0.5 * u - 0.25, 0.1 * i, -0.3 * u);
    out.push_back(c);
  }
  return out;
}

std::vector<LaneKernel> Kernels() {
  std::vector<LaneKernel> k = {LaneKernel::kSse2};
  if (LaneKernelRuns(LaneKernel::kAvx)) k.push_back(LaneKernel::kAvx);
  return k;
}

void ExpectLanesEqualAlone(const std::vector<SimulationConfig>& experiments,
                           const ControllerConfig& controller, int lanes, LaneKernel kernel) {
  const std::vector<RunResult> in_lanes = FlyInLanes(experiments, controller, lanes, kernel);
  ASSERT_EQ(in_lanes.size(), experiments.size());
  for (std::size_t i = 0; i < experiments.size(); ++i)
    ExpectSameResult(in_lanes[i], Simulate(experiments[i], controller),
                     controller.name + ", " + std::to_string(lanes) + " lanes, " +
                         std::string(LaneKernelName(kernel)) + ", experiment " +
                         std::to_string(i));
}

TEST(Lanes, EveryLawEqualsItsFlightAloneOnEveryKernel) {
  const auto experiments = Experiments(4, 4.0, IntegratorKind::kOde3);
  for (const std::string& name : ControllerPresetNames())
    for (LaneKernel kernel : Kernels())
      ExpectLanesEqualAlone(experiments, *ControllerPreset(name), 4, kernel);
}

TEST(Lanes, EveryIntegratorAndLaneCountEqualsTheFlightAlone) {
  const ControllerConfig asosmc = *ControllerPreset("asosmc");
  for (IntegratorKind integrator :
       {IntegratorKind::kEuler, IntegratorKind::kOde3, IntegratorKind::kRk4})
    for (int lanes : kLaneCounts)
      for (LaneKernel kernel : Kernels())
        // 5 experiments: the last batch is padded for every lane count.
        ExpectLanesEqualAlone(Experiments(5, 3.0, integrator), asosmc, lanes, kernel);
}

TEST(Lanes, ADivergingLaneStopsAloneAndLeavesTheOthersUntouched) {
  // Lanes 1 and 2 cross limits that the flight to the reference crosses (at different times);
  // lanes 0 and 3 complete.
  auto experiments = Experiments(4, 6.0, IntegratorKind::kOde3);
  experiments[1].limits.max_tilt = 0.05;
  experiments[2].limits.max_position = 0.6;
  const ControllerConfig csmc = *ControllerPreset("csmc");
  const std::vector<RunResult> alone = {Simulate(experiments[0], csmc),
                                        Simulate(experiments[1], csmc),
                                        Simulate(experiments[2], csmc),
                                        Simulate(experiments[3], csmc)};
  ASSERT_TRUE(alone[0].completed());
  ASSERT_FALSE(alone[1].completed()) << "the test needs a diverging lane";
  ASSERT_FALSE(alone[2].completed());
  ASSERT_TRUE(alone[3].completed());
  EXPECT_EQ(alone[1].reason, DivergenceReason::kAttitudeLimit);
  EXPECT_EQ(alone[2].reason, DivergenceReason::kPositionLimit);
  EXPECT_NE(alone[1].end_time, alone[2].end_time);
  for (LaneKernel kernel : Kernels()) {
    const std::vector<RunResult> r = FlyInLanes(experiments, csmc, 4, kernel);
    for (int i = 0; i < 4; ++i) ExpectSameResult(r[i], alone[i], "lane " + std::to_string(i));
  }
}

TEST(Lanes, TheStepLoopAllocatesNothing) {
  // A batch three times longer makes the same allocations: none grows with the steps flown.
  const ControllerConfig asosmc = *ControllerPreset("asosmc");
  auto allocations = [&](double duration) {
    const auto experiments = Experiments(4, duration, IntegratorKind::kOde3);
    const long before = testing::g_allocations.load();
    const std::vector<RunResult> r = FlyInLanes(experiments, asosmc, 4);
    const long after = testing::g_allocations.load();
    for (const RunResult& x : r) EXPECT_TRUE(x.completed()) << x.Describe();
    return after - before;
  };
  // Warm: the FFT plans and buffers of both flights' window lengths are made once per process.
  allocations(3.0);
  allocations(9.0);
  const long short_flight = allocations(3.0), long_flight = allocations(9.0);
  EXPECT_GT(short_flight, 0) << "the counter must see the batch's set-up";
  EXPECT_EQ(long_flight, short_flight);
}

TEST(Lanes, RefusesWhatItCannotFly) {
  auto experiments = Experiments(2, 1.0, IntegratorKind::kOde3);
  const ControllerConfig asosmc = *ControllerPreset("asosmc");
  EXPECT_THROW(FlyInLanes(experiments, asosmc, 3), std::invalid_argument);
  experiments[1].step = 0.0025;
  EXPECT_THROW(FlyInLanes(experiments, asosmc, 2), std::invalid_argument);
  experiments[1] = experiments[0];
  experiments[1].timing = ControllerTiming::kContinuous;
  EXPECT_THROW(FlyInLanes(experiments, asosmc, 2), std::invalid_argument);
  experiments[1] = experiments[0];
  experiments[1].disturbance.components[0].frequency = 0.7;
  EXPECT_FALSE(LaneMismatch(experiments[0], experiments[1]).empty());
  experiments[1] = experiments[0];
  experiments[1].plant_model = "rigid-body";
  EXPECT_FALSE(LaneIneligibility(experiments[1], asosmc).empty());
  EXPECT_TRUE(LaneIneligibility(experiments[0], asosmc).empty());
}

}  // namespace
}  // namespace quadsmc
