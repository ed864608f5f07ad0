#pragma once
/// @file Independent calls of the math layer packed into one vector call, for code that works on
/// one double at a time (a flight alone): the same bits as the scalar functions of scalar.hpp, in
/// one call of SLEEF's AVX or SSE2 function (chosen once, by what the CPU has).

namespace quadsmc::math {

/// s[i], c[i] = SinCos(x[i]) for i = 0, 1, 2.
void SinCos3(const double x[3], double s[3], double c[3]);

}  // namespace quadsmc::math
