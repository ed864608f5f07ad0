// The math layer's functions at SLEEF's Sse4 width (2 lanes), built with -msse4.1
// (tests/core/CMakeLists.txt): see math_layer_isa.hpp.
#include <immintrin.h>
#include <sleef.h>

#include "math_layer_isa.hpp"

namespace quadsmc::math_layer_test {

void EvaluateSse4(Function f, const double* x, const double* y, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 2) {
    switch (f) {
      case kSin:
        _mm_storeu_pd(out + i, Sleef_cinz_sind2_u35sse4(_mm_loadu_pd(x + i)));
        break;
      case kCos:
        _mm_storeu_pd(out + i, Sleef_cinz_cosd2_u35sse4(_mm_loadu_pd(x + i)));
        break;
      case kSinOfSinCos:
        _mm_storeu_pd(out + i, Sleef_cinz_sincosd2_u35sse4(_mm_loadu_pd(x + i)).x);
        break;
      case kCosOfSinCos:
        _mm_storeu_pd(out + i, Sleef_cinz_sincosd2_u35sse4(_mm_loadu_pd(x + i)).y);
        break;
      case kAtan:
        _mm_storeu_pd(out + i, Sleef_cinz_atand2_u35sse4(_mm_loadu_pd(x + i)));
        break;
      case kAtan2:
        _mm_storeu_pd(out + i,
                      Sleef_cinz_atan2d2_u35sse4(_mm_loadu_pd(y + i), _mm_loadu_pd(x + i)));
        break;
      case kExp:
        _mm_storeu_pd(out + i, Sleef_cinz_expd2_u10sse4(_mm_loadu_pd(x + i)));
        break;
      case kPow:
        _mm_storeu_pd(out + i, Sleef_cinz_powd2_u10sse4(_mm_loadu_pd(x + i), _mm_loadu_pd(y + i)));
        break;
      case kLog:
        _mm_storeu_pd(out + i, Sleef_cinz_logd2_u10sse4(_mm_loadu_pd(x + i)));
        break;
      case kErfc:
        _mm_storeu_pd(out + i, Sleef_cinz_erfcd2_u15sse4(_mm_loadu_pd(x + i)));
        break;
      case kExpm1:
        _mm_storeu_pd(out + i, Sleef_cinz_expm1d2_u10sse4(_mm_loadu_pd(x + i)));
        break;
      default:
        break;
    }
  }
}

}  // namespace quadsmc::math_layer_test
