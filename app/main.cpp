// `quadsmc`: run a scenario file, write outputs a researcher can trust.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "build_info.hpp"
#include "equations.hpp"
#include "list_command.hpp"
#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/scenario/atomic_file.hpp"
#include "run_command.hpp"
#if QUADSMC_HAVE_STABILITY
#include "stability_cli.hpp"
#endif
#if QUADSMC_HAVE_SWEEP
#include "merge_command.hpp"
#include "slurm_command.hpp"
#include "sweep_command.hpp"
#if QUADSMC_HAVE_TUNE
#include "tune_command.hpp"
#endif
#endif

namespace {

using namespace quadsmc::cli;
namespace sc = quadsmc::scenario;

constexpr const char* kExitCodes =
    "Exit codes: 0 success; 3 (run) a run diverged, outputs still written; 2 usage or "
    "scenario error (nothing written); 1 anything else (an I/O error, out of memory). Each "
    "command's --help lists its own.";
// Each command's own: it returns only these (1 is what any command returns when a file cannot
// be written or memory runs out).
constexpr const char* kRunExitCodes =
    "Exit codes: 0 every run completed; 3 a run diverged (outputs still written); 2 usage or "
    "scenario error (nothing written); 1 anything else (an I/O error, out of memory).";
constexpr const char* kCheckExitCodes =
    "Exit codes: 0 the scenario is valid (printed); 2 usage or scenario error; 1 anything else "
    "(out of memory, for instance).";
constexpr const char* kListExitCodes =
    "Exit codes: 0 listed; 2 usage error; 1 anything else (out of memory, for instance).";
constexpr const char* kEquationsExitCodes =
    "Exit codes: 0 printed; 2 usage or scenario error; 1 anything else (out of memory, for "
    "instance).";
constexpr const char* kPlotExitCodes =
    "Exit codes: 0 figures (and report) written; 2 usage error (OUTDIR is not the output "
    "folder of run, sweep or merge); 1 anything else (no Python with matplotlib, the plotting "
    "script failed).";

/// The clear form of an allocation failure (std::bad_alloc says nothing of what to change).
constexpr const char* kOutOfMemory =
    "out of memory: an allocation failed (std::bad_alloc); the run needs more memory than this "
    "machine gives it: shorten simulation.duration, lengthen simulation.step, raise "
    "output.log_every or set output.csv = false (or, for a sweep, use fewer --threads)";

std::string LongName(const std::string& arg) { return arg.substr(0, arg.find('=')); }

/// "did you mean" for a command line CLI11 rejected: an unknown command (the first word that
/// is not an option) or an unknown --option of the command, with the nearest known name.
std::optional<std::string> Suggestion(const CLI::App& app, int argc, char** argv) {
  const CLI::App* command = nullptr;
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    commands.push_back(sub->get_name());
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg[0] == '-') continue;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == arg) command = sub;
    if (command != nullptr) break;
    const std::string near = sc::NearestName(arg, commands);
    return "unknown command '" + arg + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?");
  }
  std::vector<std::string> options;
  for (const CLI::App* owner : {&app, command}) {
    if (owner == nullptr) continue;
    for (const CLI::Option* o : owner->get_options())
      for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) continue;
    const std::string name = LongName(arg);
    if (std::find(options.begin(), options.end(), name) != options.end()) continue;
    const std::string near = sc::NearestName(name, options);
    return "unknown option '" + name + "'" +
           (command != nullptr ? " of " + command->get_name() : std::string()) +
           (near.empty() ? "" : "; did you mean '" + near + "'?");
  }
  return std::nullopt;
}

int Main(int argc, char** argv, bool& json) {
  CLI::App app{"quadsmc: quadrotor sliding-mode control simulations (Kim et al. 2023, ASOSMC).",
               "quadsmc"};
  app.footer(kExitCodes);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("quadsmc ") + build::kVersion + " (git " +
                                        build::kGitCommit +
                                        (build::kGitDirty ? ", with uncommitted changes)" : ")"));
  bool quiet = false;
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
  run_cmd->footer(kRunExitCodes);

  std::string check_file;
  std::vector<std::string> check_overrides;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Validate a scenario and print it with every default filled in (TOML that run "
      "accepts).");
  check_cmd->add_option("FILE", check_file, "scenario file")->required();
  check_cmd->add_option("-s,--set", check_overrides, "override a scenario key: key.path=value");
  check_cmd->footer(kCheckExitCodes);

  CLI::App* list_cmd = app.add_subcommand(
      "list", "List the presets, controllers, integrators, references, disturbances and options.");
  list_cmd->footer(kListExitCodes);

  std::string eq_file;
  std::vector<std::string> eq_overrides;
  CLI::App* eq_cmd = app.add_subcommand(
      "equations",
      "Print, as Markdown, the equations the scenario integrates with its numbers "
      "substituted (default: the paper scenario's defaults).");
  eq_cmd->add_option("FILE", eq_file, "scenario file (optional)");
  eq_cmd->add_option("-s,--set", eq_overrides, "override a scenario key: key.path=value");
  eq_cmd->footer(kEquationsExitCodes);

  std::string plot_dir, plot_python;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Write report.html and report.md (and, with --formats, the figures) of an existing "
      "output folder of quadsmc run, sweep, merge or tune.");
  plot_cmd
      ->add_option("OUTDIR", plot_dir,
                   "output folder of quadsmc run, of quadsmc sweep / merge (samples.csv and "
                   "summary.json) or of quadsmc tune (tune.json)")
      ->required();
  plot_cmd->add_option("--python", plot_python,
                       "Python interpreter (default: found at build "
                       "time, or $QUADSMC_PYTHON)");
  AddFormatsOption(*plot_cmd);
  plot_cmd->footer(kPlotExitCodes);

#if QUADSMC_HAVE_STABILITY
  StabilityCommandOptions stab_opts;
  CLI::App* stab_cmd = AddStabilityCommand(app, stab_opts);
#endif

#if QUADSMC_HAVE_SWEEP
  SweepCommandOptions sweep_opts;
  CLI::App* sweep_cmd = AddSweepCommand(app, sweep_opts);
  MergeCommandOptions merge_opts;
  CLI::App* merge_cmd = AddMergeCommand(app, merge_opts);
  SlurmCommandOptions slurm_opts;
  CLI::App* slurm_cmd = AddSlurmCommand(app, slurm_opts);
#endif
#if QUADSMC_HAVE_TUNE
  TuneCommandOptions tune_opts;
  CLI::App* tune_cmd = AddTuneCommand(app, tune_opts);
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
    const std::optional<std::string> suggestion = Suggestion(app, argc, argv);
    if (suggestion && suggestion->starts_with("unknown command")) {
      // CLI11 says only "A subcommand is required" for a misspelt command.
      std::cerr << "quadsmc: " << *suggestion << "\nRun with --help for more information.\n";
      return kExitUsage;
    }
    app.exit(e);
    if (suggestion) std::cerr << "quadsmc: " << *suggestion << "\n";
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
    const PlotOutcome p = RunPlotStep(plot_dir, plot_python, quiet, PlotFormatsOption());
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
  if (*slurm_cmd) {
    slurm_opts.quiet = quiet;
    slurm_opts.json = json;
    return SlurmCommand(slurm_opts, std::cout, std::cerr);
  }
#endif
#if QUADSMC_HAVE_TUNE
  if (*tune_cmd) {
    tune_opts.quiet = quiet;
    tune_opts.json = json;
    return TuneCommand(tune_opts, std::cout, std::cerr);
  }
#endif
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT and SIGTERM remove the temporaries of the files being written.
  sc::InstallTemporaryCleanup();
  bool json = false;
  try {
    return Main(argc, argv, json);
  } catch (const std::bad_alloc&) {
    PrintError(std::cerr, json, std::cout, kOutOfMemory, kExitFailure);
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "quadsmc: error: " << e.what() << "\n";
    return kExitFailure;
  }
}
