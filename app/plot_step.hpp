#pragma once
/// @file The plotting step: `quadsmc run`, `quadsmc sweep`, `quadsmc merge` and
/// `quadsmc plot OUTDIR` call tools/plot/quadsmc_plot.py with a Python that can import
/// numpy (matplotlib only for static figures, --formats). The script tells a run folder from a
/// sweep folder itself. Before it runs, the run's CSV files are converted to binary .npy copies
/// in a temporary folder (parsing 35 MB of decimal text takes numpy seconds, C++ a tenth of
/// that: docs/performance.md, "The interactive report"); the script reads those when given.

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

/// "" when `text` is a valid --formats value (scenario::IsFigureFormatList, as `[output]
/// formats`), else why it is not.
std::string CheckFigureFormats(const std::string& text);

/// Runs `PYTHON SCRIPT OUTDIR [--formats F] [--quiet]` (no shell) and classifies the result.
/// `formats` "" leaves the script's default (a run folder: report.html only; a sweep: png).
PlotOutcome RunPlotStep(const std::filesystem::path& outdir, const std::string& python_option,
                        bool quiet, const std::string& formats = "");

/// Adds --no-plot, --python and --formats to a command that writes an output folder (run,
/// sweep, merge). --formats is kept by this module (PlotFormatsOption) so that every such
/// command gets it from this one call.
void AddPlotOptions(CLI::App& command, bool& no_plot, std::string& python);
/// Adds --formats alone (`quadsmc plot`).
void AddFormatsOption(CLI::App& command);
/// The --formats value given on the command line ("" when none): one command runs per process.
const std::string& PlotFormatsOption();

/// The plotting step at the end of a command that wrote `outdir`: nothing when !enabled
/// (--no-plot, or `[output] plot = false`), else RunPlotStep, its message on `err` (unless
/// `quiet`, but always when it failed). Returns the figures' state for a --json summary:
/// "disabled", "written", "skipped" (no Python or no matplotlib) or "failed". Never changes the
/// command's exit code: the outputs are written either way. The figure formats are --formats
/// when given, else `scenario_formats` (`[output] formats`; "" for the script's default).
std::string PlotOutputFolder(const std::filesystem::path& outdir, bool enabled,
                             const std::string& python_option, bool quiet, bool json,
                             std::ostream& err, const std::string& scenario_formats = "");

}  // namespace quadsmc::cli
