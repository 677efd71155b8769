/* SPDX-License-Identifier: Apache-2.0 */
/**
 * math/poly.h
 * @brief Polynomials in time: the quartic (segment 1) and quintic (segment 2) boundary
 *        value problems, evaluation, exact ranges and closed-form cost integrals.
 *
 * p(t) = c[0] + c[1] t + ... + c[n-1] t^(n-1). All functions are O(n^2) or better
 * with n <= LCP_POLY_MAX_COEF and use no memory beyond their arguments.
 */
#ifndef LCP_POLY_H
#define LCP_POLY_H

#include "lcp/lcp_real.h"

#include "lcp/lcp_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Enough for the square of a quartic (degree 8) plus headroom. */
#define LCP_POLY_MAX_COEF 11

typedef struct {
    lcp_real_t c[LCP_POLY_MAX_COEF];
    unsigned n; /**< number of coefficients in use, 1..LCP_POLY_MAX_COEF */
} lcp_poly_t;

/** The zero polynomial (n = 0, every byte 0; math/poly_zero.c): assigned where a polynomial is cleared, a
 *  few word copies instead of a memset call. */
extern const lcp_poly_t lcp_poly_zero;

/** p(t) by Horner's rule. Inline: the planner's most frequent call (a call costs about
 *  as much as the few multiply-adds it does). O(n). */
static inline lcp_real_t lcp_poly_eval(const lcp_poly_t *p, lcp_real_t t)
{
    lcp_real_t y = LCP_R(0.0);
    for (unsigned i = p->n; i-- > 0;) {
        y = y * t + p->c[i];
    }
    return y;
}

/** p(t) and, in *dp_dt, p'(t), in one Horner pass. O(n). */
static inline lcp_real_t lcp_poly_eval_d(const lcp_poly_t *p, lcp_real_t t, lcp_real_t *dp_dt)
{
    lcp_real_t y = LCP_R(0.0);
    lcp_real_t dy = LCP_R(0.0);
    for (unsigned i = p->n; i-- > 0;) {
        dy = dy * t + y;
        y = y * t + p->c[i];
    }
    *dp_dt = dy;
    return y;
}
/** lcp_poly_eval of a quintic (exactly 6 coefficients c) with its operations written
 *  out: the same bits, no loop (the planner's lateral profiles, sampled per candidate). */
static inline lcp_real_t lcp_poly_eval6(const lcp_real_t *c, lcp_real_t t)
{
    return (((((LCP_R(0.0) * t + c[5]) * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

/** lcp_poly_eval_d of a quintic (exactly 6 coefficients c), written out: the same bits. */
static inline lcp_real_t lcp_poly_eval_d6(const lcp_real_t *c, lcp_real_t t, lcp_real_t *dp_dt)
{
    lcp_real_t dy = LCP_R(0.0) * t + LCP_R(0.0);
    lcp_real_t y = LCP_R(0.0) * t + c[5];
    dy = dy * t + y;
    y = y * t + c[4];
    dy = dy * t + y;
    y = y * t + c[3];
    dy = dy * t + y;
    y = y * t + c[2];
    dy = dy * t + y;
    y = y * t + c[1];
    dy = dy * t + y;
    y = y * t + c[0];
    *dp_dt = dy;
    return y;
}

/** out = dp/dt (out may alias p). */
void lcp_poly_deriv(const lcp_poly_t *p, lcp_poly_t *out);
/** out = a * b. @return LCP_ERR_RANGE if the product needs more than LCP_POLY_MAX_COEF. */
lcp_err_t lcp_poly_mul(const lcp_poly_t *a, const lcp_poly_t *b, lcp_poly_t *out);
/** out = a + k * b. */
void lcp_poly_axpy(const lcp_poly_t *a, lcp_real_t k, const lcp_poly_t *b, lcp_poly_t *out);
/** out(tau) = p(t0 + tau) (Taylor shift, exact up to rounding; out may alias p). */
void lcp_poly_shift(const lcp_poly_t *p, lcp_real_t t0, lcp_poly_t *out);
/** Exact integral of p over [t0, t1]. */
lcp_real_t lcp_poly_integral(const lcp_poly_t *p, lcp_real_t t0, lcp_real_t t1);
/** Exact integral of p(t)^2 over [0, T] (closed form through the squared polynomial). */
lcp_real_t lcp_poly_integral_sq(const lcp_poly_t *p, lcp_real_t T);
/**
 * Exact minimum and maximum of p on [t0, t1] for degree <= 3 (stationary points from
 * the quadratic derivative). @return LCP_ERR_RANGE for higher degrees.
 */
lcp_err_t lcp_poly_range(const lcp_poly_t *p, lcp_real_t t0, lcp_real_t t1, lcp_real_t *min, lcp_real_t *max);

/**
 * Quartic longitudinal profile s(t) (eq. (3), Werling et al. [16]): s(0)=0, s'(0)=v0,
 * s''(0)=a0, s'(T)=vT, s''(T)=aT. Position at T is free, as in velocity keeping.
 * @return LCP_ERR_SINGULAR when T <= 0.
 */
lcp_err_t lcp_quartic_lon(lcp_real_t v0, lcp_real_t a0, lcp_real_t vT, lcp_real_t aT, lcp_real_t T, lcp_poly_t *s);

/**
 * Quintic lateral profile d(t) ([14]): d, d', d'' given at 0 and at T.
 * @return LCP_ERR_SINGULAR when T <= 0.
 */
lcp_err_t lcp_quintic(lcp_real_t d0, lcp_real_t v0, lcp_real_t a0, lcp_real_t dT, lcp_real_t vT, lcp_real_t aT,
                      lcp_real_t T, lcp_poly_t *d);

#ifdef __cplusplus
}
#endif
#endif /* LCP_POLY_H */
