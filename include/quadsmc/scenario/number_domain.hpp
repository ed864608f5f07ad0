#pragma once
/// @file The set a number must lie in, with the words that describe it in messages: one
/// definition for the scenario keys (docs/scenarios.md) and the command-line options
/// (`quadsmc stability --horizon`), so the same range reads the same everywhere.

#include <cmath>
#include <string>

#include "quadsmc/common/validation.hpp"

namespace quadsmc::scenario {

/// Every member is finite (no nan or inf anywhere); the kind narrows it further.
struct NumberDomain {
  enum Kind {
    kFinite,       ///< any finite number
    kPositive,     ///< > 0
    kNonNegative,  ///< >= 0
    kOpen,         ///< (lo, hi)
    kClosed,       ///< [lo, hi]
    kGreater,      ///< > lo
    kLeftOpen,     ///< (lo, hi]
    kRightOpen     ///< [lo, hi)
  } kind = kFinite;
  double lo = 0.0, hi = 0.0;

  bool Contains(double v) const {
    if (!std::isfinite(v)) return false;
    switch (kind) {
      case kFinite:
        return true;
      case kPositive:
        return v > 0.0;
      case kNonNegative:
        return v >= 0.0;
      case kOpen:
        return v > lo && v < hi;
      case kClosed:
        return v >= lo && v <= hi;
      case kGreater:
        return v > lo;
      case kLeftOpen:
        return v > lo && v <= hi;
      case kRightOpen:
        return v >= lo && v < hi;
    }
    return false;
  }

  /// What "must be ..." says: "finite and > 0", "in [1, 2e+09]", "in the open interval (0, 1)".
  std::string Describe() const {
    switch (kind) {
      case kFinite:
        return "a finite number";
      case kPositive:
        return "finite and > 0";
      case kNonNegative:
        return "finite and >= 0";
      case kOpen:
        return "in the open interval (" + FormatDouble(lo) + ", " + FormatDouble(hi) + ")";
      case kClosed:
        return "in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
      case kGreater:
        return "finite and > " + FormatDouble(lo);
      case kLeftOpen:
        return "in (" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
      case kRightOpen:
        return "in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + ")";
    }
    return "";
  }
};

}  // namespace quadsmc::scenario
