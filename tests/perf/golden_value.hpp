#pragma once
#include <cstdint>
#include <vector>
namespace quadsmc::perf_testing {

/// A run's checksum (RunChecksum) and its spectral shares (HfShares), kept as values because
/// they are compared with a tolerance.
struct GoldenValue {
  const char* name;
  std::uint64_t checksum;
  std::vector<double> hf_shares;
};

/// A unit case's checksum (UnitChecksums).
struct GoldenChecksum {
  const char* name;
  std::uint64_t checksum;
};

// The spectral share is a ratio of sums of |X_k|^2 over ~N/2 bins of an FFT of length N <= 2^16;
// each |X_k|^2 carries a relative rounding error of order log2(N) * eps ~ 4e-15 in either FFT, so
// two FFTs agree to a few 1e-14 on the share; 1e-12 leaves two orders of margin and is still far
// below any difference a reader of the metric could see (it is printed with 4 digits). The first
// 60 goldens' shares come from kissfft (the pre-optimisation core), the rest from FFTW.
inline constexpr double kHfShareTolerance = 1e-12;

}  // namespace quadsmc::perf_testing
