// `quadsmc run scenarios/paper.toml --no-plot` as a process: three controllers, CSV and
// JSON written to a fresh folder. Wall time per run (manual time: spawn to wait), the child's
// CPU time and its peak resident memory (ru_utime + ru_stime and ru_maxrss of wait4).
#include <benchmark/benchmark.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace quadsmc::bench {
namespace {

#ifdef QUADSMC_CLI_PATH
void BM_CliPaperRun(benchmark::State& st) {
  const std::string source = QUADSMC_SOURCE_DIR;
  const std::string scenario = source + "/scenarios/paper.toml";
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("quadsmc_bench_" + std::to_string(getpid()));
  long max_rss_kib = 0;
  double child_cpu_s = 0.0;
  for (auto _ : st) {
    std::filesystem::remove_all(out);
    std::vector<std::string> args = {QUADSMC_CLI_PATH, "run",   scenario,    "--no-plot",
                                     "--quiet",        "--out", out.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const auto start = std::chrono::steady_clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      st.SkipWithError("cannot start the quadsmc CLI");
      break;
    }
    int status = 0;
    rusage usage{};
    if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) ||
        (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 3)) {  // 3: a run diverged (CSMC)
      st.SkipWithError("quadsmc run failed");
      break;
    }
    const auto stop = std::chrono::steady_clock::now();
    st.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    max_rss_kib = std::max(max_rss_kib, usage.ru_maxrss);  // Linux: KiB
    auto seconds = [](const timeval& tv) {
      return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
    };
    child_cpu_s += seconds(usage.ru_utime) + seconds(usage.ru_stime);
  }
  std::filesystem::remove_all(out);
  st.counters["max_rss_MiB"] = static_cast<double>(max_rss_kib) / 1024.0;
  // The child's user + system CPU per run: what the wall time would be on an idle core (the
  // wall time also counts waiting for a core on a shared machine).
  st.counters["child_cpu_ms"] =
      benchmark::Counter(1e3 * child_cpu_s, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CliPaperRun)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
#endif

}  // namespace
}  // namespace quadsmc::bench
