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
/// a flight resolves); exp, pow, log and expm1 the 1-ULP ones (SLEEF has no others), erfc its 1.5-ULP one. Results
/// therefore depend neither on the CPU (glibc picks an FMA variant of sin where the CPU has one)
/// nor on the C library's version, and a flight in a SIMD lane equals the same flight flown alone,
/// bit for bit. Sqrt and Abs are exact in IEEE arithmetic and need no library.

#include <emmintrin.h>
#include <sleef.h>

#include <algorithm>
#include <cmath>

namespace quadsmc::math {

/// What a result's bits depend on besides the inputs (recorded in manifests).
#define QUADSMC_STR2(x) #x
#define QUADSMC_STR(x) QUADSMC_STR2(x)
inline constexpr const char* kMathLayer =
    "SLEEF " QUADSMC_STR(SLEEF_VERSION_MAJOR) "." QUADSMC_STR(SLEEF_VERSION_MINOR) "." QUADSMC_STR(
        SLEEF_VERSION_PATCHLEVEL) " cinz (no FMA), -ffp-contract=off, quadsmc's radix-2 FFT";
#undef QUADSMC_STR
#undef QUADSMC_STR2

// One value through SLEEF's SSE2 function (every x86-64 CPU has SSE2) where that is faster than
// its scalar "purec" build (sine, cosine, exp, pow: about 1.5 times here), the purec build where
// it is not (the arctangents); every variant gives the same bits (docs/performance.md).
inline double Sin(double x) { return _mm_cvtsd_f64(Sleef_cinz_sind2_u35sse2(_mm_set_sd(x))); }
inline double Cos(double x) { return _mm_cvtsd_f64(Sleef_cinz_cosd2_u35sse2(_mm_set_sd(x))); }
/// sin x and cos x in one call (the same bits as Sin and Cos).
inline void SinCos(double x, double& s, double& c) {
  const auto r = Sleef_cinz_sincosd2_u35sse2(_mm_set_sd(x));
  s = _mm_cvtsd_f64(r.x);
  c = _mm_cvtsd_f64(r.y);
}
inline double Atan(double x) { return Sleef_cinz_atand1_u35purec(x); }
inline double Atan2(double y, double x) { return Sleef_cinz_atan2d1_u35purec(y, x); }
inline double Exp(double x) { return _mm_cvtsd_f64(Sleef_cinz_expd2_u10sse2(_mm_set_sd(x))); }
inline double Pow(double x, double y) {
  return _mm_cvtsd_f64(Sleef_cinz_powd2_u10sse2(_mm_set_sd(x), _mm_set_sd(y)));
}
inline double Log(double x) { return Sleef_cinz_logd1_u10purec(x); }
/// The complementary error function.
inline double Erfc(double x) { return Sleef_cinz_erfcd1_u15purec(x); }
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
