// The math layer's functions at SLEEF's Avx width (4 lanes), built with -mavx
// (tests/core/CMakeLists.txt): see math_layer_isa.hpp.
#include <immintrin.h>
#include <sleef.h>

#include "math_layer_isa.hpp"

namespace quadsmc::math_layer_test {

void EvaluateAvx(Function f, const double* x, const double* y, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 4) {
    switch (f) {
      case kSin:
        _mm256_storeu_pd(out + i, Sleef_cinz_sind4_u35avx(_mm256_loadu_pd(x + i)));
        break;
      case kCos:
        _mm256_storeu_pd(out + i, Sleef_cinz_cosd4_u35avx(_mm256_loadu_pd(x + i)));
        break;
      case kSinOfSinCos:
        _mm256_storeu_pd(out + i, Sleef_cinz_sincosd4_u35avx(_mm256_loadu_pd(x + i)).x);
        break;
      case kCosOfSinCos:
        _mm256_storeu_pd(out + i, Sleef_cinz_sincosd4_u35avx(_mm256_loadu_pd(x + i)).y);
        break;
      case kAtan:
        _mm256_storeu_pd(out + i, Sleef_cinz_atand4_u35avx(_mm256_loadu_pd(x + i)));
        break;
      case kAtan2:
        _mm256_storeu_pd(out + i,
                         Sleef_cinz_atan2d4_u35avx(_mm256_loadu_pd(y + i), _mm256_loadu_pd(x + i)));
        break;
      case kExp:
        _mm256_storeu_pd(out + i, Sleef_cinz_expd4_u10avx(_mm256_loadu_pd(x + i)));
        break;
      case kPow:
        _mm256_storeu_pd(out + i,
                         Sleef_cinz_powd4_u10avx(_mm256_loadu_pd(x + i), _mm256_loadu_pd(y + i)));
        break;
      case kLog:
        _mm256_storeu_pd(out + i, Sleef_cinz_logd4_u10avx(_mm256_loadu_pd(x + i)));
        break;
      case kErfc:
        _mm256_storeu_pd(out + i, Sleef_cinz_erfcd4_u15avx(_mm256_loadu_pd(x + i)));
        break;
      case kExpm1:
        _mm256_storeu_pd(out + i, Sleef_cinz_expm1d4_u10avx(_mm256_loadu_pd(x + i)));
        break;
      default:
        break;
    }
  }
}

}  // namespace quadsmc::math_layer_test
