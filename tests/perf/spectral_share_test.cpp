// The spectral share (its own real FFT, src/metrics/power_spectrum_kernel.hpp) against FFTW,
// against Eigen's kissfft (the FFT of the pre-optimisation core) and against a direct O(n^2) DFT
// in long double: three independent transforms. Same definition (zero padding to a power of two,
// one-sided bins 1..N/2, bin k above the cutoff when k / (N h) > cutoff), so the shares agree to
// rounding. The four-signal passes (AVX, SSE2 pairs) must equal each signal alone bit for bit.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <random>
#include <thread>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "../../src/metrics/spectrum.hpp"
#include "quadsmc/common/types.hpp"
#include "quadsmc/metrics/metrics.hpp"
#include "quadsmc/simulation/lanes.hpp"

namespace quadsmc {
namespace {

// See kHfShareTolerance in golden_value.hpp: a few 1e-14 expected, 1e-12 allowed.
constexpr double kTolerance = 1e-12;

/// HighFrequencyPowerShare of the pre-optimisation core: the same definition computed with
/// Eigen's kissfft on the zero-padded window.
double KissShare(const double* x, std::size_t n, double sample_period, double cutoff_hz) {
  if (n < 4) return 0.0;
  std::size_t padded = 1;
  while (padded < n) padded <<= 1;
  std::vector<double> v(padded, 0.0);
  double mean = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += x[k];
  mean /= static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = x[k] - mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, v);
  double total = 0.0, high = 0.0;
  const double df = 1.0 / (static_cast<double>(padded) * sample_period);
  for (std::size_t k = 1; k <= padded / 2; ++k) {
    const double power = std::norm(spectrum[k]);
    total += power;
    if (static_cast<double>(k) * df > cutoff_hz) high += power;
  }
  return total > 0.0 ? high / total : 0.0;
}

/// The same definition computed with FFTW's real-input FFT (its SIMD codelets allowed: a
/// reference, not the bits of any CPU in particular).
double FftwShare(const std::vector<double>& x, double sample_period, double cutoff_hz) {
  const std::size_t n = x.size();
  std::size_t padded = 1;
  while (padded < n) padded <<= 1;
  double* in = fftw_alloc_real(padded);
  fftw_complex* out = fftw_alloc_complex(padded / 2 + 1);
  const fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(padded), in, out, FFTW_ESTIMATE);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  for (std::size_t k = 0; k < padded; ++k) in[k] = k < n ? x[k] - mean : 0.0;
  fftw_execute(plan);
  double total = 0.0, high = 0.0;
  const double df = 1.0 / (static_cast<double>(padded) * sample_period);
  for (std::size_t k = 1; k <= padded / 2; ++k) {
    const double power = out[k][0] * out[k][0] + out[k][1] * out[k][1];
    total += power;
    if (static_cast<double>(k) * df > cutoff_hz) high += power;
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return total > 0.0 ? high / total : 0.0;
}

/// The share by the definition, with a direct DFT accumulated in long double (64-bit mantissa):
/// independent of both FFTs, and exact to ~1e-16 relative for these lengths.
double DirectShare(const std::vector<double>& x, double h, double cutoff) {
  const std::size_t n = x.size();
  std::size_t padded = 1;
  while (padded < n) padded <<= 1;
  long double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<long double>(n);
  long double total = 0, high = 0;
  const long double two_pi = 6.283185307179586476925286766559L;
  const double df = 1.0 / (static_cast<double>(padded) * h);
  for (std::size_t k = 1; k <= padded / 2; ++k) {
    long double re = 0, im = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const long double a =
          two_pi * static_cast<long double>((k * j) % padded) / static_cast<long double>(padded);
      re += (static_cast<long double>(x[j]) - mean) * std::cos(a);
      im -= (static_cast<long double>(x[j]) - mean) * std::sin(a);
    }
    const long double p = re * re + im * im;
    total += p;
    if (static_cast<double>(k) * df > cutoff) high += p;
  }
  return total > 0 ? static_cast<double>(high / total) : 0.0;
}

std::vector<double> Signal(std::size_t n, double h, std::mt19937_64& rng, int kind) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    switch (kind) {
      case 0:  // thrust-like: offset, slow manoeuvre, small chattering
        x[k] = 0.61 + 0.05 * std::sin(t) + 1e-3 * ((k % 2) ? 1.0 : -1.0) + 1e-4 * noise(rng);
        break;
      case 1:  // torque-like: tiny values
        x[k] = 1e-6 * std::sin(2 * kPi * 12.0 * t) + 3e-7 * noise(rng);
        break;
      case 2:  // white noise
        x[k] = noise(rng);
        break;
      default:  // a step
        x[k] = k < n / 3 ? 0.0 : 2.0;
    }
  }
  return x;
}

TEST(SpectralShare, AgreesWithKissfftAndFftwOverLengthsAndSignals) {
  std::mt19937_64 rng(77);
  const double h = 0.005;
  for (std::size_t n :
       {4, 5, 7, 8, 9, 31, 64, 100, 1000, 4096, 4097, 6000, 6001, 12001, 35001, 70000}) {
    for (int kind = 0; kind < 4; ++kind) {
      const std::vector<double> x = Signal(n, h, rng, kind);
      for (double cutoff : {10.0, 3.0, 49.0, 1000.0}) {
        const double fast = HighFrequencyPowerShare(x.data(), n, 1, h, cutoff);
        const double kiss = KissShare(x.data(), n, h, cutoff);
        EXPECT_NEAR(fast, kiss, kTolerance)
            << "n " << n << " kind " << kind << " cutoff " << cutoff;
        EXPECT_NEAR(fast, FftwShare(x, h, cutoff), kTolerance)
            << "n " << n << " kind " << kind << " cutoff " << cutoff;
      }
    }
  }
}

TEST(SpectralShare, LongWindowBeyondTheTableCacheAgreesWithKissfft) {
  // N = 2^21: the tables and the work array are made for the call and released after it.
  std::mt19937_64 rng(81);
  const std::size_t n = 1'100'000;
  const std::vector<double> x = Signal(n, 0.001, rng, 0);
  for (int repeat = 0; repeat < 2; ++repeat)
    EXPECT_NEAR(HighFrequencyPowerShare(x.data(), n, 1, 0.001, 10.0),
                KissShare(x.data(), n, 0.001, 10.0), kTolerance);
}

TEST(SpectralShare, AgreesWithADirectDft) {
  std::mt19937_64 rng(78);
  const double h = 0.01;
  for (std::size_t n : {4, 6, 16, 37, 128, 300}) {
    for (int kind = 0; kind < 4; ++kind) {
      const std::vector<double> x = Signal(n, h, rng, kind);
      EXPECT_NEAR(HighFrequencyPowerShare(x.data(), n, 1, h, 10.0), DirectShare(x, h, 10.0),
                  kTolerance)
          << "n " << n << " kind " << kind;
    }
  }
}

TEST(SpectralShare, StridedInputReadsEveryStrideTh) {
  std::mt19937_64 rng(79);
  const std::vector<double> x = Signal(5000, 0.005, rng, 0);
  std::vector<double> interleaved(4 * x.size(), 1e9);  // other lanes: garbage that must not leak
  for (std::size_t k = 0; k < x.size(); ++k) interleaved[4 * k + 2] = x[k];
  EXPECT_EQ(HighFrequencyPowerShare(interleaved.data() + 2, x.size(), 4, 0.005, 10.0),
            HighFrequencyPowerShare(x.data(), x.size(), 1, 0.005, 10.0));
}

TEST(SpectralShare, FourSignalsAtOnceEqualEachAloneBitForBit) {
  // The metrics transform their four inputs in one pass (four AVX lanes or two SSE2 pairs); each
  // share must be the one of that input alone, on every length (odd and even stage counts, the
  // blocked and the whole-array stages) and for both passes.
  std::mt19937_64 rng(82);
  for (std::size_t n : {4, 5, 8, 9, 33, 100, 1000, 4097, 6000, 6001, 12001, 70000}) {
    std::vector<double> x(4 * n);
    std::array<double, 4> mean{};
    for (int i = 0; i < 4; ++i) {
      const std::vector<double> signal = Signal(n, 0.005, rng, i);
      for (std::size_t k = 0; k < n; ++k) x[4 * k + static_cast<std::size_t>(i)] = signal[k];
      for (std::size_t k = 0; k < n; ++k) mean[static_cast<std::size_t>(i)] += signal[k];
      mean[static_cast<std::size_t>(i)] /= static_cast<double>(n);
    }
    for (double cutoff : {10.0, 49.0}) {
      const std::array<double, 4> fastest = spectrum::SharesOfFour(x.data(), n, mean, 0.005, cutoff);
      const std::array<double, 4> pairs = spectrum::SharesOfFour(
          x.data(), n, mean, 0.005, cutoff, spectrum::FourSignalPass::kSse2Pairs);
      for (std::size_t i = 0; i < 4; ++i) {
        const double alone =
            spectrum::ShareWithMean(x.data() + i, n, 4, mean[i], 0.005, cutoff);
        EXPECT_EQ(fastest[i], alone) << "n " << n << " signal " << i << " cutoff " << cutoff;
        EXPECT_EQ(pairs[i], alone) << "n " << n << " signal " << i << " cutoff " << cutoff;
      }
    }
  }
  // Which pass "fastest" was: the AVX one only where the CPU runs AVX.
  if (!LaneKernelRuns(LaneKernel::kAvx)) GTEST_LOG_(INFO) << "no AVX here: both passes are SSE2";
}

TEST(SpectralShare, ConstantSignalHasNoAcPower) {
  // 0.625 * 1024 sums exactly, so the mean removal leaves exact zeros. (A constant whose mean is
  // not exact leaves rounding noise, whose share is the ratio of two noises in either FFT.)
  const std::vector<double> x(1024, 0.625);
  EXPECT_EQ(HighFrequencyPowerShare(x.data(), x.size(), 1, 0.005, 10.0), 0.0);
  const std::vector<double> zero(1000, 0.0);
  EXPECT_EQ(HighFrequencyPowerShare(zero.data(), zero.size(), 1, 0.005, 10.0), 0.0);
}

TEST(SpectralShare, NyquistToneIsAllHighAndSlowToneAllLow) {
  std::vector<double> alternating(1024), slow(1024);
  for (std::size_t k = 0; k < 1024; ++k) {
    alternating[k] = (k % 2) ? 1.0 : -1.0;  // exactly the bin N/2 = 100 Hz at h = 5 ms
    slow[k] = std::cos(2 * kPi * 4.0 * static_cast<double>(k) / 1024.0);  // bin 4 exactly
  }
  EXPECT_NEAR(HighFrequencyPowerShare(alternating.data(), 1024, 1, 0.005, 10.0), 1.0, 1e-15);
  EXPECT_NEAR(HighFrequencyPowerShare(slow.data(), 1024, 1, 0.005, 10.0), 0.0, 1e-15);
}

}  // namespace
}  // namespace quadsmc

namespace quadsmc {
namespace {

TEST(SpectralShare, ConcurrentThreadsGetTheSameBitsAsOneThread) {
  // The sweep computes shares on every thread at once: the twiddle tables are shared (made per
  // length under a lock), the work arrays are per thread. Lengths are interleaved so threads make
  // tables concurrently; each share must equal, bit for bit, the one computed alone.
  std::mt19937_64 rng(80);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::vector<std::size_t> lengths = {4, 8, 17, 64, 1000, 6001, 12001, 40000, 300, 5};
  std::vector<std::vector<double>> signals;
  for (std::size_t n : lengths) {
    std::vector<double> x(n);
    for (double& v : x) v = noise(rng);
    signals.push_back(std::move(x));
  }
  constexpr int kThreads = 4, kRounds = 3;
  std::vector<std::vector<double>> got(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t i = 0; i < signals.size(); ++i) {
          const std::vector<double>& x =
              signals[(i + static_cast<std::size_t>(t)) % signals.size()];
          got[static_cast<std::size_t>(t)].push_back(
              HighFrequencyPowerShare(x.data(), x.size(), 1, 0.005, 10.0));
        }
    });
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t)
    for (int round = 0; round < kRounds; ++round)
      for (std::size_t i = 0; i < signals.size(); ++i) {
        const std::vector<double>& x = signals[(i + static_cast<std::size_t>(t)) % signals.size()];
        const double alone = HighFrequencyPowerShare(x.data(), x.size(), 1, 0.005, 10.0);
        EXPECT_EQ(
            got[static_cast<std::size_t>(t)][static_cast<std::size_t>(round) * signals.size() + i],
            alone)
            << "thread " << t << " length " << x.size();
      }
}

}  // namespace
}  // namespace quadsmc
