// A tuning as one Slurm job: settings, estimate, script (docs/sweeps.md "The tuner").
#include "quadsmc/tune/slurm.hpp"

#include <algorithm>
#include <sstream>

namespace quadsmc::tune {
namespace {

/// Flights a candidate's cost takes: the scenario itself, or tune.samples of the [sweep] draws.
std::uint64_t FlightsPerEvaluation(const TunePlan& plan) {
  return std::max<std::uint64_t>(1, plan.spec.samples);
}

/// Candidates the optimiser of a lone controller asks for at once: a PSO swarm flies as one
/// batch; CMA-ES (after its initial population) and the local methods ask for one point.
std::uint64_t BatchOf(const TunePlan& plan) {
  if (plan.spec.algorithm != Algorithm::kPso) return 1;
  return PopulationOf(plan.spec.algorithm, plan.spec.population,
                      plan.spec.GainsOf(plan.spec.controllers.front()).size());
}

std::uint64_t CeilDiv(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

std::string Plural(std::uint64_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace

void CheckTuneSlurmSettings(const TuneSlurmSettings& s) {
  if (s.threads < 1 || s.threads > sweep::kMaxCpusPerTask)
    throw TuneUsageError("--threads " + std::to_string(s.threads) + ": must be in [1, " +
                         std::to_string(sweep::kMaxCpusPerTask) +
                         "] (the cores the job's estimate assumes; it uses every core of its "
                         "node)");
}

std::uint64_t TuneParallelFlights(const TunePlan& plan) {
  const std::uint64_t controllers = plan.spec.controllers.size();
  return controllers > 1 ? controllers : BatchOf(plan) * FlightsPerEvaluation(plan);
}

TuneSlurmEstimate EstimateTuneSlurmJob(const TunePlan& plan, const TuneSlurmSettings& s,
                                       const sweep::FlightCost& cost) {
  TuneSlurmEstimate e;
  const std::uint64_t controllers = plan.spec.controllers.size();
  const std::uint64_t budget = plan.spec.budget;
  const std::uint64_t per_evaluation = FlightsPerEvaluation(plan);
  const auto threads = static_cast<std::uint64_t>(s.threads);
  // Each controller ends with two comparison flights on the scenario (start and tuned gains).
  const std::uint64_t per_controller = budget * per_evaluation + 2;
  e.flights = controllers * per_controller;
  e.at_once = std::min(threads, TuneParallelFlights(plan));
  std::string how;
  if (controllers > 1) {
    e.flights_per_thread = CeilDiv(controllers, e.at_once) * per_controller;
    how = "each controller on its own thread, its candidates one after another";
  } else {
    const std::uint64_t batch = BatchOf(plan);
    e.flights_per_thread =
        CeilDiv(budget, batch) * CeilDiv(batch * per_evaluation, e.at_once) + 2;
    how = "batches of " + Plural(batch, "candidate") + " x " + Plural(per_evaluation, "flight");
  }
  e.seconds = static_cast<double>(e.flights_per_thread) * cost.seconds;
  e.minutes = sweep::SlurmLimitMinutes(e.seconds);
  const std::uint64_t rows = budget * controllers;
  // A row of history.csv: index, the controller's gains, status, cost, diverged, reason; the
  // widest controller's rows for every controller.
  std::uint64_t gains = 0;
  for (const std::string& c : plan.spec.controllers)
    gains = std::max<std::uint64_t>(gains, plan.spec.GainsOf(c).size());
  const std::uint64_t row_bytes = (gains + 5) * sweep::kSlurmBytesPerCell;
  e.mib = sweep::SlurmMemoryMib(static_cast<double>(cost.peak_memory_bytes) +
                                static_cast<double>(rows * row_bytes));

  const std::string each =
      plan.spec.samples > 0 ? " (tune.samples)" : " (the scenario itself, tune.samples = 0)";
  e.lines = {
      "Estimate: " + Plural(controllers, "controller") + " x " + std::to_string(budget) +
          " evaluations x " + Plural(per_evaluation, "flight") + each + " + 2 comparison " +
          "flights per controller = " + std::to_string(e.flights) + " flights",
      "On " + Plural(threads, "thread") + ": " + how + ", " +
          std::to_string(e.at_once) + " at once: " + std::to_string(e.flights_per_thread) +
          " flights on the busiest thread x " + sweep::SlurmSeconds(cost.seconds) +
          " per flight = " + sweep::SlurmSeconds(e.seconds),
      "Threads: the job uses every core of its node (SLURM_CPUS_ON_NODE), at least " +
          std::to_string(threads) + " (--mincpus); more than " +
          std::to_string(TuneParallelFlights(plan)) + " do not shorten it",
      "Cost per flight: " + cost.basis,
      sweep::SlurmTimeLimitLine(e.minutes, "job"),
      sweep::SlurmMemoryLine(cost.peak_memory_bytes, rows, row_bytes, "evaluations",
                             "history.csv", e.mib),
  };
  return e;
}

std::string TuneSlurmScript(const TunePlan& plan, const TuneSlurmSettings& s,
                            const TuneSlurmEstimate& e, const sweep::SlurmPaths& paths) {
  std::string overrides, controllers;
  for (const std::string& o : plan.overrides) overrides += " --set " + sweep::ShellWord(o);
  for (const std::string& c : plan.spec.controllers)
    controllers += (controllers.empty() ? "" : ", ") + c;
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "# The tuning of '" << plan.base.name << "' (" << plan.hash
      << ") as one Slurm job on one whole node,\n"
      << "# written by `quadsmc tune --slurm` (docs/sweeps.md). Submit it with submit.sh beside "
         "it.\n#\n"
      << "# " << Plural(plan.spec.controllers.size(), "controller") << " (" << controllers
      << "), " << plan.spec.budget << " evaluations each. The results will be in\n"
      << "#   " << paths.Tuned().string() << "/{tuned.toml, tune.json, <controller>/history.csv}\n"
      << sweep::SlurmComment(e.lines) << "#\n"
      << "# A requeued, pre-empted or resubmitted job resumes from each controller's history.csv\n"
      << "# and ends with the same bytes as an uninterrupted run. Resubmit a failed, cancelled\n"
      << "# or timed-out job with:\n"
      << "#   sbatch --parsable " << paths.TuneScript().string() << "\n"
      << "#SBATCH --job-name=" << sweep::SlurmJobName(plan.base.name) << "-tune\n"
      << "#SBATCH --nodes=1\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --exclusive\n"
      << "#SBATCH --mincpus=" << s.threads << "\n"
      << "#SBATCH --time=" << sweep::SlurmTime(e.minutes) << "\n"
      << "#SBATCH --mem=" << e.mib << "M\n"
      << "#SBATCH --requeue\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --output=" << paths.Logs().string() << "/tune.out\n"
      << "set -euo pipefail\n"
      << "exec " << sweep::ShellWord(paths.quadsmc.string()) << " tune "
      << sweep::ShellWord(paths.Scenario().string()) << overrides
      << " --threads \"${SLURM_CPUS_ON_NODE:-" << s.threads << "}\" --out "
      << sweep::ShellWord(paths.Tuned().string()) << (s.plot ? "" : " --no-plot") << "\n";
  return out.str();
}

std::vector<std::string> TuneSubmitCommands(const sweep::SlurmPaths& paths) {
  return {"job=$(sbatch --parsable " + sweep::ShellWord(paths.TuneScript().string()) + ")"};
}

std::string TuneSubmitScript(const TunePlan& plan, const sweep::SlurmPaths& paths) {
  return sweep::SlurmSubmitScript("the tuning of '" + plan.base.name + "'",
                                  "quadsmc tune --slurm", TuneSubmitCommands(paths),
                                  "tune job ${job%%;*}: the results will be in " +
                                      paths.Tuned().string());
}

sweep::SlurmJob TuneSlurmJob(const TunePlan& plan) {
  return {sweep::SlurmJobKind::kTune, plan.base.name, plan.hash, 0, 0};
}

}  // namespace quadsmc::tune
