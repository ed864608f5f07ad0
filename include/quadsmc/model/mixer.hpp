#pragma once
/// @file The mixer of Eq. 2 (docs/model.md §3): rotor speeds squared <-> inputs u1..u4.

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"

namespace quadsmc {

/// The 4x4 matrix M of u = M w^2 with its inverse and the spin direction of each rotor.
/// Built once per run; all member functions are pure and allocation-free.
class Mixer {
 public:
  Mixer(const VehicleParameters& params, const MixerOptions& options);

  /// u = M w^2 (forward map; w^2 = squared rotor speeds [rad^2/s^2]).
  Vec4 InputsFromSquaredSpeeds(const Vec4& omega_sq) const { return matrix_ * omega_sq; }
  /// w^2 = M^-1 u, each clamped at 0 when the option asks (docs/model.md §3); may be negative
  /// otherwise.
  Vec4 SquaredSpeedsFromInputs(const Vec4& u) const;
  /// Rotor speeds [rad/s]: sqrt of the clamped squares (negative squares give 0 speed).
  Vec4 RotorSpeedsFromInputs(const Vec4& u) const;
  /// The signed sum omega = sum_i spin_i w_i (docs/model.md §2: -w1 + w2 - w3 + w4 by default).
  double SignedSpeedSum(const Vec4& rotor_speeds) const { return spin_.dot(rotor_speeds); }

  const Mat4& matrix() const { return matrix_; }
  const Mat4& inverse() const { return inverse_; }
  const Vec4& spin() const { return spin_; }

 private:
  Mat4 matrix_;
  Mat4 inverse_;
  Vec4 spin_;
  bool clamp_;
};

}  // namespace quadsmc
