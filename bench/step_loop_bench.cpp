// The kernels as the step loop calls them: the right-hand side with the trigonometry it shares
// with the measurement, one integrator step per method, and the public step API.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::bench {
namespace {

/// The same with the sines and cosines given, as the step loop calls it at a stage whose
/// trigonometry the controller already computed.
void BM_ModelRhsSharedTrig(benchmark::State& st) {
  const EulerRateModel model(PaperTable1Parameters(), ModelOptions{});
  const std::vector<State> xs = FlightStates();
  std::vector<EulerTrig> trig;
  for (const State& x : xs) trig.push_back(EulerRateModel::TrigOf(x));
  const EulerRateModel::Input in = model.PrepareInput(Vec4(0.62, 1e-3, -1e-3, 1e-6));
  const Vec6 d = PaperDisturbance().Evaluate(31.0);
  State xdot;
  std::size_t i = 0;
  for (auto _ : st) {
    model.Derivative(xs[i], trig[i], in, d, xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
    if (++i == xs.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ModelRhsSharedTrig);

/// One control period through the public step API (Simulation::Step, one virtual call per
/// period), against the same flight run to the end in one call (BM_PaperFlight): the price of
/// stepping from outside, e.g. from bindings.
void BM_StepApiPaperFlight(benchmark::State& st) {
  SimulationConfig cfg;
  cfg.keep_log = false;
  Simulation sim(cfg, AsosmcTable2());
  std::size_t steps = 0;
  for (auto _ : st) {
    sim.Prepare();
    while (sim.Step()) {
    }
    steps += sim.Finish().steps;
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepApiPaperFlight)->Unit(benchmark::kMillisecond);

/// One fixed step h = 5 ms of each integrator on the plant (held input, paper disturbance on),
/// as the sampled step loop does it: stage trigonometry once, d(t) from DisturbanceEvaluator.
template <class Tableau>
void BM_IntegratorStep(benchmark::State& st) {
  const EulerRateModel model(PaperTable1Parameters(), ModelOptions{});
  const DisturbanceEvaluator dist(PaperDisturbance());
  const std::vector<State> xs = FlightStates();
  const EulerRateModel::Input in = model.PrepareInput(Vec4(0.62, 1e-3, -1e-3, 1e-6));
  auto f = [&](double t, const State& x, State& xdot) {
    model.Derivative(x, EulerRateModel::TrigOf(x), in, dist.Evaluate(t), xdot);
  };
  RkWorkspace<Tableau, State> ws;
  std::size_t i = 0;
  for (auto _ : st) {
    State x = xs[i];
    ExplicitRkStep<Tableau>(f, 30.0 + 0.005 * static_cast<double>(i), 0.005, x, ws);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    if (++i == xs.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_IntegratorStep<ExplicitEulerTableau>)->Name("BM_IntegratorStep/euler");
BENCHMARK(BM_IntegratorStep<BogackiShampine3Tableau>)->Name("BM_IntegratorStep/ode3");
BENCHMARK(BM_IntegratorStep<ClassicalRk4Tableau>)->Name("BM_IntegratorStep/rk4");

}  // namespace
}  // namespace quadsmc::bench
