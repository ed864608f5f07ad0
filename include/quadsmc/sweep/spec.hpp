#pragma once
/// @file The `[sweep]` table of a scenario file: sample count, master seed, distributions over
/// scenario keys, grids (docs/sweeps.md "The [sweep] table").
///
/// A sweep is a scenario plus a recipe for perturbing it: sample k applies one drawn value per
/// `[[sweep.vary]]` entry and one grid point of the `[[sweep.grid]]` axes, through the scenario
/// library's key-path overrides (scenario::ApplyOverride, the `--set` syntax), and every
/// controller of the scenario flies the result (paired comparison).

#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace quadsmc::sweep {

/// The most samples one sweep may have (sweep.samples and the grid size are checked against it).
inline constexpr std::uint64_t kMaxSamples = 1000000;
/// The most bootstrap resamples (sweep.bootstrap).
inline constexpr std::uint64_t kMaxBootstrap = 100000;

enum class DistributionKind {
  kUniform,          ///< min + u (max - min), u uniform in [0, 1)
  kNormal,           ///< mean + std_dev Phi^-1(u)
  kTruncatedNormal,  ///< normal restricted to [min, max] (inverse CDF, no rejection)
  kLogUniform,       ///< exp(uniform in [ln min, ln max)), 0 < min < max
  kChoice,           ///< one of `values`, each equally likely
  kRelative,         ///< nominal (1 + f), f uniform in [-percent/100, +percent/100)
  kSeed,             ///< a fresh 63-bit integer per sample, for an integer key (a seed)
};

/// The scenario-file spelling of a distribution ("truncated_normal").
std::string_view DistributionName(DistributionKind kind);

/// One `[[sweep.vary]]` entry: a scenario key and the distribution of its value.
struct ParameterSpec {
  std::string key;  ///< scenario key path, as for `--set` ("plant.mass", "plant.drag[3]")
  DistributionKind kind = DistributionKind::kUniform;
  double min = 0.0, max = 0.0;       ///< uniform, truncated_normal, log_uniform
  double mean = 0.0, std_dev = 0.0;  ///< normal, truncated_normal
  double percent = 0.0;              ///< relative: the half-width, in % of the nominal value
  double nominal = 0.0;              ///< relative: the scenario's value at `key`
  /// choice: the values as TOML text (what ApplyOverride receives) and as CSV cell text.
  std::vector<std::string> values, cells;
};

/// One `[[sweep.grid]]` axis: a key and its values (TOML text and CSV cell text).
struct GridAxis {
  std::string key;
  std::vector<std::string> values, cells;
};

/// A validated `[sweep]` table.
struct SweepSpec {
  std::uint64_t samples = 0;              ///< in [1, kMaxSamples]; a multiple of the grid size
  std::uint64_t seed = 0;                 ///< master seed
  std::uint64_t bootstrap = 1000;         ///< resamples for the 95 % confidence intervals
  std::vector<ParameterSpec> parameters;  ///< in file order
  std::vector<GridAxis> grid;             ///< in file order; the last axis varies fastest
  /// Metrics of the terminal table and of the paired win rates ("whole.x.rmse", ...).
  std::vector<std::string> compare;

  /// Number of grid points (1 without a grid).
  std::uint64_t GridPoints() const;
  /// The column names of the drawn values: parameter keys, then grid keys.
  std::vector<std::string> DrawnColumns() const;
  /// Canonical TOML text of the spec (the sweep's identity: part of its hash).
  std::string ToToml() const;
};

/// One scenario key set for one sample.
struct Assignment {
  std::string key;        ///< scenario key path
  std::string toml_text;  ///< the value as TOML text, for scenario::ApplyOverride
  std::string cell;       ///< the value as written in samples.csv
};

/// The values of sample `index`: one per parameter (drawn from its own counter-based stream,
/// keyed by the sample seed and the key path), then one per grid axis (grid point index % G).
/// A pure function of (spec, index).
std::vector<Assignment> DrawSample(const SweepSpec& spec, std::uint64_t index);

/// The node a scenario key path names in a fully explicit (effective) table, or nullptr. Same
/// syntax as scenario::ApplyOverride: keys, [i] indices, array-of-table elements by name, axis
/// names into six-element arrays.
const toml::node* FindScenarioKey(const toml::table& root, std::string_view path);

/// Reads and validates a `[sweep]` table. `effective` is the scenario with every default filled
/// in (so a relative perturbation finds its nominal value and a key path can be checked);
/// `source` names the file for messages. Every drawn key is tried on a copy of `effective`
/// (at the bounds of bounded distributions, at the mean of normal ones, and at every choice or
/// grid value) through scenario::ScenarioFromTable, so an unknown key or an out-of-domain bound
/// is rejected before anything runs. `metric_names` are the metrics the runs produce (for
/// `compare`, whose default is the RMSE of the six axes over the first metric window).
/// Throws scenario::ScenarioError naming the sweep key path ("sweep.vary[2].std_dev"), the value
/// and what is allowed.
SweepSpec ParseSweepSpec(const toml::table& sweep, const toml::table& effective,
                         std::string_view source, const std::vector<std::string>& metric_names);

}  // namespace quadsmc::sweep
