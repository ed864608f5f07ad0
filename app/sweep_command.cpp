// `quadsmc sweep`: plan, run on a thread pool with a journal, print the summary (docs/sweeps.md).
#include "sweep_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc::cli {
namespace {

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

}  // namespace

CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Monte Carlo sweep of a scenario's [sweep] table: every controller on the same "
      "samples; resumable (journal), shardable (--shard i/N, then `quadsmc merge`).");
  cmd->add_option("FILE", o.file, "scenario file with a [sweep] table (docs/sweeps.md)")
      ->required();
  cmd->add_option("-t,--threads", o.threads, "worker threads (default: every core)")
      ->check(CLI::Range(1u, 4096u));
  cmd->add_option("--shard", o.shard, "run the i-th of N slices: samples k with k % N == i")
      ->default_str("0/1");
  cmd->add_option("-o,--out", o.out_dir,
                  "output folder (default out/<scenario name>-sweep, a shard in "
                  "shard-<i>-of-<N>/ below it)");
  cmd->add_option("-s,--set", o.overrides,
                  "override a scenario or sweep key: key.path=value (repeatable)");
  cmd->add_flag("--fsync", o.fsync, "fsync the journal after every sample (power-cut safety)");
  AddPlotOptions(*cmd, o.no_plot, o.python);
  cmd->footer(
      "Exit codes: 0 the sweep finished (divergences are counted, not errors); 2 usage, scenario "
      "or sweep error (nothing run); 1 anything else (an I/O error, for instance). Run the same "
      "command again after an interrupt: it resumes from the journal.");
  return cmd;
}

int SweepCommand(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  try {
    const sweep::SweepPlan plan = sweep::PlanSweepFile(o.file, o.overrides);
    sweep::SweepOptions options;
    options.shard = sweep::ParseShard(o.shard);
    options.threads = o.threads;
    options.fsync = o.fsync;
    options.out = o.out_dir.empty() ? sweep::DefaultSweepDirectory(plan, options.shard)
                                    : std::filesystem::path(o.out_dir);
    const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
    if (tty) {
      options.on_progress = [&err](const sweep::Progress& p) {
        const double fresh = static_cast<double>(p.done - p.resumed);
        const double rate = p.elapsed_s > 0 ? fresh / p.elapsed_s : 0.0;
        const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : NAN;
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "\rsweep: %llu/%llu samples (%llu resumed), %.1f samples/s, "
                      "ETA %s   ",
                      static_cast<unsigned long long>(p.done),
                      static_cast<unsigned long long>(p.total),
                      static_cast<unsigned long long>(p.resumed), rate, Duration(eta).c_str());
        err << buf << std::flush;
      };
    }
    const sweep::SweepOutcome r = sweep::RunSweep(plan, options);
    if (tty) err << "\n";
    const std::string summary_json = sweep::SummaryJson(r.summary, plan.spec);
    if (o.json) {
      out << summary_json;
    } else if (!o.quiet) {
      out << sweep::SummaryTable(r.summary, plan.spec);
      const unsigned threads = o.threads ? o.threads : std::thread::hardware_concurrency();
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "\n%llu samples flown, %llu resumed from the journal; %.1f s on %u threads "
                    "(%.0f flights/s)\n",
                    static_cast<unsigned long long>(r.ran),
                    static_cast<unsigned long long>(r.resumed), r.wall_s, threads,
                    r.wall_s > 0
                        ? static_cast<double>(r.ran * plan.layout.controllers.size()) / r.wall_s
                        : 0.0);
      out << buf << "Wrote " << options.out.string()
          << "/{samples.csv, summary.json, sweep.json} (shard " << options.shard.Text() << ")\n";
    }
    out.flush();
    PlotOutputFolder(options.out, !o.no_plot && plan.base.output.plot, o.python, o.quiet, o.json,
                     err);
    return 0;
  } catch (const scenario::ScenarioError& e) {
    err << "quadsmc: " << e.what() << "\n";
    return 2;
  } catch (const sweep::SweepUsageError& e) {
    err << "quadsmc: sweep: " << e.what() << "\n";
    return 2;
  } catch (const ValidationError& e) {
    err << "quadsmc: " << o.file << ": error: " << e.what() << "\n";
    return 2;
  } catch (const sweep::SweepIoError& e) {
    err << "quadsmc: sweep: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace quadsmc::cli
