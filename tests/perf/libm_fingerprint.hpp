#pragma once
// Golden checksums hold where the math layer's sin, cos, exp, atan, sqrt, pow and fmod give the
// results they gave when the goldens were generated. The math layer is SLEEF's cinz family, the
// same bits on every x86-64 CPU (docs/performance.md, "The math layer"), so this holds on every
// machine with the same SLEEF; the fingerprint hashes the layer's results on a fixed set of
// arguments, and a mismatch (another SLEEF version) makes the golden tests skip
// (equivalence_test.cpp says what still checks the physics then).

#include <cmath>
#include <cstdint>

#include "golden_cases.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc::perf_testing {

inline std::uint64_t LibmFingerprint() {
  Fnv1a h;
  for (int i = -400; i <= 400; ++i) {
    const double x = 0.37 * i + 1e-3 * i * i;  // covers small, medium and large arguments
    // volatile: keep the calls out of constant folding, so they are the library's at run time.
    volatile double vx = x;
    const double a = vx;
    h.Double(math::Sin(a));
    h.Double(math::Cos(a));
    h.Double(math::Exp(-std::abs(a) * 0.05));
    h.Double(math::Atan(a));
    h.Double(std::sqrt(std::abs(a)));
    h.Double(math::Pow(std::abs(a), 1.5));
    h.Double(std::fmod(a, 6.283185307179586));
  }
  return h.value();
}

}  // namespace quadsmc::perf_testing
