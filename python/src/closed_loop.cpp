// quadsmc.ClosedLoop, the Python controller and the measurement and reference objects it sees
// (docs/python.md "Stepping", "Python controllers").
#include "quadsmc/simulation/closed_loop.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <type_traits>

#include "bindings.hpp"
#include "python_controller.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/simulation/registry.hpp"

namespace quadsmc::python {
namespace {

py::array_t<double> Array(const double* data, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(data, data + n, a.mutable_data());
  return a;
}
py::array_t<double> Array(const Vec3& v) { return Array(v.data(), 3); }

Vec4 FourNumbers(const py::handle& value, const std::string& name) {
  auto fail = [&]() -> Vec4 {
    throw py::value_error("Python controller '" + name + "' returned " +
                          py::repr(value).cast<std::string>() +
                          ": expected 4 numbers (u1 [N], u2..u4 [N m], or rotor speeds [rad/s])");
  };
  if (!py::isinstance<py::sequence>(value) && !py::isinstance<py::array>(value)) return fail();
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(
      py::isinstance<py::array>(value) ? py::handle(value.attr("tolist")()) : value);
  if (py::len(seq) != 4) return fail();
  Vec4 u;
  for (int i = 0; i < 4; ++i) {
    const py::handle item = seq[static_cast<std::size_t>(i)];
    if (!PyNumber_Check(item.ptr()) || py::isinstance<py::str>(item)) return fail();
    u[i] = PyFloat_AsDouble(item.ptr());
    if (PyErr_Occurred()) throw py::error_already_set();
  }
  return u;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The Python controller

void PythonController::Reset() {
  py::gil_scoped_acquire gil;
  if (py::hasattr(*config_.callable, "reset")) config_.callable->attr("reset")();
}

Vec4 PythonController::Call(double t, const VehicleMeasurement& m,
                            const ReferenceSample& ref) const {
  py::gil_scoped_acquire gil;
  const py::object result = (*config_.callable)(SampleMeasurement{t, m}, SampleReference{t, ref});
  const Vec4 v = FourNumbers(result, config_.name);
  if (config_.output == PythonOutput::kInputs) return v;
  return mixer_.InputsFromSquaredSpeeds(v.cwiseProduct(v));
}

PythonControllerConfig PythonControllerConfigOf(const py::object& controller) {
  if (!PyCallable_Check(controller.ptr()))
    throw py::type_error(
        "a controller is a controller name of the scenario or a callable "
        "(measurement, reference) -> 4 numbers; got " +
        py::repr(controller).cast<std::string>());
  PythonControllerConfig c;
  if (py::hasattr(controller, "name") && py::isinstance<py::str>(controller.attr("name")))
    c.name = controller.attr("name").cast<std::string>();
  else if (py::hasattr(controller, "__name__"))
    c.name = py::str(controller.attr("__name__")).cast<std::string>();
  else
    c.name = py::str(py::type::handle_of(controller).attr("__name__")).cast<std::string>();
  if (py::hasattr(controller, "output")) {
    const py::object o = controller.attr("output");
    const std::string text = py::isinstance<py::str>(o) ? o.cast<std::string>() : "";
    if (text == "inputs")
      c.output = PythonOutput::kInputs;
    else if (text == "rotor_speeds")
      c.output = PythonOutput::kRotorSpeeds;
    else
      throw py::value_error("controller '" + c.name +
                            "': output = " + py::repr(o).cast<std::string>() +
                            ", must be one of: 'inputs', 'rotor_speeds'");
  }
  c.callable = std::shared_ptr<py::object>(new py::object(controller), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return c;
}

PythonController MakePythonController(const SimulationConfig& config,
                                      const PythonControllerConfig& controller) {
  return PythonController(controller, Mixer(config.plant, config.model.mixer));
}

RunResult FlyPythonController(const SimulationConfig& config,
                              const PythonControllerConfig& controller) {
  RunResult result;
  WithPlantModel(config.plant_model, [&](auto plant) {
    using P = typename decltype(plant)::type;
    ClosedLoop<P, PythonController> loop(config, MakePlant(plant, config),
                                         MakePythonController(config, controller), controller.name);
    py::gil_scoped_release release;
    loop.Reset();
    result = loop.Finish();
  });
  return result;
}

// ---------------------------------------------------------------------------------------------
// quadsmc.ClosedLoop

namespace {

/// One ClosedLoop<Plant, Controller> behind the calls the Python object makes (one virtual call
/// per call from Python, none in the step loop).
struct Loop {
  virtual ~Loop() = default;
  virtual void Reset(const InitialCondition& initial) = 0;
  virtual bool Step() = 0;
  virtual RunResult Finish() = 0;
  virtual bool finished() const = 0;
  virtual double time() const = 0;
  virtual std::vector<double> state() const = 0;
  virtual VehicleMeasurement measurement() const = 0;
  virtual const LogRow& last_row() const = 0;
  virtual const LogLayout& layout() const = 0;
};

template <PlantModel P, ControllerModel C>
struct LoopOf final : Loop {
  ClosedLoop<P, C> loop;
  LoopOf(const SimulationConfig& s, C controller, std::string name)
      : loop(s, MakePlant(std::type_identity<P>{}, s), std::move(controller), std::move(name)) {}
  void Reset(const InitialCondition& initial) override { loop.Reset(initial); }
  bool Step() override { return loop.Step(); }
  RunResult Finish() override { return loop.Finish(); }
  bool finished() const override { return loop.finished(); }
  double time() const override { return loop.time(); }
  std::vector<double> state() const override {
    const typename P::State x = loop.state();
    return {x.data(), x.data() + x.size()};
  }
  VehicleMeasurement measurement() const override { return loop.measurement(); }
  const LogRow& last_row() const override { return loop.last_row(); }
  const LogLayout& layout() const override { return *loop.Layout(); }
};

class PyClosedLoop {
  /// Runs `fn` without the GIL, one caller at a time: a second thread using the same loop while
  /// it flies gets an error instead of a data race.
  /// A flight whose step raised (a Python controller's exception) is left mid-step: only reset()
  /// may use it again.
  template <class Fn>
  auto Locked(Fn&& fn, bool resets = false) {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock())
      throw std::runtime_error(
          "ClosedLoop: in use (flying on another thread, or called from its own controller)");
    if (broken_ && !resets)
      throw std::runtime_error("ClosedLoop: the last step raised an exception; call reset()");
    py::gil_scoped_release release;
    try {
      if constexpr (std::is_void_v<decltype(fn())>) {
        fn();
        broken_ = false;
      } else {
        auto r = fn();
        broken_ = false;
        return r;
      }
    } catch (...) {
      broken_ = true;
      throw;
    }
  }
  /// Reads the loop, with the GIL, while no other thread flies it.
  template <class Fn>
  auto Peek(Fn&& fn) const {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock())
      throw std::runtime_error(
          "ClosedLoop: in use (flying on another thread, or called from its own controller)");
    return fn();
  }

 public:
  PyClosedLoop(const PyScenario& ps, const py::object& controller) : scenario_(ps.scenario) {
    const SimulationConfig& s = scenario_.simulation;
    if (py::isinstance<py::str>(controller)) {
      const AnyControllerConfig* found =
          &ControllerNamed(scenario_, controller.cast<std::string>(), "ClosedLoop");
      law_ = cli::LawLabel(*found);
      WithPlantModel(s.plant_model, [&](auto plant) {
        using P = typename decltype(plant)::type;
        VisitController(*found, [&](const auto& c, auto kind) {
          using C = typename decltype(kind)::type;
          loop_ = std::make_unique<LoopOf<P, C>>(s, MakeController(kind, s, c), c.name);
        });
      });
    } else {
      const PythonControllerConfig c = PythonControllerConfigOf(controller);
      law_ = std::string(PythonController::kName);
      WithPlantModel(s.plant_model, [&](auto plant) {
        using P = typename decltype(plant)::type;
        loop_ =
            std::make_unique<LoopOf<P, PythonController>>(s, MakePythonController(s, c), c.name);
      });
    }
    Reset(py::none());
  }

  void Reset(const py::object& initial_state) {
    InitialCondition initial = scenario_.simulation.initial;
    if (!initial_state.is_none()) initial = InitialFrom(initial_state);
    Locked([&] { loop_->Reset(initial); }, /*resets=*/true);
  }
  bool Step() {
    return Locked([&] { return loop_->Step(); });
  }
  bool RunUntil(double t) {
    if (!std::isfinite(t))
      throw py::value_error("ClosedLoop.run_until: t = " + FormatDouble(t) + ", must be finite");
    // The first control sample at or after t (within a rounding of the step grid).
    const double tolerance = 1e-9 * std::max(1.0, std::abs(t));
    return Locked([&] {
      bool running = !loop_->finished();
      while (running && loop_->time() + tolerance < t) running = loop_->Step();
      return running && !loop_->finished();
    });
  }
  py::dict Finish() {
    cli::RunRecord rec;
    rec.result = Locked([&] { return loop_->Finish(); });
    rec.law = law_;
    return ResultToPython(scenario_, std::move(rec));
  }

  bool finished() const {
    return Peek([&] { return loop_->finished(); });
  }
  double time() const {
    return Peek([&] { return loop_->time(); });
  }
  py::array_t<double> state() const {
    const std::vector<double> x = Peek([&] { return loop_->state(); });
    return Array(x.data(), static_cast<py::ssize_t>(x.size()));
  }
  SampleMeasurement measurement() const {
    return Peek([&] { return SampleMeasurement{loop_->time(), loop_->measurement()}; });
  }
  py::dict last_row() const {
    const LogLayout& layout = loop_->layout();
    std::vector<double> v(static_cast<std::size_t>(layout.size()));
    Peek([&] {
      layout.Flatten(loop_->last_row(), v.data());
      return 0;
    });
    py::dict d;
    for (std::size_t i = 0; i < v.size(); ++i) d[py::str(layout.names()[i])] = v[i];
    return d;
  }

 private:
  InitialCondition InitialFrom(const py::object& value) const {
    if (!py::isinstance<py::dict>(value))
      throw py::type_error(
          "ClosedLoop.reset(initial_state): a dict with keys position, velocity, "
          "euler, euler_rates (3 numbers each), body_rates (3), rotor_speeds (4)");
    InitialCondition c = scenario_.simulation.initial;
    auto vec = [](const py::handle& v, const std::string& key, int n) {
      std::vector<double> x;
      try {
        x = v.cast<std::vector<double>>();
      } catch (const py::cast_error&) {
        throw py::type_error("initial_state['" + key + "']: a sequence of numbers, got " +
                             py::repr(v).cast<std::string>());
      }
      if (static_cast<int>(x.size()) != n)
        throw py::value_error("initial_state['" + key + "']: " + std::to_string(x.size()) +
                              " numbers, expected " + std::to_string(n));
      for (int i = 0; i < n; ++i)
        RequireFinite("initial." + key + "[" + std::to_string(i) + "]",
                      x[static_cast<std::size_t>(i)]);
      return x;
    };
    for (const auto& [k, v] : value.cast<py::dict>()) {
      const std::string key = py::str(k).cast<std::string>();
      if (key == "position" || key == "velocity" || key == "euler" || key == "euler_rates") {
        const std::vector<double> x = vec(v, key, 3);
        Vec3& target = key == "position"   ? c.position
                       : key == "velocity" ? c.velocity
                       : key == "euler"    ? c.euler
                                           : c.euler_rates;
        target = Vec3(x[0], x[1], x[2]);
      } else if (key == "body_rates") {
        const std::vector<double> x = vec(v, key, 3);
        c.body_rates = Vec3(x[0], x[1], x[2]);
      } else if (key == "rotor_speeds") {
        const std::vector<double> x = vec(v, key, 4);
        c.rotor_speeds = Vec4(x[0], x[1], x[2], x[3]);
      } else {
        throw py::key_error("initial_state: unknown key '" + key +
                            "' (keys: position, velocity, euler, euler_rates, body_rates, "
                            "rotor_speeds)");
      }
    }
    SimulationConfig check = scenario_.simulation;
    check.initial = c;
    check.Validate();  // e.g. body_rates on the paper's model, rotor speeds out of range
    return c;
  }

  scenario::Scenario scenario_;
  std::string law_;
  std::unique_ptr<Loop> loop_;
  mutable std::mutex busy_;
  bool broken_ = false;
};

}  // namespace

void BindClosedLoop(py::module_& m) {
  py::class_<SampleMeasurement>(m, "Measurement",
                                "What a controller sees at a sample (docs/architecture.md "
                                "'The seams'): SI units, world frame, Z-Y-X Euler angles.")
      .def_property_readonly(
          "t", [](const SampleMeasurement& s) { return s.t; }, "[s]")
      .def_property_readonly(
          "position", [](const SampleMeasurement& s) { return Array(s.m.position); }, "x, y, z [m]")
      .def_property_readonly(
          "velocity", [](const SampleMeasurement& s) { return Array(s.m.velocity); }, "[m/s]")
      .def_property_readonly(
          "euler", [](const SampleMeasurement& s) { return Array(s.m.euler); },
          "phi, theta, psi [rad]")
      .def_property_readonly(
          "euler_rates", [](const SampleMeasurement& s) { return Array(s.m.euler_rates); },
          "[rad/s]")
      .def("__repr__", [](const SampleMeasurement& s) {
        return "<quadsmc.Measurement t=" + FormatDouble(s.t) + ">";
      });
  py::class_<SampleReference>(m, "Reference", "The reference at a sample, with its derivatives.")
      .def_property_readonly(
          "t", [](const SampleReference& s) { return s.t; }, "[s]")
      .def_property_readonly(
          "position", [](const SampleReference& s) { return Array(s.ref.position); }, "[m]")
      .def_property_readonly(
          "velocity", [](const SampleReference& s) { return Array(s.ref.velocity); }, "[m/s]")
      .def_property_readonly(
          "acceleration", [](const SampleReference& s) { return Array(s.ref.acceleration); },
          "[m/s^2]")
      .def_property_readonly(
          "yaw", [](const SampleReference& s) { return s.ref.yaw; }, "[rad]")
      .def_property_readonly(
          "yaw_rate", [](const SampleReference& s) { return s.ref.yaw_rate; }, "[rad/s]")
      .def_property_readonly(
          "yaw_acceleration", [](const SampleReference& s) { return s.ref.yaw_acceleration; },
          "[rad/s^2]")
      .def("__repr__", [](const SampleReference& s) {
        return "<quadsmc.Reference t=" + FormatDouble(s.t) + ">";
      });

  py::class_<PyClosedLoop>(m, "_ClosedLoop")
      .def(py::init<const PyScenario&, const py::object&>(), py::arg("scenario"),
           py::arg("controller"))
      .def("step", &PyClosedLoop::Step)
      .def("run_until", &PyClosedLoop::RunUntil, py::arg("t"))
      .def("reset", &PyClosedLoop::Reset, py::arg("initial_state") = py::none())
      .def("finish", &PyClosedLoop::Finish)
      .def_property_readonly("finished", &PyClosedLoop::finished)
      .def_property_readonly("time", &PyClosedLoop::time)
      .def_property_readonly("state", &PyClosedLoop::state)
      .def_property_readonly("measurement", &PyClosedLoop::measurement)
      .def_property_readonly("last_row", &PyClosedLoop::last_row);
}

}  // namespace quadsmc::python
