// quadsmc.Scenario and quadsmc.ScenarioError: the CLI's scenario pipeline (load, --set, check)
// from Python, with the same validation (docs/python.md "Scenarios").
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <sstream>

#include "bindings.hpp"
#include "quadsmc/common/validation.hpp"

namespace quadsmc::python {
namespace {

/// The exception type, created once with the module (a new reference kept for its lifetime).
PyObject* g_scenario_error = nullptr;

py::object NoneIfEmpty(const std::string& s) {
  return s.empty() ? py::none() : py::object(py::str(s));
}
py::object NoneIfZero(std::uint32_t v) { return v == 0 ? py::none() : py::object(py::int_(v)); }

[[noreturn]] void Raise(const std::string& message, py::object file, py::object line,
                        py::object column, py::object key, py::object value, py::object range) {
  py::object error = py::reinterpret_borrow<py::object>(g_scenario_error)(message);
  error.attr("file") = std::move(file);
  error.attr("line") = std::move(line);
  error.attr("column") = std::move(column);
  error.attr("key") = std::move(key);
  error.attr("value") = std::move(value);
  error.attr("range") = std::move(range);
  PyErr_SetObject(g_scenario_error, error.ptr());
  throw py::error_already_set();
}

/// The TOML value text of a Python value, as `--set key=TEXT` takes it. A str is passed as the
/// CLI's text (a TOML value, or a bare word taken as a string: "rk4").
std::string ValueText(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return py::repr(v).cast<std::string>();  // shortest round trip, TOML float syntax
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    bool first = true;
    for (const py::handle item : v) {
      if (!first) out += ", ";
      first = false;
      if (py::isinstance<py::str>(item)) {
        // Inside an array a word must be a TOML string: quote it (JSON escaping is TOML's).
        out += py::module_::import("json").attr("dumps")(item).cast<std::string>();
      } else {
        out += ValueText(item, key);
      }
    }
    return out + "]";
  }
  throw py::type_error("Scenario.set('" + key +
                       "', ...): a bool, int, float, str or a list of "
                       "them, got " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
}

/// Converts the table (overrides applied) and commits it when it validates: a failed set leaves
/// the scenario as it was.
void Commit(PyScenario& s, toml::table table) {
  scenario::Scenario converted = scenario::ScenarioFromTable(table, s.source);
  s.table = std::move(table);
  s.scenario = std::move(converted);
}

PyScenario FromTable(toml::table table, std::optional<std::string> path, std::string text,
                     std::string source) {
  PyScenario s;
  s.path = std::move(path);
  s.text = std::move(text);
  s.source = std::move(source);
  Commit(s, std::move(table));
  return s;
}

void SetOne(PyScenario& s, const std::string& key, const py::handle& value) {
  if (key.empty() || key.find('=') != std::string::npos)
    throw py::value_error("Scenario.set: the key must be a key path such as 'vehicle.mass', got '" +
                          key + "'");
  const std::string text = ValueText(value, key);
  toml::table copy = s.table;
  scenario::ApplyOverride(copy, key, text);
  Commit(s, std::move(copy));
  s.overrides.push_back(key + "=" + text);
}

/// Raises ScenarioError with the fields of a ValidationError (no file: the value in force is out
/// of range, whichever way it was given).
[[noreturn]] void RaiseValidationError(const ValidationError& e) {
  Raise(e.what(), py::none(), py::none(), py::none(), NoneIfEmpty(e.field()),
        NoneIfEmpty(e.value()), NoneIfEmpty(e.allowed()));
}

}  // namespace

void BindScenario(py::module_& m) {
  g_scenario_error = PyErr_NewExceptionWithDoc(
      "quadsmc.ScenarioError",
      "A scenario that cannot be used (unreadable file, malformed TOML, unknown key, value out of "
      "its range). Attributes: file, line, column, key, value, range (None where unknown).",
      PyExc_ValueError, nullptr);
  if (g_scenario_error == nullptr) throw py::error_already_set();
  for (const char* attr : {"file", "line", "column", "key", "value", "range"})
    PyObject_SetAttrString(g_scenario_error, attr, Py_None);
  m.attr("ScenarioError") = py::handle(g_scenario_error);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::ScenarioError& e) {
      Raise(e.what(), NoneIfEmpty(e.source()), NoneIfZero(e.line()), NoneIfZero(e.column()),
            NoneIfEmpty(e.key_path()), NoneIfEmpty(e.value()), NoneIfEmpty(e.allowed()));
    } catch (const ValidationError& e) {
      RaiseValidationError(e);
    }
  });

  py::class_<PyScenario>(m, "Scenario",
                         "A validated scenario: the CLI's scenario file with its --set overrides "
                         "(docs/scenarios.md).")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            return FromTable(scenario::ReadScenarioFile(path), path.string(), "", path.string());
          },
          py::arg("path"),
          "Reads and validates a scenario file. Raises ScenarioError naming the file, line, "
          "key, value and allowed range.")
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& name) {
            return FromTable(scenario::ParseScenarioText(text, name), std::nullopt, text, name);
          },
          py::arg("text"), py::arg("name") = "<text>",
          "Parses and validates scenario TOML text; `name` stands for the file in messages.")
      .def(
          "set",
          [](PyScenario& s, const std::string& key, const py::object& value) -> PyScenario& {
            SetOne(s, key, value);
            return s;
          },
          py::arg("key"), py::arg("value"), py::return_value_policy::reference_internal,
          "Sets one key, as `quadsmc run --set key=value` does, and validates the result (a "
          "failed set changes nothing). value: bool, int, float, a list of them, or a str taken "
          "as the CLI's text ('rk4', '[1, 2, 3]'). Returns the scenario (chainable).")
      .def(
          "update",
          [](PyScenario& s, const py::dict& values) -> PyScenario& {
            // All keys applied to one table, validated once: keys that must change together
            // (simulation.step and simulation.duration) can be set together.
            toml::table copy = s.table;
            std::vector<std::string> applied;
            for (const auto& [k, v] : values) {
              const std::string key = py::str(k).cast<std::string>();
              const std::string text = ValueText(v, key);
              scenario::ApplyOverride(copy, key, text);
              applied.push_back(key + "=" + text);
            }
            Commit(s, std::move(copy));
            s.overrides.insert(s.overrides.end(), applied.begin(), applied.end());
            return s;
          },
          py::arg("values"), py::return_value_policy::reference_internal,
          "Sets several keys ({key: value}), validated together once. Returns the scenario.")
      .def(
          "check", [](const PyScenario& s) { return scenario::ScenarioToToml(s.scenario); },
          "The effective scenario as TOML text, every default filled in (`quadsmc check`).")
      .def(
          "copy", [](const PyScenario& s) { return PyScenario(s); }, "An independent copy.")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.name; })
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.source; },
          "The file name, or the name given to from_text.")
      .def_property_readonly(
          "overrides", [](const PyScenario& s) { return s.overrides; },
          "The assignments applied so far, as --set writes them.")
      .def_property_readonly(
          "controllers",
          [](const PyScenario& s) {
            std::vector<std::string> names;
            for (const AnyControllerConfig& c : s.scenario.controllers)
              names.push_back(ControllerName(c));
            return names;
          },
          "The names of the scenario's controllers, in file order.")
      .def_property_readonly("plant_model",
                             [](const PyScenario& s) { return s.scenario.simulation.plant_model; })
      .def_property_readonly("duration",
                             [](const PyScenario& s) { return s.scenario.simulation.duration; })
      .def_property_readonly("step", [](const PyScenario& s) { return s.scenario.simulation.step; })
      .def("__repr__", [](const PyScenario& s) {
        return "<quadsmc.Scenario '" + s.scenario.name + "' from " + s.source + ", " +
               std::to_string(s.overrides.size()) + " override(s)>";
      });
}

}  // namespace quadsmc::python
