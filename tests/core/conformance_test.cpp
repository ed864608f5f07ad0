// The conformance suite: every (plant, controller) pair the registry lists, under every
// integrator and both timings, with every preset of the controller. A new plant or controller
// gets these tests by registering (quadsmc/simulation/registry.hpp).
//
// Each test asserts a property of the closed loop, not a stored value: hover is an equilibrium,
// a step is tracked, nothing becomes non-finite, the step loop allocates nothing, Reset brings
// back the first flight bit for bit, two flights of one configuration agree bit for bit (also
// on two threads at once), and the public step API flies the same flight as Simulate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "../common/allocation_counter.hpp"
#include "quadsmc/simulation/closed_loop.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/simulation/simulation.hpp"

using quadsmc::testing::g_allocations;

namespace quadsmc {
namespace {

template <class P, class C>
struct Pair {
  using Plant = P;
  using Controller = C;
};

// Every (plant, controller) of the registry, as ::testing::Types.
template <class P, class... C>
using RowOf = std::tuple<Pair<P, C>...>;
template <class... P, class... C>
auto AllPairs(TypeList<P...>, TypeList<C...>)
    -> decltype(std::tuple_cat(std::declval<RowOf<P, C...>>()...));
template <class Tuple>
struct TypesOf;
template <class... T>
struct TypesOf<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};
using PairTuple = decltype(AllPairs(PlantModels{}, ControllerModels{}));
using RegisteredPairs = TypesOf<PairTuple>::type;

struct Variant {
  IntegratorKind integrator;
  ControllerTiming timing;
  std::string Name() const {
    return std::string(IntegratorName(integrator)) +
           (timing == ControllerTiming::kSampled ? " sampled" : " continuous");
  }
};

// Every integrator in both timings. The sanitizer build (no NDEBUG: Debug + ASan/UBSan, tens of
// times slower) flies two of them, one per timing and each with a different tableau: what it
// checks, memory and undefined behaviour, does not depend on the tableau's coefficients, and the
// Release build flies all six.
std::vector<Variant> Variants() {
#ifdef NDEBUG
  std::vector<Variant> v;
  for (IntegratorKind i : {IntegratorKind::kEuler, IntegratorKind::kOde3, IntegratorKind::kRk4})
    for (ControllerTiming t : {ControllerTiming::kSampled, ControllerTiming::kContinuous})
      v.push_back({i, t});
  return v;
#else
  return {{IntegratorKind::kOde3, ControllerTiming::kSampled},
          {IntegratorKind::kRk4, ControllerTiming::kContinuous}};
#endif
}

/// Hover at (0, 0, 1) m, no disturbance, from `start`, for `duration` seconds.
SimulationConfig HoverExperiment(const Variant& v, std::string_view plant, const Vec3& start,
                                 double duration) {
  SimulationConfig cfg;
  cfg.plant_model = std::string(plant);
  cfg.reference = HoverReference{};
  cfg.disturbance = {};
  cfg.initial.position = start;
  cfg.duration = duration;
  cfg.integrator = v.integrator;
  cfg.timing = v.timing;
  cfg.Validate();
  return cfg;
}

/// The paper's experiment with the given solver, timing and plant model, for `duration` seconds.
/// The sanitizer build flies the same events (the start, the z step, the disturbance onset and
/// the seconds after it) 29 s sooner: the onset at 1 s instead of 30 s.
SimulationConfig PaperExperiment(const Variant& v, std::string_view plant, double duration) {
  SimulationConfig cfg;
  cfg.plant_model = std::string(plant);
  cfg.duration = duration;
  cfg.integrator = v.integrator;
  cfg.timing = v.timing;
#ifndef NDEBUG
  constexpr double kSooner = 29.0;
  cfg.disturbance = PaperDisturbance(false, 30.0 - kSooner);
  cfg.duration = duration - kSooner;
#endif
  return cfg;
}

bool SameLogs(const RunResult& a, const RunResult& b) {
  return a.log.size() == b.log.size() && a.steps == b.steps && a.status == b.status &&
         std::memcmp(&a.end_time, &b.end_time, sizeof a.end_time) == 0 &&
         std::memcmp(a.log.data(), b.log.data(), a.log.size() * sizeof(LogRow)) == 0;
}

bool AllFinite(const RunResult& r) {
  std::vector<double> flat(static_cast<std::size_t>(r.layout->size()));
  for (const LogRow& row : r.log) {
    r.layout->Flatten(row, flat.data());
    for (double v : flat)
      if (!std::isfinite(v)) return false;
  }
  return true;
}

template <class T>
class Conformance : public ::testing::Test {
 protected:
  using Plant = typename T::Plant;
  using Controller = typename T::Controller;
  using Loop = ClosedLoop<Plant, Controller>;

  static std::vector<typename Controller::Config> Presets() {
    return ControllerPresets(std::type_identity<Controller>{});
  }
  static Loop Make(const SimulationConfig& cfg, const typename Controller::Config& c) {
    return Loop(cfg, MakePlant(std::type_identity<Plant>{}, cfg),
                MakeController(std::type_identity<Controller>{}, cfg, c), "test");
  }
  static RunResult Fly(const SimulationConfig& cfg, const typename Controller::Config& c) {
    Loop loop = Make(cfg, c);
    loop.Reset();
    return loop.Finish();
  }
};
TYPED_TEST_SUITE(Conformance, RegisteredPairs);

TYPED_TEST(Conformance, HoverIsAnEquilibrium) {
  // Started on the reference at rest, with the nominal model exact and no disturbance, every
  // error stays at rounding level: the controller demands exactly the hover thrust.
  for (const Variant& v : Variants())
    for (const auto& c : TestFixture::Presets()) {
      const RunResult r =
          TestFixture::Fly(HoverExperiment(v, TypeParam::Plant::kName, Vec3(0, 0, 1), 5.0), c);
      ASSERT_TRUE(r.completed()) << v.Name() << " " << c.name << ": " << r.Describe();
      double worst = 0.0;
      for (const LogRow& row : r.log)
        for (double e : row.error) worst = std::max(worst, std::abs(e));
      EXPECT_LT(worst, 1e-9) << v.Name() << " " << c.name;
    }
}

// Whether a controller kind tracks the reference (every kind but one that says it does not).
template <class C>
constexpr bool TracksReference() {
  if constexpr (requires { C::kTracksReference; })
    return C::kTracksReference;
  else
    return true;
}

TYPED_TEST(Conformance, AStepIsTrackedAndNothingBecomesNonFinite) {
  // From the origin to hover at (0, 0, 1) m: a 1 m climb. From 35 s on, the position error is
  // below 1 cm and the attitude error below 0.01 rad. The slowest registered preset sets the
  // horizon: CSMC's Table 2 gain on z, K = 0.1 m/s^2, reaches the surface from s(0) = -c * 1 m
  // = -2.5 m/s in |s(0)| / K = 25 s; on it, the error decays with the time constant 1/c = 0.4 s.
  // The open-loop kind holds its thrust: it must stay at rest at the start instead.
  for (const Variant& v : Variants())
    for (const auto& c : TestFixture::Presets()) {
      const RunResult r =
          TestFixture::Fly(HoverExperiment(v, TypeParam::Plant::kName, Vec3::Zero(), 40.0), c);
      ASSERT_TRUE(r.completed()) << v.Name() << " " << c.name << ": " << r.Describe();
      EXPECT_TRUE(AllFinite(r)) << v.Name() << " " << c.name;
      for (const LogRow& row : r.log) {
        if constexpr (!TracksReference<typename TypeParam::Controller>()) {
          for (double p : row.position) ASSERT_LT(std::abs(p), 1e-9) << v.Name() << " " << c.name;
          continue;
        }
        if (row.t < 35.0) continue;
        for (double e : row.error)
          ASSERT_LT(std::abs(e), 1e-2) << v.Name() << " " << c.name << " t " << row.t;
      }
    }
}

TYPED_TEST(Conformance, StepLoopAllocatesNothing) {
  for (const Variant& v : Variants())
    for (bool keep_log : {true, false}) {
      // 35 s: past the disturbance onset.
      SimulationConfig cfg = PaperExperiment(v, TypeParam::Plant::kName, 35.0);
      cfg.keep_log = keep_log;
      for (const auto& c : TestFixture::Presets()) {
        auto loop = TestFixture::Make(cfg, c);
        loop.Reset();
        const long before = g_allocations.load();
        while (loop.Step()) {
        }
        const long during = g_allocations.load() - before;
        EXPECT_EQ(during, 0) << v.Name() << " " << c.name << (keep_log ? " log" : " no-log");
      }
    }
}

TYPED_TEST(Conformance, ResetRestoresTheFirstFlightBitForBit) {
  for (const Variant& v : Variants())
    for (const auto& c : TestFixture::Presets()) {
      SimulationConfig cfg = PaperExperiment(v, TypeParam::Plant::kName, 32.0);
      auto loop = TestFixture::Make(cfg, c);
      loop.Reset();
      const RunResult first = loop.Finish();
      InitialCondition other;  // a different flight in between
      other.position = Vec3(0.3, -0.2, 0.5);
      other.euler = Vec3(0.1, -0.05, 0.2);
      loop.Reset(other);
      const RunResult second = loop.Finish();
      EXPECT_FALSE(SameLogs(first, second)) << v.Name() << " " << c.name;
      loop.Reset(cfg.initial);
      const RunResult again = loop.Finish();
      EXPECT_TRUE(SameLogs(first, again)) << v.Name() << " " << c.name;
    }
}

TYPED_TEST(Conformance, FlightsAreDeterministicAlsoOnTwoThreads) {
  for (const Variant& v : Variants())
    for (const auto& c : TestFixture::Presets()) {
      SimulationConfig cfg = PaperExperiment(v, TypeParam::Plant::kName, 32.0);
      const RunResult alone = TestFixture::Fly(cfg, c);
      RunResult a, b;
      std::thread ta([&] { a = TestFixture::Fly(cfg, c); });
      std::thread tb([&] { b = TestFixture::Fly(cfg, c); });
      ta.join();
      tb.join();
      EXPECT_TRUE(SameLogs(alone, a)) << v.Name() << " " << c.name;
      EXPECT_TRUE(SameLogs(alone, b)) << v.Name() << " " << c.name;
    }
}

TYPED_TEST(Conformance, StepApiFliesTheFlightOfSimulate) {
  // Stepping from outside, one control period at a time through the non-template Simulation,
  // gives Simulate's result bit for bit, metrics included; each Step advances one period.
  for (const Variant& v : Variants())
    for (const auto& c : TestFixture::Presets()) {
      SimulationConfig cfg = PaperExperiment(v, TypeParam::Plant::kName, 32.0);
      cfg.control_period = v.timing == ControllerTiming::kSampled ? 0.01 : cfg.control_period;
      const RunResult whole = Simulate(cfg, c);
      Simulation sim(cfg, c);
      sim.Prepare();
      EXPECT_EQ(sim.time(), 0.0);
      std::size_t steps = 0;
      while (sim.Step()) {
        ++steps;
        const double period = cfg.step * static_cast<double>(cfg.StepsPerControlPeriod());
        ASSERT_NEAR(sim.time(), static_cast<double>(steps) * period, 1e-9);
        ASSERT_EQ(sim.last_row().t, sim.time());
      }
      const RunResult stepped = sim.Finish();
      EXPECT_TRUE(SameLogs(whole, stepped)) << v.Name() << " " << c.name;
      ASSERT_EQ(whole.metrics.windows.size(), stepped.metrics.windows.size());
      for (std::size_t w = 0; w < whole.metrics.windows.size(); ++w)
        for (int i = 0; i < 6; ++i)
          EXPECT_EQ(whole.metrics.windows[w].axes[i].rmse, stepped.metrics.windows[w].axes[i].rmse);
      EXPECT_EQ(whole.Describe(), stepped.Describe());
    }
}

TYPED_TEST(Conformance, FinishAfterFinishFliesTheFlightAgain) {
  // Finish leaves the loop unprepared: a second Finish (or Step, or Run) starts again from the
  // configured initial condition instead of reading a spent result.
  // The 1 m climb that every pair flies to the end (the paper's flight diverges for some pairs
  // on the rigid body: docs/realism.md).
  const Variant v{IntegratorKind::kOde3, ControllerTiming::kSampled};
  const SimulationConfig cfg = HoverExperiment(v, TypeParam::Plant::kName, Vec3::Zero(), 31.0);
  for (const auto& c : TestFixture::Presets()) {
    auto loop = TestFixture::Make(cfg, c);
    const RunResult first = loop.Finish();
    const RunResult second = loop.Finish();
    EXPECT_TRUE(SameLogs(first, second)) << c.name;
    EXPECT_EQ(first.log.size(), cfg.LogRowCount()) << c.name;
    EXPECT_EQ(first.metrics.windows.size(), second.metrics.windows.size()) << c.name;
  }
}

TEST(ConformanceHarness, TheAllocationCounterSeesAllocations) {
  // The counter itself works (so the zeros above are not vacuous).
  static std::vector<std::vector<double>> kept;  // outlives the test: no allocation elided
  const long before = g_allocations.load();
  kept.emplace_back(100);
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(ConformanceHarness, EveryRegisteredPairIsTested) {
  EXPECT_EQ(PlantModelKinds().size() * ControllerKinds().size(), std::tuple_size_v<PairTuple>);
}

}  // namespace
}  // namespace quadsmc
