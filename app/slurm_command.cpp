// `quadsmc slurm`: a sweep's shards as a Slurm job array plus its merge job (docs/sweeps.md).
#include "slurm_command.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "output_writers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/sweep/slurm.hpp"
#include "quadsmc/sweep/sweep.hpp"
#include "slurm_job.hpp"

namespace quadsmc::cli {
namespace {

namespace fs = std::filesystem;

/// The cost per flight: given, or measured by flying the first samples of the sweep here.
sweep::FlightCost SweepFlightCost(const sweep::SweepPlan& plan, const SlurmCommandOptions& o,
                                  std::ostream& err) {
  const std::uint64_t n = std::min<std::uint64_t>(kSlurmProbeFlights, plan.spec.samples);
  return MeasureFlightCost(
      o.flight_seconds_given ? std::optional<double>(o.flight_seconds) : std::nullopt,
      n * plan.layout.controllers.size(),
      "samples 0" + (n > 1 ? " to " + std::to_string(n - 1) : std::string()),
      [&] {
        for (std::uint64_t k = 0; k < n; ++k) sweep::RunSample(plan, k);
      },
      o.quiet || o.json, "slurm", err);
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
    if (o.flight_seconds_given)
      if (const std::string p = FlightSecondsProblem(o.flight_seconds); !p.empty())
        return fail("slurm: " + p, 2);
    const SlurmJobSetup setup =
        CheckSlurmJob(o.dir, sweep::SweepSlurmJob(plan, settings), o.dry_run, "slurm");
    if (!setup.problem.empty()) return fail(setup.problem, setup.code);
    const sweep::SlurmPaths& paths = setup.paths;
    const std::optional<fs::path>& sbatch = setup.sbatch;

    const sweep::FlightCost cost = SweepFlightCost(plan, o, err);
    const sweep::SlurmEstimate estimate = sweep::EstimateSlurmJobs(plan, settings, cost);

    std::error_code ec;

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
          << JoinLines(estimate.lines, "  ");
    std::string array_id, merge_id;
    if (o.dry_run) {
      if (!o.quiet && !o.json)
        out << "Dry run: nothing submitted. To submit (or: bash " << paths.SubmitScript().string()
            << "):\n"
            << JoinLines(commands, "  ") << "The merged results will be in " << merged << "\n";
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
