#pragma once
/// @file Reference trajectories with analytic first and second derivatives (docs/model.md §11).

#include <string>
#include <variant>
#include <vector>

#include "quadsmc/common/types.hpp"

namespace quadsmc {

/// The reference at one instant: position, velocity, acceleration and yaw with derivatives.
struct ReferenceSample {
  Vec3 position = Vec3::Zero();                              ///< [m]
  Vec3 velocity = Vec3::Zero();                              ///< [m/s]
  Vec3 acceleration = Vec3::Zero();                          ///< [m/s^2]
  double yaw = 0.0, yaw_rate = 0.0, yaw_acceleration = 0.0;  ///< psi_d [rad] and derivatives
};

/// The paper's trajectory (docs/model.md §11): x = A sin(w t), y = A cos(w t), z = H * step(t -
/// t_s), yaw 0. The step's impulse is ignored: z_d' = z_d'' = 0.
struct PaperTrajectory {
  double amplitude = 2.0;          ///< A [m]
  double angular_frequency = 1.0;  ///< w [rad/s] (docs/model.md §13 item 18)
  double step_height = 1.5;        ///< H [m]
  double step_time = 1.0;          ///< t_s [s] (docs/model.md §13 item 19)
  double yaw = 0.0;                ///< psi_d [rad]
  bool operator==(const PaperTrajectory&) const = default;
};

/// Hold a point.
struct HoverReference {
  Vec3 position = Vec3(0, 0, 1);  ///< [m]
  double yaw = 0.0;               ///< [rad]
  bool operator==(const HoverReference&) const = default;
};

/// Constant-speed circle (climb_rate = 0) or helix about `center`:
/// x = cx + R cos(w t + phase), y = cy + R sin(w t + phase), z = cz + climb_rate t.
struct HelixReference {
  Vec3 center = Vec3(0, 0, 1);     ///< [m]
  double radius = 1.0;             ///< R [m]
  double angular_frequency = 0.5;  ///< w [rad/s]
  double climb_rate = 0.0;         ///< [m/s]
  double phase = 0.0;              ///< [rad]
  double yaw = 0.0;                ///< [rad]
  bool operator==(const HelixReference&) const = default;
};

/// Figure-eight (lemniscate of Gerono): x = cx + a sin(w t), y = cy + b sin(w t) cos(w t).
struct FigureEightReference {
  Vec3 center = Vec3(0, 0, 1);     ///< [m]
  double amplitude_x = 2.0;        ///< a [m]
  double amplitude_y = 2.0;        ///< b [m] (the lateral half-width is b/2)
  double angular_frequency = 0.5;  ///< w [rad/s]
  double yaw = 0.0;                ///< [rad]
  bool operator==(const FigureEightReference&) const = default;
};

using ReferenceSpec =
    std::variant<PaperTrajectory, HoverReference, HelixReference, FigureEightReference>;

/// Names of the alternatives, in variant order: "paper", "hover", "helix", "figure-eight".
std::vector<std::string> ReferenceKindNames();
std::string ReferenceKindName(const ReferenceSpec& spec);

/// Evaluate the reference and its analytic derivatives at time t [s]. Pure.
ReferenceSample SampleReference(const ReferenceSpec& spec, double t);

/// Throws ValidationError (field prefixed by `prefix`) for non-finite or out-of-domain values.
void ValidateReference(const ReferenceSpec& spec, const std::string& prefix = "reference");

}  // namespace quadsmc
