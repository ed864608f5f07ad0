// Tuning throughput against the sweep's, on the same flight: the paper's scenario with SOSMC
// alone, one thread. One iteration = 48 flights: a sweep of 48 samples (disturbance amplitude
// within +-1 %), or a tuning with a budget of 48 evaluations (CMA-ES, population 8, four gains)
// into a fresh folder. Target: evaluations per second at least 0.9x the sweep's flights per
// second, each flight alone as the tuner's candidates fly (the tuner adds little: the
// optimiser's step, the history line, the override). Arg 2 is the sweep in SIMD lanes (its
// default): the candidates of a swarm differ in their gains and cannot share a batch.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "quadsmc/sweep/sweep.hpp"
#include "quadsmc/tune/tuner.hpp"

namespace quadsmc::bench {
namespace {

constexpr int kFlights = 48;

std::string ScenarioText() {
  std::ifstream in(std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios" / "paper.toml");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text = text.substr(0, text.find("[[controllers]]"));
  text += "[[controllers]]\nname = \"sosmc\"\npreset = \"sosmc\"\n";
  text += "\n[sweep]\nsamples = " + std::to_string(kFlights) +
          "\nseed = 1\nbootstrap = 0\n[[sweep.vary]]\nkey = \"disturbance.scale\"\n"
          "distribution = \"relative\"\npercent = 1.0\n";
  text += "\n[tune]\nbudget = " + std::to_string(kFlights) + "\nseed = 1\n";
  for (const char* g : {"alpha.roll", "alpha.pitch", "gamma.roll", "gamma.pitch"})
    text += std::string("[[tune.gain]]\nkey = \"controllers.sosmc.") + g +
            "\"\nmin = 0.0001\nmax = 10.0\nscale = \"log\"\n";
  text += "[[tune.objective]]\nmetric = \"after_disturbance.roll.rmse\"\n";
  return text;
}

void BM_TuneAgainstSweep(benchmark::State& st) {
  const bool tune = st.range(0) == 1;
  const int lanes = st.range(0) == 2 ? 0 : 1;  // the sweep in lanes (auto), or flights alone
  static const std::string text = ScenarioText();
  static const sweep::SweepPlan sweep_plan = sweep::PlanSweep(text, "paper-sosmc.toml");
  static const tune::TunePlan tune_plan = tune::PlanTune(text, "paper-sosmc.toml");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("quadsmc-tune-bench-" + std::to_string(::getpid()));
  std::uint64_t flights = 0;
  for (auto _ : st) {
    st.PauseTiming();
    std::filesystem::remove_all(dir);
    st.ResumeTiming();
    if (tune) {
      tune::TuneOptions o;
      o.out = dir;
      o.threads = 1;
      const tune::TuneOutcome r = tune::RunTune(tune_plan, o);
      flights += r.controllers.front().history.size();
      benchmark::DoNotOptimize(r.tuned_toml.data());
    } else {
      sweep::SweepOptions o;
      o.threads = 1;
      o.lanes = lanes;
      o.out = dir;
      const sweep::SweepOutcome r = sweep::RunSweep(sweep_plan, o);
      flights += r.ran;
      benchmark::DoNotOptimize(r.summary.controllers.data());
    }
  }
  std::filesystem::remove_all(dir);
  st.SetLabel(tune          ? "tune: evaluations (+2 comparison flights)"
              : lanes == 1 ? "sweep: flights alone"
                           : "sweep: flights in lanes");
  st.counters["per_s"] =
      benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TuneAgainstSweep)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("job")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsmc::bench
