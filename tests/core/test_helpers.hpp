#pragma once
// Shared helpers of the core tests: one matrix comparison and seeded draws.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>

namespace quadsmc::testing {

/// Max-norm comparison with a named, justified tolerance.
template <class A, class B>
::testing::AssertionResult NearMax(const A& a, const B& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol
                                       << "\na = " << a.transpose() << "\nb = " << b.transpose();
}

/// The tests' only random source: seeded, so every failure reproduces.
inline std::mt19937_64& Rng() {
  static std::mt19937_64 rng(20231108);
  return rng;
}
inline double Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(Rng());
}

}  // namespace quadsmc::testing
