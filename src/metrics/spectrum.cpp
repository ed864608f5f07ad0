// The spectral share: the power sums of the zero-padded window by the real-input FFT of
// power_spectrum_kernel.hpp, four signals at a time (the metrics' four inputs) in one AVX pass
// or two SSE2 passes, with the same bits as one signal alone (docs/performance.md, "The
// spectral share"; checked against FFTW, Eigen's kissfft and a direct DFT in
// tests/perf/spectral_share_test.cpp).
#include "spectrum.hpp"

#include <sleef.h>

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "power_spectrum_kernel.hpp"
#include "quadsmc/metrics/metrics.hpp"

namespace quadsmc::spectrum {

// spectrum_avx.cpp, built with -mavx: called only where the CPU has AVX.
void PowerSumsOfFourAvx(const double* x, std::size_t count, const double* mean, std::size_t n,
                        std::size_t first_high, const double* const tables[4],
                        const std::uint32_t* bit_reverse, void* work, double* total, double* high);

namespace {

typedef double Pair __attribute__((vector_size(16)));
static_assert(sizeof(Complex<Pair>) == 32);
/// One work element of the widest pass (four signals, AVX: two vectors of four doubles), and
/// aligned as that pass's vectors require.
struct alignas(64) WorkElement {
  unsigned char bytes[64];
};
constexpr std::size_t kWidestElementBytes = sizeof(WorkElement);

std::size_t PaddedLength(std::size_t n) {
  std::size_t padded = 1;
  while (padded < n) padded <<= 1;
  return padded;
}

int Log2(std::size_t power_of_two) {
  int log2 = 0;
  while ((std::size_t{1} << log2) < power_of_two) ++log2;
  return log2;
}

/// The twiddles and bit reversal of one length N = 2M (power_spectrum_kernel.hpp, Twiddles).
/// Each twiddle is SLEEF's sincospi of an exact dyadic fraction (error below 0.506 ULP), so the
/// table has the same bits on every CPU.
class Tables {
 public:
  explicit Tables(std::size_t n)
      : stage_re_(n / 2),
        stage_im_(n / 2),
        split_re_(n / 4),
        split_im_(n / 4),
        bit_reverse_(n / 2) {
    const std::size_t m = n / 2;
    for (std::size_t h = 1; h < m; h <<= 1)
      for (std::size_t k = 0; k < h; ++k) {
        const auto w =
            Sleef_cinz_sincospid1_u05purec(-static_cast<double>(k) / static_cast<double>(h));
        stage_re_[h - 1 + k] = w.y;
        stage_im_[h - 1 + k] = w.x;
      }
    for (std::size_t k = 0; k < m / 2; ++k) {
      const auto w =
          Sleef_cinz_sincospid1_u05purec(-2.0 * static_cast<double>(k) / static_cast<double>(n));
      split_re_[k] = w.y;
      split_im_[k] = w.x;
    }
    const int bits = Log2(m);
    for (std::size_t j = 0; j < m; ++j) {
      std::uint32_t r = 0;
      for (int b = 0; b < bits; ++b)
        if ((j >> b) & 1U) r |= std::uint32_t{1} << (bits - 1 - b);
      bit_reverse_[j] = r;
    }
  }
  Twiddles View() const {
    return {stage_re_.data(), stage_im_.data(), split_re_.data(), split_im_.data(),
            bit_reverse_.data()};
  }
  static std::size_t Bytes(std::size_t n) {
    return (n / 2) * 2 * sizeof(double) + (n / 4) * 2 * sizeof(double) +
           (n / 2) * sizeof(std::uint32_t);
  }

 private:
  std::vector<double> stage_re_, stage_im_, split_re_, split_im_;
  std::vector<std::uint32_t> bit_reverse_;
};

/// The tables of length n: made on first use and kept for the process up to N = 2^kMaxCachedLog2
/// (a 175 min window at h = 10 ms); longer ones are made for the call (`local`).
constexpr int kMaxCachedLog2 = 20;

const Tables& TablesFor(std::size_t n, std::unique_ptr<Tables>& local) {
  if (Log2(n) > kMaxCachedLog2) {
    local = std::make_unique<Tables>(n);
    return *local;
  }
  static std::array<std::unique_ptr<Tables>, kMaxCachedLog2 + 1> cache;
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<Tables>& t = cache[static_cast<std::size_t>(Log2(n))];
  if (!t) t = std::make_unique<Tables>(n);
  return *t;  // never changed once made: read without the lock
}

// Work array per thread, kept between calls up to N = 2^20 points (32 MiB): repeated runs
// touch no fresh pages (a first touch costs ~16 us per 4 KiB page on the benchmark VM).
constexpr std::size_t kKeptWorkLength = std::size_t{1} << 20;

/// Bytes of the work array of length n (its widest use).
std::size_t WorkArrayBytes(std::size_t n) { return n / 2 * kWidestElementBytes; }

/// Runs `pass(work)` with a work array for length n: this thread's kept one, grown only, or
/// one of its own beyond the kept length.
template <class Pass>
void WithWork(std::size_t n, Pass&& pass) {
  thread_local std::vector<WorkElement> kept;
  std::vector<WorkElement> local;
  std::vector<WorkElement>* w = n > kKeptWorkLength ? &local : &kept;
  if (w->size() < n / 2) *w = std::vector<WorkElement>(n / 2);  // grown only
  pass(static_cast<void*>(w->data()));
}

/// The first bin above the cutoff: bins k = 1..N/2, bin k is high when k df > cutoff with
/// df = 1 / (N h) (the predicate grows with k, so the high bins are a tail); N/2 + 1 if none.
std::size_t FirstHighBin(std::size_t padded, double sample_period, double cutoff_hz) {
  const double df = 1.0 / (static_cast<double>(padded) * sample_period);
  std::size_t k = 1;
  while (k <= padded / 2 && !(static_cast<double>(k) * df > cutoff_hz)) ++k;
  return k;
}

double Share(double total, double high) { return total > 0.0 ? high / total : 0.0; }

double Mean(const double* x, std::size_t n, std::size_t stride) {
  double mean = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += x[k * stride];
  return mean / static_cast<double>(n);
}

using PowerSumsOfFourFn = void (*)(const double*, std::size_t, const double*, std::size_t,
                                   std::size_t, const double* const*, const std::uint32_t*, void*,
                                   double*, double*);

/// Four signals as two pairs, SSE2: the baseline of every x86-64 CPU.
void PowerSumsOfFourSse2(const double* x, std::size_t count, const double* mean, std::size_t n,
                         std::size_t first_high, const double* const tables[4],
                         const std::uint32_t* bit_reverse, void* work, double* total,
                         double* high) {
  const Twiddles tw{tables[0], tables[1], tables[2], tables[3], bit_reverse};
  for (int pair = 0; pair < 2; ++pair)
    PowerSums<Pair>(x + 2 * pair, count, 4, mean + 2 * pair, n, first_high, tw,
                    static_cast<Complex<Pair>*>(work), total + 2 * pair, high + 2 * pair);
}

PowerSumsOfFourFn ChoosePowerSumsOfFour() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx") ? PowerSumsOfFourAvx : PowerSumsOfFourSse2;
}

}  // namespace

std::size_t WorkBytes(std::size_t n) {
  const std::size_t padded = PaddedLength(n);
  // Beyond the kept length the call allocates its own work array and tables beside the kept.
  return padded > kKeptWorkLength
             ? WorkArrayBytes(padded) + WorkArrayBytes(kKeptWorkLength) + Tables::Bytes(padded)
             : WorkArrayBytes(padded) + Tables::Bytes(padded);
}

double ShareWithMean(const double* x, std::size_t n, std::size_t stride, double mean,
                     double sample_period, double cutoff_hz) {
  const std::size_t padded = PaddedLength(n);
  std::unique_ptr<Tables> local;
  const Twiddles tw = TablesFor(padded, local).View();
  double total = 0.0, high = 0.0;
  WithWork(padded, [&](void* work) {
    PowerSums<double>(x, n, stride, &mean, padded, FirstHighBin(padded, sample_period, cutoff_hz),
                      tw, static_cast<Complex<double>*>(work), &total, &high);
  });
  return Share(total, high);
}

std::array<double, 4> SharesOfFour(const double* x, std::size_t n,
                                   const std::array<double, 4>& mean, double sample_period,
                                   double cutoff_hz, FourSignalPass pass) {
  static const PowerSumsOfFourFn fastest = ChoosePowerSumsOfFour();
  const PowerSumsOfFourFn impl = pass == FourSignalPass::kSse2Pairs ? PowerSumsOfFourSse2 : fastest;
  const std::size_t padded = PaddedLength(n);
  std::unique_ptr<Tables> local;
  const Twiddles tw = TablesFor(padded, local).View();
  const double* const tables[4] = {tw.stage_re, tw.stage_im, tw.split_re, tw.split_im};
  std::array<double, 4> total{}, high{};
  WithWork(padded, [&](void* work) {
    impl(x, n, mean.data(), padded, FirstHighBin(padded, sample_period, cutoff_hz), tables,
         tw.bit_reverse, work, total.data(), high.data());
  });
  std::array<double, 4> share{};
  for (int i = 0; i < 4; ++i) share[i] = Share(total[i], high[i]);
  return share;
}

}  // namespace quadsmc::spectrum

namespace quadsmc {

double HighFrequencyPowerShare(const double* x, std::size_t n, std::size_t stride,
                               double sample_period, double cutoff_hz) {
  if (n < 4) return 0.0;
  // Zero-padded to a power of two: O(n log n) for any window length; padding keeps the total
  // power (Parseval) and only interpolates the spectrum between bins.
  return spectrum::ShareWithMean(x, n, stride, spectrum::Mean(x, n, stride), sample_period,
                                 cutoff_hz);
}

}  // namespace quadsmc
