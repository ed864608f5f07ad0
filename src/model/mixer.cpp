#include "quadsmc/model/mixer.hpp"

#include <Eigen/LU>
#include <cmath>

namespace quadsmc {

Mixer::Mixer(const VehicleParameters& params, const MixerOptions& options)
    : clamp_(options.clamp_negative_squares) {
  const double b = params.thrust_coefficient, a = params.torque_coefficient;
  switch (options.pattern) {
    case MixerPattern::kSpecPlus:
      // docs/model.md §3: rotor 1 on +y, 2 on +x, 3 on -y, 4 on -x; rotors 2, 4 spin about +z.
      matrix_ << b, b, b, b,  //
          b, 0, -b, 0,        //
          0, -b, 0, b,        //
          a, -a, a, -a;
      spin_ << -1, 1, -1, 1;
      break;
    case MixerPattern::kBouabdallah:
      // Reversed spin directions: the yaw row and the sign of omega flip (docs/model.md §3).
      matrix_ << b, b, b, b,  //
          b, 0, -b, 0,        //
          0, -b, 0, b,        //
          -a, a, -a, a;
      spin_ << 1, -1, 1, -1;
      break;
    case MixerPattern::kCustom:
      matrix_ = options.custom_matrix;
      spin_ = options.custom_spin;
      break;
  }
  inverse_ = matrix_.inverse();
}

Vec4 Mixer::SquaredSpeedsFromInputs(const Vec4& u) const {
  Vec4 w2 = inverse_ * u;
  if (clamp_) w2 = w2.cwiseMax(0.0);
  return w2;
}

Vec4 Mixer::RotorSpeedsFromInputs(const Vec4& u) const {
  // Negative squares (possible without the clamp) give zero speed rather than nan.
  return SquaredSpeedsFromInputs(u).cwiseMax(0.0).cwiseSqrt();
}

}  // namespace quadsmc
