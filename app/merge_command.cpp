// `quadsmc merge`: shard folders -> the single-machine sweep result (docs/sweeps.md).
#include "merge_command.hpp"

#include <filesystem>
#include <iostream>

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
      "Exit codes: 0 merged; 2 the folders are not the complete, disjoint shards of one sweep; "
      "1 anything else (an I/O error, for instance).");
  return cmd;
}

int MergeCommand(const MergeCommandOptions& o, std::ostream& out, std::ostream& err) {
  try {
    std::vector<std::filesystem::path> dirs(o.dirs.begin(), o.dirs.end());
    const sweep::SweepPlan plan = sweep::ReadSweepPlan(dirs.front());
    const std::filesystem::path target = o.out_dir.empty()
                                             ? sweep::DefaultSweepDirectory(plan, sweep::Shard{})
                                             : std::filesystem::path(o.out_dir);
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
    err << "quadsmc: merge: " << e.what() << "\n";
    return 2;
  } catch (const sweep::SweepUsageError& e) {
    err << "quadsmc: " << e.what() << "\n";
    return 2;
  } catch (const sweep::SweepIoError& e) {
    err << "quadsmc: merge: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace quadsmc::cli
