#pragma once
/// @file The random streams of a sweep (docs/sweeps.md "Random numbers"); the generator itself is
/// quadsmc/common/random.hpp.

#include <cstdint>

#include "quadsmc/common/random.hpp"

namespace quadsmc::sweep {

/// Streams of the sweep: per-sample seeds and the bootstrap (parameter streams are key hashes).
inline constexpr std::uint64_t kSampleSeedStream = 0x73616D706C65ULL;  // "sample"
inline constexpr std::uint64_t kBootstrapStream = 0x626F6F74ULL;       // "boot"

/// The seed of sample `index` of a sweep with master seed `master_seed`.
constexpr std::uint64_t SampleSeed(std::uint64_t master_seed, std::uint64_t index) {
  return CounterBits(master_seed, kSampleSeedStream, index);
}

}  // namespace quadsmc::sweep
