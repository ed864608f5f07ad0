#pragma once
/// @file `quadsmc sweep FILE [--threads N] [--shard i/N] [--out DIR]`: a Monte Carlo sweep of a
/// scenario's [sweep] table (docs/sweeps.md).

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>
#include <vector>

namespace quadsmc::cli {

struct SweepCommandOptions {
  std::string file;
  unsigned threads = 0;                ///< --threads; 0 = every core
  std::string lanes = "auto";          ///< --lanes: auto, 1, 2, 4 or 8
  std::string shard = "0/1";           ///< --shard i/N
  std::string out_dir;                 ///< --out; "" = out/<scenario name>-sweep[/shard-i-of-N]
  std::vector<std::string> overrides;  ///< --set key.path=value (sweep.* keys included)
  bool fsync = false;                  ///< --fsync: fsync the journal after every sample
  bool no_plot = false;                ///< --no-plot: no figures
  std::string python;                  ///< --python for the plotting step
  bool quiet = false;                  ///< the tool's --quiet
  bool json = false;                   ///< the tool's --json: summary.json on stdout
};

/// Adds the `sweep` subcommand to the tool, its options bound to `options`.
CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& options);

/// Runs (or resumes) the sweep, writes samples.csv, summary.json, sweep.json (and the journal),
/// prints the summary table, then draws the figures (figures/, unless --no-plot or
/// `[output] plot = false`). Returns 0 when the sweep finished (divergences are results of a
/// sweep, counted in the table), 2 for a scenario, sweep or usage error, 1 for an I/O error.
int SweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace quadsmc::cli
