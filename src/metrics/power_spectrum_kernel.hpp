#pragma once
/// @file The power spectrum sums of the spectral share: a real-input FFT, radix 2, written once
/// over the lane type T (double, or a GCC vector of 2 or 4 doubles holding that many signals).
///
/// Every lane runs the same IEEE operations in the same order whatever T is (the build has
/// -ffp-contract=off), so a signal's sums have the same bits whether it is transformed alone,
/// in a pair (SSE2) or in a group of four (AVX). The share is defined in docs/outputs.md; the
/// FFT's design and speed are in docs/performance.md, "The spectral share". The blocking of the
/// stages (below) reorders independent butterflies only, so it changes no bit either.
///
/// Included by spectrum.cpp and spectrum_avx.cpp (built with -mavx). Everything here has
/// internal linkage and the file includes no other header of the project, and of the standard
/// library only C headers and <utility>'s index sequences (types, no functions): the AVX file
/// then compiles no inline function the rest of the library shares (docs/performance.md, "A
/// hazard").

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

namespace quadsmc::spectrum {
namespace {

/// The tables of one transform length N = 2 M (spectrum.cpp builds them): the stage twiddles,
/// e^{-i pi k / h} at index h - 1 + k for h = 1, 2, 4, ..., M/2 and k < h; the split twiddles
/// e^{-2 pi i k / N}, k < M/2; the bit reversal of log2 M bits, M entries.
struct Twiddles {
  const double* stage_re;
  const double* stage_im;
  const double* split_re;
  const double* split_im;
  const std::uint32_t* bit_reverse;
};

template <class T>
struct Complex {
  T re, im;
};

/// x in every lane: one broadcast (T{} + x would add a zero, which the compiler must keep).
template <class T, std::size_t... I>
inline T SplatLanes(double x, std::index_sequence<I...>) {
  return T{((void)I, x)...};
}
template <class T>
inline T Splat(double x) {
  if constexpr (sizeof(T) == sizeof(double))
    return x;
  else
    return SplatLanes<T>(x, std::make_index_sequence<sizeof(T) / sizeof(double)>{});
}

/// a, b <- a + w b, a - w b.
template <class T>
inline void Butterfly(Complex<T>& a, Complex<T>& b, double w_re, double w_im) {
  const T wr = Splat<T>(w_re), wi = Splat<T>(w_im);
  const T xr = b.re * wr - b.im * wi;
  const T xi = b.re * wi + b.im * wr;
  b.re = a.re - xr;
  b.im = a.im - xi;
  a.re = a.re + xr;
  a.im = a.im + xi;
}

/// One radix-2 stage of half-length h over the elements [lo, hi).
template <class T>
void Stage(Complex<T>* d, std::size_t h, const Twiddles& tw, std::size_t lo, std::size_t hi) {
  const double* wr = tw.stage_re + (h - 1);
  const double* wi = tw.stage_im + (h - 1);
  for (std::size_t b = lo; b < hi; b += 2 * h)
    for (std::size_t k = 0; k < h; ++k) Butterfly(d[b + k], d[b + k + h], wr[k], wi[k]);
}

/// The stages of half-lengths h and 2h in one pass (four elements in registers): the same
/// butterflies as two Stage calls, with half the memory traffic.
template <class T>
void TwoStages(Complex<T>* d, std::size_t h, const Twiddles& tw, std::size_t lo, std::size_t hi) {
  const double* r1 = tw.stage_re + (h - 1);
  const double* i1 = tw.stage_im + (h - 1);
  const double* r2 = tw.stage_re + (2 * h - 1);
  const double* i2 = tw.stage_im + (2 * h - 1);
  for (std::size_t b = lo; b < hi; b += 4 * h)
    for (std::size_t k = 0; k < h; ++k) {
      const std::size_t a = b + k;
      Complex<T> p = d[a], q = d[a + h], r = d[a + 2 * h], s = d[a + 3 * h];
      Butterfly(p, q, r1[k], i1[k]);
      Butterfly(r, s, r1[k], i1[k]);
      Butterfly(p, r, r2[k], i2[k]);
      Butterfly(q, s, r2[k + h], i2[k + h]);
      d[a] = p;
      d[a + h] = q;
      d[a + 2 * h] = r;
      d[a + 3 * h] = s;
    }
}

/// In-place FFT of M points in bit-reversed order (decimation in time). The stages whose
/// butterflies stay within a block of 16 KiB run block by block while the block is in the L1
/// cache; the longer ones pass over the whole array, two stages at a time.
template <class T>
void Fft(Complex<T>* d, std::size_t m, const Twiddles& tw) {
  constexpr std::size_t kBlockElements = 16384 / sizeof(Complex<T>);
  const std::size_t block = m < kBlockElements ? m : kBlockElements;
  int stages = 0;
  while ((std::size_t{1} << stages) < m) ++stages;
  std::size_t h = 1;
  int done = 0;
  for (std::size_t lo = 0; lo < m; lo += block) {
    h = 1;
    done = 0;
    if (stages % 2 == 1) {
      Stage(d, 1, tw, lo, lo + block);
      h = 2;
      done = 1;
    }
    for (; 4 * h <= block; h *= 4, done += 2) TwoStages(d, h, tw, lo, lo + block);
  }
  for (; done + 1 < stages; h *= 4, done += 2) TwoStages(d, h, tw, 0, m);
  if (done < stages) Stage(d, h, tw, 0, m);
}

/// For the lanes of T (signal l's sample j at x[j * stride + l], its mean mean[l]; `count`
/// samples zero-padded to n = 2M points): the sums of |X_k|^2 over the bins k = 1..M (total[l])
/// and over k = first_high..M (high[l]), each in increasing k. `work` holds M elements.
template <class T>
void PowerSums(const double* x, std::size_t count, std::size_t stride, const double* mean,
               std::size_t n, std::size_t first_high, const Twiddles& tw, Complex<T>* work,
               double* total, double* high) {
  const std::size_t m = n / 2;
  T mu;
  std::memcpy(&mu, mean, sizeof(T));
  // z_j = v_2j + i v_2j+1 (v = x - mean, zero beyond count), stored at bit-reversed j.
  for (std::size_t j = 0; j < m; ++j) {
    T even{}, odd{};
    if (2 * j < count) {
      std::memcpy(&even, x + 2 * j * stride, sizeof(T));
      even = even - mu;
    }
    if (2 * j + 1 < count) {
      std::memcpy(&odd, x + (2 * j + 1) * stride, sizeof(T));
      odd = odd - mu;
    }
    work[tw.bit_reverse[j]] = Complex<T>{even, odd};
  }
  Fft(work, m, tw);
  // The real spectrum from Z (the M-point FFT): with E = (Z_k + conj Z_M-k) / 2 and
  // O = (Z_k - conj Z_M-k) / 2i, X_k = E + W^k O and X_M-k = conj(E - W^k O), W = e^{-2 pi i/N}.
  // Each power is written over the element it came from (re), so no second array is needed:
  // bin k < M at work[k].re, bin M at work[0].im.
  {
    const T e = work[0].re, o = work[0].im;
    work[0].im = (e - o) * (e - o);  // X_M = E_0 - O_0, real
  }
  for (std::size_t k = 1; k < m / 2; ++k) {
    const T zr = work[k].re, zi = work[k].im;
    const T yr = work[m - k].re, yi = -work[m - k].im;
    const T er = (zr + yr) * 0.5, ei = (zi + yi) * 0.5;
    const T o_re = (zi - yi) * 0.5, o_im = (yr - zr) * 0.5;
    const T wr = Splat<T>(tw.split_re[k]), wi = Splat<T>(tw.split_im[k]);
    const T tr = o_re * wr - o_im * wi, ti = o_re * wi + o_im * wr;
    const T ar = er + tr, ai = ei + ti, cr = er - tr, ci = ei - ti;
    work[k].re = ar * ar + ai * ai;
    work[m - k].re = cr * cr + ci * ci;
  }
  if (m >= 2) {
    const T e = work[m / 2].re, o = work[m / 2].im;  // X_M/2 = E - i O with E, O real
    work[m / 2].re = e * e + o * o;
  }
  T sum{}, tail{};
  for (std::size_t k = 1; k <= m; ++k) {
    const T p = k < m ? work[k].re : work[0].im;
    sum = sum + p;
    if (k >= first_high) tail = tail + p;
  }
  std::memcpy(total, &sum, sizeof(T));
  std::memcpy(high, &tail, sizeof(T));
}

}  // namespace
}  // namespace quadsmc::spectrum
