#pragma once
/// @file What the binding's source files share: the scenario object, the conversions of results
/// to Python, and one registration function per concern (docs/python.md).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "metrics_json.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::python {

namespace py = pybind11;

/// A scenario as the Python module holds it: the parsed table with the overrides applied so far,
/// and the validated Scenario that table converts to. The overrides are kept as `--set`
/// assignments so that a sweep plans the same file with the same overrides as the CLI.
struct PyScenario {
  std::optional<std::string> path;     ///< the file it was read from (Scenario.load)
  std::string text;                    ///< the text it was parsed from (Scenario.from_text)
  std::string source;                  ///< the name in messages: the path or "<text>"
  std::vector<std::string> overrides;  ///< "key.path=value", in the order applied
  toml::table table;
  scenario::Scenario scenario;
};

/// One finished flight as the dictionary the Python layer wraps in quadsmc.Result: metrics (the
/// run's entry of metrics.json), columns (the CLI's CSV header), log (column name -> float64
/// array, views of the run's rows without a copy) and wall_time_s.
py::dict ResultToPython(const scenario::Scenario& s, cli::RunRecord record);

/// The scenario's controller of that name; ValueError naming the caller and the scenario's
/// controllers when it has none.
const AnyControllerConfig& ControllerNamed(const scenario::Scenario& s, const std::string& name,
                                           const char* caller);

/// The Python value of a JSON document (dicts, lists, floats, None).
py::object JsonToPython(const nlohmann::json& j);

void BindScenario(py::module_& m);
void BindRun(py::module_& m);
void BindClosedLoop(py::module_& m);
void BindAnalysis(py::module_& m);

}  // namespace quadsmc::python
