#pragma once
/// @file The files `quadsmc run` writes (docs/outputs.md): CSV logs, metrics.json, metrics.csv,
/// manifest.json. Each file is written to a temporary name in the same folder and renamed when
/// complete, so an interrupted run never leaves a file that looks whole.

#include <cstdio>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "metrics_json.hpp"
#include "quadsmc/scenario/atomic_file.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::cli {

/// An output file could not be written (exit code 1).
using scenario::IoError;

/// Writes dir/name through a temporary and a rename (quadsmc/scenario/atomic_file.hpp).
using scenario::WriteFileAtomically;

/// Shortest text that reads back as the same double ("nan", "inf", "-inf" when not finite).
std::string ShortestDouble(double v);

/// Writes the CSV of one run: header the run's LogLayout, one row per logged step (shortest
/// round-trip precision). Returns false on a write error.
bool WriteLogCsv(std::FILE* f, const RunResult& result);

/// metrics.csv: controller,law,status,window,complete,channel,metric,value (long format).
std::string MetricsCsv(const std::vector<RunRecord>& runs, const scenario::Scenario& s);

/// What manifest.json records beyond the scenario.
struct ManifestContext {
  std::string start_time_utc;  ///< ISO 8601, "2024-01-01T12:00:00Z"
  std::vector<std::string> command_line;
  std::vector<std::string> overrides;  ///< the --set assignments
  std::vector<std::string> files;      ///< the files written, relative to the output folder
};
nlohmann::json ManifestJson(const scenario::Scenario& s, const std::vector<RunRecord>& runs,
                            const ManifestContext& context);

/// The effective scenario (ScenarioToTable) as a JSON object.
nlohmann::json ScenarioJson(const scenario::Scenario& s);

/// The current UTC time as ISO 8601 with a "Z" suffix.
std::string UtcNowIso8601();

/// Why `dir` cannot be an output folder (exists and is not a folder, or it or the folder it
/// would be created in cannot be written, with the system's reason), or nullopt. `run` and
/// `sweep` check it before any flight: exit code 2, nothing written.
std::optional<std::string> OutputFolderProblem(const std::filesystem::path& dir);

/// What wrote an output folder: `quadsmc run` (manifest.json), `quadsmc sweep` or `merge`
/// (sweep.json, or a journal.csv of a sweep under way), or neither (absent, empty, other files).
enum class FolderKind { kOther, kRun, kSweep };
FolderKind FolderKindOf(const std::filesystem::path& dir);

/// Names what `dir` holds when it belongs to the other kind of job: "the output folder of a
/// quadsmc sweep (sweep.json)". "" when `dir` may be written by a job of kind `writer`.
std::string ForeignFolderProblem(const std::filesystem::path& dir, FolderKind writer);

/// An error on `err` ("quadsmc: MESSAGE"), and, with `json_mode`, the {"error", "exit_code"}
/// object on `out`.
void PrintError(std::ostream& err, bool json_mode, std::ostream& out, const std::string& message,
                int code);

}  // namespace quadsmc::cli
