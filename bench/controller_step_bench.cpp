// One controller evaluation per kind and baseline law, on the same measurements and references
// (the instants of an ASOSMC paper flight): the paper's cascade with ASOSMC, the boundary-layer
// and terminal laws, the PX4 cascade and the geometric SE(3) law. Each baseline is to cost at
// most twice the ASOSMC step.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_common.hpp"
#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/pid_cascade.hpp"
#include "quadsmc/control/se3_controller.hpp"

namespace quadsmc::bench {
namespace {

struct Inputs {
  std::vector<VehicleMeasurement> ms;
  std::vector<ReferenceSample> refs;
  std::vector<double> ts;
};

const Inputs& FlightInputs() {
  static const Inputs in = [] {
    Inputs i;
    for (const LogRow& r : PaperFlightRows()) {
      i.ms.push_back(MeasurementOf(r));
      i.refs.push_back(SampleReference(PaperTrajectory{}, r.t));
      i.ts.push_back(r.t);
    }
    return i;
  }();
  return in;
}

/// Controller::Evaluate with zero integral states and the memories as constructed.
template <class Controller>
void EvaluateLoop(benchmark::State& st, const Controller& ctrl) {
  const Inputs& in = FlightInputs();
  const typename Controller::Integral z = Controller::Integral::Zero();
  typename Controller::Output out{};
  std::size_t i = 0;
  for (auto _ : st) {
    ctrl.Evaluate(in.ts[i], in.ms[i], in.refs[i], z, out);
    benchmark::DoNotOptimize(out.u.data());
    benchmark::ClobberMemory();
    if (++i == in.ms.size()) i = 0;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_EvaluateAsosmc(benchmark::State& st) {
  EvaluateLoop(st, CascadeController(AsosmcTable2(), PaperTable1Parameters()));
}
BENCHMARK(BM_EvaluateAsosmc);

void BM_EvaluateCsmcBoundaryLayer(benchmark::State& st) {
  EvaluateLoop(st, CascadeController(CsmcBoundaryLayerPreset(), PaperTable1Parameters()));
}
BENCHMARK(BM_EvaluateCsmcBoundaryLayer);

void BM_EvaluateNtsmc(benchmark::State& st) {
  EvaluateLoop(st, CascadeController(NtsmcPreset(), PaperTable1Parameters()));
}
BENCHMARK(BM_EvaluateNtsmc);

void BM_EvaluatePid(benchmark::State& st) {
  EvaluateLoop(st, PidCascadeController(PidConfig{}, PaperTable1Parameters()));
}
BENCHMARK(BM_EvaluatePid);

void BM_EvaluateSe3(benchmark::State& st) {
  EvaluateLoop(st, Se3Controller(Se3Config{}, PaperTable1Parameters()));
}
BENCHMARK(BM_EvaluateSe3);

}  // namespace
}  // namespace quadsmc::bench
