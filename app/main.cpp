// `quadsmc`: run a scenario file, write outputs a researcher can trust.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "build_info.hpp"
#include "equations.hpp"
#include "list_command.hpp"
#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "run_command.hpp"
#if QUADSMC_HAVE_STABILITY
#include "stability_cli.hpp"
#endif
#if QUADSMC_HAVE_SWEEP
#include "merge_command.hpp"
#include "sweep_command.hpp"
#endif

namespace {

using namespace quadsmc::cli;
namespace sc = quadsmc::scenario;

constexpr const char* kExitCodes =
    "Exit codes: 0 every run completed; 3 a run diverged (outputs still written); 2 usage or "
    "scenario error (nothing written); 1 anything else (an I/O error, for instance).";

int Main(int argc, char** argv) {
  CLI::App app{"quadsmc: quadrotor sliding-mode control simulations (Kim et al. 2023, ASOSMC).",
               "quadsmc"};
  app.footer(kExitCodes);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("quadsmc ") + build::kVersion + " (git " +
                                        build::kGitCommit +
                                        (build::kGitDirty ? ", with uncommitted changes)" : ")"));
  bool quiet = false, json = false;
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.add_flag("--json", json, "machine-readable summary on stdout");
  app.fallthrough();

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Run every controller of a scenario; print the comparison table; write the outputs "
      "(CSV per controller, metrics.json, metrics.csv, manifest.json, figures).");
  run_cmd->add_option("FILE", run.file, "scenario file (TOML, docs/scenarios.md)")->required();
  run_cmd->add_option("-o,--out", run.out_dir, "output folder (default out/<scenario name>/)");
  run_cmd->add_option("-c,--controllers", run.controllers, "run only these controllers (a,b)")
      ->delimiter(',');
  run_cmd->add_option("-s,--set", run.overrides,
                      "override a scenario key: key.path=value (repeatable; same validation)");
  AddPlotOptions(*run_cmd, run.no_plot, run.python);
  run_cmd->footer(kExitCodes);

  std::string check_file;
  std::vector<std::string> check_overrides;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Validate a scenario and print it with every default filled in (TOML that run "
      "accepts).");
  check_cmd->add_option("FILE", check_file, "scenario file")->required();
  check_cmd->add_option("-s,--set", check_overrides, "override a scenario key: key.path=value");

  CLI::App* list_cmd = app.add_subcommand(
      "list", "List the presets, controllers, integrators, references, disturbances and options.");

  std::string eq_file;
  std::vector<std::string> eq_overrides;
  CLI::App* eq_cmd = app.add_subcommand(
      "equations",
      "Print, as Markdown, the equations the scenario integrates with its numbers "
      "substituted (default: the paper scenario's defaults).");
  eq_cmd->add_option("FILE", eq_file, "scenario file (optional)");
  eq_cmd->add_option("-s,--set", eq_overrides, "override a scenario key: key.path=value");

  std::string plot_dir, plot_python;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw the figures (and, for a run, the report) of an existing output folder of quadsmc "
      "run, sweep or merge.");
  plot_cmd
      ->add_option("OUTDIR", plot_dir,
                   "output folder of quadsmc run, or of quadsmc sweep / merge "
                   "(samples.csv and summary.json)")
      ->required();
  plot_cmd->add_option("--python", plot_python,
                       "Python interpreter (default: found at build "
                       "time, or $QUADSMC_PYTHON)");

#if QUADSMC_HAVE_STABILITY
  StabilityCommandOptions stab_opts;
  CLI::App* stab_cmd = AddStabilityCommand(app, stab_opts);
#endif

#if QUADSMC_HAVE_SWEEP
  SweepCommandOptions sweep_opts;
  CLI::App* sweep_cmd = AddSweepCommand(app, sweep_opts);
  MergeCommandOptions merge_opts;
  CLI::App* merge_cmd = AddMergeCommand(app, merge_opts);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }

  if (*run_cmd) {
    run.quiet = quiet;
    run.json = json;
    run.command_line.assign(argv, argv + argc);
    return RunCommand(run, std::cout, std::cerr);
  }
  if (*check_cmd) return CheckCommand(check_file, check_overrides, json, std::cout, std::cerr);
  if (*list_cmd) {
    PrintList(std::cout, json);
    return kExitOk;
  }
  if (*eq_cmd) {
    try {
      const sc::Scenario s = eq_file.empty() ? sc::ScenarioFromTable(toml::table{}, "defaults")
                                             : sc::LoadScenario(eq_file, eq_overrides);
      WriteEquations(s, std::cout);
      return kExitOk;
    } catch (const sc::ScenarioError& e) {
      std::cerr << "quadsmc: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  if (*plot_cmd) {
    std::error_code ec;
    if (!std::filesystem::is_directory(plot_dir, ec)) {
      std::cerr << "quadsmc: plot: '" << plot_dir << "' is not a folder (expected the output of "
                << "quadsmc run, sweep or merge)\n";
      return kExitUsage;
    }
    const PlotOutcome p = RunPlotStep(plot_dir, plot_python, quiet);
    if (!quiet || p.status != PlotOutcome::Status::kWritten)
      std::cerr << "quadsmc: " << p.message << "\n";
    switch (p.status) {
      case PlotOutcome::Status::kWritten:
        return kExitOk;
      case PlotOutcome::Status::kNoInterpreter:
        return kExitFailure;
      case PlotOutcome::Status::kNoMatplotlib:
        return kExitFailure;
      case PlotOutcome::Status::kFailed:
        return p.exit_code == kExitUsage ? kExitUsage : kExitFailure;
    }
  }
#if QUADSMC_HAVE_STABILITY
  if (*stab_cmd) {
    stab_opts.json = json;
    return StabilityCommand(stab_opts, std::cout, std::cerr);
  }
#endif
#if QUADSMC_HAVE_SWEEP
  if (*sweep_cmd) {
    sweep_opts.quiet = quiet;
    sweep_opts.json = json;
    return SweepCommand(sweep_opts, std::cout, std::cerr);
  }
  if (*merge_cmd) {
    merge_opts.quiet = quiet;
    merge_opts.json = json;
    return MergeCommand(merge_opts, std::cout, std::cerr);
  }
#endif
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "quadsmc: error: " << e.what() << "\n";
    return kExitFailure;
  }
}
