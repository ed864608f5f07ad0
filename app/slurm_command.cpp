// `quadsmc slurm`: a sweep's shards as a Slurm job array plus its merge job (docs/sweeps.md).
#include "slurm_command.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "output_writers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/sweep/slurm.hpp"
#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc::cli {
namespace {

namespace fs = std::filesystem;

/// Samples flown to measure the cost per flight: two, so one unusual flight (a divergence ends
/// early) weighs half.
constexpr std::uint64_t kProbeSamples = 2;

/// The executable `name` on $PATH, or nullopt.
std::optional<fs::path> OnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view rest(path);
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string_view entry = rest.substr(0, colon);
    if (!entry.empty()) {
      const fs::path candidate = fs::path(entry) / name;
      if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate))
        return candidate;
    }
    if (colon == std::string_view::npos) return std::nullopt;
    rest.remove_prefix(colon + 1);
  }
}

struct Captured {
  int code = 0;  ///< exit status; 128 + signal; 127 when it could not be started
  std::string out;
};

/// Runs `argv` (no shell: every path is one argument), its stdout captured, its stderr the
/// tool's own (sbatch's messages reach the user unchanged).
Captured RunCapturing(const std::vector<std::string>& argv) {
  Captured c;
  int fds[2];
  if (::pipe(fds) != 0) return {127, ""};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {127, ""};
  }
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    c.out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.code = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
  return c;
}

/// Peak resident memory of this process so far (getrusage reports KiB on Linux).
std::uint64_t PeakMemoryBytes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;
}

/// The cost per flight: given, or measured by flying the first samples of the sweep here.
sweep::FlightCost MeasureFlightCost(const sweep::SweepPlan& plan, const SlurmCommandOptions& o,
                                    std::ostream& err) {
  sweep::FlightCost cost;
  if (o.flight_seconds_given) {
    cost.seconds = o.flight_seconds;
    cost.basis = "given (--flight-seconds)";
  } else {
    const std::uint64_t n = std::min<std::uint64_t>(kProbeSamples, plan.spec.samples);
    if (!o.quiet && !o.json)
      err << "quadsmc: slurm: flying " << n << (n == 1 ? " sample" : " samples")
          << " here to measure the cost per flight (--flight-seconds skips it)\n";
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < n; ++k) sweep::RunSample(plan, k);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::uint64_t flights = n * plan.layout.controllers.size();
    cost.seconds = std::max(s / static_cast<double>(flights), 1e-6);
    cost.basis = "measured here, " + std::to_string(flights) + " flights (samples 0" +
                 (n > 1 ? " to " + std::to_string(n - 1) : std::string()) +
                 ") on one thread; a diverged flight ends early and a cluster node may be "
                 "slower: --flight-seconds sets it";
  }
  cost.peak_memory_bytes = PeakMemoryBytes();
  return cost;
}

std::string Join(const std::vector<std::string>& lines, const std::string& indent) {
  std::string out;
  for (const std::string& l : lines) out += indent + l + "\n";
  return out;
}

}  // namespace

CLI::App* AddSlurmCommand(CLI::App& app, SlurmCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "slurm",
      "Run a sweep on a Slurm cluster: write into DIR a job array (one task per shard, each "
      "resuming from its journal when requeued) and a merge job that waits for it, and submit "
      "both with sbatch.");
  cmd->add_option("FILE", o.file, "scenario file with a [sweep] table (docs/sweeps.md)")
      ->required();
  cmd->add_option("DIR", o.dir,
                  "job folder: scripts, logs/, shard-<i>/, merged/ (new, empty, or this job's)")
      ->required();
  cmd->add_option("-n,--shards", o.shards, "N: array tasks, one shard each, in [1, min(samples, "
                                           "1000)]")
      ->required();
  cmd->add_option("-m,--max-running", o.max_running,
                  "M: tasks running at once (the array's %M), in [1, N]; default N")
      ->each([&o](const std::string&) { o.max_running_given = true; });
  cmd->add_option("-c,--cpus-per-task", o.cpus_per_task,
                  "threads of each task, in [1, 4096]; default 4");
  cmd->add_option("--flight-seconds", o.flight_seconds,
                  "wall seconds of one flight on a cluster node, > 0 (default: measured here by "
                  "flying 2 samples)")
      ->each([&o](const std::string&) { o.flight_seconds_given = true; });
  cmd->add_option("-s,--set", o.overrides,
                  "override a scenario or sweep key: key.path=value (repeatable; passed to every "
                  "task)");
  cmd->add_flag("--no-plot", o.no_plot, "the merge job draws no figures");
  cmd->add_flag("--dry-run", o.dry_run, "write the scripts and print the sbatch commands; submit "
                                        "nothing");
  cmd->footer(
      "Exit codes: 0 written and submitted (--dry-run: written); 2 usage, scenario or sweep "
      "error, a DIR that is not this job's folder, or no sbatch on PATH without --dry-run "
      "(nothing written); 1 anything else (an I/O error, sbatch refused the job).");
  return cmd;
}

int SlurmCommand(const SlurmCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  try {
    const sweep::SweepPlan plan = sweep::PlanSweepFile(o.file, o.overrides);
    const sweep::SlurmSettings settings{o.shards, o.max_running_given ? o.max_running : o.shards,
                                        o.cpus_per_task, !o.no_plot};
    sweep::CheckSlurmSettings(settings, plan);
    if (o.flight_seconds_given && !(std::isfinite(o.flight_seconds) && o.flight_seconds > 0))
      return fail("slurm: --flight-seconds " + ShortestDouble(o.flight_seconds) +
                      ": must be finite and > 0 (wall seconds of one flight)",
                  2);
    sweep::SlurmPaths paths;
    paths.dir = fs::absolute(o.dir).lexically_normal();
    if (!paths.dir.has_filename()) paths.dir = paths.dir.parent_path();  // "DIR/"
    if (const std::string p = sweep::SlurmPathProblem(paths.dir); !p.empty())
      return fail("slurm: DIR: " + p, 2);
    if (auto problem = OutputFolderProblem(paths.dir)) return fail("slurm: " + *problem, 2);
    if (const std::string p = sweep::SlurmJobFolderProblem(paths.dir, plan, settings); !p.empty())
      return fail("slurm: " + p, 2);
    const std::optional<fs::path> sbatch = OnPath("sbatch");
    if (!o.dry_run && !sbatch)
      return fail(
          "slurm: sbatch is not on PATH (no Slurm client here): nothing written; --dry-run "
          "writes the scripts and prints the commands to submit them where Slurm is",
          2);
    std::error_code ec;
    paths.quadsmc = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return fail("slurm: cannot find this quadsmc binary (/proc/self/exe): " +
                            ec.message(), 1);

    const sweep::FlightCost cost = MeasureFlightCost(plan, o, err);
    const sweep::SlurmEstimate estimate = sweep::EstimateSlurmJobs(plan, settings, cost);

    fs::create_directories(paths.Logs(), ec);
    if (ec) return fail("slurm: cannot create " + paths.Logs().string() + ": " + ec.message(), 1);
    scenario::RemoveStaleTemporaries(paths.dir);
    // The scenario is copied: the tasks read the same text whenever they start, whatever
    // happens to FILE after submission.
    WriteFileAtomically(paths.dir, "scenario.toml", plan.source_text);
    WriteFileAtomically(paths.dir, paths.ArrayScript().filename().string(),
                        sweep::SlurmArrayScript(plan, settings, estimate, paths));
    WriteFileAtomically(paths.dir, paths.MergeScript().filename().string(),
                        sweep::SlurmMergeScript(plan, settings, estimate, paths));
    WriteFileAtomically(paths.dir, paths.SubmitScript().filename().string(),
                        sweep::SlurmSubmitScript(plan, paths));
    WriteFileAtomically(paths.dir, "slurm.json", sweep::SlurmJobManifestJson(plan, settings));

    const std::vector<std::string> commands = sweep::SlurmSubmitCommands(paths);
    const std::string merged = paths.Merged().string() + "/{samples.csv, summary.json, sweep.json}";
    if (!o.quiet && !o.json)
      out << "Wrote " << paths.dir.string()
          << "/{sweep-array.sh, merge.sh, submit.sh, scenario.toml, slurm.json}: sweep '"
          << plan.base.name << "' (" << plan.hash << "), " << plan.spec.samples << " samples in "
          << settings.shards << " shards, at most " << settings.max_running << " at once\n"
          << Join(estimate.lines, "  ");
    std::string array_id, merge_id;
    if (o.dry_run) {
      if (!o.quiet && !o.json)
        out << "Dry run: nothing submitted. To submit (or: bash " << paths.SubmitScript().string()
            << "):\n"
            << Join(commands, "  ") << "The merged results will be in " << merged << "\n";
    } else {
      const Captured a = RunCapturing({sbatch->string(), "--parsable", paths.ArrayScript().string()});
      array_id = sweep::ParsableJobId(a.out);
      if (a.code != 0 || array_id.empty())
        return fail("slurm: sbatch refused the job array (exit " + std::to_string(a.code) +
                        (a.out.empty() ? std::string() : ", it printed '" + a.out + "'") +
                        "); nothing submitted; the scripts are in " + paths.dir.string(),
                    1);
      const Captured m = RunCapturing({sbatch->string(), "--parsable",
                                       "--dependency=afterok:" + array_id,
                                       paths.MergeScript().string()});
      merge_id = sweep::ParsableJobId(m.out);
      if (m.code != 0 || merge_id.empty())
        return fail("slurm: the job array is job " + array_id +
                        ", but sbatch refused the merge job (exit " + std::to_string(m.code) +
                        "); submit it with: sbatch --dependency=afterok:" + array_id + " " +
                        paths.MergeScript().string(),
                    1);
      if (!o.quiet && !o.json)
        out << "Submitted the job array as job " << array_id << " and the merge as job "
            << merge_id << " (it starts once every task succeeded).\n"
            << "The merged results will be in " << merged << "; logs in "
            << paths.Logs().string() << "/\n"
            << "A failed or cancelled task I: sbatch --parsable --array=I "
            << paths.ArrayScript().string() << " (it resumes from its journal), then "
            << sweep::SlurmRedependCommand(merge_id, "<its job id>", array_id) << "\n";
    }
    if (o.json) {
      nlohmann::json j = {{"dir", paths.dir.string()},
                          {"array_script", paths.ArrayScript().string()},
                          {"merge_script", paths.MergeScript().string()},
                          {"submit_script", paths.SubmitScript().string()},
                          {"merged", paths.Merged().string()},
                          {"shards", settings.shards},
                          {"max_running", settings.max_running},
                          {"cpus_per_task", settings.cpus_per_task},
                          {"flight_seconds", cost.seconds},
                          {"task_time", sweep::SlurmTime(estimate.task_minutes)},
                          {"task_mem_mib", estimate.task_mib},
                          {"estimate", estimate.lines},
                          {"submitted", !o.dry_run},
                          {"commands", commands}};
      if (!o.dry_run) {
        j["array_job"] = array_id;
        j["merge_job"] = merge_id;
      }
      out << j.dump(2) << "\n";
    }
    return 0;
  } catch (const scenario::ScenarioError& e) {
    return fail(e.what(), 2);
  } catch (const sweep::SweepUsageError& e) {
    return fail(std::string("slurm: ") + e.what(), 2);
  } catch (const ValidationError& e) {
    return fail(o.file + ": error: " + e.what(), 2);
  } catch (const sweep::SweepIoError& e) {
    return fail(std::string("slurm: ") + e.what(), 1);
  }
}

}  // namespace quadsmc::cli
