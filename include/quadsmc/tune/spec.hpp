#pragma once
/// @file The `[tune]` table of a scenario file: which controllers are tuned, their free gains and
/// bounds, the objective, the algorithm and its budget (docs/tuning.md "The [tune] table").
///
/// A gain is a scenario key path, as for `--set` and `[[sweep.vary]]`
/// ("controllers.sosmc.alpha.roll"); its controller is the one the path names. Every controller
/// that has gains is tuned on its own, with the same budget and objective, so a comparison after
/// tuning is one of equal effort.

#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/common/enum_names.hpp"

namespace quadsmc::tune {

/// How a gain's bounds map to the optimiser's unit interval.
enum class GainScale {
  kLinear,  ///< gain = min + u (max - min)
  kLog,     ///< gain = min (max / min)^u, 0 < min < max: equal steps in orders of magnitude
};

/// The optimisers (docs/tuning.md "Algorithms"): two from pagmo, three from NLopt.
enum class Algorithm {
  kCmaes,       ///< pagmo cmaes: global, derivative-free, scale-invariant (the default)
  kPso,         ///< pagmo pso_gen: global particle swarm, the swarm flown as one batch
  kCobyla,      ///< NLopt COBYLA: local, derivative-free, handles the bounds as constraints
  kBobyqa,      ///< NLopt BOBYQA: local, quadratic models within the bounds (two gains or more)
  kNelderMead,  ///< NLopt Nelder-Mead simplex with bounds: local
};

/// How the costs of the Monte Carlo samples combine into a candidate's cost.
enum class Statistic {
  kMean,      ///< the mean over the samples
  kQuantile,  ///< the `level` quantile (the ceil(level N)-th smallest cost)
  kCvar,      ///< the mean of the worst ceil((1 - level) N) costs (conditional value at risk)
};

/// Conditions from `quadsmc stability` that a candidate must meet before it is flown.
enum class Constraint {
  kSuperTwistingRobustness,  ///< Moreno-Osorio's sufficient condition, every channel and point
  kLyapunovPositiveDefinite,  ///< P of docs/model.md §8 positive definite, every channel and point
  kFiniteTimeBound,  ///< the certified T(x0) of every channel and point at most max_reaching_time
};

/// One free gain.
struct GainSpec {
  std::string key;         ///< scenario key path ("controllers.sosmc.alpha.roll")
  std::string controller;  ///< the controller the path names ("sosmc")
  double min = 0.0, max = 0.0;
  GainScale scale = GainScale::kLinear;
  double start = 0.0;  ///< the scenario's own value: the optimiser's starting point
};

/// One term of the objective: weight times a metric of the tuned controller's flight.
struct ObjectiveTerm {
  std::string metric;      ///< a metric name of the run ("after_disturbance.roll.rmse")
  double weight = 1.0;     ///< > 0
  std::size_t column = 0;  ///< its index in sweep::MetricLayout::names
};

/// The most evaluations one tuning may spend per controller.
inline constexpr std::uint64_t kMaxBudget = 1000000;

/// A validated `[tune]` table.
struct TuneSpec {
  std::vector<std::string> controllers;  ///< tuned, in the scenario's controller order
  std::vector<GainSpec> gains;           ///< in file order
  std::vector<ObjectiveTerm> objective;  ///< in file order
  Statistic statistic = Statistic::kMean;
  double level = 0.9;         ///< quantile / CVaR level, in (0, 1)
  std::uint64_t samples = 0;  ///< 0: the scenario itself; N: the [sweep] table's first N samples
  Algorithm algorithm = Algorithm::kCmaes;
  std::uint64_t budget = 200;      ///< evaluations per tuned controller
  std::uint64_t seed = 0;          ///< the optimiser's and the initial population's seed
  std::uint64_t population = 0;    ///< cmaes / pso population (0: the algorithm's default)
  unsigned threads = 0;            ///< 0: every core; never changes a result
  double penalty = 1e6;            ///< the cost of a flight that diverged (at least)
  std::vector<Constraint> constraints;
  /// The channels the constraints judge (default all six): a controller's untuned channels may
  /// fail a condition that no tuned gain can change.
  std::vector<Axis> constraint_axes = {kX, kY, kZ, kRoll, kPitch, kYaw};
  double max_reaching_time = std::numeric_limits<double>::infinity();  ///< [s] finite_time_bound

  /// The gains of one controller, in file order.
  std::vector<GainSpec> GainsOf(std::string_view controller) const;
  /// Canonical TOML text of the spec (threads left out: they never change a result).
  std::string ToToml() const;
};

/// The population a population-based algorithm uses for `dimension` gains when
/// TuneSpec::population is 0 (CMA-ES: 4 + floor(3 ln n), at least 5; PSO: 20); 1 for the local
/// methods, which evaluate one point at a time.
std::uint64_t PopulationOf(Algorithm algorithm, std::uint64_t population, std::size_t dimension);

/// Reads and validates a `[tune]` table. `effective` is the scenario with every default explicit
/// (so a gain's key can be found and its starting value read), `metric_names` the metrics of its
/// runs, `controllers` the scenario's controller names, `has_sweep` whether the file has a
/// [sweep] table (for `samples`). Every gain is tried at both bounds on a copy of `effective`
/// (scenario::ScenarioFromTable), so an unknown key, a gain that is not a number or a bound
/// outside the gain's valid range is rejected before anything runs. Throws
/// scenario::ScenarioError naming the key path ("tune.gain[1].min"), the value and what is
/// allowed.
TuneSpec ParseTuneSpec(const toml::table& tune, const toml::table& effective,
                       std::string_view source, const std::vector<std::string>& metric_names,
                       const std::vector<std::string>& controllers, bool has_sweep);

}  // namespace quadsmc::tune

namespace quadsmc {
#define QUADSMC_DECLARE_ENUM_TABLE(E) \
  template <>                         \
  std::span<const EnumEntry<E>> EnumTable();
QUADSMC_DECLARE_ENUM_TABLE(tune::GainScale)
QUADSMC_DECLARE_ENUM_TABLE(tune::Algorithm)
QUADSMC_DECLARE_ENUM_TABLE(tune::Statistic)
QUADSMC_DECLARE_ENUM_TABLE(tune::Constraint)
#undef QUADSMC_DECLARE_ENUM_TABLE
}  // namespace quadsmc
