#pragma once
/// @file A SIMD batch of doubles, one sample per lane, with the math layer's functions lane-wise.
///
/// `Batch<N>` is N doubles in a GCC vector; its arithmetic is IEEE lane by lane, so with
/// -ffp-contract=off (the build's flag) a lane computes exactly what the same expression on a
/// double computes. The elementary functions are the SLEEF cinz functions of scalar.hpp at the
/// native width of the instruction set this file is compiled for (AVX: 4 lanes a call; otherwise
/// SSE2: 2), which give the same bits as the scalar ones: a flight in a lane equals the same
/// flight alone, bit for bit (docs/performance.md, "The math layer").
///
/// Everything here lives in an inline namespace named after that instruction set, so code built
/// for AVX (src/simulation/lanes_kernel.cpp, compiled once per instruction set) and code built
/// for the baseline never share a template instance: no AVX instruction can reach a function
/// the baseline build calls.

#include <immintrin.h>
#include <sleef.h>

#include <cstring>

#include "quadsmc/math/scalar.hpp"

#if defined(__AVX__)
#define QUADSMC_SIMD_ISA avx
#else
#define QUADSMC_SIMD_ISA sse2
#endif

namespace quadsmc::math {
inline namespace QUADSMC_SIMD_ISA {

#if defined(__AVX__)
using Native = __m256d;
inline constexpr int kNativeLanes = 4;
inline Native NativeSin(Native x) { return Sleef_cinz_sind4_u35avx(x); }
inline Native NativeCos(Native x) { return Sleef_cinz_cosd4_u35avx(x); }
inline void NativeSinCos(Native x, Native& s, Native& c) {
  const auto r = Sleef_cinz_sincosd4_u35avx(x);
  s = r.x;
  c = r.y;
}
inline Native NativeAtan(Native x) { return Sleef_cinz_atand4_u35avx(x); }
inline Native NativeAtan2(Native y, Native x) { return Sleef_cinz_atan2d4_u35avx(y, x); }
inline Native NativeExp(Native x) { return Sleef_cinz_expd4_u10avx(x); }
inline Native NativePow(Native x, Native y) { return Sleef_cinz_powd4_u10avx(x, y); }
inline Native NativeSqrt(Native x) { return _mm256_sqrt_pd(x); }
#else
using Native = __m128d;
inline constexpr int kNativeLanes = 2;
inline Native NativeSin(Native x) { return Sleef_cinz_sind2_u35sse2(x); }
inline Native NativeCos(Native x) { return Sleef_cinz_cosd2_u35sse2(x); }
inline void NativeSinCos(Native x, Native& s, Native& c) {
  const auto r = Sleef_cinz_sincosd2_u35sse2(x);
  s = r.x;
  c = r.y;
}
inline Native NativeAtan(Native x) { return Sleef_cinz_atand2_u35sse2(x); }
inline Native NativeAtan2(Native y, Native x) { return Sleef_cinz_atan2d2_u35sse2(y, x); }
inline Native NativeExp(Native x) { return Sleef_cinz_expd2_u10sse2(x); }
inline Native NativePow(Native x, Native y) { return Sleef_cinz_powd2_u10sse2(x, y); }
inline Native NativeSqrt(Native x) { return _mm_sqrt_pd(x); }
#endif

template <int N>
struct Mask;

/// GCC vector types of N doubles and of N 64-bit lane masks.
template <int N>
struct VectorOf;
template <>
struct VectorOf<2> {
  typedef double type __attribute__((vector_size(16)));
  typedef long long mask __attribute__((vector_size(16)));
};
template <>
struct VectorOf<4> {
  typedef double type __attribute__((vector_size(32)));
  typedef long long mask __attribute__((vector_size(32)));
};
template <>
struct VectorOf<8> {
  typedef double type __attribute__((vector_size(64)));
  typedef long long mask __attribute__((vector_size(64)));
};

/// N doubles, one per lane. Arithmetic with a double applies it to every lane.
template <int N>
struct Batch {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "lanes: a power of two, at least 2");
  static constexpr int kLanes = N;
  using Vector = typename VectorOf<N>::type;
  Vector v;

  Batch() = default;
  Batch(double x) : v(Vector{} + x) {}  // NOLINT(google-explicit-constructor): a broadcast
  explicit Batch(Vector x) : v(x) {}

  double operator[](int lane) const { return v[lane]; }
  void set(int lane, double x) { v[lane] = x; }

  friend Batch operator+(const Batch& a, const Batch& b) { return Batch(a.v + b.v); }
  friend Batch operator-(const Batch& a, const Batch& b) { return Batch(a.v - b.v); }
  friend Batch operator*(const Batch& a, const Batch& b) { return Batch(a.v * b.v); }
  friend Batch operator/(const Batch& a, const Batch& b) { return Batch(a.v / b.v); }
  friend Batch operator-(const Batch& a) { return Batch(-a.v); }
  Batch& operator+=(const Batch& b) {
    v += b.v;
    return *this;
  }
  Batch& operator-=(const Batch& b) {
    v -= b.v;
    return *this;
  }
  Batch& operator*=(const Batch& b) {
    v *= b.v;
    return *this;
  }
  Batch& operator/=(const Batch& b) {
    v /= b.v;
    return *this;
  }

  friend Mask<N> operator<(const Batch& a, const Batch& b) { return Mask<N>(a.v < b.v); }
  friend Mask<N> operator>(const Batch& a, const Batch& b) { return Mask<N>(a.v > b.v); }
  friend Mask<N> operator<=(const Batch& a, const Batch& b) { return Mask<N>(a.v <= b.v); }
  friend Mask<N> operator>=(const Batch& a, const Batch& b) { return Mask<N>(a.v >= b.v); }
  friend Mask<N> operator==(const Batch& a, const Batch& b) { return Mask<N>(a.v == b.v); }
};

/// A lane-wise condition: all bits set where true.
template <int N>
struct Mask {
  using Vector = typename VectorOf<N>::mask;
  Vector m;
  explicit Mask(Vector x) : m(x) {}
  bool operator[](int lane) const { return m[lane] != 0; }
  friend Mask operator&(const Mask& a, const Mask& b) { return Mask(a.m & b.m); }
  friend Mask operator|(const Mask& a, const Mask& b) { return Mask(a.m | b.m); }
  friend Mask operator!(const Mask& a) { return Mask(~a.m); }
  bool any() const {
    for (int l = 0; l < N; ++l)
      if (m[l] != 0) return true;
    return false;
  }
};

template <int N>
inline Batch<N> Select(const Mask<N>& condition, const Batch<N>& a, const Batch<N>& b) {
  return Batch<N>(condition.m ? a.v : b.v);
}
template <int N>
inline Mask<N> IsFinite(const Batch<N>& x) {
  return (x - x) == Batch<N>(0.0);  // inf - inf and nan - nan are nan
}

namespace detail {
/// f applied to each native-width chunk of x (N a multiple of the native width), or to x
/// zero-padded to it (N smaller).
template <int N, class F>
inline Batch<N> Chunked(const Batch<N>& x, F&& f) {
  Batch<N> r;
  if constexpr (N >= kNativeLanes) {
    for (int c = 0; c < N; c += kNativeLanes) {
      Native a;
      std::memcpy(&a, reinterpret_cast<const double*>(&x.v) + c, sizeof a);
      const Native y = f(a);
      std::memcpy(reinterpret_cast<double*>(&r.v) + c, &y, sizeof y);
    }
  } else {
    double in[kNativeLanes] = {}, out[kNativeLanes];
    std::memcpy(in, &x.v, sizeof x.v);
    Native a;
    std::memcpy(&a, in, sizeof a);
    const Native y = f(a);
    std::memcpy(out, &y, sizeof y);
    std::memcpy(&r.v, out, sizeof r.v);
  }
  return r;
}
template <int N, class F>
inline Batch<N> Chunked2(const Batch<N>& x, const Batch<N>& y, F&& f) {
  Batch<N> r;
  double in_x[N > kNativeLanes ? N : kNativeLanes] = {},
                                     in_y[N > kNativeLanes ? N : kNativeLanes] = {},
                                     out[N > kNativeLanes ? N : kNativeLanes];
  std::memcpy(in_x, &x.v, sizeof x.v);
  std::memcpy(in_y, &y.v, sizeof y.v);
  for (int c = 0; c < N; c += kNativeLanes) {
    Native a, b;
    std::memcpy(&a, in_x + c, sizeof a);
    std::memcpy(&b, in_y + c, sizeof b);
    const Native z = f(a, b);
    std::memcpy(out + c, &z, sizeof z);
  }
  std::memcpy(&r.v, out, sizeof r.v);
  return r;
}
}  // namespace detail

template <int N>
inline Batch<N> Sin(const Batch<N>& x) {
  return detail::Chunked(x, [](Native a) { return NativeSin(a); });
}
template <int N>
inline Batch<N> Cos(const Batch<N>& x) {
  return detail::Chunked(x, [](Native a) { return NativeCos(a); });
}
template <int N>
inline void SinCos(const Batch<N>& x, Batch<N>& s, Batch<N>& c) {
  Native cs[N > kNativeLanes ? N / kNativeLanes : 1];
  int k = 0;
  s = detail::Chunked(x, [&](Native a) {
    Native sn;
    NativeSinCos(a, sn, cs[k++]);
    return sn;
  });
  k = 0;
  c = detail::Chunked(x, [&](Native) { return cs[k++]; });
}
template <int N>
inline Batch<N> Atan(const Batch<N>& x) {
  return detail::Chunked(x, [](Native a) { return NativeAtan(a); });
}
template <int N>
inline Batch<N> Atan2(const Batch<N>& y, const Batch<N>& x) {
  return detail::Chunked2(y, x, [](Native a, Native b) { return NativeAtan2(a, b); });
}
template <int N>
inline Batch<N> Exp(const Batch<N>& x) {
  return detail::Chunked(x, [](Native a) { return NativeExp(a); });
}
template <int N>
inline Batch<N> Pow(const Batch<N>& x, const Batch<N>& y) {
  return detail::Chunked2(x, y, [](Native a, Native b) { return NativePow(a, b); });
}
template <int N>
inline Batch<N> Pow(const Batch<N>& x, double y) {
  return Pow(x, Batch<N>(y));
}
template <int N>
inline Batch<N> Sqrt(const Batch<N>& x) {
  return detail::Chunked(x, [](Native a) { return NativeSqrt(a); });
}
/// |x|: the sign bit cleared, as std::abs does (so |-0| = +0).
template <int N>
inline Batch<N> Abs(const Batch<N>& x) {
  using Bits = typename Mask<N>::Vector;
  Bits b;
  std::memcpy(&b, &x.v, sizeof b);
  b &= ~(Bits{} + static_cast<long long>(0x8000000000000000ULL));
  Batch<N> r;
  std::memcpy(&r.v, &b, sizeof b);
  return r;
}
/// Lane-wise Max, Min, Clamp and Sgn: the same choices as the double versions.
template <int N>
inline Batch<N> Max(const Batch<N>& a, const Batch<N>& b) {
  return Select(a < b, b, a);
}
template <int N>
inline Batch<N> Min(const Batch<N>& a, const Batch<N>& b) {
  return Select(b < a, b, a);
}
template <int N>
inline Batch<N> Clamp(const Batch<N>& x, double lo, double hi) {
  return Select(x < Batch<N>(lo), Batch<N>(lo), Select(Batch<N>(hi) < x, Batch<N>(hi), x));
}
template <int N>
inline Batch<N> Sgn(const Batch<N>& s) {
  return Select(s > Batch<N>(0.0), Batch<N>(1.0), Batch<N>(0.0)) -
         Select(s < Batch<N>(0.0), Batch<N>(1.0), Batch<N>(0.0));
}
template <int N>
inline double GetLane(const Batch<N>& x, int lane) {
  return x[lane];
}
template <int N>
inline void SetLane(Batch<N>& x, int lane, double v) {
  x.set(lane, v);
}

}  // namespace QUADSMC_SIMD_ISA
}  // namespace quadsmc::math
