// `quadsmc sweep`: plan, run on a thread pool with a journal, print the summary (docs/sweeps.md).
#include "sweep_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "lanes_option.hpp"
#include "output_writers.hpp"
#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/simulation/lanes.hpp"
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

/// The journal rows a resume dropped, in words.
std::string DropText(const std::filesystem::path& journal, const sweep::JournalDrop& d) {
  return journal.string() + ": dropped " + std::to_string(d.rows) +
         (d.rows == 1 ? " row" : " rows") + " from line " + std::to_string(d.first_line) +
         " on: line " + std::to_string(d.first_line) + " " + d.reason +
         "; their samples are flown again";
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
  AddLanesOption(*cmd, o.lanes, "flights");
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
      "or sweep error, or an output folder that cannot be written or belongs to a run (nothing "
      "run); 1 anything else (an I/O error, out of memory). Run the same command again after "
      "an interrupt: it resumes from the journal.");
  return cmd;
}

int SweepCommand(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  try {
    const sweep::SweepPlan plan = sweep::PlanSweepFile(o.file, o.overrides);
    sweep::SweepOptions options;
    options.shard = sweep::ParseShard(o.shard);
    options.threads = o.threads;
    const std::optional<int> lanes = ParseLanesOption(o.lanes);
    if (!lanes) throw sweep::SweepUsageError(BadLanesMessage(o.lanes));
    options.lanes = *lanes;
    options.fsync = o.fsync;
    options.out = o.out_dir.empty() ? sweep::DefaultSweepDirectory(plan, options.shard)
                                    : std::filesystem::path(o.out_dir);
    // The same rule as `quadsmc run`: an output folder that cannot be written, or one of the
    // other kind of job, is a usage error before any flight.
    if (auto problem = OutputFolderProblem(options.out)) return fail(*problem, 2);
    if (const std::string foreign = ForeignFolderProblem(options.out, FolderKind::kSweep);
        !foreign.empty())
      return fail(foreign, 2);
    if (std::filesystem::is_directory(options.out))
      for (const std::string& name : scenario::RemoveStaleTemporaries(options.out))
        if (!o.quiet)
          err << "quadsmc: sweep: removed " << (options.out / name).string()
              << ", a temporary of an interrupted run\n";
    const std::filesystem::path journal = options.out / "journal.csv";
    options.on_journal_drop = [&](const sweep::JournalDrop& d) {
      err << "quadsmc: sweep: " << DropText(journal, d) << "\n";
    };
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
      if (r.journal_drop.rows == 0) {
        out << summary_json;  // the bytes of summary.json
      } else {
        nlohmann::json j = nlohmann::json::parse(summary_json);
        j["journal_dropped"] = {{"rows", r.journal_drop.rows},
                                {"first_line", r.journal_drop.first_line},
                                {"reason", r.journal_drop.reason},
                                {"message", DropText(journal, r.journal_drop)}};
        out << j.dump(2) << "\n";
      }
    } else if (!o.quiet) {
      out << sweep::SummaryTable(r.summary, plan.spec);
      const unsigned threads = o.threads ? o.threads : std::thread::hardware_concurrency();
      char buf[200];
      std::snprintf(
          buf, sizeof buf,
          "\n%llu samples flown, %llu resumed from the journal; %.1f s on %u threads, "
          "%d lanes (%s) (%.0f flights/s)\n",
          static_cast<unsigned long long>(r.ran), static_cast<unsigned long long>(r.resumed),
          r.wall_s, threads, sweep::EffectiveLanes(options.lanes),
          std::string(LaneKernelName(FastestLaneKernel())).c_str(),
          r.wall_s > 0 ? static_cast<double>(r.ran * plan.layout.controllers.size()) / r.wall_s
                       : 0.0);
      out << buf << "Wrote " << options.out.string()
          << "/{samples.csv, summary.json, sweep.json} (shard " << options.shard.Text() << ")\n";
    }
    out.flush();
    PlotOutputFolder(options.out, !o.no_plot && plan.base.output.plot, o.python, o.quiet, o.json,
                     err);
    return 0;
  } catch (const scenario::ScenarioError& e) {
    return fail(e.what(), 2);
  } catch (const sweep::SweepUsageError& e) {
    return fail(std::string("sweep: ") + e.what(), 2);
  } catch (const ValidationError& e) {
    return fail(o.file + ": error: " + e.what(), 2);
  } catch (const sweep::SweepIoError& e) {
    return fail(std::string("sweep: ") + e.what(), 1);
  }
}

}  // namespace quadsmc::cli
