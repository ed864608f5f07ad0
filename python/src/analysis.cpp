// quadsmc.sweep, quadsmc.stability and quadsmc.tune: the data of summary.json, of `quadsmc
// stability --json` and of tune.json (docs/python.md "Sweeps, stability and tuning"). The C++
// runs without the GIL; a sweep polls Ctrl-C.
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/stability/stability_analysis.hpp"
#include "quadsmc/sweep/sweep.hpp"
#include "quadsmc/tune/tuner.hpp"
#include "stability_command.hpp"

namespace quadsmc::python {
namespace {

py::dict Sweep(const PyScenario& ps, const std::string& out, unsigned threads,
               const std::optional<std::string>& shard, const py::object& progress, int lanes) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("sweep(progress=...): a callable (done, total), got " +
                         py::repr(progress).cast<std::string>());
  // The CLI's planning: the file (or text) with the same --set assignments.
  const sweep::SweepPlan plan = ps.path ? sweep::PlanSweepFile(*ps.path, ps.overrides)
                                        : sweep::PlanSweep(ps.text, ps.source, ps.overrides);
  sweep::SweepOptions options;
  options.threads = threads;
  options.lanes = lanes;
  options.out = out;
  if (shard) options.shard = sweep::ParseShard(*shard);
  bool interrupted = false;
  std::optional<py::error_already_set> callback_error;
  options.cancel = [&] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {  // Ctrl-C (or another signal handler that raised)
      interrupted = true;
      return true;
    }
    return callback_error.has_value();
  };
  if (!progress.is_none())
    options.on_progress = [&](const sweep::Progress& p) {
      py::gil_scoped_acquire gil;
      if (callback_error) return;
      try {
        progress(p.done, p.total);
      } catch (py::error_already_set& e) {
        callback_error.emplace(std::move(e));
      }
    };
  sweep::SweepOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = sweep::RunSweep(plan, options);
  }
  if (interrupted) throw py::error_already_set();
  if (callback_error) throw std::move(*callback_error);
  py::dict d;
  d["finished"] = outcome.finished;
  d["ran"] = outcome.ran;
  d["resumed"] = outcome.resumed;
  d["wall_s"] = outcome.wall_s;
  if (outcome.finished)
    d["summary"] =
        py::module_::import("json").attr("loads")(sweep::SummaryJson(outcome.summary, plan.spec));
  else
    d["summary"] = py::none();
  return d;
}

py::object Stability(const PyScenario& ps, bool closed_loop,
                     std::optional<double> reaching_tolerance, std::optional<double> delta1,
                     std::optional<std::string> reduced_form, std::optional<std::string> integrator,
                     std::optional<double> horizon) {
  stability::StabilityOptions options;
  options.run_closed_loop = closed_loop;
  if (reaching_tolerance) options.reaching_tolerance = *reaching_tolerance;
  if (delta1) options.delta1 = *delta1;
  if (horizon) options.reduced.horizon = *horizon;
  if (reduced_form) {
    bool found = false;
    std::string names;
    for (const auto f :
         {stability::ReducedSystemForm::kSpec, stability::ReducedSystemForm::kPaperLiteral}) {
      names += (names.empty() ? "" : ", ") + std::string(stability::ReducedSystemFormName(f));
      if (*reduced_form == stability::ReducedSystemFormName(f)) {
        options.reduced_form = f;
        found = true;
      }
    }
    if (!found)
      throw py::value_error("stability(reduced_form='" + *reduced_form +
                            "'): must be one of: " + names);
  }
  if (integrator) {
    const auto kind = scenario::EnumFromName<IntegratorKind>(*integrator);
    if (!kind) {
      std::string names;
      for (const auto& e : scenario::EnumTable<IntegratorKind>())
        names += (names.empty() ? "" : ", ") + std::string(e.name);
      throw py::value_error("stability(integrator='" + *integrator +
                            "'): must be one of: " + names);
    }
    options.reduced.integrator = *kind;
  }
  options.Validate();
  std::ostringstream out;
  {
    py::gil_scoped_release release;
    cli::RunStabilityCommand(ps.scenario.simulation, ps.scenario.controllers, /*json=*/true, out,
                             options);
  }
  return py::module_::import("json").attr("loads")(out.str());
}

py::object Tune(const PyScenario& ps, const std::string& out, std::optional<unsigned> threads,
                int lanes) {
  // The CLI's planning: the file (or text) with the same --set assignments, tune.* included.
  const tune::TunePlan plan = ps.path ? tune::PlanTuneFile(*ps.path, ps.overrides)
                                      : tune::PlanTune(ps.text, ps.source, ps.overrides);
  tune::TuneOptions options;
  options.out = out;
  options.threads = threads;
  options.lanes = lanes;
  tune::TuneOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = tune::RunTune(plan, options);
  }
  return py::module_::import("json").attr("loads")(tune::TuneJson(plan, outcome));
}

}  // namespace

void BindAnalysis(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sweep::SweepUsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const tune::TuneUsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const scenario::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  m.def("_sweep", &Sweep, py::arg("scenario"), py::arg("out"), py::arg("threads") = 0,
        py::arg("shard") = py::none(), py::arg("progress") = py::none(), py::arg("lanes") = 0);
  m.def("_stability", &Stability, py::arg("scenario"), py::arg("closed_loop") = true,
        py::arg("reaching_tolerance") = py::none(), py::arg("delta1") = py::none(),
        py::arg("reduced_form") = py::none(), py::arg("integrator") = py::none(),
        py::arg("horizon") = py::none());
  m.def("_tune", &Tune, py::arg("scenario"), py::arg("out"), py::arg("threads") = py::none(),
        py::arg("lanes") = 0);
}

}  // namespace quadsmc::python
