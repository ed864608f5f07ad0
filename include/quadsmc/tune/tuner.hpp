#pragma once
/// @file `quadsmc tune`: the plan, the cost of a gain set, the crash-safe history and the tuning
/// of every controller with the same budget (docs/tuning.md).
///
/// Determinism: a candidate's cost is a pure function of the plan and its gains; a batch's
/// candidates are flown on a pool of threads and their results put back in request order; the
/// optimisers are seeded from tune.seed. So the history, the best gains and every output are the
/// same bytes whatever the thread count, and a run killed and resumed from its history.csv asks
/// for the same points and ends with the same result.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/scenario/atomic_file.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/sweep/results.hpp"
#include "quadsmc/sweep/spec.hpp"
#include "quadsmc/tune/optimizer.hpp"
#include "quadsmc/tune/spec.hpp"

namespace quadsmc::tune {

/// Bad usage that is not a scenario error: an output folder that holds another tuning, a
/// history edited by hand. Exit code 2.
class TuneUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything a tuning needs, derived once from the scenario file's text.
struct TunePlan {
  std::string source;       ///< the file name, for messages
  std::string source_text;  ///< the file's text (kept in tune-setup.json)
  std::vector<std::string> overrides;  ///< `--set key.path=value`, applied before planning
  scenario::Scenario base;             ///< the scenario without its [tune] and [sweep] tables
  toml::table effective;  ///< `base` with every default explicit, [plant] included
  /// The [sweep] table's draws, when tune.samples > 0.
  std::optional<sweep::SweepSpec> sweep;
  sweep::MetricLayout metrics;
  TuneSpec spec;
  std::string hash;  ///< FNV-1a 64 of the effective scenario, the sweep spec and the tune spec
};

/// Parses the text, applies the overrides (tune keys such as tune.budget included), splits off
/// [tune] and [sweep], validates the scenario and the tune spec. Throws scenario::ScenarioError
/// (exit 2) for any problem, naming the key path.
TunePlan PlanTune(std::string_view text, std::string_view source,
                  const std::vector<std::string>& overrides = {});
/// Reads the file (scenario::ScenarioError when unreadable), then PlanTune.
TunePlan PlanTuneFile(const std::filesystem::path& path,
                      const std::vector<std::string>& overrides = {});

/// What became of one candidate gain set.
enum class EvaluationStatus {
  kFlown,     ///< every flight completed
  kDiverged,  ///< at least one flight diverged (its cost: the penalty or more)
  kRejected,  ///< a constraint rejected the gains before any flight
  kInvalid,   ///< the scenario rejects the combination of gains (each bound alone is valid)
};
std::string_view EvaluationStatusName(EvaluationStatus s);

/// One row of history.csv.
struct Evaluation {
  std::uint64_t index = 0;     ///< 0 is the scenario's own gains
  std::vector<double> gains;   ///< the controller's tuned gains, in [[tune.gain]] order
  EvaluationStatus status = EvaluationStatus::kFlown;
  double cost = 0.0;
  std::uint64_t diverged = 0;  ///< flights that diverged (of max(1, tune.samples))
  std::string reason;  ///< the first divergence's reason, the constraints that failed, or why invalid
};

/// The cost levels (docs/tuning.md "Cost"): a completed flight costs its weighted metrics, at
/// most `penalty` (a larger value is cut to it); a diverged flight penalty (2 - t/T), between
/// penalty and twice it, earlier divergence costing more; a flight whose objective metric is not
/// a number, a rejected or an invalid candidate 2 penalty.
double FlightCost(const TunePlan& plan, const sweep::RunOutcome& run, double duration);

/// Evaluates candidate gain sets of one controller (values in [[tune.gain]] order) with
/// `threads` threads (0: every core). A candidate's Monte Carlo samples (tune.samples > 1) fly
/// `lanes` at a time in SIMD lanes where they may (FlyInLanes; 0: the widest this CPU runs, 1:
/// each alone). Pure: the same gains give the same Evaluation, bit for bit, whatever the
/// thread and lane counts. `index` is left 0.
std::vector<Evaluation> EvaluateCandidates(const TunePlan& plan, std::string_view controller,
                                           const std::vector<std::vector<double>>& candidates,
                                           unsigned threads, int lanes = 0);

/// The tuned controller's gain values for a point of the unit cube; the start point maps to the
/// scenario's values exactly.
std::vector<double> GainsAt(const std::vector<GainSpec>& gains, const std::vector<double>& unit);
/// The point of the unit cube of the scenario's own gain values.
std::vector<double> StartPoint(const std::vector<GainSpec>& gains);

/// Progress of a running tuning (for the terminal line).
struct TuneProgress {
  std::string controller;
  std::size_t controller_index = 0, controller_count = 0;
  std::uint64_t done = 0, budget = 0;  ///< evaluations of this controller
  std::uint64_t resumed = 0;           ///< of `done`, read back from history.csv
  double best = 0.0;
  double elapsed_s = 0.0;  ///< wall time of this controller's new evaluations
  bool finished = false;   ///< this controller's tuning has ended (its last report)
};

struct TuneOptions {
  std::optional<unsigned> threads;  ///< overrides tune.threads
  /// A candidate's samples per batch of SIMD lanes (EvaluateCandidates): 0 auto, 1, 2, 4 or 8.
  int lanes = 0;
  std::filesystem::path out;        ///< output folder (created)
  std::function<void(const TuneProgress&)> on_progress;  ///< after every batch
  /// Test hook: stop after this many new evaluations in all (0: no limit), leaving the history
  /// as a killed run would. The outputs are not written.
  std::uint64_t stop_after = 0;
};

/// The comparison flight of one gain set on the scenario itself.
struct ComparisonRun {
  sweep::RunOutcome outcome;
  double cost = 0.0;  ///< the objective of this one flight (FlightCost)
};

/// One controller's tuning.
struct ControllerTuning {
  std::string controller;
  std::vector<GainSpec> gains;
  std::vector<Evaluation> history;  ///< in evaluation order; history[0] is the start
  std::size_t best = 0;             ///< index of the lowest cost (the first of equal ones)
  std::uint64_t resumed = 0;        ///< evaluations read back from history.csv
  OptimizerOutcome optimizer;
  std::map<std::string, std::uint64_t> rejected;  ///< constraint name -> candidates it failed
  std::map<std::string, std::uint64_t> diverged;  ///< divergence reason -> flights
  std::uint64_t invalid = 0, clipped = 0;  ///< invalid candidates; flights cut to the penalty
  ComparisonRun before, after;  ///< the scenario flown with the start and the best gains
};

struct TuneOutcome {
  std::vector<ControllerTuning> controllers;
  std::string tuned_toml;  ///< the scenario with every controller's best gains
  bool finished = true;    ///< false when stop_after stopped it early
  double wall_s = 0.0;
};

/// Tunes every controller of the plan in turn (budget each), resuming from the histories in
/// `options.out`, then writes tuned.toml, tune.json and each <controller>/history.csv (every
/// file to a temporary name, then renamed; the histories grow by one flushed line per
/// evaluation). Throws TuneUsageError when `out` holds another tuning.
TuneOutcome RunTune(const TunePlan& plan, const TuneOptions& options);

/// tune.json text of an outcome.
std::string TuneJson(const TunePlan& plan, const TuneOutcome& outcome);

/// The default output folder: out/<scenario name>-tune.
std::filesystem::path DefaultTuneDirectory(const TunePlan& plan);

}  // namespace quadsmc::tune

namespace quadsmc {
template <>
std::span<const EnumEntry<tune::EvaluationStatus>> EnumTable();
}  // namespace quadsmc
