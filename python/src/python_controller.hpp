#pragma once
/// @file A controller written in Python: any callable (measurement, reference) -> four numbers
/// flies any registered plant through the same ClosedLoop as the C++ controllers
/// (docs/python.md "Python controllers"). Each sample calls back into Python with the GIL held.

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/mixer.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/simulation/simulation.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc::python {

namespace py = pybind11;

/// What the callable's four numbers are.
enum class PythonOutput {
  kInputs,       ///< (u1, u2, u3, u4): thrust [N], roll, pitch and yaw torques [N m]
  kRotorSpeeds,  ///< (w1, w2, w3, w4) [rad/s], through the plant's mixer u = M w^2 (model.md §3)
};

struct PythonControllerConfig {
  std::string name = "python";
  /// The callable. Shared so that copies of the configuration need no GIL; the last owner
  /// releases it with the GIL held.
  std::shared_ptr<py::object> callable;
  PythonOutput output = PythonOutput::kInputs;
};

/// What the callable receives: the measurement it controls from, with the time of the sample.
struct SampleMeasurement {
  double t = 0.0;
  VehicleMeasurement m;
};
/// The reference at that instant.
struct SampleReference {
  double t = 0.0;
  ReferenceSample ref;
};

struct PythonControllerOutput {
  using Integral = Eigen::Matrix<double, 0, 1>;
  Vec4 u = Vec4::Zero();
  Integral integral_rate;
};

/// Satisfies ControllerModel (quadsmc/simulation/concepts.hpp). Not registered: it is built only
/// by the Python module, which instantiates ClosedLoop<Plant, PythonController> for every
/// registered plant.
class PythonController final {
 public:
  static constexpr std::string_view kName = "python";
  static constexpr std::string_view kHelp =
      "a Python callable (measurement, reference) -> (u1, u2, u3, u4) or rotor speeds";
  using Config = PythonControllerConfig;
  using Output = PythonControllerOutput;
  using Integral = PythonControllerOutput::Integral;
  static constexpr int kIntegralStates = 0;
  static constexpr std::array<std::string_view, 0> kLogColumns = {};

  PythonController(Config config, const Mixer& mixer) : config_(std::move(config)), mixer_(mixer) {}

  /// Calls the callable's reset() when it has one (a Python controller with memory).
  void Reset();
  void Evaluate(double t, const VehicleMeasurement& m, const ReferenceSample& ref, const Integral&,
                Output& out) const {
    out.u = Call(t, m, ref);
  }
  void CommitMajorStep(double, const Output&) {}
  void SampledStep(double t, double, const VehicleMeasurement& m, const ReferenceSample& ref,
                   Output& out) {
    out.u = Call(t, m, ref);
  }
  /// No desired attitude of its own: logged level, so e_phi, e_theta, e_psi are the attitude.
  static void LogTo(const Output&, LogRow& row) { row.desired_euler = {0.0, 0.0, 0.0}; }

  const Config& config() const { return config_; }

 private:
  /// The callable's u for this sample (rotor speeds mapped through the mixer). Raises the
  /// callable's own exception, or ValueError when it does not return four finite-typed numbers.
  Vec4 Call(double t, const VehicleMeasurement& m, const ReferenceSample& ref) const;

  Config config_;
  Mixer mixer_;
};

/// The configuration of a Python object given as a controller: a callable, with optional
/// attributes `name` (str; default its __name__) and `output` ("inputs" or "rotor_speeds").
/// Raises TypeError for an object that is not callable, ValueError for an unknown output.
PythonControllerConfig PythonControllerConfigOf(const py::object& controller);

/// The controller flying `config`'s plant (the mixer of its vehicle).
PythonController MakePythonController(const SimulationConfig& config,
                                      const PythonControllerConfig& controller);

/// One whole flight of `config` with the Python controller (the GIL released between samples).
RunResult FlyPythonController(const SimulationConfig& config,
                              const PythonControllerConfig& controller);

}  // namespace quadsmc::python
