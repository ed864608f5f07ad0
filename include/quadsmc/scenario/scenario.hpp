#pragma once
/// @file Scenario files: TOML text <-> a validated experiment description (docs/scenarios.md).
///
/// The pipeline is text -> toml::table (ParseScenarioText: ASCII pre-scan, then toml++) ->
/// overrides on the table (ApplyOverride, the same path syntax for `--set` and for sweeps) ->
/// Scenario (ScenarioFromTable: strict schema, every value checked, then the core Validate()s).
/// ScenarioToToml writes the effective scenario with every default filled in; loading that text
/// gives back the same Scenario (round trip).

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::scenario {

/// A scenario that cannot be used: unreadable file, malformed TOML, unknown key, wrong type,
/// value out of its domain. what() is the full one-line message
/// "FILE:LINE:COLUMN: KEY.PATH = VALUE: must be ALLOWED" (location omitted when unknown).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string message, std::string source, std::uint32_t line, std::uint32_t column,
                std::string key_path, std::string value, std::string allowed);
  const std::string& source() const { return source_; }      ///< file name, or "--set ..." text
  std::uint32_t line() const { return line_; }               ///< 1-based, 0 when unknown
  std::uint32_t column() const { return column_; }           ///< 1-based, 0 when unknown
  const std::string& key_path() const { return key_path_; }  ///< "vehicle.mass"; "" for syntax
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string source_;
  std::uint32_t line_, column_;
  std::string key_path_, value_, allowed_;
};

/// What `quadsmc run` writes, and its limits ([output] table).
struct OutputOptions {
  /// Output folder; empty means "out/<scenario name>" relative to the working directory.
  std::string directory;
  bool csv = true;   ///< write <controller>.csv (the log is kept only when true)
  bool plot = true;  ///< call the plotting step after writing (also `--no-plot`)
  /// Static figures `quadsmc run` draws besides the interactive report.html: a comma-separated
  /// subset of png, pdf, svg, or "none" (also `--formats`, which wins; docs/outputs.md).
  std::string formats = "none";
  /// Upper bound on the logs kept in memory, all controllers together [MiB] (default 2 GiB).
  double memory_limit_mib = 2048.0;
};

/// How the disturbance was described; SimulationConfig::disturbance is built from it.
struct DisturbanceSource {
  std::string preset = "paper";  ///< "paper" (docs/model.md §10) or "none"
  double onset = 30.0;           ///< [s], paper preset: the gate (or shift) time
  bool time_shifted = false;     ///< paper preset: sin(w (t - onset)) instead of gating
  double scale = 1.0;            ///< multiplies every component (docs/model.md §13 item 17)
  /// Components appended to the preset's (step gusts, extra x/y steps of docs/model.md §10...).
  std::vector<DisturbanceComponent> components;
};

/// A complete, validated experiment: one plant and reference flown by several controllers.
struct Scenario {
  std::string name = "scenario";  ///< [A-Za-z0-9_.-]+, names the output folder
  std::string description;
  std::string vehicle_preset = "paper";  ///< preset [vehicle] started from
  std::string plant_preset;  ///< preset [plant] started from; "" = the [vehicle] parameters
  DisturbanceSource disturbance;
  SimulationConfig simulation;
  std::vector<AnyControllerConfig> controllers;  ///< in file order; names unique
  std::vector<std::string> controller_presets;   ///< preset each controller started from
  OutputOptions output;
  std::string source;  ///< where it was read from (file name), for messages and the manifest
  bool has_sweep_table = false;  ///< the file has a [sweep] table (ignored here: quadsmc sweep)

  /// The output folder in force: output.directory, or "out/<name>".
  std::filesystem::path OutputDirectory() const;
  /// Bytes the kept logs of every controller need: LogRowCount * sizeof(LogRow) * controllers.
  std::uint64_t LogBytes() const;
  /// Bytes the metrics of one flight hold at their peak, kept log or not: the input history of
  /// the spectral share and its FFT work arrays (MetricsAccumulator::PeakBytes; the flights of
  /// `quadsmc run` follow one another, so one flight's at a time).
  std::uint64_t MetricsBytes() const;
};

/// The disturbance a source describes (the preset's components, then the extra ones).
DisturbanceSpec BuildDisturbance(const DisturbanceSource& source);

/// Rejects bytes the scenario format does not allow (non-ASCII and control characters outside
/// strings and comments) and constructs that crash the Debian toml++ 3.3 parser, then parses.
/// Throws ScenarioError with the location of the first problem.
toml::table ParseScenarioText(std::string_view text, std::string_view source_name);

/// Reads and parses a file (ParseScenarioText). Throws ScenarioError when it cannot be read.
toml::table ReadScenarioFile(const std::filesystem::path& path);

/// Converts a parsed table into a validated Scenario. Throws ScenarioError naming the key path,
/// the value and what is allowed, with the file, line and column of the offending value.
Scenario ScenarioFromTable(const toml::table& table, std::string_view source_name);

/// ReadScenarioFile, then each "key.path=value" override in order, then ScenarioFromTable.
Scenario LoadScenario(const std::filesystem::path& path,
                      const std::vector<std::string>& overrides = {});

/// Sets one key of a parsed scenario table (before conversion), for `--set` and sweeps.
///
/// Path syntax (docs/scenarios.md): dot-separated keys, each optionally followed by `[i]`
/// indices, e.g. `vehicle.mass`, `controllers[2].beta[2]`, `model.mixer.matrix[1][3]`.
/// In an array of tables a key selects the element by its `name` (or, without a name, its
/// `preset`): `controllers.asosmc.beta[2]`. Missing tables are created. An index into an array
/// that the file does not give (a per-axis array left at its preset value) records a partial
/// override `beta = { 2 = ... }`, which the loader merges into the preset's array; per-axis
/// arrays also accept axis names: `controllers.asosmc.beta.z`.
///
/// `value_text` is a TOML value (`0.07`, `true`, `[1, 2, 3]`, `"ode3"`); text that is not a
/// valid TOML value is taken as a string, so `simulation.integrator=rk4` works unquoted.
/// Throws ScenarioError for a malformed path, an index out of range, or a value that does not
/// parse. The caller re-validates by calling ScenarioFromTable.
void ApplyOverride(toml::table& table, std::string_view path, std::string_view value_text);

/// Splits "key.path=value" at the first '=' and calls ApplyOverride.
void ApplyOverrideAssignment(toml::table& table, std::string_view assignment);

/// The effective scenario as a TOML table / text, with every default filled in.
toml::table ScenarioToTable(const Scenario& scenario);
std::string ScenarioToToml(const Scenario& scenario);

/// One docs/model.md §13 option in force, for the manifest ("model.gravity" -> "z-up").
struct OptionEntry {
  std::string key;
  std::variant<std::string, double, bool> value;
  int spec_item = 0;  ///< docs/model.md §13 row number
};

/// Every docs/model.md §13 option in force, model-wide and per controller
/// ("controllers.<name>.<key>").
std::vector<OptionEntry> SpecOptions(const Scenario& scenario);

/// "did you mean" helper: the candidate nearest to `word` by edit distance, or "" when none is
/// close enough (distance <= max(2, |word| / 3)).
std::string NearestName(std::string_view word, const std::vector<std::string>& candidates);

/// FNV-1a 64-bit hash, as 16 lowercase hex digits (the manifest's scenario hash).
std::string Fnv1a64Hex(std::string_view text);

/// What `[output] formats` and `--formats` accept, as an error message says it.
inline constexpr const char* kFigureFormatsAllowed =
    "a comma-separated subset of png, pdf, svg (\"png,pdf\"), or \"none\"";
/// True when `text` is "none" or a comma-separated list of png, pdf, svg (no spaces).
bool IsFigureFormatList(std::string_view text);

}  // namespace quadsmc::scenario
