// Sweep throughput: paper flights per second through the whole sweep machinery (draw,
// override, validate, fly every controller without a log, journal append), on 1 and 2 threads.
// One iteration = one sweep of kSamples samples into a fresh folder; flights = samples x 3.
// Targets from the issue: 2 threads >= 1.8x one thread, >= 900 flights/s in total. BM_SweepLanes:
// the same sweep flown in SIMD lanes (docs/performance.md, "Flights in lanes").
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc::bench {
namespace {

constexpr int kSamples = 48;

/// scenarios/paper.toml with a [sweep] that barely perturbs it (disturbance amplitude within
/// +-1 %), so every sample is a paper flight (CSMC leaves the position bound at ~48 s, as in
/// the nominal run); and scenarios/paper-robustness.toml as shipped (many short diverged runs).
const sweep::SweepPlan& Plan(int which) {
  static const sweep::SweepPlan paper = [] {
    const std::filesystem::path file =
        std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios" / "paper.toml";
    std::string text = [&] {
      std::FILE* f = std::fopen(file.c_str(), "rb");
      std::string t;
      char buf[4096];
      for (std::size_t n; f != nullptr && (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
        t.append(buf, n);
      if (f != nullptr) std::fclose(f);
      return t;
    }();
    text += "\n[sweep]\nsamples = " + std::to_string(kSamples) +
            "\nseed = 1\nbootstrap = 0\n[[sweep.vary]]\nkey = \"disturbance.scale\"\n"
            "distribution = \"relative\"\npercent = 1.0\n";
    return sweep::PlanSweep(text, file.string());
  }();
  static const sweep::SweepPlan robust = sweep::PlanSweepFile(
      std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios" / "paper-robustness.toml",
      {"sweep.samples=" + std::to_string(kSamples), "sweep.bootstrap=0"});
  return which == 0 ? paper : robust;
}

/// Sweeps into a fresh folder once per iteration; counts the flights and the steps flown.
void SweepIterations(benchmark::State& st, const sweep::SweepPlan& plan, sweep::SweepOptions o,
                     std::uint64_t& flights, std::uint64_t& steps_done) {
  o.out = std::filesystem::temp_directory_path() /
          ("quadsmc-sweep-bench-" + std::to_string(::getpid()));
  for (auto _ : st) {
    st.PauseTiming();
    std::filesystem::remove_all(o.out);
    st.ResumeTiming();
    const sweep::SweepOutcome r = sweep::RunSweep(plan, o);
    flights += r.ran * plan.layout.controllers.size();
    for (const sweep::SampleResult& s : r.results)
      for (const sweep::RunOutcome& run : s.runs)
        steps_done += static_cast<std::uint64_t>(run.end_time / plan.base.simulation.step + 0.5);
    benchmark::DoNotOptimize(r.summary.controllers.data());
  }
  std::filesystem::remove_all(o.out);
}

void BM_Sweep(benchmark::State& st) {
  const sweep::SweepPlan& plan = Plan(static_cast<int>(st.range(0)));
  sweep::SweepOptions o;
  o.threads = static_cast<unsigned>(st.range(1));
  std::uint64_t flights = 0, steps_done = 0;
  SweepIterations(st, plan, o, flights, steps_done);
  st.SetLabel(std::string(st.range(0) == 0 ? "paper" : "paper-robustness") + ", " +
              std::to_string(o.threads) + " thread" + (o.threads > 1 ? "s" : ""));
  st.counters["flights_per_s"] =
      benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps_done), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"scenario", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The robustness sweep on one thread with every --lanes value (1: every flight alone, the
/// scalar path): the lanes' speed-up is the ratio of flights_per_s in one run.
void BM_SweepLanes(benchmark::State& st) {
  const sweep::SweepPlan& plan = Plan(1);
  sweep::SweepOptions o;
  o.threads = 1;
  o.lanes = static_cast<int>(st.range(0));
  std::uint64_t flights = 0, steps_done = 0;
  SweepIterations(st, plan, o, flights, steps_done);
  st.SetLabel("paper-robustness, 1 thread, " + std::to_string(sweep::EffectiveLanes(o.lanes)) +
              " lanes");
  st.counters["flights_per_s"] =
      benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SweepLanes)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->ArgName("lanes")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsmc::bench
