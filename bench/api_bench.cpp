// Kernels through the public API only: the plant's right-hand side, one controller
// step per reaching law, the metrics of a kept log and one spectral share. This file also builds
// against the pre-optimisation core (bench/baseline.sh), for the "before" column.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "quadsmc/model/euler_rate_model.hpp"

namespace quadsmc::bench {
namespace {

/// EulerRateModel::Derivative (docs/model.md §2) with its own trigonometry, at the flight's states,
/// with the paper disturbance switched on (every term of the right-hand side is evaluated).
void BM_ModelRhs(benchmark::State& st) {
  const EulerRateModel model(PaperTable1Parameters(), ModelOptions{});
  const std::vector<State> xs = FlightStates();
  const EulerRateModel::Input in = model.PrepareInput(Vec4(0.62, 1e-3, -1e-3, 1e-6));
  const Vec6 d = PaperDisturbance().Evaluate(31.0);
  State xdot;
  std::size_t i = 0;
  for (auto _ : st) {
    model.Derivative(xs[i], in, d, xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
    if (++i == xs.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ModelRhs);

/// CascadeController::SampledStep (docs/model.md §14 steps 1-6): sliding surfaces, reaching law,
/// desired attitude with its derivatives, thrust, torques, integral update; its own trigonometry.
void BM_ControllerStep(benchmark::State& st) {
  const ControllerConfig config = LawConfig(static_cast<int>(st.range(0)));
  st.SetLabel(config.name);
  CascadeController ctrl(config, PaperTable1Parameters());
  std::vector<VehicleMeasurement> ms;
  std::vector<ReferenceSample> refs;
  for (const LogRow& r : PaperFlightRows()) {
    ms.push_back(MeasurementOf(r));
    refs.push_back(SampleReference(PaperTrajectory{}, r.t));
  }
  ControlOutput out;
  std::size_t i = 0, k = 0;
  for (auto _ : st) {
    ctrl.SampledStep(0.005 * static_cast<double>(k++), 0.005, ms[i], refs[i], out);
    benchmark::DoNotOptimize(out.u.data());
    benchmark::ClobberMemory();
    if (++i == ms.size()) {
      i = 0;
      ctrl.Reset();  // keeps the integral states in the flight's range
      k = 0;
    }
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ControllerStep)->DenseRange(0, 2);

/// The metrics of a kept 60 s log (docs/model.md §11 windows: whole, before and after the onset):
/// the per-sample sums and the 12 spectral shares (4 inputs x 3 windows, FFTs of 16384 and 8192).
void BM_MetricsFromLog(benchmark::State& st) {
  const SimulationConfig cfg;
  const RunResult run = Simulate(cfg, AsosmcTable2());
  for (auto _ : st) {
    Metrics m = ComputeMetrics(run.log, cfg.EffectiveMetricWindows(), cfg.metrics,
                               cfg.EffectiveStepSpec(), cfg.step, cfg.duration);
    benchmark::DoNotOptimize(m.windows.data());
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_MetricsFromLog)->Unit(benchmark::kMicrosecond);

/// One spectral share of a 12,001-sample input (zero-padded to 16384).
void BM_SpectralShare(benchmark::State& st) {
  const SimulationConfig cfg;
  const RunResult run = Simulate(cfg, AsosmcTable2());
  std::vector<double> u2;
  for (const LogRow& r : run.log) u2.push_back(r.u[1]);
  for (auto _ : st) {
    double share = HighFrequencyPowerShare(u2.data(), u2.size(), 1, cfg.step, 10.0);
    benchmark::DoNotOptimize(share);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SpectralShare)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadsmc::bench
