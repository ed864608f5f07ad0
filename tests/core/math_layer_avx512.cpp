// The math layer's functions at SLEEF's Avx512 width (8 lanes), built with -mavx512f
// (tests/core/CMakeLists.txt): see math_layer_isa.hpp.
#include <immintrin.h>
#include <sleef.h>

#include "math_layer_isa.hpp"

namespace quadsmc::math_layer_test {

void EvaluateAvx512(Function f, const double* x, const double* y, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 8) {
    switch (f) {
      case kSin:
        _mm512_storeu_pd(out + i, Sleef_cinz_sind8_u35avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kCos:
        _mm512_storeu_pd(out + i, Sleef_cinz_cosd8_u35avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kSinOfSinCos:
        _mm512_storeu_pd(out + i, Sleef_cinz_sincosd8_u35avx512fnofma(_mm512_loadu_pd(x + i)).x);
        break;
      case kCosOfSinCos:
        _mm512_storeu_pd(out + i, Sleef_cinz_sincosd8_u35avx512fnofma(_mm512_loadu_pd(x + i)).y);
        break;
      case kAtan:
        _mm512_storeu_pd(out + i, Sleef_cinz_atand8_u35avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kAtan2:
        _mm512_storeu_pd(out + i, Sleef_cinz_atan2d8_u35avx512fnofma(_mm512_loadu_pd(y + i),
                                                                     _mm512_loadu_pd(x + i)));
        break;
      case kExp:
        _mm512_storeu_pd(out + i, Sleef_cinz_expd8_u10avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kPow:
        _mm512_storeu_pd(out + i, Sleef_cinz_powd8_u10avx512fnofma(_mm512_loadu_pd(x + i),
                                                                   _mm512_loadu_pd(y + i)));
        break;
      case kLog:
        _mm512_storeu_pd(out + i, Sleef_cinz_logd8_u10avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kErfc:
        _mm512_storeu_pd(out + i, Sleef_cinz_erfcd8_u15avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      case kExpm1:
        _mm512_storeu_pd(out + i, Sleef_cinz_expm1d8_u10avx512fnofma(_mm512_loadu_pd(x + i)));
        break;
      default:
        break;
    }
  }
}

}  // namespace quadsmc::math_layer_test
