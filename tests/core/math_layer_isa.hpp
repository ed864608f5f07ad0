#pragma once
// The math layer's functions at every SLEEF width, for math_layer_test.cpp: one body
// (math_layer_width.inc) compiled once per instruction set (math_layer_<isa>.cpp,
// tests/core/CMakeLists.txt), each called only where the CPU runs it. Every function evaluates
// out[i] = f(x[i]) (or f(x[i], y[i])) for i < n, n a multiple of 8.

#include <cstddef>

namespace quadsmc::math_layer_test {

/// The functions of the math layer (include/quadsmc/math/scalar.hpp), in this order.
enum Function {
  kSin,
  kCos,
  kSinOfSinCos,
  kCosOfSinCos,
  kAtan,
  kAtan2,
  kExp,
  kPow,
  kLog,
  kErfc,
  kExpm1,
  kFunctionCount
};

void EvaluateSse2(Function f, const double* x, const double* y, double* out, std::size_t n);
void EvaluateSse4(Function f, const double* x, const double* y, double* out, std::size_t n);
void EvaluateAvx(Function f, const double* x, const double* y, double* out, std::size_t n);
void EvaluateAvx512(Function f, const double* x, const double* y, double* out, std::size_t n);

}  // namespace quadsmc::math_layer_test
