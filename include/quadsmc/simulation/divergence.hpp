#pragma once
/// @file When a flight is declared diverged, and on which quantity.

#include <string_view>

namespace quadsmc {

/// The bounds of a flight (docs/model.md §1 angle limits; a configurable position bound).
struct DivergenceLimits {
  double max_tilt = 1.5707963267948966;  ///< |phi|, |theta| beyond this [rad] (90 deg)
  double max_position = 100.0;           ///< |x|, |y|, |z| beyond this [m]
};

enum class DivergenceReason {
  kNone,
  kNonFiniteState,  ///< a state became nan or inf
  kAttitudeLimit,   ///< |phi| or |theta| beyond DivergenceLimits::max_tilt
  kPositionLimit,   ///< a position coordinate beyond DivergenceLimits::max_position
};

/// What a plant's divergence check found: the reason, the quantity's name (a string literal of
/// the plant's) and its value, formatted after the step loop (no allocation in it).
struct Divergence {
  DivergenceReason reason = DivergenceReason::kNone;
  std::string_view quantity;
  double value = 0.0;
  double limit = 0.0;

  bool diverged() const { return reason != DivergenceReason::kNone; }
};

}  // namespace quadsmc
