// The math layer's functions at SLEEF's sse4 width (2 lanes), built with -msse4.1:
// math_layer_width.inc.
#define QML_EVALUATE EvaluateSse4
#define QML_WIDTH 2
#define QML_ISA sse4
#define QML_VECTOR __m128d
#define QML_LOAD _mm_loadu_pd
#define QML_STORE _mm_storeu_pd
#include "math_layer_width.inc"
