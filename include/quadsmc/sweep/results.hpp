#pragma once
/// @file One sample's results and their text form: the rows of samples.csv and of the journal
/// (docs/sweeps.md "Outputs").
///
/// Every double is written with the shortest text that reads back as the same bits, so a result
/// read back from the journal or from a shard's samples.csv is identical to the one computed, and
/// a resumed or merged sweep writes the same bytes as an uninterrupted one.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::sweep {

/// The metrics of one run flattened to named numbers:
/// "<window>.<axis>.{rmse,iae,itae,max_abs}" for the six axes, "<window>.u<i>.{effort,
/// total_variation_rate,hf_power_share}" for the four inputs, per metric window, then
/// "z_step.settling_time" and "z_step.overshoot_percent" when the scenario judges the z step.
/// Every metric is "lower is better".
struct MetricLayout {
  std::vector<std::string> windows;  ///< window names, in the scenario's order
  bool z_step = false;
  bool rotor_saturation = false;  ///< the plant reports rotor saturation (w1..w4)
  std::vector<std::string> names;

  /// The layout of a scenario's runs (its effective metric windows and step spec).
  static MetricLayout ForSimulation(const SimulationConfig& config);
  /// Writes names.size() values; nan for a window the run does not have, and for the settling
  /// time of a z step that never settled.
  void Extract(const Metrics& metrics, double* out) const;
};

/// The outcome of one controller on one sample.
struct RunOutcome {
  RunStatus status = RunStatus::kCompleted;
  DivergenceReason reason = DivergenceReason::kNone;
  double end_time = 0.0;        ///< [s] the divergence time for a diverged run
  std::vector<double> metrics;  ///< MetricLayout::names order; ignored for a diverged run

  bool completed() const { return status == RunStatus::kCompleted; }
};

/// One sample: its index and seed, the values drawn for it (CSV cell text), and one outcome per
/// controller (the scenario's controller order).
struct SampleResult {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> drawn;
  std::vector<RunOutcome> runs;
};

/// The columns of samples.csv: sample, seed, the drawn keys, then per controller
/// "<controller>.status", "<controller>.reason", "<controller>.end_time" and
/// "<controller>.<metric>" for every metric. A diverged run's metric cells are empty (its
/// status says why), never numbers that look valid.
struct TableLayout {
  std::vector<std::string> drawn_columns;
  std::vector<std::string> controllers;
  MetricLayout metrics;

  std::vector<std::string> ColumnNames() const;
  std::string Header() const;  ///< the header line, without the newline
  /// One row, without the newline (shortest round-trip numbers, CSV quoting where needed).
  std::string FormatRow(const SampleResult& result) const;
  /// Reads a row written by FormatRow. Throws std::invalid_argument naming the column.
  SampleResult ParseRow(std::string_view line) const;
};

/// samples.csv: the header and one row per result (in the given order), each ending in "\n".
std::string SamplesCsv(const TableLayout& layout, const std::vector<SampleResult>& results);
/// Reads samples.csv text. Throws std::invalid_argument ("line N: ...") for a header that is not
/// this layout's or a malformed row.
std::vector<SampleResult> ParseSamplesCsv(const TableLayout& layout, std::string_view text);

/// Shortest round-trip text of a double ("nan", "inf", "-inf" when not finite).
std::string NumberText(double v);
/// The same as TOML: a float literal ("2.0" rather than "2", which TOML reads as an integer).
std::string TomlFloatText(double v);
/// Reads NumberText's output back (exact). Throws std::invalid_argument.
double ParseNumber(std::string_view text);

/// Splits one CSV line into cells ("" quoting as written by FormatRow). Throws
/// std::invalid_argument for an unterminated quote.
std::vector<std::string> SplitCsvLine(std::string_view line);
/// A cell as CSV: quoted when it holds a comma, a quote or a space at either end.
std::string CsvCell(std::string_view text);

/// A JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(std::string_view text);

}  // namespace quadsmc::sweep
