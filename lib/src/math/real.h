/* SPDX-License-Identifier: Apache-2.0 */
/* Math functions in lcp_real_t: one name per operation, sqrtf/sqrt etc. chosen with
 * the real type, so no call promotes a float to double. In the float build the
 * transcendental ones are our own (below): the same bits on every target, where
 * libm's differ between C libraries; sqrt, fabs, floor, ceil and lround are exact
 * operations in every C library, fmin and fmax ours (inline, the same results). The
 * double build keeps libm's transcendental functions, whose results its references
 * (stream goldens, the Python twins) were made with. */
#ifndef LCP_MATH_REAL_H
#define LCP_MATH_REAL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "lcp/lcp_real.h"

/** +infinity in lcp_real_t (INFINITY itself is a float). */
#define LCP_REAL_INF ((lcp_real_t)INFINITY)

/* The float build's sin, cos, atan, tanh and exp, from IEEE additions, multiplications,
 * divisions and floorf only, so every target gives the same bits: the C libraries' sinf,
 * cosf, atanf, tanhf and expf round differently (newlib on the Cortex-M4F has the older
 * fdlibm code, glibc newer algorithms or FMA variants), so with them a target and its host
 * twin would differ in the last bits. The kernels are fdlibm's single-precision
 * polynomials (errors within 3 ulp, test/unit/test_fmath.c); arguments are reduced by
 * Cody-Waite with three-part constants, exact for |x| < 2^7 * pi/2 (accuracy degrades
 * smoothly beyond, results stay the same bits on every target). Non-finite in, NaN out
 * (+-1 for tanh(+-inf), 0 / inf for exp). Cost: 10-20 float operations, one or two
 * divisions; no tables, no state. */
/* The kernels, out of line (math/fmath.c): one copy in the library, called from every
 * inlined sin and cos. sin on [-pi/4, pi/4]. */
float lcp_f_ksin(float x);
/* cos on [-pi/4, pi/4]. */
float lcp_f_kcos(float x);

/* sin and cos of |x| >= pi/4, inf and NaN: reduced to [-pi/4, pi/4] (math/fmath.c). */
float lcp_f_sin_reduced(float x);
float lcp_f_cos_reduced(float x);

/* |x| < pi/4 (the common case: headings) inline, the rest out of line. */
static inline float lcp_f_sin(float x)
{
    return fabsf(x) < 0.7853981f ? lcp_f_ksin(x) : lcp_f_sin_reduced(x);
}

static inline float lcp_f_cos(float x)
{
    return fabsf(x) < 0.7853981f ? lcp_f_kcos(x) : lcp_f_cos_reduced(x);
}

/* fdlibm's atanf: |x| reduced to one of five intervals around atan(0, 0.5, 1, 1.5, inf). */
static inline float lcp_f_atan(float x)
{
    static const float atanhi[4] = {4.6364760399e-01f, 7.8539812565e-01f, 9.8279368877e-01f, 1.5707962513e+00f};
    static const float atanlo[4] = {5.0121582440e-09f, 3.7748947079e-08f, 3.4473217170e-08f, 7.5497894159e-08f};
    if (x != x) {
        return x;
    }
    const float ax = fabsf(x);
    if (ax >= 67108864.0f) { /* 2^26: atan is pi/2 to float precision (also for inf) */
        return x > 0.0f ? atanhi[3] + atanlo[3] : -atanhi[3] - atanlo[3];
    }
    int id;
    float t;
    if (ax < 0.4375f) {
        if (ax < 2.44140625e-04f) { /* 2^-12 */
            return x;
        }
        id = -1;
        t = x;
    } else if (ax < 0.6875f) {
        id = 0;
        t = (2.0f * ax - 1.0f) / (2.0f + ax);
    } else if (ax < 1.1875f) {
        id = 1;
        t = (ax - 1.0f) / (ax + 1.0f);
    } else if (ax < 2.4375f) {
        id = 2;
        t = (ax - 1.5f) / (1.0f + 1.5f * ax);
    } else {
        id = 3;
        t = -1.0f / ax;
    }
    const float z = t * t;
    const float w = z * z;
    const float s1 = z * (3.3333334327e-01f +
                          w * (1.4285714924e-01f + w * (9.0908870101e-02f + w * (6.6610731184e-02f +
                                                                                w * (4.9768779427e-02f + w * 1.6285819933e-02f)))));
    const float s2 = w * (-2.0000000298e-01f +
                          w * (-1.1111110449e-01f + w * (-7.6918758452e-02f + w * (-5.8335702866e-02f + w * -3.6531571299e-02f))));
    if (id < 0) {
        return t - t * (s1 + s2);
    }
    const float r = atanhi[id] - ((t * (s1 + s2) - atanlo[id]) - t);
    return x < 0.0f ? -r : r;
}

/* 2^k for a whole k in [-126, 127], from its bits. */
static inline float lcp_f_pow2i(int32_t k)
{
    const uint32_t bits = (uint32_t)(k + 127) << 23;
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/* fdlibm's expf: x = k ln2 + r, a rational approximation of e^r, times 2^k. */
static inline float lcp_f_exp(float x)
{
    if (x != x) {
        return x;
    }
    if (x > 88.72f) {
        return HUGE_VALF;
    }
    if (x < -87.33f) {
        return 0.0f; /* below the normal range: flushed (the planner never gets there) */
    }
    const float k = floorf(x * 1.4426950216e+00f + 0.5f);
    const float hi = x - k * 6.9314575195e-01f; /* ln 2 in two parts, k * part exact */
    const float lo = k * 1.4286067653e-06f;
    const float r = hi - lo;
    const float t = r * r;
    const float c = r - t * (1.6666667163e-01f +
                             t * (-2.7777778450e-03f + t * (6.6137559770e-05f + t * (-1.6533901999e-06f + t * 4.1381369442e-08f))));
    const float y = 1.0f - ((lo - (r * c) / (2.0f - c)) - hi);
    const int32_t ki = (int32_t)k;
    return ki > 127 ? y * 2.0f * lcp_f_pow2i(ki - 1) : ki < -126 ? y * lcp_f_pow2i(ki + 1) * 0.5f : y * lcp_f_pow2i(ki);
}

/* tanh: Lambert's continued fraction near 0 (no cancellation), 1 - 2 / (e^2|x| + 1)
 * beyond, 1 where float cannot tell. */
static inline float lcp_f_tanh(float x)
{
    if (x != x) {
        return x;
    }
    const float ax = fabsf(x);
    float r;
    if (ax < 0.625f) {
        const float z = x * x;
        /* x / (1 + z / (3 + z / (5 + ... z / 17))): truncation error < 1e-12 for z < 0.4 */
        float d = 17.0f;
        for (int n = 15; n >= 1; n -= 2) {
            d = (float)n + z / d;
        }
        return x / d;
    }
    if (ax > 9.1f) {
        r = 1.0f;
    } else {
        r = 1.0f - 2.0f / (lcp_f_exp(2.0f * ax) + 1.0f);
    }
    return x < 0.0f ? -r : r;
}

#if LCP_REAL_FLOAT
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
#endif

/* C's fmin and fmax, inline (in newlib they are calls that classify both arguments, ~30
 * instructions on the Cortex-M4F): a NaN argument gives the other, else the smaller /
 * larger, and x when the two compare equal - glibc's choice for signed zeros (newlib
 * returns y there), so every target gives the host's bits. */
static inline lcp_real_t lcp_fmin(lcp_real_t x, lcp_real_t y)
{
    return (x <= y || y != y) ? x : y;
}

static inline lcp_real_t lcp_fmax(lcp_real_t x, lcp_real_t y)
{
    return (x >= y || y != y) ? x : y;
}

/** Largest whole exponent lcp_pow_real() takes by multiplication. */
#define LCP_POWI_MAX 16u

/**
 * x^n for a whole n >= 0. Float build: square and multiply (at most 2 log2(n) IEEE
 * products), so the result is the same bits with any C library; libm's powf rounds
 * differently in newlib and glibc, so with it the Cortex-M4F and its host twin would
 * disagree in the last bit. Double build: libm's pow, whose results the double build's references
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
