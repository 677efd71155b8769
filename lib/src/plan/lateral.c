/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2: quintic lateral profiles, cost eq. (7), slip bound eq. (8). */
#include "plan/lateral.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"
#include "plan/longitudinal.h"
#include "control/control.h"

typedef struct {
    lcp_real_t x1, x2, x3, y1, y2, y3;
} derivs_t;

/* First three derivatives of s(t) and d(t), computed once per candidate. */
typedef struct {
    lcp_poly_t s1, s2, s3, d1, d2, d3;
} deriv_polys_t;

static void deriv_polys(const lcp_poly_t *s, const lcp_poly_t *d, deriv_polys_t *o)
{
    lcp_poly_deriv(s, &o->s1);
    lcp_poly_deriv(&o->s1, &o->s2);
    lcp_poly_deriv(&o->s2, &o->s3);
    lcp_poly_deriv(d, &o->d1);
    lcp_poly_deriv(&o->d1, &o->d2);
    lcp_poly_deriv(&o->d2, &o->d3);
}

static void derivs_at(const deriv_polys_t *p, lcp_real_t t, derivs_t *o)
{
    o->x1 = lcp_poly_eval(&p->s1, t);
    o->x2 = lcp_poly_eval(&p->s2, t);
    o->x3 = lcp_poly_eval(&p->s3, t);
    o->y1 = lcp_poly_eval(&p->d1, t);
    o->y2 = lcp_poly_eval(&p->d2, t);
    o->y3 = lcp_poly_eval(&p->d3, t);
}

/* The longitudinal derivatives at the Simpson samples of one duration: the same for every
 * end offset of it (the quartic depends on T alone), evaluated by the first candidate
 * that reaches a sample (samples are visited in order) and read by the others. */
typedef struct {
    unsigned filled; /* samples 0 .. filled - 1 are set */
    lcp_real_t x1[LCP_LAT_SIMPSON_N + 1], x2[LCP_LAT_SIMPSON_N + 1], x3[LCP_LAT_SIMPSON_N + 1];
} lon_samples_t;

/* derivs_at at sample k (time t), the longitudinal part from (or into) *ls. */
static void derivs_at_sample(const deriv_polys_t *p, lcp_real_t t, unsigned k, lon_samples_t *ls, derivs_t *o)
{
    if (k >= ls->filled) {
        ls->x1[k] = lcp_poly_eval(&p->s1, t);
        ls->x2[k] = lcp_poly_eval(&p->s2, t);
        ls->x3[k] = lcp_poly_eval(&p->s3, t);
        ls->filled = k + 1u;
    }
    o->x1 = ls->x1[k];
    o->x2 = ls->x2[k];
    o->x3 = ls->x3[k];
    o->y1 = lcp_poly_eval(&p->d1, t);
    o->y2 = lcp_poly_eval(&p->d2, t);
    o->y3 = lcp_poly_eval(&p->d3, t);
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
    deriv_polys_t p;
    derivs_t q;
    deriv_polys(s, d, &p);
    derivs_at(&p, t, &q);
    return curvature_of(&q);
}

/* The one evaluation of a candidate: bounds (eq. 8 and |d''| <= a_lat_max) and cost
 * eq. (7) in one pass over the Simpson samples. Returns 1 when within the bounds.
 * stop_early = 1 (the planner's hot path) returns 0 at the first violation without a
 * cost; 0 computes the cost whatever the bounds say. */
static int lat_eval(const lcp_config_t *cfg, const deriv_polys_t *dp, const lcp_poly_t *d, lcp_real_t T,
                    lcp_real_t d_target_m, lcp_real_t kappa_road_1pm, int stop_early, lon_samples_t *ls,
                    lcp_real_t *cost_out)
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
    lcp_real_t cost = cfg->w_jerk * lcp_poly_integral_sq(&dp->d3, T);
    cost += cfg->w_time * T;
    lcp_real_t e = lcp_poly_eval(d, T) - d_target_m;
    cost += cfg->w_error * e * e;
    lcp_real_t ke = curvature_of(&q); /* the last sample is t = T: kappa(T) - kappa_road */
    cost += cfg->w_heading * ke * ke;
    *cost_out = cost + cfg->w_smooth * acc * h / LCP_R(3.0);
    return within;
}

lcp_real_t lcp_lat_cost(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                    lcp_real_t d_target_m, lcp_real_t kappa_road_1pm)
{
    deriv_polys_t dp;
    lcp_real_t cost = LCP_R(0.0);
    lon_samples_t ls;
    ls.filled = 0;
    deriv_polys(s, d, &dp);
    (void)lat_eval(cfg, &dp, d, T, d_target_m, kappa_road_1pm, 0, &ls, &cost);
    return cost;
}

int lcp_lat_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                          lcp_real_t kappa_road_1pm)
{
    deriv_polys_t dp;
    lcp_real_t cost = LCP_R(0.0);
    lon_samples_t ls;
    ls.filled = 0;
    deriv_polys(s, d, &dp);
    return lat_eval(cfg, &dp, d, T, LCP_R(0.0), kappa_road_1pm, 1, &ls, &cost);
}

/* Candidates are kept compact (lcp_cand_t: time index, end-offset index, cost) and
 * rebuilt when checked, so the search needs only 16 bytes of stack per candidate. */

static lcp_err_t build(const lcp_lat_problem_t *pb, const lcp_real_t *offsets, lcp_real_t step, unsigned it, unsigned io,
                       lcp_host_traj_t *traj, lcp_real_t *T)
{
    *T = pb->t_min_s + step * (lcp_real_t)it;
    lcp_err_t err = lcp_quintic(pb->d0_m, pb->vd0_mps, pb->ad0_mps2, pb->d_target_m + offsets[io], LCP_R(0.0), LCP_R(0.0), *T,
                                &traj->lat);
    if (err == LCP_OK) {
        err = lcp_quartic_lon(pb->v0_mps, pb->a0_mps2, pb->vT_mps, LCP_R(0.0), *T, &traj->lon);
    }
    traj->lat_T_s = *T;
    traj->lon_T_s = *T;
    return err;
}

/* Sample every (duration, end offset), keep those within the bounds with their cost. */
static lcp_err_t collect(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_real_t *offsets,
                         lcp_cand_t *c, unsigned *nc, lcp_lat_result_t *res)
{
    lcp_err_t first_err = LCP_OK;
    unsigned n_off = pb->sample_offsets ? LCP_MAX_LAT_END : 1u;
    for (unsigned it = 0; it < LCP_MAX_LAT_T; ++it) {
        if (pb->t_min_s + cfg->lat_t_step_s * (lcp_real_t)it > pb->t_max_s + LCP_R(1e-9)) {
            break;
        }
        lon_samples_t ls;
        ls.filled = 0;
        for (unsigned io = 0; io < n_off; ++io) {
            lcp_host_traj_t traj;
            lcp_real_t T;
            lcp_err_t err = build(pb, offsets, cfg->lat_t_step_s, it, io, &traj, &T);
            if (err != LCP_OK) {
                first_err = first_err == LCP_OK ? err : first_err;
                continue;
            }
            res->evaluated++;
            if (!lcp_lon_within_bounds(cfg, &traj.lon, T)) {
                continue;
            }
            deriv_polys_t dp;
            deriv_polys(&traj.lon, &traj.lat, &dp);
            lcp_real_t cost;
            if (!lat_eval(cfg, &dp, &traj.lat, T, pb->d_target_m, pb->kappa_road_1pm, 1, &ls, &cost)) {
                continue;
            }
            c[*nc].i0 = (unsigned char)it;
            c[*nc].i1 = (signed char)io;
            c[*nc].cost = cost;
            ++*nc;
        }
    }
    return first_err;
}

/* The checks of one candidate against the scene, cheapest first (a candidate must pass
 * all three, so the order does not change the answer): the gap and its follower/leader
 * bounds, then the inevitable-collision test, then the sampled collision check over the
 * whole horizon (the host keeps its end speed after T in the new lane). mask: the scene
 * objects checked as obstacles; judged: those the follower/leader bounds judge. */
static int feasible(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, uint64_t mask, const lcp_fb_lane_t *lane,
                    const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t *fb, lcp_fb_out_t *fo, lcp_lat_result_t *res)
{
    *fb = lcp_lat_follower_brake_in(cfg, traj, T, pb->preds, lane, pb->target_lane_rel, LCP_R(0.5) * pb->d_target_m,
                                    pb->follower_min_gap_s, pb->host_brake_mps2, pb->leader_brake_max_mps2, fo);
    lcp_veto_t veto = LCP_VETO_NONE;
    if (*fb > pb->follower_brake_max_mps2) {
        res->rejected_follower = 1;
        veto = fo->veto != LCP_VETO_NONE ? fo->veto : LCP_VETO_FOLLOWER_BRAKE;
    } else if (pb->response_brake_mps2 > LCP_R(0.0) && fo->follower >= 0 &&
               lcp_lat_follower_response(cfg, traj, T, &pb->preds[fo->follower], pb->target_lane_rel,
                                         LCP_R(0.5) * pb->d_target_m, pb->host_brake_mps2) +
                       cfg->follower_response_margin_mps2 >
                   pb->response_brake_mps2) {
        res->rejected_follower = 1;
        veto = LCP_VETO_FOLLOWER_RESPONSE;
    } else if (lcp_lat_conflict(cfg, pb->scene, pb->preds, pb->scene->n, mask, traj, T, pb->extra_margin_m,
                                lcp_check_horizon_s(cfg, pb->check, T), lcp_check_ics_decel_mps2(cfg, pb->check))) {
        veto = LCP_VETO_CONFLICT;
    }
    if (veto != LCP_VETO_NONE && res->veto == LCP_VETO_NONE) {
        res->veto = veto; /* the cheapest candidate's (candidates come in cost order) */
    }
    return veto == LCP_VETO_NONE;
}

int lcp_lat_conflict(const lcp_config_t *cfg, const lcp_scene_t *scene, const lcp_prediction_t *preds, unsigned n,
                     uint64_t mask, const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t margin_m, lcp_real_t horizon_s,
                     lcp_real_t ics_decel_mps2)
{
    if (lcp_collision_ics_at(cfg, ics_decel_mps2, traj, T, preds, n, mask)) {
        return 1;
    }
    const lcp_check_t chk = {mask, margin_m, T};
    return lcp_scene_collides(scene, traj, LCP_R(0.0), horizon_s, &chk, NULL);
}

/* 1 when the centre of traj passes line_d_m toward side on [0, T] (on the planner's
 * LCP_LAT_SIMPSON_N + 1 samples and at the extremum of the quintic between them, found
 * where the sampled lateral speed changes sign). */
static int passes_line(const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t line_d_m, int side)
{
    const lcp_real_t sg = side > 0 ? LCP_R(1.0) : -LCP_R(1.0);
    const lcp_real_t inv_n = LCP_R(1.0) / (lcp_real_t)LCP_LAT_SIMPSON_N;
    lcp_real_t vd_prev = LCP_R(0.0);
    lcp_real_t t_prev = LCP_R(0.0);
    for (unsigned k = 0; k <= LCP_LAT_SIMPSON_N; ++k) {
        lcp_real_t t = T * (lcp_real_t)k * inv_n;
        lcp_real_t vd;
        lcp_real_t d = lcp_poly_eval_d(&traj->lat, t, &vd);
        if (sg * (d - line_d_m) > LCP_R(0.0)) {
            return 1;
        }
        if (k > 0u && sg * vd_prev > LCP_R(0.0) && sg * vd <= LCP_R(0.0)) {
            /* the turning point between the samples, by linear interpolation of vd */
            lcp_real_t tm = t_prev + (t - t_prev) * (vd_prev / (vd_prev - vd));
            if (sg * (lcp_poly_eval(&traj->lat, tm) - line_d_m) > LCP_R(0.0)) {
                return 1;
            }
        }
        vd_prev = vd;
        t_prev = t;
    }
    return 0;
}

lcp_err_t lcp_lat_plan(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, int exhaustive, lcp_lat_result_t *res)
{
    if (cfg == NULL || pb == NULL || res == NULL || (pb->scene != NULL && pb->preds == NULL)) {
        return LCP_ERR_NULL;
    }
    lcp_cand_t c[LCP_MAX_LAT_T * LCP_MAX_LAT_END];
    unsigned nc = 0;
    memset(res, 0, sizeof *res);
    res->follower_index = -1;
    res->leader_index = -1;
    const lcp_real_t offsets[LCP_MAX_LAT_END] = {LCP_R(0.0), -cfg->lat_end_offset_m, cfg->lat_end_offset_m};
    lcp_err_t err = collect(cfg, pb, offsets, c, &nc, res);
    unsigned char done[LCP_MAX_LAT_T * LCP_MAX_LAT_END];
    memset(done, 0, sizeof done);
    /* Committed: segment 2's own check (lateral_step.c plan_unsafe) - the followers by
     * their braking, the leaders followed, neither as obstacles of the scene check. Once
     * per plan, not per candidate. */
    const int committed = pb->scene != NULL && pb->committed;
    const uint64_t reacting =
        committed ? lcp_lat_reacting_mask(cfg, pb->preds, pb->scene->n, pb->target_lane_rel, LCP_REACT_BOTH) : 0u;
    const uint64_t followers =
        committed ? lcp_lat_reacting_mask(cfg, pb->preds, pb->scene->n, pb->target_lane_rel, LCP_REACT_FOLLOWERS)
                  : ~(uint64_t)0;
    const uint64_t mask = pb->mask & ~reacting;
    /* the judged vehicles' part of the follower check that no candidate changes */
    lcp_fb_lane_t lane;
    lane.n = 0;
    if (pb->scene != NULL) {
        lcp_fb_lane_build(pb->preds, pb->scene->n, pb->mask & followers, pb->target_lane_rel, pb->committed, &lane);
    }
    for (unsigned best; (best = lcp_cand_next(c, done, nc)) < nc;) {
        lcp_host_traj_t traj;
        lcp_real_t T;
        (void)build(pb, offsets, cfg->lat_t_step_s, c[best].i0, (unsigned)c[best].i1, &traj, &T); /* built once above */
        if (pb->stay_side != 0 && passes_line(&traj, T, pb->stay_line_d_m, pb->stay_side)) {
            continue;
        }
        lcp_fb_out_t fo = {-1, -1, LCP_VETO_NONE};
        lcp_real_t fb = LCP_R(0.0);
        if (pb->scene != NULL && !feasible(cfg, pb, mask, &lane, &traj, T, &fb, &fo, res)) {
            continue;
        }
        res->feasible++;
        if (!res->found || c[best].cost < res->cost) {
            res->found = 1;
            res->veto = LCP_VETO_NONE;
            res->traj = traj;
            res->T_s = T;
            res->cost = c[best].cost;
            res->follower_brake_mps2 = fb;
            res->follower_index = fo.follower;
            res->leader_index = fo.leader;
        }
        if (!exhaustive) {
            break;
        }
    }
    return err;
}
