/* SPDX-License-Identifier: Apache-2.0 */
/* Math functions in lcp_real_t: one name per operation, sqrtf/sqrt etc. chosen with
 * the real type, so no call promotes a float to double. In the float build the
 * transcendental ones are our own (math/fmath.h): the same bits on every target, where
 * libm's differ between C libraries; sqrt, fabs, floor, ceil, lround, fmin and fmax are
 * exact operations in every C library. The double build keeps libm's, whose results its
 * references (stream goldens, the Python twins) were made with. */
#ifndef LCP_MATH_REAL_H
#define LCP_MATH_REAL_H

#include <math.h>

#include "lcp/lcp_real.h"

/** +infinity in lcp_real_t (INFINITY itself is a float). */
#define LCP_REAL_INF ((lcp_real_t)INFINITY)

#if LCP_REAL_FLOAT
#include "math/fmath.h"
#define lcp_sqrt sqrtf
#define lcp_fabs fabsf
#define lcp_floor floorf
#define lcp_ceil ceilf
#define lcp_atan lcp_f_atan
#define lcp_cos lcp_f_cos
#define lcp_sin lcp_f_sin
#define lcp_pow powf /* not on the planner's path: lcp_pow_real() multiplies whole exponents out */
#define lcp_tanh lcp_f_tanh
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

/** Largest whole exponent lcp_pow_real() takes by multiplication. */
#define LCP_POWI_MAX 16u

/**
 * x^n for a whole n >= 0. Float build: square and multiply (at most 2 log2(n) IEEE
 * products), so the result is the same bits with any C library; libm's powf rounds
 * differently in newlib and glibc, which made the Cortex-M4F and its host twin disagree
 * in the last bit. Double build: libm's pow, whose results the double build's references
 * (goldens, the Python twins) were made with.
 */
static inline lcp_real_t lcp_powi(lcp_real_t x, unsigned n)
{
#if LCP_REAL_FLOAT
    lcp_real_t r = 1.0f;
    lcp_real_t b = x;
    while (n != 0u) {
        if ((n & 1u) != 0u) {
            r *= b;
        }
        n >>= 1u;
        if (n != 0u) {
            b *= b;
        }
    }
    return r;
#else
    return pow(x, (double)n);
#endif
}

/**
 * x^y: a whole y in [0, LCP_POWI_MAX] by lcp_powi() (the same bits on every target in
 * the float build), any other y by libm's pow. Cost: a few products, or one pow.
 */
static inline lcp_real_t lcp_pow_real(lcp_real_t x, lcp_real_t y)
{
    if (y >= (lcp_real_t)0 && y <= (lcp_real_t)LCP_POWI_MAX && lcp_floor(y) == y) {
        return lcp_powi(x, (unsigned)y);
    }
    return lcp_pow(x, y);
}

#endif /* LCP_MATH_REAL_H */
