#pragma once
/// @file A tuning as one Slurm job (docs/sweeps.md "The tuner"): one whole node, requeue-safe
/// because `quadsmc tune` resumes from its histories; the estimate of its time and memory, its
/// script and the commands that submit it. Pure functions of the plan and the settings, built on
/// the sweep's job writer (quadsmc/sweep/slurm.hpp): the same limits, words, paths and job folder
/// rule.

#include <cstdint>
#include <string>
#include <vector>

#include "quadsmc/sweep/slurm.hpp"
#include "quadsmc/tune/tuner.hpp"

namespace quadsmc::tune {

/// The threads a tuning job's estimate assumes when neither --threads nor tune.threads names a
/// number: a small node's cores, so that the job fits almost anywhere.
inline constexpr std::int64_t kDefaultSlurmThreads = 4;

/// What the user chooses (signed, so that a negative value is reported as itself).
struct TuneSlurmSettings {
  /// --threads T: the cores the estimate assumes and the job asks its node to have at least
  /// (--mincpus); the job itself uses every core of its node. In [1, 4096].
  std::int64_t threads = kDefaultSlurmThreads;
  bool plot = true;  ///< the job draws the convergence figure (false: --no-plot)
};

/// Checks the settings; throws TuneUsageError naming the option, its value and the range.
void CheckTuneSlurmSettings(const TuneSlurmSettings& settings);

/// The flights the tuner can fly at once (docs/tuning.md "Threads"): with several controllers,
/// one controller per thread, each flying its candidates one after another; with one, a batch
/// of candidates (a PSO swarm; one point for CMA-ES and the local methods) times the flights of
/// each (max(1, tune.samples)).
std::uint64_t TuneParallelFlights(const TunePlan& plan);

/// The time and memory of a tuning's job, with the arithmetic in words.
struct TuneSlurmEstimate {
  std::uint64_t flights = 0;             ///< every flight: evaluations and comparisons
  std::uint64_t at_once = 0;             ///< flights in parallel: min(threads, parallel flights)
  std::uint64_t flights_per_thread = 0;  ///< the longest thread's flights
  double seconds = 0.0;                  ///< flights_per_thread x the cost per flight
  std::uint64_t minutes = 0;             ///< --time: 2 x seconds + 10 min, whole minutes
  std::uint64_t mib = 0;                 ///< --mem
  std::vector<std::string> lines;        ///< the estimate and its basis, one sentence a line
};

/// Estimates the job's time and memory (docs/sweeps.md "The tuner").
TuneSlurmEstimate EstimateTuneSlurmJob(const TunePlan& plan, const TuneSlurmSettings& settings,
                                       const sweep::FlightCost& cost);

/// The job: `quadsmc tune DIR/scenario.toml --threads <the node's cores> --out DIR/tune` on one
/// exclusive node, requeued on pre-emption, its log appended to DIR/logs/tune.out.
std::string TuneSlurmScript(const TunePlan& plan, const TuneSlurmSettings& settings,
                            const TuneSlurmEstimate& estimate, const sweep::SlurmPaths& paths);
/// The command that submits it.
std::vector<std::string> TuneSubmitCommands(const sweep::SlurmPaths& paths);
/// submit.sh: that command as a script that prints the job id.
std::string TuneSubmitScript(const TunePlan& plan, const sweep::SlurmPaths& paths);
/// What makes a folder this tuning's job folder (slurm.json).
sweep::SlurmJob TuneSlurmJob(const TunePlan& plan);

}  // namespace quadsmc::tune
