// The math layer's functions at SLEEF's sse2 width (2 lanes): math_layer_width.inc.
#define QML_EVALUATE EvaluateSse2
#define QML_WIDTH 2
#define QML_ISA sse2
#define QML_VECTOR __m128d
#define QML_LOAD _mm_loadu_pd
#define QML_STORE _mm_storeu_pd
#include "math_layer_width.inc"
