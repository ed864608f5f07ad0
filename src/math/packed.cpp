#include "quadsmc/math/packed.hpp"

#include <immintrin.h>
#include <sleef.h>

namespace quadsmc::math {

namespace packed {
// packed_avx.cpp, built with -mavx: called only where the CPU has AVX.
void SinCos3Avx(const double x[3], double s[3], double c[3]);
}  // namespace packed

namespace {

void SinCos3Sse2(const double x[3], double s[3], double c[3]) {
  const auto a = Sleef_cinz_sincosd2_u35sse2(_mm_loadu_pd(x));
  const auto b = Sleef_cinz_sincosd2_u35sse2(_mm_set_pd(0.0, x[2]));
  _mm_storeu_pd(s, a.x);
  _mm_storeu_pd(c, a.y);
  _mm_store_sd(s + 2, b.x);
  _mm_store_sd(c + 2, b.y);
}

using SinCos3Fn = void (*)(const double*, double*, double*);

SinCos3Fn ChooseSinCos3() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx") ? packed::SinCos3Avx : SinCos3Sse2;
}

}  // namespace

void SinCos3(const double x[3], double s[3], double c[3]) {
  static const SinCos3Fn impl = ChooseSinCos3();
  impl(x, s, c);
}

}  // namespace quadsmc::math
