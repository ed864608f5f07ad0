// `quadsmc merge`: shard folders -> the single-machine sweep result (docs/sweeps.md).
#include "merge_command.hpp"

#include <filesystem>
#include <iostream>

#include "output_writers.hpp"
#include "plot_step.hpp"
#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc::cli {

CLI::App* AddMergeCommand(CLI::App& app, MergeCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Combine the output folders of the shards of one sweep (quadsmc sweep --shard i/N) "
      "into the result one machine would have written.");
  cmd->add_option("DIR", o.dirs, "shard output folders (each with sweep.json and samples.csv)")
      ->required();
  cmd->add_option("-o,--out", o.out_dir, "output folder (default out/<scenario name>-sweep)");
  AddPlotOptions(*cmd, o.no_plot, o.python);
  cmd->footer(
      "Exit codes: 0 merged; 2 the folders are not the complete, disjoint shards of one sweep, "
      "or --out is one of them, a run's folder or one that cannot be written; 1 anything else "
      "(an I/O error, out of memory).");
  return cmd;
}

/// Why `target` may not receive the merge of `dirs`, or "": it is one of the shard folders (the
/// merged files would overwrite that shard's and sit beside its journal), holds a sweep's
/// journal, belongs to a run, or cannot be written.
std::string MergeTargetProblem(const std::vector<std::filesystem::path>& dirs,
                               const std::filesystem::path& target) {
  std::error_code ec;
  for (const std::filesystem::path& d : dirs)
    if (std::filesystem::equivalent(d, target, ec))
      return "merge: --out " + target.string() + " is one of the shard folders (" + d.string() +
             "); merge into a folder of its own";
  if (std::filesystem::exists(target / "journal.csv", ec))
    return "merge: --out " + target.string() +
           " holds the journal.csv of a sweep run there; merge into a folder of its own";
  if (auto problem = OutputFolderProblem(target)) return "merge: " + *problem;
  if (std::string foreign = ForeignFolderProblem(target, FolderKind::kSweep); !foreign.empty())
    return "merge: " + foreign;
  return "";
}

int MergeCommand(const MergeCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  try {
    std::vector<std::filesystem::path> dirs(o.dirs.begin(), o.dirs.end());
    sweep::CheckShardFoldersFinished(dirs);  // every unfinished one named, not only the first
    const sweep::SweepPlan plan = sweep::ReadSweepPlan(dirs.front());
    const std::filesystem::path target = o.out_dir.empty()
                                             ? sweep::DefaultSweepDirectory(plan, sweep::Shard{})
                                             : std::filesystem::path(o.out_dir);
    if (const std::string problem = MergeTargetProblem(dirs, target); !problem.empty())
      return fail(problem, 2);
    if (std::filesystem::is_directory(target)) scenario::RemoveStaleTemporaries(target);
    const sweep::SweepOutcome r = sweep::MergeSweeps(dirs, target);
    if (o.json) {
      out << sweep::SummaryJson(r.summary, plan.spec);
    } else if (!o.quiet) {
      out << sweep::SummaryTable(r.summary, plan.spec) << "\nMerged " << dirs.size() << " folders ("
          << r.results.size() << " samples) into " << target.string()
          << "/{samples.csv, summary.json, sweep.json}\n";
    }
    out.flush();
    PlotOutputFolder(target, !o.no_plot && plan.base.output.plot, o.python, o.quiet, o.json, err);
    return 0;
  } catch (const scenario::ScenarioError& e) {
    return fail(std::string("merge: ") + e.what(), 2);
  } catch (const sweep::SweepUsageError& e) {
    return fail(e.what(), 2);
  } catch (const sweep::SweepIoError& e) {
    return fail(std::string("merge: ") + e.what(), 1);
  }
}

}  // namespace quadsmc::cli
