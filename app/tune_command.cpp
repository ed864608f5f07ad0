// `quadsmc tune`: plan, tune with a progress line, print the comparison (docs/tuning.md).
#include "tune_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "lanes_option.hpp"
#include "output_writers.hpp"
#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/tune/tuner.hpp"

namespace quadsmc::cli {
namespace {

std::string Seconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The terminal table: per controller, the start and the tuned gains' cost and flight.
void PrintSummary(const tune::TunePlan& plan, const tune::TuneOutcome& r, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %11s %11s %12s %9s %9s %9s\n", "controller", "start",
                "tuned", "evaluations", "rejected", "diverged", "invalid");
  out << line;
  for (const tune::ControllerTuning& t : r.controllers) {
    std::uint64_t rejected = 0, diverged = 0;
    for (const tune::Evaluation& e : t.history) {
      rejected += e.status == tune::EvaluationStatus::kRejected;
      diverged += e.status == tune::EvaluationStatus::kDiverged;
    }
    std::snprintf(line, sizeof line, "%-14s %11s %11s %12zu %9llu %9llu %9llu\n",
                  t.controller.c_str(), Number(t.history.front().cost).c_str(),
                  Number(t.history[t.best].cost).c_str(), t.history.size(),
                  static_cast<unsigned long long>(rejected),
                  static_cast<unsigned long long>(diverged),
                  static_cast<unsigned long long>(t.invalid));
    out << line;
  }
  out << "\ncost: " << (plan.spec.samples > 0 ? std::string(EnumName(plan.spec.statistic)) +
                                                    " over " + std::to_string(plan.spec.samples) +
                                                    " samples of "
                                              : std::string(""))
      << "the weighted objective; a diverged flight costs " << Number(plan.spec.penalty)
      << " or more\n";
  for (const tune::ControllerTuning& t : r.controllers) {
    out << "\n" << t.controller << " on the scenario itself (start -> tuned):\n";
    const auto flight = [](const tune::ComparisonRun& c) {
      return c.outcome.completed() ? std::string("completed")
                                   : "diverged at " + Number(c.outcome.end_time) + " s";
    };
    out << "  flight: " << flight(t.before) << " -> " << flight(t.after) << "\n";
    for (const tune::ObjectiveTerm& term : plan.spec.objective)
      out << "  " << term.metric << ": " << Number(t.before.outcome.metrics[term.column]) << " -> "
          << Number(t.after.outcome.metrics[term.column]) << "\n";
    for (std::size_t i = 0; i < t.gains.size(); ++i)
      out << "  " << t.gains[i].key << " = " << Number(t.history.front().gains[i]) << " -> "
          << Number(t.history[t.best].gains[i]) << "\n";
  }
}

}  // namespace

CLI::App* AddTuneCommand(CLI::App& app, TuneCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Tune the gains a scenario's [tune] table frees (pagmo CMA-ES / PSO, NLopt COBYLA / "
      "BOBYQA / Nelder-Mead), every tuned controller with the same budget; resumable.");
  cmd->add_option("FILE", o.file, "scenario file with a [tune] table (docs/tuning.md)")->required();
  cmd->add_option("-t,--threads", o.threads,
                  "worker threads (default: tune.threads, 0 = every core); with --slurm, the "
                  "cores the estimate assumes and the node must have (default: tune.threads, "
                  "else 4; the job uses every core of its node)")
      ->check(CLI::Range(1u, 4096u));
  cmd->add_option("-o,--out", o.out_dir, "output folder (default out/<scenario name>-tune)");
  cmd->add_option("-s,--set", o.overrides,
                  "override a scenario or tune key: key.path=value (repeatable)");
  AddLanesOption(*cmd, o.lanes, "a candidate's Monte Carlo samples (tune.samples)");
  AddPlotOptions(*cmd, o.no_plot, o.python);
  CLI::Option* slurm = cmd->add_option(
      "--slurm", o.slurm_dir,
      "DIR: run the tuning as one Slurm job on one whole node instead: write its script into "
      "DIR (new, empty, or this job's folder) and submit it with sbatch; the results go to "
      "DIR/tune");
  cmd->add_flag("--dry-run", o.dry_run,
                "with --slurm: write the job and print the sbatch command; submit nothing")
      ->needs(slurm);
  cmd->add_option("--flight-seconds", o.flight_seconds,
                  "with --slurm: wall seconds of one flight on a cluster node, > 0 (default: "
                  "measured here by flying 2 flights per controller)")
      ->needs(slurm);
  cmd->footer(
      "Exit codes: 0 the tuning finished (divergent candidates are costed, not errors), or "
      "with --slurm the job was written and submitted (--dry-run: written); 2 usage, scenario "
      "or tune error, an output folder holding something else, a --slurm DIR that is not this "
      "job's folder, or no sbatch on PATH without --dry-run (nothing run or written); 1 "
      "anything else (an I/O error, sbatch refused the job). Run the same command again after "
      "an interrupt: it resumes from each controller's history.csv and ends with the same "
      "result.");
  return cmd;
}

int TuneCommand(const TuneCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  // A bad --lanes is refused before anything is read or written, with --slurm too (the job
  // runs the tuning with the node's own lanes: they change no result).
  const std::optional<int> lanes = ParseLanesOption(o.lanes);
  if (!lanes) return fail(BadLanesMessage(o.lanes), 2);
  if (!o.slurm_dir.empty()) return TuneSlurmCommand(o, out, err);
  try {
    const tune::TunePlan plan = tune::PlanTuneFile(o.file, o.overrides);
    tune::TuneOptions options;
    options.threads = o.threads;
    options.lanes = *lanes;
    options.out = o.out_dir.empty() ? tune::DefaultTuneDirectory(plan)
                                    : std::filesystem::path(o.out_dir);
    if (auto problem = OutputFolderProblem(options.out)) return fail(*problem, 2);
    if (std::filesystem::is_directory(options.out))
      (void)scenario::RemoveStaleTemporaries(options.out);
    const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
    if (!o.quiet)
      options.on_progress = [&err, tty](const tune::TuneProgress& p) {
        const double fresh = static_cast<double>(p.done - p.resumed);
        const double rate = p.elapsed_s > 0 ? fresh / p.elapsed_s : 0.0;
        const double eta = rate > 0 ? static_cast<double>(p.budget - p.done) / rate : NAN;
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "tune: %s (%zu/%zu): %llu/%llu evaluations (%llu resumed), best %.6g, "
                      "%.1f evaluations/s, ETA %s",
                      p.controller.c_str(), p.controller_index + 1, p.controller_count,
                      static_cast<unsigned long long>(p.done),
                      static_cast<unsigned long long>(p.budget),
                      static_cast<unsigned long long>(p.resumed), p.best, rate,
                      Seconds(eta).c_str());
        // On a terminal the line is redrawn (one line, the controller that reported last); in
        // a log, one line per controller when it ends.
        if (tty) {
          err << "\r" << buf << "   " << std::flush;
        } else if (p.finished) {
          err << buf << "\n";
        }
      };
    const tune::TuneOutcome r = tune::RunTune(plan, options);
    if (tty) err << "\n";
    if (o.json) {
      out << tune::TuneJson(plan, r);
    } else if (!o.quiet) {
      PrintSummary(plan, r, out);
      out << "\nWrote " << options.out.string()
          << "/{tuned.toml, tune.json, <controller>/history.csv}"
          << " in " << Number(r.wall_s) << " s\nFly the tuned gains: quadsmc run "
          << (options.out / "tuned.toml").string() << "\n";
    }
    out.flush();
    PlotOutputFolder(options.out, !o.no_plot && plan.base.output.plot, o.python, o.quiet, o.json,
                     err);
    return 0;
  } catch (...) {
    return TuneErrorExit(o, out, err);
  }
}

int TuneErrorExit(const TuneCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  try {
    throw;
  } catch (const scenario::ScenarioError& e) {
    return fail(e.what(), 2);
  } catch (const tune::TuneUsageError& e) {
    return fail(std::string("tune: ") + e.what(), 2);
  } catch (const ValidationError& e) {
    return fail(o.file + ": error: " + e.what(), 2);
  } catch (const scenario::IoError& e) {
    return fail(std::string("tune: ") + e.what(), 1);
  }
}

}  // namespace quadsmc::cli
