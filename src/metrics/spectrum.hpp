#pragma once
/// @file The spectral share of the metrics (the chattering metrics of docs/outputs.md): a
/// real-input FFT of the zero-padded window (power_spectrum_kernel.hpp). Internal to
/// src/metrics; the public entry is HighFrequencyPowerShare.

#include <array>
#include <cstddef>

namespace quadsmc::spectrum {

/// HighFrequencyPowerShare (metrics.hpp) of a signal whose mean is already known (the metrics
/// accumulator computes the four inputs' means in one pass).
double ShareWithMean(const double* x, std::size_t n, std::size_t stride, double mean,
                     double sample_period, double cutoff_hz);

/// The shares of four signals interleaved (signal i's sample j at x[4 j + i]), each with its
/// own mean, in one pass: each equals ShareWithMean of that signal alone, bit for bit.
/// `pass` picks how: the fastest this CPU runs (four lanes with AVX), or two SSE2 pairs (every
/// x86-64 CPU; the tests compare the two).
enum class FourSignalPass { kFastest, kSse2Pairs };
std::array<double, 4> SharesOfFour(const double* x, std::size_t n,
                                   const std::array<double, 4>& mean, double sample_period,
                                   double cutoff_hz,
                                   FourSignalPass pass = FourSignalPass::kFastest);

/// Heap bytes ShareWithMean or SharesOfFour allocates at most for a signal of n samples: the work arrays of the
/// padded length, and those kept per thread from earlier calls.
std::size_t WorkBytes(std::size_t n);

}  // namespace quadsmc::spectrum
