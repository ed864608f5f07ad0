// The reduced-system step loops perform no heap allocation. Every operator new
// of this test program is counted; a whole reduced-system run (validation, step choice, the loop)
// must add none.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/stability/reduced_system.hpp"

using quadsmc::testing::g_allocations;

namespace quadsmc::stability {
namespace {

TEST(ReducedSystemLoop, PerformsNoHeapAllocation) {
  const std::vector<PerturbationTerm> rho = {{0.25, 0.5, 0.1}, {0.1, 3.0, 0.0}};
  const ControllerConfig c = AsosmcTable2();
  const AsosmcChannel ch{c.alpha[kZ], c.beta[kZ], c.gamma[kZ], c.epsilon[kZ]};
  for (IntegratorKind k : {IntegratorKind::kEuler, IntegratorKind::kRk4, IntegratorKind::kOde3}) {
    ReducedSimulationOptions o;
    o.integrator = k;
    o.horizon = 5.0;
    const long before = g_allocations.load();
    const auto a = SimulateFrozenSuperTwisting({19.2, 22.3}, Vec2(-3.75, 0.0), rho, o);
    const auto b = SimulateAsosmcReachingLaw(ch, Vec2(-3.75, 0.0), rho, o);
    EXPECT_EQ(g_allocations.load() - before, 0) << IntegratorName(k);
    EXPECT_GT(a.steps, 1000u);  // the loop did run
    EXPECT_GT(b.steps, 1000u);
  }
}

TEST(ReducedSystemLoop, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
}

}  // namespace
}  // namespace quadsmc::stability
