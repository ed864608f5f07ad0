#pragma once
/// @file A sweep as Slurm jobs (docs/sweeps.md "On a Slurm cluster"): the job array of its shards,
/// the merge job that waits for it, the estimate of each task's time and memory, and the job
/// folder that holds them. Pure functions of the plan and the settings, so the scripts are the
/// same bytes for the same inputs and a test can read them without a scheduler.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc::sweep {

/// The most array tasks: Slurm's default MaxArraySize of 1001 allows the indices 0..1000; larger
/// sweeps put more samples in each shard.
inline constexpr std::int64_t kMaxArrayTasks = 1000;
/// The most threads of one task (the bound of `quadsmc sweep --threads`).
inline constexpr std::int64_t kMaxCpusPerTask = 4096;

/// What the user chooses (signed, so that a negative value is reported as itself).
struct SlurmSettings {
  std::int64_t shards = 0;         ///< --shards N: one array task per shard, in [1, min(samples, 1000)]
  std::int64_t max_running = 1;    ///< --max-running M: the array's %M throttle, in [1, N]
  std::int64_t cpus_per_task = 4;  ///< --cpus-per-task C: threads of each task, in [1, 4096]
  bool plot = true;                ///< the merge job draws the figures (false: --no-plot)
};

/// Checks the settings against the plan; throws SweepUsageError naming the option, its value and
/// the allowed range.
void CheckSlurmSettings(const SlurmSettings& settings, const SweepPlan& plan);

/// The cost of one flight (one controller, one sample) and where the number comes from.
struct FlightCost {
  double seconds = 0.0;  ///< wall seconds per flight, > 0
  std::string basis;     ///< "measured: ...", "--flight-seconds"
  std::uint64_t peak_memory_bytes = 0;  ///< peak resident memory of the process that measured
};

/// The time and memory each job asks for, with the arithmetic in words.
struct SlurmEstimate {
  std::uint64_t samples_per_task = 0;  ///< the largest shard: ceil(samples / N)
  double task_seconds = 0.0;           ///< samples_per_task x controllers x flight / C
  std::uint64_t task_minutes = 0;      ///< --time of a task: 2 x task_seconds + 10 min, whole minutes
  std::uint64_t task_mib = 0;          ///< --mem of a task
  double merge_seconds = 0.0;          ///< the merge's statistics (the bootstrap dominates)
  std::uint64_t merge_minutes = 0;     ///< --time of the merge job
  std::uint64_t merge_mib = 0;         ///< --mem of the merge job
  std::vector<std::string> lines;      ///< the estimate and its basis, one sentence a line
};

/// Estimates a task's and the merge's time and memory (docs/sweeps.md "Time and memory").
SlurmEstimate EstimateSlurmJobs(const SweepPlan& plan, const SlurmSettings& settings,
                                const FlightCost& cost);

/// Bytes a row of a results file takes in memory, per column: a number is at most 24 characters
/// in shortest round-trip form; the row is held as text and parsed, about four copies at the
/// peak.
inline constexpr std::uint64_t kSlurmBytesPerCell = 4 * 24;
/// The --time of a job estimated to take `seconds`: 2 x the estimate + 10 min, whole minutes
/// (Slurm kills a job at its limit and does not requeue it).
std::uint64_t SlurmLimitMinutes(double seconds);
/// The --mem of a job estimated to peak at `bytes`: twice it, in 64 MiB steps, at least 256 MiB.
std::uint64_t SlurmMemoryMib(double bytes);
/// The estimate's sentence for a time limit, `job` naming what is killed ("task", "job").
std::string SlurmTimeLimitLine(std::uint64_t minutes, std::string_view job);
/// The estimate's sentence for a memory request: the measured peak plus `rows` rows of `file`
/// (`row_bytes` each, `rows_noun` naming them: "samples").
std::string SlurmMemoryLine(std::uint64_t peak_bytes, std::uint64_t rows, std::uint64_t row_bytes,
                            std::string_view rows_noun, std::string_view file,
                            std::uint64_t mib);
/// Three significant digits and a unit, for a cost that may be milliseconds or minutes.
std::string SlurmSeconds(double seconds);
/// A job name Slurm shows in squeue: "quadsmc-" and the scenario name, letters, digits, '.', '_'
/// and '-' only.
std::string SlurmJobName(std::string_view scenario_name);
/// The lines as shell comments, one "# " line each.
std::string SlurmComment(const std::vector<std::string>& lines);

/// A Slurm time limit: "HH:MM:00", or "D-HH:MM:00" from one day on.
std::string SlurmTime(std::uint64_t minutes);

/// `text` as one word of a POSIX shell, in single quotes where needed.
std::string ShellWord(std::string_view text);

/// The absolute paths the scripts name (a cluster job runs in another folder, on another node).
struct SlurmPaths {
  std::filesystem::path quadsmc;  ///< the quadsmc binary
  std::filesystem::path dir;      ///< the job folder
  std::filesystem::path Scenario() const { return dir / "scenario.toml"; }
  std::filesystem::path ArrayScript() const { return dir / "sweep-array.sh"; }
  std::filesystem::path MergeScript() const { return dir / "merge.sh"; }
  std::filesystem::path TuneScript() const { return dir / "tune.sh"; }
  std::filesystem::path SubmitScript() const { return dir / "submit.sh"; }
  std::filesystem::path Logs() const { return dir / "logs"; }
  std::filesystem::path Merged() const { return dir / "merged"; }
  std::filesystem::path Tuned() const { return dir / "tune"; }  ///< a tuning's --out
  std::filesystem::path ShardDir(std::uint64_t i) const {
    return dir / ("shard-" + std::to_string(i));
  }
};

/// Why `dir` cannot be a job folder's path (it is written into #SBATCH lines, where Slurm reads
/// '%' as a pattern and splits at blanks), or "".
std::string SlurmPathProblem(const std::filesystem::path& dir);

/// The job array: task i runs `quadsmc sweep DIR/scenario.toml --shard i/N --out DIR/shard-i`.
std::string SlurmArrayScript(const SweepPlan& plan, const SlurmSettings& settings,
                             const SlurmEstimate& estimate, const SlurmPaths& paths);
/// The merge job: `quadsmc merge DIR/shard-0 ... DIR/shard-(N-1) --out DIR/merged`.
std::string SlurmMergeScript(const SweepPlan& plan, const SlurmSettings& settings,
                             const SlurmEstimate& estimate, const SlurmPaths& paths);
/// The commands that submit both, the merge after every task succeeded (afterok), one a line.
std::vector<std::string> SlurmSubmitCommands(const SlurmPaths& paths);
/// After resubmitting a failed or cancelled task as `new_job`: makes the merge job wait for it
/// and for the end of the rest of the array (afterok on an array with a cancelled task is never
/// satisfied, so the merge job would wait forever).
std::string SlurmRedependCommand(std::string_view merge_job, std::string_view new_job,
                                 std::string_view array_job);
/// submit.sh: those commands as a script that prints the two job ids.
std::string SlurmSubmitScript(const SweepPlan& plan, const SlurmPaths& paths);
/// A submit.sh: a header naming `what` it submits, the commands, then `echo "<report>"` (the
/// report may name the shell variables the commands set).
std::string SlurmSubmitScript(std::string_view what, std::string_view writer,
                              const std::vector<std::string>& commands, std::string_view report);

/// What a job folder holds: a sweep's job array (and merge) or a tuning's one job.
enum class SlurmJobKind { kSweep, kTune };

/// What makes a folder the job folder of one job: its kind, its scenario's name, the hash of
/// the sweep or tuning, and a sweep's sample and shard counts.
struct SlurmJob {
  SlurmJobKind kind = SlurmJobKind::kSweep;
  std::string scenario;
  std::string hash;
  std::uint64_t samples = 0;  ///< a sweep's samples (0 for a tuning)
  std::int64_t shards = 0;    ///< a sweep's --shards (0 for a tuning)
};
SlurmJob SweepSlurmJob(const SweepPlan& plan, const SlurmSettings& settings);

/// slurm.json: what makes a folder the job folder of one sweep in N shards, or of one tuning.
std::string SlurmJobManifestJson(const SlurmJob& job);
std::string SlurmJobManifestJson(const SweepPlan& plan, const SlurmSettings& settings);
/// Why `dir` may not receive this job ("" when it may): it exists and is not a folder, or is a
/// non-empty folder that is not the job folder of this job (a sweep: in this many shards). A
/// rerun into the folder of the same job is allowed: a sweep's tasks resume from their
/// journals, a tuning from its histories.
std::string SlurmJobFolderProblem(const std::filesystem::path& dir, const SlurmJob& job);
std::string SlurmJobFolderProblem(const std::filesystem::path& dir, const SweepPlan& plan,
                                  const SlurmSettings& settings);

/// The array job id of `sbatch --parsable` output ("123" or "123;cluster", a newline after it);
/// "" when it is not one.
std::string ParsableJobId(std::string_view sbatch_output);

}  // namespace quadsmc::sweep
