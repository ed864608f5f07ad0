// The math layer's functions at SLEEF's avx width (4 lanes), built with -mavx:
// math_layer_width.inc.
#define QML_EVALUATE EvaluateAvx
#define QML_WIDTH 4
#define QML_ISA avx
#define QML_VECTOR __m256d
#define QML_LOAD _mm256_loadu_pd
#define QML_STORE _mm256_storeu_pd
#include "math_layer_width.inc"
