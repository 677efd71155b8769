/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2's evaluation of one candidate: slip bound eq. (8) and cost eq. (7). */
#include "plan/lat_eval.h"

#include "math/real.h"

typedef struct {
    lcp_real_t x1, x2, x3, y1, y2, y3;
} derivs_t;

void lcp_lat_derivs_lon(const lcp_poly_t *s, lcp_lat_derivs_t *o)
{
    lcp_poly_deriv(s, &o->s1);
    lcp_poly_deriv(&o->s1, &o->s2);
    lcp_poly_deriv(&o->s2, &o->s3);
}

void lcp_lat_derivs_lat(const lcp_poly_t *d, lcp_lat_derivs_t *o)
{
    lcp_poly_deriv(d, &o->d1);
    lcp_poly_deriv(&o->d1, &o->d2);
    lcp_poly_deriv(&o->d2, &o->d3);
}

static void deriv_polys(const lcp_poly_t *s, const lcp_poly_t *d, lcp_lat_derivs_t *o)
{
    lcp_lat_derivs_lon(s, o);
    lcp_lat_derivs_lat(d, o);
}

static void derivs_at(const lcp_lat_derivs_t *p, lcp_real_t t, derivs_t *o)
{
    o->x1 = lcp_poly_eval(&p->s1, t);
    o->x2 = lcp_poly_eval(&p->s2, t);
    o->x3 = lcp_poly_eval(&p->s3, t);
    o->y1 = lcp_poly_eval(&p->d1, t);
    o->y2 = lcp_poly_eval(&p->d2, t);
    o->y3 = lcp_poly_eval(&p->d3, t);
}

/* lcp_poly_eval of 2 to 5 coefficients with its operations written out (the same bits:
 * Horner from 0): the lateral and longitudinal derivatives at each Simpson sample are
 * the planner's most frequent evaluations, and a loop over n costs more than they do. */
static inline lcp_real_t horner2(const lcp_real_t *c, lcp_real_t t)
{
    return (LCP_R(0.0) * t + c[1]) * t + c[0];
}

static inline lcp_real_t horner3(const lcp_real_t *c, lcp_real_t t)
{
    return ((LCP_R(0.0) * t + c[2]) * t + c[1]) * t + c[0];
}

static inline lcp_real_t horner4(const lcp_real_t *c, lcp_real_t t)
{
    return (((LCP_R(0.0) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

static inline lcp_real_t horner5(const lcp_real_t *c, lcp_real_t t)
{
    return ((((LCP_R(0.0) * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

/* derivs_at at sample k (time t), the longitudinal part from (or into) *ls; written out
 * for the planner's quartic s and quintic d. */
static void derivs_at_sample(const lcp_lat_derivs_t *p, lcp_real_t t, unsigned k, lcp_lat_lon_samples_t *ls, derivs_t *o)
{
    if (k >= ls->filled) {
        if (p->s1.n == 4u && p->s2.n == 3u && p->s3.n == 2u) {
            ls->x1[k] = horner4(p->s1.c, t);
            ls->x2[k] = horner3(p->s2.c, t);
            ls->x3[k] = horner2(p->s3.c, t);
        } else {
            ls->x1[k] = lcp_poly_eval(&p->s1, t);
            ls->x2[k] = lcp_poly_eval(&p->s2, t);
            ls->x3[k] = lcp_poly_eval(&p->s3, t);
        }
        ls->filled = k + 1u;
    }
    o->x1 = ls->x1[k];
    o->x2 = ls->x2[k];
    o->x3 = ls->x3[k];
    if (p->d1.n == 5u && p->d2.n == 4u && p->d3.n == 3u) {
        o->y1 = horner5(p->d1.c, t);
        o->y2 = horner4(p->d2.c, t);
        o->y3 = horner3(p->d3.c, t);
    } else {
        o->y1 = lcp_poly_eval(&p->d1, t);
        o->y2 = lcp_poly_eval(&p->d2, t);
        o->y3 = lcp_poly_eval(&p->d3, t);
    }
}

/* Speeds below this are treated as this for curvature (no division by ~0). */
#define LAT_V_FLOOR LCP_R(0.5)

static lcp_real_t curvature_of(const derivs_t *q)
{
    lcp_real_t v2 = lcp_fmax(q->x1 * q->x1 + q->y1 * q->y1, LAT_V_FLOOR * LAT_V_FLOOR);
    return (q->x1 * q->y2 - q->y1 * q->x2) / (v2 * lcp_sqrt(v2));
}

lcp_real_t lcp_lat_curvature(const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t t)
{
    lcp_lat_derivs_t p;
    derivs_t q;
    deriv_polys(s, d, &p);
    derivs_at(&p, t, &q);
    return curvature_of(&q);
}

lcp_real_t lcp_lat_cost_head(const lcp_config_t *cfg, const lcp_lat_derivs_t *dp, const lcp_poly_t *d, lcp_real_t T,
                             lcp_real_t d_target_m)
{
    lcp_real_t cost = cfg->w_jerk * lcp_poly_integral_sq(&dp->d3, T);
    cost += cfg->w_time * T;
    lcp_real_t e = lcp_poly_eval(d, T) - d_target_m;
    cost += cfg->w_error * e * e;
    return cost;
}

int lcp_lat_eval(const lcp_config_t *cfg, const lcp_lat_derivs_t *dp, lcp_real_t head, lcp_real_t T,
                 lcp_real_t kappa_road_1pm, int stop_early, lcp_lat_lon_samples_t *ls, lcp_real_t *cost_out)
{
    lcp_real_t mn;
    lcp_real_t mx;
    int within = 1;
    if (lcp_poly_range(&dp->d2, LCP_R(0.0), T, &mn, &mx) != LCP_OK || mn < -cfg->a_lat_max_mps2 ||
        mx > cfg->a_lat_max_mps2) {
        within = 0;
        if (stop_early) {
            return 0;
        }
    }
    lcp_real_t h = T / (lcp_real_t)LCP_LAT_SIMPSON_N;
    lcp_real_t acc = LCP_R(0.0);
    derivs_t q;
    /* Per sample one square root and one divide (the FPU's 14-cycle operations): the
     * speed v (floored), 1/v^2, and from them kappa = num / v^3 and its rate
     * kappa' = dnum / v^3 - 1.5 num (v^2)' / v^5 (analytic), with shared
     * subexpressions; the bound |kappa| v^2 <= a_lat_max is compared multiplied out. */
    for (unsigned k = 0; k <= LCP_LAT_SIMPSON_N; ++k) {
        derivs_at_sample(dp, h * (lcp_real_t)k, k, ls, &q);
        lcp_real_t v2 = q.x1 * q.x1 + q.y1 * q.y1;
        lcp_real_t v2f = v2 > LAT_V_FLOOR * LAT_V_FLOOR ? v2 : LAT_V_FLOOR * LAT_V_FLOOR;
        lcp_real_t vf = lcp_sqrt(v2f); /* = max(|v|, LAT_V_FLOOR) */
        lcp_real_t inv_v2 = LCP_R(1.0) / v2f;
        lcp_real_t inv_v = vf * inv_v2;
        lcp_real_t inv_v3 = inv_v2 * inv_v;
        lcp_real_t num = q.x1 * q.y2 - q.y1 * q.x2;
        lcp_real_t kappa = kappa_road_1pm + num * inv_v3;
        if (v2 > LAT_V_FLOOR * LAT_V_FLOOR && lcp_fabs(kappa) * v2 > cfg->a_lat_max_mps2) {
            within = 0;
            if (stop_early) {
                return 0;
            }
        }
        lcp_real_t dnum = q.x1 * q.y3 - q.y1 * q.x3;
        lcp_real_t dv2 = LCP_R(2.0) * (q.x1 * q.x2 + q.y1 * q.y2);
        lcp_real_t kr = inv_v3 * (dnum - LCP_R(1.5) * num * dv2 * inv_v2);
        lcp_real_t wgt = (k == 0 || k == LCP_LAT_SIMPSON_N) ? LCP_R(1.0) : ((k % 2u) ? LCP_R(4.0) : LCP_R(2.0));
        acc += wgt * kr * kr * inv_v;
    }
    lcp_real_t cost = head;
    lcp_real_t ke = curvature_of(&q); /* the last sample is t = T: kappa(T) - kappa_road */
    cost += cfg->w_heading * ke * ke;
    *cost_out = cost + cfg->w_smooth * acc * h / LCP_R(3.0);
    return within;
}

lcp_real_t lcp_lat_cost(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                    lcp_real_t d_target_m, lcp_real_t kappa_road_1pm)
{
    lcp_lat_derivs_t dp;
    lcp_real_t cost = LCP_R(0.0);
    lcp_lat_lon_samples_t ls;
    ls.filled = 0;
    deriv_polys(s, d, &dp);
    (void)lcp_lat_eval(cfg, &dp, lcp_lat_cost_head(cfg, &dp, d, T, d_target_m), T, kappa_road_1pm, 0, &ls, &cost);
    return cost;
}

int lcp_lat_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                          lcp_real_t kappa_road_1pm)
{
    lcp_lat_derivs_t dp;
    lcp_real_t cost = LCP_R(0.0);
    lcp_lat_lon_samples_t ls;
    ls.filled = 0;
    deriv_polys(s, d, &dp);
    return lcp_lat_eval(cfg, &dp, LCP_R(0.0), T, kappa_road_1pm, 1, &ls, &cost);
}
