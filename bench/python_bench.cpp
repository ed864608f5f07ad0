// The Python module's cost, measured in one process with the interpreter embedded: the paper's
// ASOSMC flight through quadsmc.run (a Result: NumPy columns, metrics dict) against the same flight
// through the C++ API (Simulate: the RunResult with its log and metrics), and flights whose
// controller is Python: the example PD (examples/python/pd_controller.py) and a constant thrust
// (the callback's own cost). docs/performance.md "The Python module" has the numbers.
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace py = pybind11;

namespace quadsmc::bench {
namespace {

constexpr const char* kPaper = QUADSMC_SOURCE_DIR "/scenarios/paper.toml";

/// The paper's ASOSMC, as the CLI loads it.
const AnyControllerConfig& PaperAsosmc(const scenario::Scenario& s) {
  for (const AnyControllerConfig& c : s.controllers)
    if (ControllerName(c) == "asosmc") return c;
  throw std::runtime_error("scenarios/paper.toml has no asosmc");
}

// One iteration's work, out of line: what `valgrind --toggle-collect` counts (docs/performance.md).
[[gnu::noinline]] void CppFlight(const SimulationConfig& s, const AnyControllerConfig& c) {
  RunResult r = Simulate(s, c);
  benchmark::DoNotOptimize(r.log.data());
}
[[gnu::noinline]] void PythonRun(const py::object& run, const py::object& s, const py::object& c) {
  py::object results = run(s, c);
  benchmark::DoNotOptimize(results.ptr());
}

void BM_PaperFlightCpp(benchmark::State& st) {
  const scenario::Scenario s = scenario::LoadScenario(kPaper);
  const AnyControllerConfig& c = PaperAsosmc(s);
  py::gil_scoped_release release;  // as a C++ program runs it: no interpreter involved
  for (auto _ : st) CppFlight(s.simulation, c);
  st.SetItemsProcessed(st.iterations());
}

/// `flights` is Python code for the controllers argument of quadsmc.run.
void PythonFlight(benchmark::State& st, const char* controllers) {
  py::dict scope;
  scope["paper_path"] = kPaper;
  py::exec(R"(
import quadsmc
from pd_controller import PD
paper = quadsmc.Scenario.load(paper_path)
pd = PD.for_scenario(paper)
thrust = 0.0627 * 9.8
def hold(m, r):
    return (thrust, 0.0, 0.0, 0.0)
)",
           scope);
  const py::object run = scope["quadsmc"].attr("run");
  const py::object paper = scope["paper"];
  const py::object which = py::eval(controllers, scope);
  for (auto _ : st) PythonRun(run, paper, which);
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(controllers);
}

void BM_PaperFlightPython(benchmark::State& st) { PythonFlight(st, "['asosmc']"); }
void BM_PythonPdFlight(benchmark::State& st) { PythonFlight(st, "[pd]"); }
void BM_PythonConstantFlight(benchmark::State& st) { PythonFlight(st, "[hold]"); }

BENCHMARK(BM_PaperFlightCpp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperFlightPython)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PythonPdFlight)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PythonConstantFlight)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsmc::bench

int main(int argc, char** argv) {
  py::scoped_interpreter interpreter;
  py::module_::import("sys").attr("path").attr("insert")(0, QUADSMC_PYTHON_PACKAGE_DIR);
  py::module_::import("sys").attr("path").attr("insert")(0, QUADSMC_SOURCE_DIR "/examples/python");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
