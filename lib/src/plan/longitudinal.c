/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 1: quartic longitudinal profiles, cost eq. (5), reserve eq. (4). */
#include "plan/longitudinal.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"

lcp_real_t lcp_lon_reserve(const lcp_config_t *cfg, lcp_real_t v_ref_T_mps)
{
    return cfg->d_min_m + cfg->alpha_s * lcp_fmax(LCP_R(0.0), v_ref_T_mps);
}

lcp_real_t lcp_lon_cost(const lcp_config_t *cfg, const lcp_poly_t *s, lcp_real_t T, const lcp_lon_ref_t *ref)
{
    lcp_poly_t a;
    lcp_poly_deriv(s, &a);
    lcp_poly_deriv(&a, &a);
    lcp_real_t j = cfg->w_acc * lcp_poly_integral_sq(&a, T);
    if (ref->kind != 0) {
        lcp_real_t r = lcp_lon_reserve(cfg, ref->v0_mps + ref->a_mps2 * T);
        lcp_real_t off = (lcp_real_t)ref->kind * -(r + ref->half_lengths_m);
        lcp_poly_t target;
        target = lcp_poly_zero;
        target.n = 3;
        target.c[0] = ref->s0_m + off;
        target.c[1] = ref->v0_mps;
        target.c[2] = LCP_R(0.5) * ref->a_mps2;
        lcp_poly_t dd;
        lcp_poly_axpy(&target, -LCP_R(1.0), s, &dd);
        j += cfg->w_dist * lcp_poly_integral_sq(&dd, T);
    }
    return j;
}

/* 1 when s keeps a in [a_lo, a_max] and v in [0, v_max] on [0, T] (exact ranges). */
static int within(const lcp_config_t *cfg, const lcp_poly_t *s, lcp_real_t T, lcp_real_t a_lo_mps2)
{
    lcp_poly_t v;
    lcp_poly_t a;
    lcp_real_t mn;
    lcp_real_t mx;
    lcp_poly_deriv(s, &v);
    lcp_poly_deriv(&v, &a);
    if (lcp_poly_range(&a, LCP_R(0.0), T, &mn, &mx) != LCP_OK) {
        return 0;
    }
    /* Tolerance so a profile starting exactly at a bound is not rejected by rounding. */
    if (mn < a_lo_mps2 - LCP_R(1e-9) || mx > cfg->a_max_mps2 + LCP_R(1e-9)) {
        return 0;
    }
    if (lcp_poly_range(&v, LCP_R(0.0), T, &mn, &mx) != LCP_OK) {
        return 0;
    }
    return mn >= -LCP_R(1e-9) && mx <= cfg->v_max_mps + LCP_R(1e-9);
}

int lcp_lon_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, lcp_real_t T)
{
    return within(cfg, s, T, -cfg->decel_max_mps2);
}

/* The gap's leader and follower at one operation time T (the same for every final
 * speed of it): predicted once per T, read by every candidate of that T. */
typedef struct {
    lcp_real_t lead_s_m, fol_s_m, fol_v_mps;
} gap_at_t;

static void gap_at(const lcp_lon_problem_t *pb, lcp_real_t T, gap_at_t *g)
{
    lcp_real_t ov;
    g->lead_s_m = LCP_R(0.0);
    g->fol_s_m = LCP_R(0.0);
    g->fol_v_mps = LCP_R(0.0);
    if (pb->gap_leader != NULL) {
        lcp_predict_lon_at(pb->gap_leader, T, &g->lead_s_m, &ov);
    }
    if (pb->gap_follower != NULL) {
        lcp_predict_lon_at(pb->gap_follower, T, &g->fol_s_m, &g->fol_v_mps);
    }
}

/* Does the host end (at T, position sT, speed vT) inside the gap with d_min to both and
 * a tolerable follower? */
static int ends_in_gap(const lcp_config_t *cfg, const lcp_lon_problem_t *pb, const gap_at_t *g, lcp_real_t sT,
                       lcp_real_t vT)
{
    if (pb->gap_leader != NULL) {
        lcp_real_t gap = g->lead_s_m - sT - LCP_R(0.5) * (cfg->host_length_m + pb->gap_leader->length_m);
        if (gap < cfg->d_min_m) {
            return 0;
        }
    }
    if (pb->gap_follower != NULL) {
        lcp_real_t gap = sT - g->fol_s_m - LCP_R(0.5) * (cfg->host_length_m + pb->gap_follower->length_m);
        /* Judged at the set speed the host returns to after the change (see lateral.c). */
        lcp_real_t v_after = vT < cfg->v_set_mps ? vT : cfg->v_set_mps;
        if (gap < cfg->d_min_m || lcp_follower_brake_need(cfg, gap, g->fol_v_mps, v_after) > cfg->follower_brake_max_mps2) {
            return 0;
        }
    }
    return 1;
}

/* Candidates are compact (lcp_cand_t: time index, speed step, cost); the profile is
 * rebuilt when checked. */
static lcp_err_t build(const lcp_config_t *cfg, const lcp_lon_problem_t *pb, unsigned it, int k, lcp_poly_t *s,
                       lcp_real_t *T, lcp_real_t *vT)
{
    *T = cfg->lon_t_min_s + cfg->lon_t_step_s * (lcp_real_t)it;
    *vT = pb->v0_mps + cfg->lon_dv_step_mps * (lcp_real_t)k;
    return lcp_quartic_lon(pb->v0_mps, pb->a0_mps2, *vT, LCP_R(0.0), *T, s);
}

lcp_err_t lcp_lon_plan(const lcp_config_t *cfg, const lcp_lon_problem_t *pb, int exhaustive, lcp_lon_result_t *res)
{
    if (cfg == NULL || pb == NULL || res == NULL || pb->scene == NULL) {
        return LCP_ERR_NULL;
    }
    lcp_scene_t *scene = pb->scene; /* sampled into as checked (the problem itself is const) */
    lcp_err_t first_err = LCP_OK;
    lcp_cand_t c[LCP_MAX_LON_T * LCP_MAX_LON_V];
    unsigned nc = 0;
    unsigned nt = lcp_config_lon_t_count(cfg);
    int kmax = (int)cfg->lon_dv_count;
    memset(res, 0, sizeof *res);
    /* the envelope, or the problem's own floor when it is set (and stricter) */
    const lcp_real_t a_lo = pb->a_floor_mps2 < LCP_R(0.0) ? lcp_fmax(pb->a_floor_mps2, -cfg->decel_max_mps2)
                                                         : -cfg->decel_max_mps2;
    for (unsigned it = 0; it < nt; ++it) {
        gap_at_t g;
        gap_at(pb, cfg->lon_t_min_s + cfg->lon_t_step_s * (lcp_real_t)it, &g); /* build's T */
        int klo = pb->dv_sign > 0 ? 1 : (pb->dv_sign < 0 ? -kmax : 0);
        int khi = pb->dv_sign > 0 ? kmax : (pb->dv_sign < 0 ? -1 : 0);
        for (int k = klo; k <= khi && nc < LCP_MAX_LON_T * LCP_MAX_LON_V; ++k) {
            lcp_poly_t s;
            lcp_real_t T;
            lcp_real_t vT;
            lcp_err_t err = build(cfg, pb, it, k, &s, &T, &vT);
            if (err != LCP_OK) {
                first_err = first_err == LCP_OK ? err : first_err;
                continue;
            }
            if (vT < LCP_R(0.0) || vT > cfg->v_max_mps || T < pb->t_min_s - LCP_R(1e-9)) {
                continue;
            }
            res->evaluated++;
            /* The end-of-profile gap test first (a few operations), then the exact
             * bounds, and the cost only for those that pass both: a candidate has to pass
             * all, so the set in cost order, and the answer, are the same. */
            if (!ends_in_gap(cfg, pb, &g, lcp_poly_eval(&s, T), vT) || !within(cfg, &s, T, a_lo)) {
                continue;
            }
            c[nc].i0 = (unsigned char)it;
            c[nc].i1 = (signed char)k;
            c[nc].cost = lcp_lon_cost(cfg, &s, T, &pb->ref);
            ++nc;
        }
    }
    /* Evaluate in cost order (selection of the next cheapest); in the default mode the
     * first feasible one is the answer, so the costly checks stop there. */
    unsigned char done[LCP_MAX_LON_T * LCP_MAX_LON_V];
    memset(done, 0, sizeof done);
    for (unsigned best; (best = lcp_cand_next(c, done, nc)) < nc;) {
        lcp_host_traj_t h;
        lcp_real_t T;
        lcp_real_t vT;
        (void)build(cfg, pb, c[best].i0, c[best].i1, &h.lon, &T, &vT); /* built once above */
        h.lon_T_s = T;
        h.lat = lcp_poly_zero;
        h.lat.n = 1;
        h.lat.c[0] = pb->lat_d_m;
        h.lat_T_s = LCP_R(0.0);
        /* The sampled check (the gap test passed above). In its own lane the host leaves
         * its followers' job to them (the state table already forbids decelerating with
         * the own back cell occupied). */
        const lcp_check_t chk = {pb->own_lane_mask, cfg->start_margin_m, LCP_R(0.0)};
        if (lcp_scene_collides(scene, &h, LCP_R(0.0), T, &chk, NULL)) {
            continue;
        }
        res->feasible++;
        if (!res->found || c[best].cost < res->cost) {
            res->found = 1;
            res->s = h.lon;
            res->T_s = T;
            res->vT_mps = vT;
            res->cost = c[best].cost;
        }
        if (!exhaustive) {
            break;
        }
    }
    return first_err;
}
