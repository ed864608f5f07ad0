#pragma once
/// @file What a controller sees of the vehicle: the seam between plant models and controllers.

#include <optional>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/euler_trig.hpp"

namespace quadsmc {

/// Initial condition of a flight, as world-frame position and velocity, Z-Y-X Euler angles and
/// their rates (docs/model.md §11: all zero by default). Every plant builds its state from it.
struct InitialCondition {
  Vec3 position = Vec3::Zero();     ///< p_W [m]: x, y, z (z up)
  Vec3 velocity = Vec3::Zero();     ///< v_W [m/s]
  Vec3 euler = Vec3::Zero();        ///< (phi, theta, psi) [rad]
  Vec3 euler_rates = Vec3::Zero();  ///< (phi', theta', psi') [rad/s] (docs/model.md §1)
  std::optional<Vec3> body_rates;    ///< rigid body: (p, q, r) [rad/s]; unset: from euler_rates
  std::optional<Vec4> rotor_speeds;  ///< rigid body: w1..w4 [rad/s]; unset: the hover speeds
};

/// The same quantities as measured at one instant, with the sines and cosines of the Euler
/// angles. Every plant model converts its own state to this (the paper's Euler-rate model reads
/// it off its state; a quaternion model derives it), so controllers never change.
struct VehicleMeasurement {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 euler = Vec3::Zero();
  Vec3 euler_rates = Vec3::Zero();
  EulerTrig trig;  ///< EulerTrigOf(euler): always consistent with `euler`

  /// The measurement of the given quantities, its trigonometry computed.
  static VehicleMeasurement Of(const Vec3& position, const Vec3& velocity, const Vec3& euler,
                               const Vec3& euler_rates) {
    return {position, velocity, euler, euler_rates, EulerTrigOf(euler[0], euler[1], euler[2])};
  }
  static VehicleMeasurement Of(const InitialCondition& c) {
    return Of(c.position, c.velocity, c.euler, c.euler_rates);
  }
};

}  // namespace quadsmc
