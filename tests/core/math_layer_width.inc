// The body of math_layer_<isa>.cpp: the math layer's functions at one SLEEF width, named by the
// including file's macros (QML_EVALUATE, QML_WIDTH, QML_ISA, QML_VECTOR, QML_LOAD, QML_STORE).
#include <immintrin.h>
#include <sleef.h>

#include "math_layer_isa.hpp"

#define QML_NAME(f, w, ulp, isa) Sleef_cinz_##f##d##w##_##ulp##isa
#define QML_EXPAND(f, w, ulp, isa) QML_NAME(f, w, ulp, isa)
#define QML(f, ulp) QML_EXPAND(f, QML_WIDTH, ulp, QML_ISA)

namespace quadsmc::math_layer_test {

void QML_EVALUATE(Function f, const double* x, const double* y, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += QML_WIDTH) {
    const QML_VECTOR a = QML_LOAD(x + i), b = QML_LOAD(y + i);
    QML_VECTOR r;
    switch (f) {
      case kSin: r = QML(sin, u35)(a); break;
      case kCos: r = QML(cos, u35)(a); break;
      case kSinOfSinCos: r = QML(sincos, u35)(a).x; break;
      case kCosOfSinCos: r = QML(sincos, u35)(a).y; break;
      case kAtan: r = QML(atan, u35)(a); break;
      case kAtan2: r = QML(atan2, u35)(b, a); break;
      case kExp: r = QML(exp, u10)(a); break;
      case kPow: r = QML(pow, u10)(a, b); break;
      case kLog: r = QML(log, u10)(a); break;
      case kErfc: r = QML(erfc, u15)(a); break;
      default: r = QML(expm1, u10)(a); break;
    }
    QML_STORE(out + i, r);
  }
}

}  // namespace quadsmc::math_layer_test
