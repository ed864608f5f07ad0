#pragma once
/// @file `quadsmc merge DIR... [--out DIR]`: combine the shard folders of one sweep into the
/// single-machine result (docs/sweeps.md "Beyond one machine").

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>
#include <vector>

namespace quadsmc::cli {

struct MergeCommandOptions {
  std::vector<std::string> dirs;  ///< shard output folders
  std::string out_dir;            ///< --out; "" = out/<scenario name>-sweep
  bool no_plot = false;           ///< --no-plot: no figures
  std::string python;             ///< --python for the plotting step
  bool quiet = false;
  bool json = false;
};

/// Adds the `merge` subcommand to the tool, its options bound to `options`.
CLI::App* AddMergeCommand(CLI::App& app, MergeCommandOptions& options);

/// Merges; writes samples.csv, summary.json and sweep.json byte-identical to an unsharded run;
/// prints the summary table, then draws the figures as `quadsmc sweep` does. Returns 0, 2 for
/// folders that do not make up one sweep, 1 for I/O.
int MergeCommand(const MergeCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace quadsmc::cli
