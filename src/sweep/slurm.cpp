// A sweep as Slurm jobs: settings, estimate, scripts, the job folder (docs/sweeps.md).
#include "quadsmc/sweep/slurm.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;

constexpr const char* kJobManifestName = "slurm.json";
constexpr const char* kJobManifestFormat = "quadsmc-slurm-1";

/// Slack of every time limit: Slurm kills a task at its limit and does not requeue it, so the
/// limit is twice the estimate (a node slower than the one that measured, a noisy neighbour)
/// plus a start-up margin.
constexpr double kTimeFactor = 2.0;
constexpr double kTimeMarginSeconds = 600.0;
/// Memory: twice the estimate, in 64 MiB steps, at least 256 MiB (below that some clusters
/// refuse a job, and the saving is nothing).
constexpr double kMemoryFactor = 2.0;
constexpr std::uint64_t kMemoryStepMib = 64;
constexpr std::uint64_t kMemoryFloorMib = 256;
/// The merge's statistics: the bootstrap's resamples x samples x controllers, about 0.5 s for the
/// 1,000-sample, 1,000-resample, 3-controller study (docs/sweeps.md "Statistics").
constexpr double kMergeSecondsPerResampledSample = 0.5 / (1000.0 * 1000.0 * 3.0);

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::uint64_t Columns(const SweepPlan& plan) {
  const std::string header = plan.layout.Header();
  return static_cast<std::uint64_t>(std::count(header.begin(), header.end(), ',')) + 1;
}

std::string_view HashKey(SlurmJobKind kind) {
  return kind == SlurmJobKind::kSweep ? "sweep_hash" : "tune_hash";
}
/// The job in a sentence: "sweep", "tuning".
std::string_view Noun(SlurmJobKind kind) {
  return kind == SlurmJobKind::kSweep ? "sweep" : "tuning";
}

}  // namespace

std::string SlurmSeconds(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g s", v);
  return buf;
}

std::uint64_t SlurmLimitMinutes(double seconds) {
  return static_cast<std::uint64_t>(std::ceil((kTimeFactor * seconds + kTimeMarginSeconds) / 60.0));
}

std::uint64_t SlurmMemoryMib(double bytes) {
  const double mib = kMemoryFactor * bytes / (1024.0 * 1024.0);
  const auto steps = static_cast<std::uint64_t>(std::ceil(mib / kMemoryStepMib));
  return std::max(kMemoryFloorMib, steps * kMemoryStepMib);
}

std::string SlurmTimeLimitLine(std::uint64_t minutes, std::string_view job) {
  return "Time limit: 2 x the estimate + 10 min, in whole minutes: --time=" + SlurmTime(minutes) +
         " (a " + std::string(job) + " killed at its limit is not requeued)";
}

std::string SlurmMemoryLine(std::uint64_t peak_bytes, std::uint64_t rows, std::uint64_t row_bytes,
                            std::string_view rows_noun, std::string_view file, std::uint64_t mib) {
  return "Memory: 2 x (" + Fixed(static_cast<double>(peak_bytes) / (1024.0 * 1024.0), 1) +
         " MiB peak of the measuring process + " + std::to_string(rows) + " " +
         std::string(rows_noun) + " x " + std::to_string(row_bytes) + " bytes, " +
         std::to_string(kSlurmBytesPerCell) + " per " + std::string(file) + " column), in " +
         std::to_string(kMemoryStepMib) + " MiB steps, at least " +
         std::to_string(kMemoryFloorMib) + " MiB: --mem=" + std::to_string(mib) + "M";
}

std::string SlurmJobName(std::string_view scenario_name) {
  std::string name = "quadsmc-";
  for (const char c : scenario_name)
    name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c
                                                                                            : '-';
  return name;
}

std::string SlurmComment(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += "# " + l + "\n";
  return out;
}

void CheckSlurmSettings(const SlurmSettings& s, const SweepPlan& plan) {
  const auto samples = static_cast<std::int64_t>(plan.spec.samples);
  const std::int64_t max_shards = std::min(samples, kMaxArrayTasks);
  if (s.shards < 1 || s.shards > max_shards)
    throw SweepUsageError("--shards " + std::to_string(s.shards) + ": must be in [1, " +
                          std::to_string(max_shards) + "] (at most one shard per sample, " +
                          std::to_string(samples) + " samples, and at most " +
                          std::to_string(kMaxArrayTasks) +
                          " array tasks, Slurm's default MaxArraySize)");
  if (s.max_running < 1 || s.max_running > s.shards)
    throw SweepUsageError("--max-running " + std::to_string(s.max_running) +
                          ": must be in [1, N] = [1, " + std::to_string(s.shards) +
                          "] (tasks of the array running at once)");
  if (s.cpus_per_task < 1 || s.cpus_per_task > kMaxCpusPerTask)
    throw SweepUsageError("--cpus-per-task " + std::to_string(s.cpus_per_task) +
                          ": must be in [1, " + std::to_string(kMaxCpusPerTask) +
                          "] (the worker threads of each task)");
}

SlurmEstimate EstimateSlurmJobs(const SweepPlan& plan, const SlurmSettings& s,
                                const FlightCost& cost) {
  SlurmEstimate e;
  const auto shards = static_cast<std::uint64_t>(s.shards);
  const auto cpus = static_cast<std::uint64_t>(s.cpus_per_task);
  const std::uint64_t controllers = plan.layout.controllers.size();
  e.samples_per_task = (plan.spec.samples + shards - 1) / shards;
  const std::uint64_t per_thread = (e.samples_per_task + cpus - 1) / cpus;
  e.task_seconds = static_cast<double>(per_thread * controllers) * cost.seconds;
  e.task_minutes = SlurmLimitMinutes(e.task_seconds);
  const std::uint64_t row_bytes = Columns(plan) * kSlurmBytesPerCell;
  const auto peak = static_cast<double>(cost.peak_memory_bytes);
  e.task_mib = SlurmMemoryMib(peak + static_cast<double>(e.samples_per_task * row_bytes));
  e.merge_seconds = static_cast<double>(plan.spec.samples) *
                    static_cast<double>(plan.spec.bootstrap + 1) *
                    static_cast<double>(controllers) * kMergeSecondsPerResampledSample;
  e.merge_minutes = SlurmLimitMinutes(e.merge_seconds);
  e.merge_mib = SlurmMemoryMib(peak + static_cast<double>(plan.spec.samples * row_bytes));

  e.lines = {
      "Estimate per task: " + std::to_string(e.samples_per_task) + " samples on " +
          std::to_string(cpus) + (cpus == 1 ? " thread: " : " threads: ") +
          std::to_string(per_thread) + " samples per thread x " + std::to_string(controllers) +
          " controllers x " + SlurmSeconds(cost.seconds) + " per flight = " +
          SlurmSeconds(e.task_seconds),
      "Cost per flight: " + cost.basis,
      SlurmTimeLimitLine(e.task_minutes, "task"),
      SlurmMemoryLine(cost.peak_memory_bytes, e.samples_per_task, row_bytes, "samples",
                      "samples.csv", e.task_mib),
      "Merge: " + std::to_string(plan.spec.samples) + " samples x " +
          std::to_string(plan.spec.bootstrap) + " bootstrap resamples, about " +
          SlurmSeconds(e.merge_seconds) + ": --time=" + SlurmTime(e.merge_minutes) +
          " --mem=" + std::to_string(e.merge_mib) + "M",
  };
  return e;
}

std::string SlurmTime(std::uint64_t minutes) {
  const std::uint64_t days = minutes / (24 * 60), h = (minutes / 60) % 24, m = minutes % 60;
  char buf[64];
  if (days > 0)
    std::snprintf(buf, sizeof buf, "%llu-%02llu:%02llu:00", static_cast<unsigned long long>(days),
                  static_cast<unsigned long long>(h), static_cast<unsigned long long>(m));
  else
    std::snprintf(buf, sizeof buf, "%02llu:%02llu:00", static_cast<unsigned long long>(h),
                  static_cast<unsigned long long>(m));
  return buf;
}

std::string ShellWord(std::string_view text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("/._-+=:,@").find(c) !=
                                                              std::string_view::npos;
  });
  if (plain) return std::string(text);
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string SlurmPathProblem(const fs::path& dir) {
  const std::string p = dir.string();
  for (const char c : p)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string_view("/._-+=,@").find(c) != std::string_view::npos))
      return "the job folder " + p + " holds '" + std::string(1, c) +
             "': its path may hold only letters, digits and / . _ - + = , @ (it is written into "
             "#SBATCH lines, where Slurm splits at blanks and reads % as a pattern)";
  return "";
}

std::string SlurmArrayScript(const SweepPlan& plan, const SlurmSettings& s,
                             const SlurmEstimate& e, const SlurmPaths& paths) {
  const std::string n = std::to_string(s.shards);
  std::string overrides;
  for (const std::string& o : plan.overrides) overrides += " --set " + ShellWord(o);
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "# The shards of sweep '" << plan.base.name << "' (" << plan.hash
      << ") as a Slurm job array, written by `quadsmc slurm` (docs/sweeps.md).\n"
      << "# Submit with submit.sh beside it (this array, then the merge job after it).\n#\n"
      << "# " << plan.spec.samples << " samples in " << n
      << " shards: task i flies the samples k with k % " << n << " == i, at most "
      << s.max_running << " tasks at once.\n"
      << SlurmComment(e.lines) << "#\n"
      << "# A requeued, pre-empted or resubmitted task resumes from the journal in its shard\n"
      << "# folder. Resubmit a failed or cancelled task I by its index, then let the merge job\n"
      << "# wait for it (afterok on an array with a cancelled task is never satisfied):\n"
      << "#   sbatch --parsable --array=I " << paths.ArrayScript().string() << "\n"
      << "#   " << SlurmRedependCommand("<merge job>", "<new job>", "<array job>") << "\n"
      << "#SBATCH --job-name=" << SlurmJobName(plan.base.name) << "\n"
      << "#SBATCH --array="
      << (s.shards == 1 ? std::string("0")
                        : "0-" + std::to_string(s.shards - 1) + "%" + std::to_string(s.max_running))
      << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=" << s.cpus_per_task << "\n"
      << "#SBATCH --time=" << SlurmTime(e.task_minutes) << "\n"
      << "#SBATCH --mem=" << e.task_mib << "M\n"
      << "#SBATCH --requeue\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --output=" << paths.Logs().string() << "/shard-%a.out\n"
      << "set -euo pipefail\n"
      << "task=${SLURM_ARRAY_TASK_ID:?run it with sbatch: a task of the job array}\n"
      << "exec " << ShellWord(paths.quadsmc.string()) << " sweep "
      << ShellWord(paths.Scenario().string()) << overrides << " --shard \"${task}/" << n
      << "\" --threads \"${SLURM_CPUS_PER_TASK:-" << s.cpus_per_task << "}\" --out "
      << ShellWord(paths.dir.string()) << "/shard-\"${task}\" --no-plot\n";
  return out.str();
}

std::string SlurmMergeScript(const SweepPlan& plan, const SlurmSettings& s,
                             const SlurmEstimate& e, const SlurmPaths& paths) {
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "# The merge of the " << s.shards << " shards of sweep '" << plan.base.name << "' ("
      << plan.hash << ") into\n# " << paths.Merged().string()
      << ", written by `quadsmc slurm` (docs/sweeps.md). Submitted to start once every\n"
      << "# task of the array succeeded (--dependency=afterok); run it again (bash merge.sh, or\n"
      << "# sbatch merge.sh) after resubmitting a failed task. Missing shards are named, exit 2.\n"
      << "#SBATCH --job-name=" << SlurmJobName(plan.base.name) << "-merge\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=1\n"
      << "#SBATCH --time=" << SlurmTime(e.merge_minutes) << "\n"
      << "#SBATCH --mem=" << e.merge_mib << "M\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --output=" << paths.Logs().string() << "/merge.out\n"
      << "set -euo pipefail\n"
      << "shards=()\n"
      << "for ((i = 0; i < " << s.shards << "; i++)); do shards+=("
      << ShellWord(paths.dir.string()) << "/shard-\"${i}\"); done\n"
      << "exec " << ShellWord(paths.quadsmc.string()) << " merge \"${shards[@]}\" --out "
      << ShellWord(paths.Merged().string()) << (s.plot ? "" : " --no-plot") << "\n";
  return out.str();
}

std::vector<std::string> SlurmSubmitCommands(const SlurmPaths& paths) {
  return {"array=$(sbatch --parsable " + ShellWord(paths.ArrayScript().string()) + ")",
          "merge=$(sbatch --parsable --dependency=afterok:${array%%;*} " +
              ShellWord(paths.MergeScript().string()) + ")"};
}

std::string SlurmRedependCommand(std::string_view merge_job, std::string_view new_job,
                                 std::string_view array_job) {
  return "scontrol update jobid=" + std::string(merge_job) + " dependency=afterok:" +
         std::string(new_job) + ",afterany:" + std::string(array_job);
}

std::string SlurmSubmitScript(std::string_view what, std::string_view writer,
                              const std::vector<std::string>& commands, std::string_view report) {
  std::string out = "#!/bin/bash\n# Submits " + std::string(what) + ", written by `" +
                    std::string(writer) + "` (docs/sweeps.md).\nset -euo pipefail\n";
  for (const std::string& c : commands) out += c + "\n";
  return out + "echo \"" + std::string(report) + "\"\n";
}

std::string SlurmSubmitScript(const SweepPlan& plan, const SlurmPaths& paths) {
  return SlurmSubmitScript("the job array of sweep '" + plan.base.name + "' and its merge",
                           "quadsmc slurm", SlurmSubmitCommands(paths),
                           "array job ${array%%;*}, merge job ${merge%%;*}: the merged results "
                           "will be in " +
                               paths.Merged().string());
}

SlurmJob SweepSlurmJob(const SweepPlan& plan, const SlurmSettings& s) {
  return {SlurmJobKind::kSweep, plan.base.name, plan.hash, plan.spec.samples, s.shards};
}

std::string SlurmJobManifestJson(const SlurmJob& job) {
  std::string out = std::string("{\n  \"format\": \"") + kJobManifestFormat +
                    "\",\n  \"scenario\": " + JsonString(job.scenario) + ",\n  \"" +
                    std::string(HashKey(job.kind)) + "\": " + JsonString(job.hash);
  if (job.kind == SlurmJobKind::kSweep)
    out += ",\n  \"samples\": " + std::to_string(job.samples) +
           ",\n  \"shards\": " + std::to_string(job.shards);
  return out + "\n}\n";
}

std::string SlurmJobManifestJson(const SweepPlan& plan, const SlurmSettings& s) {
  return SlurmJobManifestJson(SweepSlurmJob(plan, s));
}

std::string SlurmJobFolderProblem(const fs::path& dir, const SlurmJob& job) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return "";
  if (!fs::is_directory(dir, ec)) return dir.string() + " exists and is not a folder";
  if (fs::is_empty(dir, ec)) return "";
  const fs::path manifest = dir / kJobManifestName;
  const std::string choose = "; choose a new folder for this job";
  std::ifstream in(manifest, std::ios::binary);
  if (!in)
    return dir.string() + " exists and is not the job folder of a `quadsmc slurm` or `quadsmc "
           "tune --slurm` (it holds no " + kJobManifestName + ")" + choose;
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  const auto has_string = [&j](std::string_view key) {
    return j.contains(key) && j[std::string(key)].is_string();
  };
  const SlurmJobKind other =
      job.kind == SlurmJobKind::kSweep ? SlurmJobKind::kTune : SlurmJobKind::kSweep;
  const bool of_other = j.is_object() && has_string(HashKey(other));
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != kJobManifestFormat ||
      !(has_string(HashKey(job.kind)) || of_other) ||
      (job.kind == SlurmJobKind::kSweep && !of_other &&
       !(j.contains("shards") && j["shards"].is_number_unsigned())))
    return manifest.string() + " is not a job manifest of this quadsmc (format " +
           kJobManifestFormat + ")" + choose;
  if (of_other)
    return dir.string() + " is the job folder of a " + std::string(Noun(other)) + "; this is a " +
           std::string(Noun(job.kind)) + choose;
  const std::string hash = j[std::string(HashKey(job.kind))].get<std::string>();
  if (hash != job.hash)
    return dir.string() + " is the job folder of " + std::string(Noun(job.kind)) + " " + hash +
           "; this is " + std::string(Noun(job.kind)) + " " + job.hash + " (another scenario, --set or " +
           (job.kind == SlurmJobKind::kSweep ? "sweep" : "[tune]") + " table)" + choose;
  if (job.kind != SlurmJobKind::kSweep) return "";
  const auto shards = j["shards"].get<std::uint64_t>();
  if (shards != static_cast<std::uint64_t>(job.shards))
    return dir.string() + " is the job folder of this sweep in --shards " +
           std::to_string(shards) + "; --shards " + std::to_string(job.shards) +
           " would not resume its shards: give --shards " + std::to_string(shards) +
           ", or choose a new folder";
  return "";
}

std::string SlurmJobFolderProblem(const fs::path& dir, const SweepPlan& plan,
                                  const SlurmSettings& s) {
  return SlurmJobFolderProblem(dir, SweepSlurmJob(plan, s));
}

std::string ParsableJobId(std::string_view text) {
  const std::size_t end = text.find_first_of(";\n");
  const std::string_view id = text.substr(0, end);
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return "";
  return std::string(id);
}

}  // namespace quadsmc::sweep
