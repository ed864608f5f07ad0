#pragma once
/// @file The spectral share of the metrics (the chattering metrics of docs/outputs.md): FFTW's
/// real-input FFT of the zero-padded window. Internal to src/metrics; the public entry is
/// HighFrequencyPowerShare.

#include <cstddef>

namespace quadsmc::spectrum {

/// HighFrequencyPowerShare (metrics.hpp) of a signal whose mean is already known (the metrics
/// accumulator computes the four inputs' means in one pass).
double ShareWithMean(const double* x, std::size_t n, std::size_t stride, double mean,
                     double sample_period, double cutoff_hz);

/// Heap bytes ShareWithMean allocates at most for a signal of n samples: the work arrays of the
/// padded length, and those kept per thread from earlier calls.
std::size_t WorkBytes(std::size_t n);

}  // namespace quadsmc::spectrum
