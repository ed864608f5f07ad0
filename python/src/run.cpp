// quadsmc.run: the flights of a scenario as `quadsmc run` flies them, their logs handed over as
// one NumPy block (docs/python.md "Runs").
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cstring>

#include "bindings.hpp"
#include "python_controller.hpp"
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::python {

py::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = JsonToPython(v);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& v : j) l.append(JsonToPython(v));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

py::dict ResultToPython(const scenario::Scenario& s, cli::RunRecord record) {
  // The log is handed over as it is, without a copy: one (rows, doubles of a LogRow) block owning
  // the RunResult's rows, each column a strided view of it. A LogRow is doubles only, without
  // padding (static_assert in log.hpp); which double each column is, LogLayout::Flatten says: the
  // flattened row of a row that holds its own indices.
  constexpr std::size_t kRowDoubles = sizeof(LogRow) / sizeof(double);
  const LogLayout& layout = *record.result.layout;
  std::array<double, kRowDoubles> indices;
  for (std::size_t i = 0; i < kRowDoubles; ++i) indices[i] = static_cast<double>(i);
  LogRow probe;
  std::memcpy(static_cast<void*>(&probe), indices.data(), sizeof probe);  // doubles only
  std::vector<double> offsets(static_cast<std::size_t>(layout.size()));
  layout.Flatten(probe, offsets.data());

  auto* rows = new std::vector<LogRow>(std::move(record.result.log));
  const py::capsule owner(rows, [](void* p) { delete static_cast<std::vector<LogRow>*>(p); });
  const auto n = static_cast<py::ssize_t>(rows->size());
  const double* base = n > 0 ? reinterpret_cast<const double*>(rows->data()) : nullptr;
  py::dict log;
  for (std::size_t c = 0; c < offsets.size(); ++c) {
    const auto offset = static_cast<py::ssize_t>(offsets[c]);
    if (n == 0) {
      log[py::str(layout.names()[c])] = py::array_t<double>(0);
      continue;
    }
    log[py::str(layout.names()[c])] =
        py::array_t<double>({n}, {static_cast<py::ssize_t>(sizeof(LogRow))}, base + offset, owner);
  }
  py::dict d;
  d["columns"] = layout.names();
  d["log"] = std::move(log);
  d["wall_time_s"] = record.wall_time_s;
  std::vector<cli::RunRecord> one;
  one.push_back(std::move(record));  // its log moved out above
  d["metrics"] = JsonToPython(cli::MetricsJson(s, one)["runs"][0]);
  return d;
}

const AnyControllerConfig& ControllerNamed(const scenario::Scenario& s, const std::string& name,
                                           const char* caller) {
  for (const AnyControllerConfig& c : s.controllers)
    if (ControllerName(c) == name) return c;
  std::string names;
  for (const AnyControllerConfig& c : s.controllers)
    names += (names.empty() ? "" : ", ") + ControllerName(c);
  throw py::value_error(std::string(caller) + ": no controller named '" + name + "' in " +
                        s.source + " (controllers: " + names + ")");
}

namespace {

using Clock = std::chrono::steady_clock;

/// One controller of a run: a scenario controller or a Python one.
struct Flight {
  std::optional<AnyControllerConfig> config;
  std::optional<PythonControllerConfig> python;
};

std::vector<Flight> FlightsOf(const scenario::Scenario& s, const py::object& controllers) {
  std::vector<Flight> flights;
  if (controllers.is_none()) {
    for (const AnyControllerConfig& c : s.controllers) flights.push_back({c, std::nullopt});
    return flights;
  }
  if (py::isinstance<py::str>(controllers) || !py::isinstance<py::iterable>(controllers))
    throw py::type_error("run(controllers=...): a list of controller names or Python controllers");
  for (const py::handle item : controllers) {
    if (py::isinstance<py::str>(item)) {
      flights.push_back({ControllerNamed(s, item.cast<std::string>(), "run"), std::nullopt});
    } else {
      flights.push_back(
          {std::nullopt, PythonControllerConfigOf(py::reinterpret_borrow<py::object>(item))});
    }
  }
  return flights;
}

py::list Run(const PyScenario& ps, const py::object& controllers) {
  const scenario::Scenario& s = ps.scenario;
  const std::vector<Flight> flights = FlightsOf(s, controllers);
  py::list results;
  for (const Flight& f : flights) {
    cli::RunRecord rec;
    const auto t0 = Clock::now();
    if (f.config) {
      {
        py::gil_scoped_release release;
        rec.result = Simulate(s.simulation, *f.config);
      }
      rec.result.controller = ControllerName(*f.config);
      rec.law = cli::LawLabel(*f.config);
    } else {
      rec.result = FlyPythonController(s.simulation, *f.python);
      rec.law = std::string(PythonController::kName);
    }
    rec.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    results.append(ResultToPython(s, std::move(rec)));
  }
  return results;
}

}  // namespace

void BindRun(py::module_& m) {
  m.def("_run", &Run, py::arg("scenario"), py::arg("controllers") = py::none(),
        "The flights of the scenario (quadsmc.run wraps each in a Result).");
}

}  // namespace quadsmc::python
