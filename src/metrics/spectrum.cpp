// The spectral share by FFTW's real-input FFT (a library made for the job: rounding within
// ~1e-15 of a direct DFT, tests/perf/spectral_share_test.cpp; docs/performance.md).
#include "spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <array>
#include <mutex>

#include "quadsmc/metrics/metrics.hpp"

namespace quadsmc::spectrum {
namespace {

// FFTW's planner (plan creation and destruction) is not thread-safe; fftw_execute_* is. Every
// planner call holds this lock (the sweep's threads compute shares concurrently).
std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}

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

/// Input and output arrays of one transform length, from fftw_malloc: SIMD-aligned, so every
/// array pair has the alignment the plan was made with (fftw_execute_dft_r2c requires it).
class Buffers {
 public:
  Buffers() = default;
  explicit Buffers(std::size_t n)
      : n_(n), in_(fftw_alloc_real(n)), out_(fftw_alloc_complex(n / 2 + 1)) {}
  Buffers(const Buffers&) = delete;
  Buffers& operator=(const Buffers&) = delete;
  Buffers(Buffers&& o) noexcept { Swap(o); }
  Buffers& operator=(Buffers&& o) noexcept {
    Swap(o);
    return *this;
  }
  ~Buffers() {
    fftw_free(in_);
    fftw_free(out_);
  }
  std::size_t size() const { return n_; }
  double* in() const { return in_; }
  fftw_complex* out() const { return out_; }

 private:
  void Swap(Buffers& o) noexcept {
    std::swap(n_, o.n_);
    std::swap(in_, o.in_);
    std::swap(out_, o.out_);
  }
  std::size_t n_ = 0;
  double* in_ = nullptr;
  fftw_complex* out_ = nullptr;
};

/// FFTW_ESTIMATE: the plan is chosen by heuristics, without timing trial runs, so the same
/// length gets the same algorithm (and the same rounding) in every run. FFTW_NO_SIMD: only the
/// scalar codelets, so the algorithm and its rounding do not depend on which SIMD instruction
/// sets the CPU has either (docs/performance.md, "The math layer").
/// The caller holds PlannerMutex().
fftw_plan NewPlan(std::size_t n, const Buffers& b) {
  return fftw_plan_dft_r2c_1d(static_cast<int>(n), b.in(), b.out(), FFTW_ESTIMATE | FFTW_NO_SIMD);
}

fftw_plan MakePlan(std::size_t n, const Buffers& b) {
  const std::lock_guard<std::mutex> lock(PlannerMutex());
  return NewPlan(n, b);
}

/// The plan for length n: made on first use and kept for the process up to N = 2^kMaxCachedLog2;
/// longer ones (windows over 175 min at h = 10 ms) are made for the call.
constexpr int kMaxCachedLog2 = 20;

fftw_plan CachedPlan(std::size_t n, const Buffers& b) {
  static std::array<fftw_plan, kMaxCachedLog2 + 1> plans{};
  const std::lock_guard<std::mutex> lock(PlannerMutex());
  fftw_plan& p = plans[static_cast<std::size_t>(Log2(n))];
  if (p == nullptr) p = NewPlan(n, b);
  return p;
}

// Work arrays per thread, kept between calls up to 2^21 points (32 MiB): repeated runs touch
// no fresh pages (a first touch costs ~16 us per 4 KiB page on the benchmark VM).
constexpr std::size_t kKeptWorkLength = std::size_t{1} << 21;

/// Bytes of the Buffers of one transform length.
std::size_t BufferBytes(std::size_t n) {
  return n * sizeof(double) + (n / 2 + 1) * sizeof(fftw_complex);
}

/// Sums of |X_k|^2 of v_j = x[j stride] - mean (j < count), 0 for count <= j < N: over the bins
/// k = 1..N/2 (`total`) and over k = first_high..N/2 (`high`).
void PowerSums(const double* x, std::size_t count, std::size_t stride, double mean, std::size_t n,
               std::size_t first_high, double& total, double& high) {
  thread_local Buffers kept;
  Buffers local;
  Buffers* b = &kept;
  if (n > kKeptWorkLength) {
    local = Buffers(n);
    b = &local;
  } else if (kept.size() < n) {
    kept = Buffers(n);  // grown only
  }
  double* v = b->in();
  for (std::size_t j = 0; j < count; ++j) v[j] = x[j * stride] - mean;
  std::fill(v + count, v + n, 0.0);
  const bool cached = Log2(n) <= kMaxCachedLog2;
  const fftw_plan plan = cached ? CachedPlan(n, *b) : MakePlan(n, *b);
  fftw_execute_dft_r2c(plan, v, b->out());
  if (!cached) {
    const std::lock_guard<std::mutex> lock(PlannerMutex());
    fftw_destroy_plan(plan);
  }
  const fftw_complex* z = b->out();
  total = 0.0;
  high = 0.0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    const double p = z[k][0] * z[k][0] + z[k][1] * z[k][1];
    total += p;
    if (k >= first_high) high += p;
  }
}

/// The first bin above the cutoff: bins k = 1..N/2, bin k is high when k df > cutoff with
/// df = 1 / (N h) (the predicate grows with k, so the high bins are a tail); N/2 + 1 if none.
std::size_t FirstHighBin(std::size_t padded, double sample_period, double cutoff_hz) {
  const double df = 1.0 / (static_cast<double>(padded) * sample_period);
  std::size_t k = 1;
  while (k <= padded / 2 && !(static_cast<double>(k) * df > cutoff_hz)) ++k;
  return k;
}

double Mean(const double* x, std::size_t n, std::size_t stride) {
  double mean = 0.0;
  for (std::size_t k = 0; k < n; ++k) mean += x[k * stride];
  return mean / static_cast<double>(n);
}

}  // namespace

std::size_t WorkBytes(std::size_t n) {
  const std::size_t padded = PaddedLength(n);
  // Beyond the kept length the call allocates its own arrays beside the kept ones.
  return padded > kKeptWorkLength ? BufferBytes(padded) + BufferBytes(kKeptWorkLength)
                                  : BufferBytes(padded);
}

double ShareWithMean(const double* x, std::size_t n, std::size_t stride, double mean,
                     double sample_period, double cutoff_hz) {
  const std::size_t padded = PaddedLength(n);
  double total = 0.0, high = 0.0;
  PowerSums(x, n, stride, mean, padded, FirstHighBin(padded, sample_period, cutoff_hz), total,
            high);
  return total > 0.0 ? high / total : 0.0;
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
