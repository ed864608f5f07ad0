// The math layer's functions at SLEEF's avx512fnofma width (8 lanes), built with -mavx512f:
// math_layer_width.inc.
#define QML_EVALUATE EvaluateAvx512
#define QML_WIDTH 8
#define QML_ISA avx512fnofma
#define QML_VECTOR __m512d
#define QML_LOAD _mm512_loadu_pd
#define QML_STORE _mm512_storeu_pd
#include "math_layer_width.inc"
