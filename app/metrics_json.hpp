#pragma once
/// @file metrics.json (docs/outputs.md): the results of a run's flights as one JSON document. Pure
/// (no file, no clock), so the CLI and the Python module (python/) build the same document.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::cli {

/// One finished flight with its wall-clock time.
struct RunRecord {
  RunResult result;
  std::string law;  ///< LawLabel of its controller
  double wall_time_s = 0.0;
};

/// What the `law` column of the results says of a controller: the reaching law of the
/// sliding-mode kind ("asosmc", "csmc-bl", ...), the kind's name for the others ("pid").
std::string LawLabel(const AnyControllerConfig& controller);

/// A finite number, or null (JSON has no nan or inf).
nlohmann::json NumberOrNull(double v);

/// Whether a window of a run is complete: the run covered all of it.
bool WindowComplete(const RunRecord& run, const WindowMetrics& w);

/// metrics.json, in the structure fixed with the plotting step (docs/outputs.md).
nlohmann::json MetricsJson(const scenario::Scenario& s, const std::vector<RunRecord>& runs);

}  // namespace quadsmc::cli
