#pragma once
/// @file The plotting step: `quadsmc run`, `quadsmc sweep`, `quadsmc merge` and
/// `quadsmc plot OUTDIR` call tools/plot/quadsmc_plot.py with a Python that can import
/// matplotlib. The script tells a run folder from a sweep folder itself.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace quadsmc::cli {

struct PlotOutcome {
  enum class Status {
    kWritten,        ///< figures and report written
    kNoInterpreter,  ///< no Python found (or the script is missing): figures skipped
    kNoMatplotlib,   ///< the script ran without matplotlib: report written, no figures
    kFailed,         ///< the script failed (its exit code in `exit_code`)
  };
  Status status = Status::kWritten;
  int exit_code = 0;
  std::string python;   ///< the interpreter used or tried
  std::string message;  ///< one line for the terminal
};

/// The interpreter in force: `python_option` (--python), else $QUADSMC_PYTHON, else the one
/// found at configure time (cmake/QuadsmcPlotPython.cmake); "" when none.
std::string PlotPython(const std::string& python_option);
/// The plotting script: $QUADSMC_PLOT_SCRIPT, else the configure-time path.
std::string PlotScript();

/// Runs `PYTHON SCRIPT OUTDIR [--quiet]` (no shell) and classifies the result.
PlotOutcome RunPlotStep(const std::filesystem::path& outdir, const std::string& python_option,
                        bool quiet);

/// Adds --no-plot and --python to a command that writes an output folder (run, sweep, merge).
void AddPlotOptions(CLI::App& command, bool& no_plot, std::string& python);

/// The plotting step at the end of a command that wrote `outdir`: nothing when !enabled
/// (--no-plot, or `[output] plot = false`), else RunPlotStep, its message on `err` (unless
/// `quiet`, but always when it failed). Returns the figures' state for a --json summary:
/// "disabled", "written", "skipped" (no Python or no matplotlib) or "failed". Never changes the
/// command's exit code: the outputs are written either way.
std::string PlotOutputFolder(const std::filesystem::path& outdir, bool enabled,
                             const std::string& python_option, bool quiet, bool json,
                             std::ostream& err);

}  // namespace quadsmc::cli
