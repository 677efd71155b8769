/* SPDX-License-Identifier: Apache-2.0 */
/* Math functions in lcp_real_t: one name per operation, sqrtf/sqrt etc. chosen with
 * the real type, so no call promotes a float to double. */
#ifndef LCP_MATH_REAL_H
#define LCP_MATH_REAL_H

#include <math.h>

#include "lcp/lcp_real.h"

/** +infinity in lcp_real_t (INFINITY itself is a float). */
#define LCP_REAL_INF ((lcp_real_t)INFINITY)

#if LCP_REAL_FLOAT
#define lcp_sqrt sqrtf
#define lcp_fabs fabsf
#define lcp_floor floorf
#define lcp_ceil ceilf
#define lcp_atan atanf
#define lcp_cos cosf
#define lcp_sin sinf
#define lcp_pow powf
#define lcp_tanh tanhf
#define lcp_lround lroundf
#define lcp_fmin fminf
#define lcp_fmax fmaxf
#else
#define lcp_sqrt sqrt
#define lcp_fabs fabs
#define lcp_floor floor
#define lcp_ceil ceil
#define lcp_atan atan
#define lcp_cos cos
#define lcp_sin sin
#define lcp_pow pow
#define lcp_tanh tanh
#define lcp_lround lround
#define lcp_fmin fmin
#define lcp_fmax fmax
#endif

#endif /* LCP_MATH_REAL_H */
