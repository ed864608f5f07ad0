// The AVX half of packed.cpp (built with -mavx: src/CMakeLists.txt). It includes only SLEEF's
// and the compiler's headers, so no inline function of the project is compiled for AVX here.
#include <immintrin.h>
#include <sleef.h>

namespace quadsmc::math::packed {

void SinCos3Avx(const double x[3], double s[3], double c[3]) {
  const auto r = Sleef_cinz_sincosd4_u35avx(_mm256_set_pd(0.0, x[2], x[1], x[0]));
  alignas(32) double sv[4], cv[4];
  _mm256_store_pd(sv, r.x);
  _mm256_store_pd(cv, r.y);
  for (int i = 0; i < 3; ++i) {
    s[i] = sv[i];
    c[i] = cv[i];
  }
}

}  // namespace quadsmc::math::packed
