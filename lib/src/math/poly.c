/* Polynomials in time: boundary value problems, ranges, exact integrals. */
#include "math/poly.h"

#include <math.h>
#include <string.h>

double lcp_poly_eval(const lcp_poly_t *p, double t)
{
    double y = 0.0;
    for (unsigned i = p->n; i-- > 0;) {
        y = y * t + p->c[i];
    }
    return y;
}

double lcp_poly_eval_d(const lcp_poly_t *p, double t, double *dp_dt)
{
    double y = 0.0;
    double dy = 0.0;
    for (unsigned i = p->n; i-- > 0;) {
        dy = dy * t + y;
        y = y * t + p->c[i];
    }
    *dp_dt = dy;
    return y;
}

void lcp_poly_deriv(const lcp_poly_t *p, lcp_poly_t *out)
{
    lcp_poly_t r;
    memset(&r, 0, sizeof r);
    if (p->n <= 1) {
        r.n = 1;
    } else {
        r.n = p->n - 1;
        for (unsigned i = 1; i < p->n; ++i) {
            r.c[i - 1] = (double)i * p->c[i];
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
    memset(&r, 0, sizeof r);
    r.n = a->n + b->n - 1u;
    for (unsigned i = 0; i < a->n; ++i) {
        for (unsigned j = 0; j < b->n; ++j) {
            r.c[i + j] += a->c[i] * b->c[j];
        }
    }
    *out = r;
    return LCP_OK;
}

void lcp_poly_axpy(const lcp_poly_t *a, double k, const lcp_poly_t *b, lcp_poly_t *out)
{
    lcp_poly_t r;
    memset(&r, 0, sizeof r);
    r.n = a->n > b->n ? a->n : b->n;
    for (unsigned i = 0; i < r.n; ++i) {
        double av = i < a->n ? a->c[i] : 0.0;
        double bv = i < b->n ? b->c[i] : 0.0;
        r.c[i] = av + k * bv;
    }
    *out = r;
}

/* Antiderivative evaluated at t (constant 0), by Horner on c[i]/(i+1). */
static double antideriv(const lcp_poly_t *p, double t)
{
    double y = 0.0;
    for (unsigned i = p->n; i-- > 0;) {
        y = y * t + p->c[i] / (double)(i + 1u);
    }
    return y * t;
}

double lcp_poly_integral(const lcp_poly_t *p, double t0, double t1)
{
    return antideriv(p, t1) - antideriv(p, t0);
}

double lcp_poly_integral_sq(const lcp_poly_t *p, double T)
{
    lcp_poly_t sq;
    if (lcp_poly_mul(p, p, &sq) != LCP_OK) {
        /* Degree too high for the product buffer: sum of c_i c_j T^(i+j+1)/(i+j+1). */
        double acc = 0.0;
        for (unsigned i = 0; i < p->n; ++i) {
            for (unsigned j = 0; j < p->n; ++j) {
                acc += p->c[i] * p->c[j] * pow(T, (double)(i + j + 1u)) / (double)(i + j + 1u);
            }
        }
        return acc;
    }
    return lcp_poly_integral(&sq, 0.0, T);
}

static void range_visit(const lcp_poly_t *p, double t, double t0, double t1, double *mn, double *mx)
{
    if (t < t0 || t > t1) {
        return;
    }
    double y = lcp_poly_eval(p, t);
    if (y < *mn) {
        *mn = y;
    }
    if (y > *mx) {
        *mx = y;
    }
}

lcp_err_t lcp_poly_range(const lcp_poly_t *p, double t0, double t1, double *min, double *max)
{
    unsigned deg = p->n > 0 ? p->n - 1u : 0u;
    while (deg > 0 && p->c[deg] == 0.0) {
        --deg;
    }
    if (deg > 3) {
        return LCP_ERR_RANGE;
    }
    double mn = lcp_poly_eval(p, t0);
    double mx = mn;
    range_visit(p, t1, t0, t1, &mn, &mx);
    /* Stationary points: roots of c1 + 2 c2 t + 3 c3 t^2. */
    double a = deg >= 3 ? 3.0 * p->c[3] : 0.0;
    double b = deg >= 2 ? 2.0 * p->c[2] : 0.0;
    double c = deg >= 1 ? p->c[1] : 0.0;
    if (a != 0.0) {
        double disc = b * b - 4.0 * a * c;
        if (disc >= 0.0) {
            double sq = sqrt(disc);
            /* Numerically stable pair of roots. */
            double q = -0.5 * (b + (b >= 0.0 ? sq : -sq));
            range_visit(p, q / a, t0, t1, &mn, &mx);
            if (q != 0.0) {
                range_visit(p, c / q, t0, t1, &mn, &mx);
            }
        }
    } else if (b != 0.0) {
        range_visit(p, -c / b, t0, t1, &mn, &mx);
    }
    *min = mn;
    *max = mx;
    return LCP_OK;
}

lcp_err_t lcp_quartic_lon(double v0, double a0, double vT, double aT, double T, lcp_poly_t *s)
{
    if (!(T > 0.0)) {
        return LCP_ERR_SINGULAR;
    }
    /* s = v0 t + a0/2 t^2 + c3 t^3 + c4 t^4; solve the 2x2 system of s'(T), s''(T):
     *   3T^2 c3 + 4T^3 c4 = vT - v0 - a0 T
     *   6T   c3 + 12T^2 c4 = aT - a0
     * Its closed-form solution (determinant 12 T^4): */
    double bv = vT - v0 - a0 * T;
    double ba = aT - a0;
    double c3 = (12.0 * T * T * bv - 4.0 * T * T * T * ba) / (12.0 * T * T * T * T);
    double c4 = (3.0 * T * T * ba - 6.0 * T * bv) / (12.0 * T * T * T * T);
    memset(s, 0, sizeof *s);
    s->n = 5;
    s->c[1] = v0;
    s->c[2] = 0.5 * a0;
    s->c[3] = c3;
    s->c[4] = c4;
    return LCP_OK;
}

lcp_err_t lcp_quintic(double d0, double v0, double a0, double dT, double vT, double aT,
                      double T, lcp_poly_t *d)
{
    if (!(T > 0.0)) {
        return LCP_ERR_SINGULAR;
    }
    double T2 = T * T;
    double T3 = T2 * T;
    double T4 = T3 * T;
    double T5 = T4 * T;
    /* Residuals after the known low-order terms, then the standard closed form
     * of the 3x3 system for c3, c4, c5. */
    double h0 = dT - (d0 + v0 * T + 0.5 * a0 * T2);
    double h1 = vT - (v0 + a0 * T);
    double h2 = aT - a0;
    memset(d, 0, sizeof *d);
    d->n = 6;
    d->c[0] = d0;
    d->c[1] = v0;
    d->c[2] = 0.5 * a0;
    d->c[3] = (10.0 * h0 - 4.0 * h1 * T + 0.5 * h2 * T2) / T3;
    d->c[4] = (-15.0 * h0 + 7.0 * h1 * T - h2 * T2) / T4;
    d->c[5] = (6.0 * h0 - 3.0 * h1 * T + 0.5 * h2 * T2) / T5;
    return LCP_OK;
}

void lcp_poly_shift(const lcp_poly_t *p, double t0, lcp_poly_t *out)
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
