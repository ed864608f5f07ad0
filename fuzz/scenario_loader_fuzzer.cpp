// libFuzzer target for the scenario loader: any byte string must give a Scenario or a
// ScenarioError, never a crash, a sanitizer report, a hang or another exception. An accepted
// scenario must round-trip through its effective TOML. Input after a line "--" is used as one
// `--set` assignment, so the override path is fuzzed too. Every numeric key has a range that keeps
// the flight finite, so an accepted scenario must also fly its first control period with finite
// values for every controller.
//
// Built with toml++ header-only and assertions on (fuzz/CMakeLists.txt), so the parser itself is
// instrumented and its internal assertions fire here instead of being silent in a release build.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace {

// One control period of every controller; aborts on a non-finite state or log value. The flight
// is cut to that period (without a log or custom windows) so that no input allocates by its
// duration.
void FirstStepIsFinite(const quadsmc::scenario::Scenario& s) {
  quadsmc::SimulationConfig c = s.simulation;
  c.duration = c.timing == quadsmc::ControllerTiming::kSampled ? c.control_period : c.step;
  c.keep_log = false;
  c.metrics.windows.clear();
  for (const quadsmc::AnyControllerConfig& k : s.controllers) {
    quadsmc::Simulation sim(c, k);
    sim.Prepare();
    sim.Step();
    for (const double v : sim.state())
      if (!std::isfinite(v)) std::abort();  // accepted, but the first step is not finite
    const auto* row = reinterpret_cast<const double*>(&sim.last_row());  // doubles only
    for (std::size_t i = 0; i < sizeof(quadsmc::LogRow) / sizeof(double); ++i)
      if (!std::isfinite(row[i])) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sc = quadsmc::scenario;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n--\n");
  const std::string_view text = input.substr(0, split);
  const std::string_view assignment =
      split == std::string_view::npos ? std::string_view() : input.substr(split + 4);
  try {
    toml::table table = sc::ParseScenarioText(text, "fuzz.toml");
    if (!assignment.empty()) sc::ApplyOverrideAssignment(table, assignment);
    sc::Scenario s = sc::ScenarioFromTable(table, "fuzz.toml");
    s.has_sweep_table = false;  // the effective text only notes a [sweep] table in a comment
    const std::string effective = sc::ScenarioToToml(s);
    const sc::Scenario again =
        sc::ScenarioFromTable(sc::ParseScenarioText(effective, "effective.toml"), "effective.toml");
    if (sc::ScenarioToToml(again) != effective) std::abort();  // round trip broken
    FirstStepIsFinite(s);
  } catch (const sc::ScenarioError&) {
    // The expected outcome for invalid input.
  }
  return 0;
}
