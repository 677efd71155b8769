/* SPDX-License-Identifier: Apache-2.0 */
/* Polynomials in time: boundary value problems, ranges, exact integrals. */
#include "math/poly.h"

#include "math/real.h"

void lcp_poly_deriv(const lcp_poly_t *p, lcp_poly_t *out)
{
    const unsigned n = p->n;
    if (n >= 2u && n <= 6u) {
        /* Up to a quintic (the planners' profiles and their derivatives) written out: the
         * loop's products, and the same bytes (the unused coefficients zero). The inputs
         * are read first: out may alias p. */
        const lcp_real_t c1 = p->c[1];
        const lcp_real_t c2 = p->c[2];
        const lcp_real_t c3 = p->c[3];
        const lcp_real_t c4 = p->c[4];
        const lcp_real_t c5 = p->c[5];
        *out = lcp_poly_zero;
        out->n = n - 1u;
        out->c[0] = LCP_R(1.0) * c1;
        if (n > 2u) {
            out->c[1] = LCP_R(2.0) * c2;
        }
        if (n > 3u) {
            out->c[2] = LCP_R(3.0) * c3;
        }
        if (n > 4u) {
            out->c[3] = LCP_R(4.0) * c4;
        }
        if (n > 5u) {
            out->c[4] = LCP_R(5.0) * c5;
        }
        return;
    }
    lcp_poly_t r;
    r = lcp_poly_zero;
    if (p->n <= 1) {
        r.n = 1;
    } else {
        r.n = p->n - 1;
        for (unsigned i = 1; i < p->n; ++i) {
            r.c[i - 1] = (lcp_real_t)i * p->c[i];
        }
    }
    *out = r;
}

lcp_err_t lcp_poly_mul(const lcp_poly_t *a, const lcp_poly_t *b, lcp_poly_t *out)
{
    if (a->n + b->n - 1u > LCP_POLY_MAX_COEF) {
        return LCP_ERR_RANGE;
    }
    lcp_poly_t r;
    r = lcp_poly_zero;
    r.n = a->n + b->n - 1u;
    for (unsigned i = 0; i < a->n; ++i) {
        for (unsigned j = 0; j < b->n; ++j) {
            r.c[i + j] += a->c[i] * b->c[j];
        }
    }
    *out = r;
    return LCP_OK;
}

void lcp_poly_axpy(const lcp_poly_t *a, lcp_real_t k, const lcp_poly_t *b, lcp_poly_t *out)
{
    lcp_poly_t r;
    r = lcp_poly_zero;
    r.n = a->n > b->n ? a->n : b->n;
    for (unsigned i = 0; i < r.n; ++i) {
        lcp_real_t av = i < a->n ? a->c[i] : LCP_R(0.0);
        lcp_real_t bv = i < b->n ? b->c[i] : LCP_R(0.0);
        r.c[i] = av + k * bv;
    }
    *out = r;
}

/* Antiderivative evaluated at t (constant 0), by Horner on c[i]/(i+1). */
static lcp_real_t antideriv(const lcp_poly_t *p, lcp_real_t t)
{
    lcp_real_t y = LCP_R(0.0);
    for (unsigned i = p->n; i-- > 0;) {
        y = y * t + p->c[i] / (lcp_real_t)(i + 1u);
    }
    return y * t;
}

lcp_real_t lcp_poly_integral(const lcp_poly_t *p, lcp_real_t t0, lcp_real_t t1)
{
    return antideriv(p, t1) - antideriv(p, t0);
}

/* One coefficient sq_k (of t^k) of the square taken by the Horner steps of both
 * antiderivatives (at T and at 0), divided once. */
static inline void sq_step(lcp_real_t sq_k, unsigned k, lcp_real_t T, lcp_real_t *y_T, lcp_real_t *y_0)
{
    const lcp_real_t q = sq_k / (lcp_real_t)(k + 1u);
    *y_T = *y_T * T + q;
    *y_0 = *y_0 * LCP_R(0.0) + q;
}

/* lcp_poly_integral_sq of the planners' two degrees with lcp_poly_mul(p, p) and
 * lcp_poly_integral(square, 0, T) fused and written out (the same operations in the same
 * order, nothing stored: each coefficient of the square from the highest down, as the
 * product's sum in its order, ascending i from 0): 3 coefficients (the lateral jerk, the
 * longitudinal acceleration) and 5 (the distance error of a quartic). */
static lcp_real_t integral_sq3(const lcp_real_t *c, lcp_real_t T)
{
    const lcp_real_t z = LCP_R(0.0);
    lcp_real_t y_T = z;
    lcp_real_t y_0 = z;
    sq_step(z + c[2] * c[2], 4u, T, &y_T, &y_0);
    sq_step((z + c[1] * c[2]) + c[2] * c[1], 3u, T, &y_T, &y_0);
    sq_step(((z + c[0] * c[2]) + c[1] * c[1]) + c[2] * c[0], 2u, T, &y_T, &y_0);
    sq_step((z + c[0] * c[1]) + c[1] * c[0], 1u, T, &y_T, &y_0);
    sq_step(z + c[0] * c[0], 0u, T, &y_T, &y_0);
    return y_T * T - y_0 * z;
}

static lcp_real_t integral_sq5(const lcp_real_t *c, lcp_real_t T)
{
    const lcp_real_t z = LCP_R(0.0);
    lcp_real_t y_T = z;
    lcp_real_t y_0 = z;
    sq_step(z + c[4] * c[4], 8u, T, &y_T, &y_0);
    sq_step((z + c[3] * c[4]) + c[4] * c[3], 7u, T, &y_T, &y_0);
    sq_step(((z + c[2] * c[4]) + c[3] * c[3]) + c[4] * c[2], 6u, T, &y_T, &y_0);
    sq_step((((z + c[1] * c[4]) + c[2] * c[3]) + c[3] * c[2]) + c[4] * c[1], 5u, T, &y_T, &y_0);
    sq_step(((((z + c[0] * c[4]) + c[1] * c[3]) + c[2] * c[2]) + c[3] * c[1]) + c[4] * c[0], 4u, T, &y_T, &y_0);
    sq_step((((z + c[0] * c[3]) + c[1] * c[2]) + c[2] * c[1]) + c[3] * c[0], 3u, T, &y_T, &y_0);
    sq_step(((z + c[0] * c[2]) + c[1] * c[1]) + c[2] * c[0], 2u, T, &y_T, &y_0);
    sq_step((z + c[0] * c[1]) + c[1] * c[0], 1u, T, &y_T, &y_0);
    sq_step(z + c[0] * c[0], 0u, T, &y_T, &y_0);
    return y_T * T - y_0 * z;
}

lcp_real_t lcp_poly_integral_sq(const lcp_poly_t *p, lcp_real_t T)
{
    const unsigned n = p->n;
    if (n == 3u) {
        return integral_sq3(p->c, T);
    }
    if (n == 5u) {
        return integral_sq5(p->c, T);
    }
    lcp_poly_t sq;
    if (lcp_poly_mul(p, p, &sq) != LCP_OK) {
        /* Degree too high for the product buffer: sum of c_i c_j T^(i+j+1)/(i+j+1). */
        lcp_real_t acc = LCP_R(0.0);
        for (unsigned i = 0; i < p->n; ++i) {
            for (unsigned j = 0; j < p->n; ++j) {
                acc += p->c[i] * p->c[j] * lcp_powi(T, i + j + 1u) / (lcp_real_t)(i + j + 1u);
            }
        }
        return acc;
    }
    return lcp_poly_integral(&sq, LCP_R(0.0), T);
}

/* lcp_poly_eval with the cubic and quadratic (the ranges' usual polynomials: the planners'
 * accelerations and speeds) written out: the same bits. */
static inline lcp_real_t eval_low(const lcp_poly_t *p, lcp_real_t t)
{
    const lcp_real_t *c = p->c;
    if (p->n == 4u) {
        return (((LCP_R(0.0) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
    }
    if (p->n == 3u) {
        return ((LCP_R(0.0) * t + c[2]) * t + c[1]) * t + c[0];
    }
    return lcp_poly_eval(p, t);
}

static void range_visit(const lcp_poly_t *p, lcp_real_t t, lcp_real_t t0, lcp_real_t t1, lcp_real_t *mn, lcp_real_t *mx)
{
    if (t < t0 || t > t1) {
        return;
    }
    lcp_real_t y = eval_low(p, t);
    if (y < *mn) {
        *mn = y;
    }
    if (y > *mx) {
        *mx = y;
    }
}

lcp_err_t lcp_poly_range(const lcp_poly_t *p, lcp_real_t t0, lcp_real_t t1, lcp_real_t *min, lcp_real_t *max)
{
    unsigned deg = p->n > 0 ? p->n - 1u : 0u;
    while (deg > 0 && p->c[deg] == LCP_R(0.0)) {
        --deg;
    }
    if (deg > 3) {
        return LCP_ERR_RANGE;
    }
    lcp_real_t mn = eval_low(p, t0);
    lcp_real_t mx = mn;
    range_visit(p, t1, t0, t1, &mn, &mx);
    /* Stationary points: roots of c1 + 2 c2 t + 3 c3 t^2. */
    lcp_real_t a = deg >= 3 ? LCP_R(3.0) * p->c[3] : LCP_R(0.0);
    lcp_real_t b = deg >= 2 ? LCP_R(2.0) * p->c[2] : LCP_R(0.0);
    lcp_real_t c = deg >= 1 ? p->c[1] : LCP_R(0.0);
    if (a != LCP_R(0.0)) {
        lcp_real_t disc = b * b - LCP_R(4.0) * a * c;
        if (disc >= LCP_R(0.0)) {
            lcp_real_t sq = lcp_sqrt(disc);
            /* Numerically stable pair of roots. */
            lcp_real_t q = -LCP_R(0.5) * (b + (b >= LCP_R(0.0) ? sq : -sq));
            range_visit(p, q / a, t0, t1, &mn, &mx);
            if (q != LCP_R(0.0)) {
                range_visit(p, c / q, t0, t1, &mn, &mx);
            }
        }
    } else if (b != LCP_R(0.0)) {
        range_visit(p, -c / b, t0, t1, &mn, &mx);
    }
    *min = mn;
    *max = mx;
    return LCP_OK;
}

lcp_err_t lcp_quartic_lon(lcp_real_t v0, lcp_real_t a0, lcp_real_t vT, lcp_real_t aT, lcp_real_t T, lcp_poly_t *s)
{
    if (!(T > LCP_R(0.0))) {
        return LCP_ERR_SINGULAR;
    }
    /* s = v0 t + a0/2 t^2 + c3 t^3 + c4 t^4; solve the 2x2 system of s'(T), s''(T):
     *   3T^2 c3 + 4T^3 c4 = vT - v0 - a0 T
     *   6T   c3 + 12T^2 c4 = aT - a0
     * Its closed-form solution (determinant 12 T^4): */
    lcp_real_t bv = vT - v0 - a0 * T;
    lcp_real_t ba = aT - a0;
    lcp_real_t c3 = (LCP_R(12.0) * T * T * bv - LCP_R(4.0) * T * T * T * ba) / (LCP_R(12.0) * T * T * T * T);
    lcp_real_t c4 = (LCP_R(3.0) * T * T * ba - LCP_R(6.0) * T * bv) / (LCP_R(12.0) * T * T * T * T);
    *s = lcp_poly_zero;
    s->n = 5;
    s->c[1] = v0;
    s->c[2] = LCP_R(0.5) * a0;
    s->c[3] = c3;
    s->c[4] = c4;
    return LCP_OK;
}

lcp_err_t lcp_quintic(lcp_real_t d0, lcp_real_t v0, lcp_real_t a0, lcp_real_t dT, lcp_real_t vT, lcp_real_t aT,
                      lcp_real_t T, lcp_poly_t *d)
{
    if (!(T > LCP_R(0.0))) {
        return LCP_ERR_SINGULAR;
    }
    lcp_real_t T2 = T * T;
    lcp_real_t T3 = T2 * T;
    lcp_real_t T4 = T3 * T;
    lcp_real_t T5 = T4 * T;
    /* Residuals after the known low-order terms, then the standard closed form
     * of the 3x3 system for c3, c4, c5. */
    lcp_real_t h0 = dT - (d0 + v0 * T + LCP_R(0.5) * a0 * T2);
    lcp_real_t h1 = vT - (v0 + a0 * T);
    lcp_real_t h2 = aT - a0;
    *d = lcp_poly_zero;
    d->n = 6;
    d->c[0] = d0;
    d->c[1] = v0;
    d->c[2] = LCP_R(0.5) * a0;
    d->c[3] = (LCP_R(10.0) * h0 - LCP_R(4.0) * h1 * T + LCP_R(0.5) * h2 * T2) / T3;
    d->c[4] = (-LCP_R(15.0) * h0 + LCP_R(7.0) * h1 * T - h2 * T2) / T4;
    d->c[5] = (LCP_R(6.0) * h0 - LCP_R(3.0) * h1 * T + LCP_R(0.5) * h2 * T2) / T5;
    return LCP_OK;
}

void lcp_poly_shift(const lcp_poly_t *p, lcp_real_t t0, lcp_poly_t *out)
{
    /* Repeated synthetic division (Horner shift): O(n^2). */
    lcp_poly_t r = *p;
    for (unsigned i = 0; i + 1u < r.n; ++i) {
        for (unsigned j = r.n - 1u; j > i; --j) {
            r.c[j - 1u] += t0 * r.c[j];
        }
    }
    *out = r;
}
