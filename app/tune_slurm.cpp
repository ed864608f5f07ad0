// `quadsmc tune FILE --slurm DIR`: the tuning as one Slurm job on one whole node (docs/sweeps.md
// "The tuner").
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "output_writers.hpp"
#include "quadsmc/tune/slurm.hpp"
#include "slurm_job.hpp"
#include "tune_command.hpp"

namespace quadsmc::cli {
namespace {

namespace fs = std::filesystem;

/// The cost per flight: given, or measured by evaluating each controller's own gains here, on
/// kSlurmProbeFlights flights each (tune.samples' first draws, or the candidate flown again).
sweep::FlightCost TuneFlightCost(const tune::TunePlan& plan, const TuneCommandOptions& o,
                                 std::ostream& err) {
  tune::TunePlan probe = plan;
  probe.spec.samples = std::min<std::uint64_t>(kSlurmProbeFlights, plan.spec.samples);
  const std::uint64_t repeats = probe.spec.samples >= kSlurmProbeFlights ? 1 : kSlurmProbeFlights;
  const std::string which =
      (plan.spec.samples >= kSlurmProbeFlights
           ? "samples 0 to " + std::to_string(kSlurmProbeFlights - 1) + " with"
           : std::string(plan.spec.samples == 0 ? "the scenario itself" : "sample 0") +
                 " flown " + std::to_string(kSlurmProbeFlights) + " times with") +
      " each controller's own gains";
  return MeasureFlightCost(
      o.flight_seconds, plan.spec.controllers.size() * kSlurmProbeFlights,
      which,
      [&] {
        for (const std::string& c : plan.spec.controllers) {
          const std::vector<tune::GainSpec> gains = plan.spec.GainsOf(c);
          const std::vector<std::vector<double>> start(
              repeats, tune::GainsAt(gains, tune::StartPoint(gains)));
          (void)tune::EvaluateCandidates(probe, c, start, 1);
        }
      },
      o.quiet || o.json, "tune", err);
}

}  // namespace

int TuneSlurmCommand(const TuneCommandOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& message, int code) {
    PrintError(err, o.json, out, message, code);
    return code;
  };
  try {
    if (!o.out_dir.empty())
      return fail("tune: --out " + o.out_dir +
                      ": not with --slurm (the job writes its results to DIR/tune)",
                  2);
    const tune::TunePlan plan = tune::PlanTuneFile(o.file, o.overrides);
    const tune::TuneSlurmSettings settings{
        o.threads             ? static_cast<std::int64_t>(*o.threads)
        : plan.spec.threads > 0 ? static_cast<std::int64_t>(plan.spec.threads)
                                : tune::kDefaultSlurmThreads,
        !o.no_plot};
    tune::CheckTuneSlurmSettings(settings);
    if (o.flight_seconds)
      if (const std::string p = FlightSecondsProblem(*o.flight_seconds); !p.empty())
        return fail("tune: " + p, 2);
    const SlurmJobSetup setup =
        CheckSlurmJob(o.slurm_dir, tune::TuneSlurmJob(plan), o.dry_run, "tune");
    if (!setup.problem.empty()) return fail(setup.problem, setup.code);
    const sweep::SlurmPaths& paths = setup.paths;

    const sweep::FlightCost cost = TuneFlightCost(plan, o, err);
    const tune::TuneSlurmEstimate estimate = tune::EstimateTuneSlurmJob(plan, settings, cost);

    std::error_code ec;
    fs::create_directories(paths.Logs(), ec);
    if (ec) return fail("tune: cannot create " + paths.Logs().string() + ": " + ec.message(), 1);
    scenario::RemoveStaleTemporaries(paths.dir);
    // The scenario is copied: the job reads the same text whenever it starts or is requeued,
    // whatever happens to FILE after submission.
    WriteFileAtomically(paths.dir, "scenario.toml", plan.source_text);
    WriteFileAtomically(paths.dir, paths.TuneScript().filename().string(),
                        tune::TuneSlurmScript(plan, settings, estimate, paths));
    WriteFileAtomically(paths.dir, paths.SubmitScript().filename().string(),
                        tune::TuneSubmitScript(plan, paths));
    WriteFileAtomically(paths.dir, "slurm.json",
                        sweep::SlurmJobManifestJson(tune::TuneSlurmJob(plan)));

    const std::vector<std::string> commands = tune::TuneSubmitCommands(paths);
    const std::string results =
        paths.Tuned().string() + "/{tuned.toml, tune.json, <controller>/history.csv}";
    const std::string resubmit = "sbatch --parsable " + paths.TuneScript().string();
    if (!o.quiet && !o.json)
      out << "Wrote " << paths.dir.string()
          << "/{tune.sh, submit.sh, scenario.toml, slurm.json}: tuning '" << plan.base.name
          << "' (" << plan.hash << "), " << plan.spec.controllers.size()
          << (plan.spec.controllers.size() == 1 ? " controller x " : " controllers x ")
          << plan.spec.budget << " evaluations, one job on one whole node\n"
          << JoinLines(estimate.lines, "  ");
    std::string job;
    if (o.dry_run) {
      if (!o.quiet && !o.json)
        out << "Dry run: nothing submitted. To submit (or: bash " << paths.SubmitScript().string()
            << "):\n"
            << JoinLines(commands, "  ") << "The results will be in " << results << "\n";
    } else {
      const Captured c =
          RunCapturing({setup.sbatch->string(), "--parsable", paths.TuneScript().string()});
      job = sweep::ParsableJobId(c.out);
      if (c.code != 0 || job.empty())
        return fail("tune: sbatch refused the job (exit " + std::to_string(c.code) +
                        (c.out.empty() ? std::string() : ", it printed '" + c.out + "'") +
                        "); nothing submitted; the script is in " + paths.dir.string(),
                    1);
      if (!o.quiet && !o.json)
        out << "Submitted the tuning as job " << job << ".\n"
            << "The results will be in " << results << "; log in " << paths.Logs().string()
            << "/tune.out\n"
            << "A failed, cancelled or timed-out job: " << resubmit
            << " (it resumes from each controller's history.csv)\n";
    }
    if (o.json) {
      nlohmann::json j = {{"dir", paths.dir.string()},
                          {"tune_script", paths.TuneScript().string()},
                          {"submit_script", paths.SubmitScript().string()},
                          {"results", paths.Tuned().string()},
                          {"threads", settings.threads},
                          {"flight_seconds", cost.seconds},
                          {"time", sweep::SlurmTime(estimate.minutes)},
                          {"mem_mib", estimate.mib},
                          {"estimate", estimate.lines},
                          {"submitted", !o.dry_run},
                          {"commands", commands}};
      if (!o.dry_run) j["job"] = job;
      out << j.dump(2) << "\n";
    }
    return 0;
  } catch (...) {
    return TuneErrorExit(o, out, err);
  }
}

}  // namespace quadsmc::cli
