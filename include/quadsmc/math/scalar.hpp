#pragma once
/// @file The one math layer of the plant, controller, disturbance and metrics arithmetic.
///
/// The model and control kernels are templates over their scalar type T: `double`, or a SIMD
/// batch of doubles where several samples fly in lanes (quadsmc/math/batch.hpp). Every
/// elementary function and every data-dependent choice those kernels make goes through the
/// functions below, so a new scalar type needs overloads here and nowhere else.
///
/// The elementary functions are SLEEF's `cinz` family (docs/performance.md, "The math layer"):
/// written without fused multiply-add, and giving the same bits for 1, 2, 4 and 8 lanes on every
/// x86-64 instruction set. Sine, cosine and the arctangents are the 3.5-ULP versions (two to three
/// times faster than the 1-ULP ones, and a rounding error of 8e-16 relative is far below anything
/// a flight resolves); exp, pow, log and expm1 the 1-ULP ones (SLEEF has no others). Results therefore depend neither on
/// the CPU (glibc picks an FMA variant of sin where the CPU has one) nor on the C library's
/// version, and a flight in a SIMD lane equals the same flight flown alone, bit for bit. Sqrt
/// and Abs are exact in IEEE arithmetic and need no library.

#include <sleef.h>

#include <algorithm>
#include <cmath>

namespace quadsmc::math {

inline double Sin(double x) { return Sleef_cinz_sind1_u35purec(x); }
inline double Cos(double x) { return Sleef_cinz_cosd1_u35purec(x); }
/// sin x and cos x in one call (the same bits as Sin and Cos).
inline void SinCos(double x, double& s, double& c) {
  const auto r = Sleef_cinz_sincosd1_u35purec(x);
  s = r.x;
  c = r.y;
}
inline double Atan(double x) { return Sleef_cinz_atand1_u35purec(x); }
inline double Atan2(double y, double x) { return Sleef_cinz_atan2d1_u35purec(y, x); }
inline double Exp(double x) { return Sleef_cinz_expd1_u10purec(x); }
inline double Pow(double x, double y) { return Sleef_cinz_powd1_u10purec(x, y); }
inline double Log(double x) { return Sleef_cinz_logd1_u10purec(x); }
/// e^x - 1, accurate for small x.
inline double Expm1(double x) { return Sleef_cinz_expm1d1_u10purec(x); }
inline double Sqrt(double x) { return std::sqrt(x); }
inline double Abs(double x) { return std::abs(x); }

/// std::max(a, b): b when a < b, else a (so Max(nan, b) is nan, Max(a, nan) is a).
inline double Max(double a, double b) { return std::max(a, b); }
/// std::min(a, b): b when b < a, else a.
inline double Min(double a, double b) { return std::min(a, b); }
/// std::clamp(x, lo, hi): lo when x < lo, else hi when hi < x, else x.
inline double Clamp(double x, double lo, double hi) { return std::clamp(x, lo, hi); }
inline bool IsFinite(double x) { return std::isfinite(x); }
/// `condition ? a : b`, with both sides evaluated (a batch blends lane by lane).
inline double Select(bool condition, double a, double b) { return condition ? a : b; }

/// Lane access, so a kernel can fill or read a scalar and a batch alike: a double has one lane.
template <class T>
inline constexpr int kLanes = T::kLanes;
template <>
inline constexpr int kLanes<double> = 1;
inline double GetLane(double x, int /*lane*/) { return x; }
inline void SetLane(double& x, int /*lane*/, double v) { x = v; }

/// sgn with sgn(0) = 0 (docs/model.md §13 item 23, as MATLAB's sign and Simulink's Sign block).
inline double Sgn(double s) { return static_cast<double>((s > 0.0) - (s < 0.0)); }

}  // namespace quadsmc::math
