#pragma once
/// @file `quadsmc tune FILE [--threads N] [--out DIR] [--set key=value]`: tunes the gains that a
/// scenario's [tune] table frees, every tuned controller with the same budget (docs/tuning.md);
/// with `--slurm DIR`, writes and submits that tuning as one Slurm job (docs/sweeps.md "The
/// tuner").

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace quadsmc::cli {

struct TuneCommandOptions {
  std::string file;
  std::optional<unsigned> threads;     ///< --threads; overrides tune.threads
  std::string lanes = "auto";          ///< --lanes: auto, 1, 2, 4 or 8
  std::string out_dir;                 ///< --out; "" = out/<scenario name>-tune
  std::vector<std::string> overrides;  ///< --set key.path=value (tune.* keys included)
  bool no_plot = false;                ///< --no-plot: no convergence figure
  std::string python;                  ///< --python for the plotting step
  std::string slurm_dir;               ///< --slurm DIR: a Slurm job's folder; "" = tune here
  bool dry_run = false;                ///< --dry-run (with --slurm): write the job, submit nothing
  std::optional<double> flight_seconds;  ///< --flight-seconds (with --slurm); none = measured
  bool quiet = false;                  ///< the tool's --quiet
  bool json = false;                   ///< the tool's --json: tune.json on stdout
};

/// Adds the `tune` subcommand to the tool, its options bound to `options`.
CLI::App* AddTuneCommand(CLI::App& app, TuneCommandOptions& options);

/// Runs (or resumes) the tuning, writes tuned.toml, tune.json and each controller's history.csv,
/// prints the before/after table. Returns 0 when it finished, 2 for a scenario, tune or usage
/// error (nothing written), 1 for an I/O error.
int TuneCommand(const TuneCommandOptions& options, std::ostream& out, std::ostream& err);

/// In a catch block of the tune command: prints the message of the exception in flight and
/// returns its exit code, 2 for a scenario, tune or validation error, 1 for an I/O error;
/// rethrows any other.
int TuneErrorExit(const TuneCommandOptions& options, std::ostream& out, std::ostream& err);

/// `--slurm DIR`: checks everything, measures the cost per flight (unless --flight-seconds),
/// writes DIR's job script and submits it with sbatch (or, with --dry-run, prints the command).
/// Returns 0; 2 for a usage, scenario or tune error, a DIR of another job, or no sbatch without
/// --dry-run (nothing written); 1 for an I/O error or an sbatch that failed.
int TuneSlurmCommand(const TuneCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace quadsmc::cli
