#pragma once
// Golden checksums hold only where the C library's sin, cos, exp, atan, sqrt, pow and fmod give
// the results they gave on the generating machine. This fingerprint hashes their results on a
// fixed set of arguments; a mismatch makes the golden tests skip (equivalence_test.cpp says what
// still checks the physics then).

#include <cmath>
#include <cstdint>

#include "golden_cases.hpp"

namespace quadsmc::perf_testing {

inline std::uint64_t LibmFingerprint() {
  Fnv1a h;
  for (int i = -400; i <= 400; ++i) {
    const double x = 0.37 * i + 1e-3 * i * i;  // covers small, medium and large arguments
    // volatile: keep the calls out of constant folding, so they are libm's at run time.
    volatile double vx = x;
    const double a = vx;
    h.Double(std::sin(a));
    h.Double(std::cos(a));
    h.Double(std::exp(-std::abs(a) * 0.05));
    h.Double(std::atan(a));
    h.Double(std::sqrt(std::abs(a)));
    h.Double(std::pow(std::abs(a), 1.5));
    h.Double(std::fmod(a, 6.283185307179586));
  }
  return h.value();
}

}  // namespace quadsmc::perf_testing
