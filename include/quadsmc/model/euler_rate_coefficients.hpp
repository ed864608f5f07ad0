#pragma once
/// @file The constant coefficients of the Euler-rate model (docs/model.md §2, §6, §9).
///
/// One set, computed once per run from a vehicle's parameters and the model options, serves the
/// plant's right-hand side, the controller's equivalent control (from the nominal vehicle) and
/// `quadsmc equations`, so the three can never disagree on a coefficient.

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"

namespace quadsmc {

/// Coefficients of docs/model.md §2, each the factor of one term:
///   x''   = (u1/m)(c phi s theta c psi + s phi s psi) - (r1/m) x' + g_x d_x      (y, z alike)
///   phi'' = roll_coupling q r + roll_gyro q omega + roll_input u2 - roll_drag p + g_phi d_phi
/// and so on for theta and psi.
struct EulerRateCoefficients {
  double inv_mass = 0.0;                   ///< 1/m
  double gravity_signed = 0.0;             ///< -g with z up (default), +g with z down (§13 item 1)
  Vec3 lin_drag_over_mass = Vec3::Zero();  ///< r_i (1/m), i = x, y, z
  double roll_coupling = 0.0, pitch_coupling = 0.0, yaw_coupling = 0.0;  ///< (I_y - I_z)/I_x ...
  double roll_gyro = 0.0, pitch_gyro = 0.0;    ///< -J_r/I_x, +-J_r/I_y (§13 item 2)
  double roll_input = 0.0, pitch_input = 0.0;  ///< l/I_x, l/I_y
  double yaw_input = 0.0;                      ///< c/I_z (§13 item 3)
  double roll_drag = 0.0, pitch_drag = 0.0;    ///< r4 l/I_x, r5 l/I_y
  double yaw_drag = 0.0;                       ///< r6/I_z or r6 l/I_z (§13 item 4)
  Vec6 disturbance_gain = Vec6::Ones();        ///< 1, or 1/m and 1/I per axis (§13 item 15, §10)

  // The same quantities in the form the controller's equivalent control inverts them (§6).
  // Each is computed as the controller has always computed it (a quotient, not the product with
  // a reciprocal above), which keeps every result bit-identical to the paper reproduction.
  Vec3 drag_per_mass = Vec3::Zero();           ///< r_i / m, i = x, y, z
  double roll_scale = 0.0, pitch_scale = 0.0;  ///< I_x/l, I_y/l
  double yaw_scale = 0.0;                      ///< I_z/c
};

/// The coefficients of `params` under `options`. `yaw_drag` selects the yaw-drag form separately
/// because the controller's assumption (its own option) may differ from the plant's.
EulerRateCoefficients EulerRateCoefficientsOf(const VehicleParameters& params,
                                              const ModelOptions& options, YawDragForm yaw_drag);
inline EulerRateCoefficients EulerRateCoefficientsOf(const VehicleParameters& params,
                                                     const ModelOptions& options) {
  return EulerRateCoefficientsOf(params, options, options.yaw_drag);
}

}  // namespace quadsmc
