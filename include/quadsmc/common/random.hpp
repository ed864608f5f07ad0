#pragma once
/// @file Counter-based random numbers and the project's own distribution code (docs/sweeps.md):
/// the draws of sweeps, sensor noise and turbulence.
///
/// The standard library's distributions are implementation-defined, and a sequential generator
/// makes sample k depend on how many draws came before it. Here every random number is a pure
/// function of (key, stream, counter): the counter-th output of a SplitMix64 sequence whose state
/// starts at a key mixed from the seed and the stream. Sample k of a sweep therefore draws the
/// same values whatever the order, the thread count or the shard.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace quadsmc {

/// SplitMix64's increment (the golden ratio in 64-bit fixed point).
inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;

/// SplitMix64's output function (Steele, Lea and Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// The counter-th 64 random bits of stream `stream` under `seed`: output number `counter` of
/// SplitMix64 started from the state Mix64(seed ^ Mix64(stream + gamma)). Pure: no state.
constexpr std::uint64_t CounterBits(std::uint64_t seed, std::uint64_t stream,
                                    std::uint64_t counter) {
  const std::uint64_t state = Mix64(seed ^ Mix64(stream + kGoldenGamma));
  return Mix64(state + (counter + 1) * kGoldenGamma);
}


/// The stream number of a named quantity (FNV-1a 64 of the name): a sweep parameter's draws
/// depend on its key path, not on its position in the file.
std::uint64_t StreamOfName(std::string_view name);

/// A double in [0, 1) from the top 53 bits: k * 2^-53, every value equally likely.
constexpr double UnitFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}
/// A double in the open interval (0, 1) for inverse CDFs: (2k + 1) 2^-53 with k the top 52
/// bits, exact, so never 0 or 1 (the extreme values are 2^-53 and 1 - 2^-53).
constexpr double OpenUnitFromBits(std::uint64_t bits) {
  return static_cast<double>(((bits >> 12) << 1) | 1) * 0x1.0p-53;
}

/// The standard normal quantile Phi^-1(p) for p in (0, 1): Wichura's algorithm AS 241
/// (PPND16, relative accuracy about 1e-16). Returns -inf / +inf at p = 0 / 1, nan outside.
double NormalQuantile(double p);
/// A standard normal draw that is a pure function of (seed, stream, counter): the quantile of
/// the counter-th open-unit number of the stream (sensor noise, turbulence).
inline double NormalFromCounter(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return NormalQuantile(OpenUnitFromBits(CounterBits(seed, stream, counter)));
}
/// The same quantile taken from the upper tail: x with Q(x) = 1 - Phi(x) = q, accurate for tiny q.
double NormalUpperQuantile(double q);
/// Phi(x) = 0.5 erfc(-x / sqrt 2).
double NormalCdf(double x);
/// Q(x) = 1 - Phi(x) = 0.5 erfc(x / sqrt 2), accurate far in the upper tail.
double NormalUpperTail(double x);

/// A sequential SplitMix64 generator for long runs of draws (bootstrap resampling), seeded from
/// CounterBits so each resample has its own independent, reproducible sequence.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t state) : state_(state) {}
  constexpr std::uint64_t Next() {
    state_ += kGoldenGamma;
    return Mix64(state_);
  }
  /// Uniform in [0, n) for 0 < n < 2^53: floor(u n) with u from 53 bits (bias below n 2^-53).
  constexpr std::size_t NextIndex(std::size_t n) {
    return static_cast<std::size_t>(UnitFromBits(Next()) * static_cast<double>(n));
  }

 private:
  std::uint64_t state_;
};

}  // namespace quadsmc
