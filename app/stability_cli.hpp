#pragma once
/// @file The `quadsmc stability` subcommand: its options (the analysis's numeric settings, each
/// with its allowed range, shown in --help) and the command (docs/stability.md, "Options").

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>
#include <vector>

#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc::cli {

struct StabilityCommandOptions {
  std::string file;
  std::vector<std::string> overrides;  ///< --set key.path=value
  /// The analysis settings, bound to the options (--horizon, --tolerance-x1, ...); the library's
  /// defaults unless given.
  stability::StabilityOptions analysis;
  /// --integrator, the reduced runs' integrator (AddStabilityCommand sets the library's default).
  std::string integrator;
  /// --reduced-form (docs/model.md §13 item 28; AddStabilityCommand sets the library's default).
  std::string reduced_form;
  bool no_closed_loop = false;  ///< --no-closed-loop
  bool json = false;            ///< the tool's --json
};

/// Adds the `stability` subcommand to the tool, its options bound to `options`. A number outside
/// its range is a usage error naming the option and the range (exit 2).
CLI::App* AddStabilityCommand(CLI::App& app, StabilityCommandOptions& options);

/// Loads the scenario and writes the analysis (tables, or JSON with options.json). Returns 0; 2
/// for a scenario error or options that contradict each other (--min-step above --step).
int StabilityCommand(const StabilityCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace quadsmc::cli
