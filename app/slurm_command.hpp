#pragma once
/// @file `quadsmc slurm FILE DIR --shards N`: a sweep as a Slurm job array of its shards and a
/// merge job that waits for it, written into DIR and submitted (docs/sweeps.md "On a Slurm
/// cluster").

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace quadsmc::cli {

struct SlurmCommandOptions {
  std::string file;
  std::string dir;                     ///< the job folder
  std::int64_t shards = 0;             ///< --shards N (required)
  std::int64_t max_running = 0;        ///< --max-running M, when max_running_given
  bool max_running_given = false;
  std::int64_t cpus_per_task = 4;      ///< --cpus-per-task C
  double flight_seconds = 0.0;         ///< --flight-seconds; 0 = measured here
  bool flight_seconds_given = false;
  std::vector<std::string> overrides;  ///< --set key.path=value (sweep.* keys included)
  bool no_plot = false;                ///< --no-plot: the merge job draws no figures
  bool dry_run = false;                ///< --dry-run: write the scripts, print the commands
  bool quiet = false;                  ///< the tool's --quiet
  bool json = false;                   ///< the tool's --json
};

/// Adds the `slurm` subcommand to the tool, its options bound to `options`.
CLI::App* AddSlurmCommand(CLI::App& app, SlurmCommandOptions& options);

/// Checks everything, measures the cost per flight (unless --flight-seconds), writes DIR's
/// scripts and submits them with sbatch (or, with --dry-run, prints the commands). Returns 0; 2
/// for a usage, scenario or sweep error, a DIR of another job, or no sbatch without --dry-run
/// (nothing written); 1 for an I/O error or an sbatch that failed.
int SlurmCommand(const SlurmCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace quadsmc::cli
