// A full 60 s paper flight per controller (docs/model.md §11 defaults: ODE3, h = 5 ms, sampled
// controller at Ts = 5 ms, the paper disturbance from 30 s), metrics computed, with the 12,001-row
// log kept in memory and without it (metrics accumulated online). One iteration = one flight, from
// building the Simulation to the RunResult with its metrics.
#include <benchmark/benchmark.h>

#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::bench {
namespace {

void BM_PaperFlight(benchmark::State& st) {
  ControllerConfig c;
  switch (st.range(0)) {
    case 0:
      c = CsmcTable2();
      break;
    case 1:
      c = SosmcTable2();
      break;
    default:
      c = AsosmcTable2();
  }
  SimulationConfig cfg;  // every default is the paper scenario
  cfg.keep_log = st.range(1) != 0;
  st.SetLabel(c.name + (cfg.keep_log ? " log" : " no-log"));
  std::size_t steps = 0;
  for (auto _ : st) {
    Simulation sim(cfg, c);
    RunResult r = sim.Run();
    steps += r.steps;
    benchmark::DoNotOptimize(r.metrics.windows.data());
  }
  st.SetItemsProcessed(st.iterations());  // flights per second
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
// CSMC leaves the position bound at t = 48.02 s (docs/model.md §12): its flight is 9,603 steps.
BENCHMARK(BM_PaperFlight)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->ArgNames({"law", "log"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsmc::bench
