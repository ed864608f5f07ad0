#pragma once
/// @file The open-loop controller: a constant thrust and no torque, whatever the vehicle does.
///
/// It sees the bare plant: with thrust = weight and ideal rotors a vehicle at rest stays at rest,
/// and any drift, lag or saturation is the plant's own (docs/realism.md).

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc {

struct OpenLoopConfig {
  std::string name = "open-loop-hover";
  /// u1 = thrust_to_weight x m g of the nominal vehicle; 1 holds the hover speed on every rotor.
  double thrust_to_weight = 1.0;

  /// Throws ValidationError naming "<name>.thrust_to_weight": finite and >= 0.
  void Validate() const;
};

struct OpenLoopOutput {
  using Integral = Eigen::Matrix<double, 0, 1>;
  Vec4 u = Vec4::Zero();  ///< (u1, 0, 0, 0)
  Integral integral_rate;
};

/// u = (thrust_to_weight m g, 0, 0, 0) at every sample. Satisfies ControllerModel
/// (quadsmc/simulation/concepts.hpp).
class OpenLoopController final {
 public:
  static constexpr std::string_view kName = "open-loop";
  static constexpr std::string_view kHelp =
      "a constant thrust (a multiple of the nominal weight) and no torque: the bare plant";
  using Config = OpenLoopConfig;
  using Output = OpenLoopOutput;
  using Integral = OpenLoopOutput::Integral;
  static constexpr int kIntegralStates = 0;
  static constexpr std::array<std::string_view, 0> kLogColumns = {};
  /// It holds the thrust whatever the reference: the conformance suite does not ask it to track.
  static constexpr bool kTracksReference = false;

  OpenLoopController(const OpenLoopConfig& config, const VehicleParameters& nominal)
      : config_(config), thrust_(config.thrust_to_weight * nominal.mass * nominal.gravity) {}

  void Reset() {}
  void Evaluate(double, const VehicleMeasurement&, const ReferenceSample&, const Integral&,
                OpenLoopOutput& out) const {
    out.u = Vec4(thrust_, 0.0, 0.0, 0.0);
  }
  void CommitMajorStep(double, const OpenLoopOutput&) {}
  void SampledStep(double t, double, const VehicleMeasurement& m, const ReferenceSample& ref,
                   OpenLoopOutput& out) {
    Evaluate(t, m, ref, Integral(), out);
  }
  /// The desired attitude is level: the errors e_phi, e_theta, e_psi are the attitude itself.
  static void LogTo(const OpenLoopOutput&, LogRow& row) { row.desired_euler = {0.0, 0.0, 0.0}; }

  const OpenLoopConfig& config() const { return config_; }

 private:
  OpenLoopConfig config_;
  double thrust_;
};

}  // namespace quadsmc
