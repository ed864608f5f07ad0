#pragma once
/// @file The one math layer of the plant and controller arithmetic.
///
/// The model and control kernels are templates over their scalar type T: `double` today, and a
/// SIMD batch of doubles where several samples fly in lanes. Every elementary function and every
/// data-dependent choice those kernels make goes through the functions below, so a new scalar
/// type needs overloads here and nowhere else. For `double` each one is the C library's function
/// or the plain expression it replaces (same calls, same bits); a batch type overloads them with
/// lane-wise versions (a blend instead of a branch for Max, Clamp and Sgn).

#include <algorithm>
#include <cmath>

namespace quadsmc::math {

inline double Sin(double x) { return std::sin(x); }
inline double Cos(double x) { return std::cos(x); }
inline double Atan(double x) { return std::atan(x); }
inline double Atan2(double y, double x) { return std::atan2(y, x); }
inline double Exp(double x) { return std::exp(x); }
inline double Pow(double x, double y) { return std::pow(x, y); }
inline double Sqrt(double x) { return std::sqrt(x); }
inline double Abs(double x) { return std::abs(x); }

/// std::max(a, b): b when a < b, else a (so Max(nan, b) is nan, Max(a, nan) is a).
inline double Max(double a, double b) { return std::max(a, b); }
/// std::clamp(x, lo, hi).
inline double Clamp(double x, double lo, double hi) { return std::clamp(x, lo, hi); }

/// sgn with sgn(0) = 0 (docs/model.md §13 item 23, as MATLAB's sign and Simulink's Sign block).
inline double Sgn(double s) { return static_cast<double>((s > 0.0) - (s < 0.0)); }

}  // namespace quadsmc::math
