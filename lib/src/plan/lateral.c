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
                    lcp_real_t d_target_m, lcp_real_t kappa_road_1pm, int stop_early, lcp_real_t *cost_out)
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
        derivs_at(dp, h * (lcp_real_t)k, &q);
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
    deriv_polys(s, d, &dp);
    (void)lat_eval(cfg, &dp, d, T, d_target_m, kappa_road_1pm, 0, &cost);
    return cost;
}

int lcp_lat_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                          lcp_real_t kappa_road_1pm)
{
    deriv_polys_t dp;
    lcp_real_t cost = LCP_R(0.0);
    deriv_polys(s, d, &dp);
    return lat_eval(cfg, &dp, d, T, LCP_R(0.0), kappa_road_1pm, 1, &cost);
}

/* A start's follower that keeps pace with the host now - closer than the start's room
 * behind it (min_gap_s at its speed plus d_min) at the host's speed within
 * LCP_PACE_DV_MPS: the gap at the crossing (time t, host at v_cross_mps) if it matched
 * the host's speed changes - the gap of now plus what the speed difference of now adds -
 * in *gap_m, and its speed then (the host's) in *v_mps; returns 1. The host's own
 * acceleration opens no gap in front of a car that follows it (one that does not pass
 * on the right does). Returns 0 for any other follower. */
static int pacing_gap(const lcp_config_t *cfg, const lcp_prediction_t *f, lcp_real_t host_s0_m, lcp_real_t host_v0_mps,
                      lcp_real_t v_cross_mps, lcp_real_t t, lcp_real_t min_gap_s, lcp_real_t *gap_m, lcp_real_t *v_mps)
{
    lcp_real_t v_f = lcp_fmax(f->v0_mps, f->v_pace_mps);
    lcp_real_t gap0 = host_s0_m - f->s0_m - LCP_R(0.5) * (cfg->host_length_m + f->length_m);
    if (gap0 < LCP_R(0.0) || gap0 >= lcp_start_room_m(min_gap_s, v_f, cfg->d_min_m) || lcp_fabs(v_f - host_v0_mps) >= LCP_PACE_DV_MPS) {
        return 0;
    }
    *gap_m = gap0 + (host_v0_mps - v_f) * t;
    *v_mps = lcp_fmax(v_f, v_cross_mps);
    return 1;
}

lcp_real_t lcp_lat_follower_brake(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                              const lcp_prediction_t *preds, unsigned n, uint64_t mask,
                              int8_t target_lane_rel, lcp_real_t lane_line_d_m, int reacting, lcp_real_t min_gap_s,
                              lcp_real_t host_brake_mps2, lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o)
{
    o->veto = LCP_VETO_NONE;
    /* Moment the host centre crosses the lane line: between the first sample past it and
     * the one before, linearly interpolated (else T/2). Not the first sample itself: a
     * symmetric change crosses exactly at T/2, a sample, where rounding decided which
     * sample counted - and the follower was judged 1/N of T apart in float and double. */
    lcp_real_t t_cross = LCP_R(0.5) * T;
    lcp_real_t hs;
    lcp_real_t hd;
    lcp_real_t hv;
    lcp_real_t hvd;
    lcp_real_t t_prev = LCP_R(0.0);
    lcp_real_t past_prev = LCP_R(0.0);
    const lcp_real_t side = target_lane_rel > 0 ? LCP_R(1.0) : -LCP_R(1.0);
    /* 1/N is exact (N a power of two), so t is the same as T k / N without a divide. */
    const lcp_real_t inv_n = LCP_R(1.0) / (lcp_real_t)LCP_LAT_SIMPSON_N;
    for (unsigned k = 0; k <= LCP_LAT_SIMPSON_N && target_lane_rel != 0; ++k) {
        lcp_real_t t = T * (lcp_real_t)k * inv_n;
        lcp_host_traj_at(traj, t, &hs, &hd, &hv, &hvd);
        lcp_real_t past = side * (hd - lane_line_d_m); /* >= 0: at or past the line */
        if (past >= LCP_R(0.0)) {
            t_cross = k == 0u ? t : t_prev + (t - t_prev) * (-past_prev / (past - past_prev));
            break;
        }
        t_prev = t;
        past_prev = past;
    }
    const lcp_real_t times[3] = {LCP_R(0.0), t_cross, T};
    lcp_real_t h_s[3];
    lcp_real_t h_v[3];
    for (unsigned m = 0; m < 3; ++m) {
        lcp_host_traj_at(traj, times[m], &h_s[m], &hd, &h_v[m], &hvd);
    }
    /* Target-lane vehicles at the three times: the gap must stay the same gap (no vehicle
     * changes from ahead of the host to behind it, or back: squeezing past a car
     * diagonally is not a lane change anyone expects), and the nearest behind / ahead are
     * the new follower / leader at the lane crossing and at the end. */
    int fi[3] = {-1, -1, -1};
    int li[3] = {-1, -1, -1};
    lcp_real_t f_s[3] = {-LCP_FAR_M, -LCP_FAR_M, -LCP_FAR_M};
    lcp_real_t l_s[3] = {LCP_FAR_M, LCP_FAR_M, LCP_FAR_M};
    lcp_real_t f_v[3] = {0, 0, 0};
    lcp_real_t l_v[3] = {0, 0, 0};
    for (unsigned i = 0; i < n; ++i) {
        /* In the target lane now or at the end of its prediction: nobody is counted on
         * to leave the lane (a drift within it looks like a change to the fit). */
        if (!((mask >> i) & 1u) || (preds[i].lane_rel_end != target_lane_rel && preds[i].lane_rel != target_lane_rel)) {
            continue;
        }
        int ahead0 = 0;
        for (unsigned m = 0; m < 3; ++m) {
            lcp_real_t os;
            lcp_real_t od;
            lcp_real_t ov;
            lcp_predict_at(&preds[i], times[m], &os, &od, &ov);
            /* Nobody is counted on to brake for the host: a vehicle predicted to slow
             * down is also taken at its present speed, and the closer of the two is used
             * for a vehicle behind (the gap must hold if the follower does not brake; if
             * it would then pass the host, the gap is not the same gap: infeasible).
             * reacting = 1 (a committed change): followers keep their present speed, they
             * have the host ahead of them and react to it (no extrapolated speeding up). */
            /* A start takes a vehicle behind at its pace (mean speed over its history)
             * when that is faster than its speed now: a dawdling follower's dip is not a
             * gap (0.6 s planned on a dip of 1 m/s gave 0.495 s at the crossing). */
            lcp_real_t v_cv = reacting ? preds[i].v0_mps : lcp_fmax(preds[i].v0_mps, preds[i].v_pace_mps);
            lcp_real_t os_cv = preds[i].s0_m + v_cv * times[m];
            if (m > 0u && !ahead0 && (os_cv > os || reacting)) {
                os = os_cv;
                ov = v_cv;
            }
            int ahead = os > h_s[m];
            if (m == 0u) {
                ahead0 = ahead;
            } else if (ahead != ahead0) {
                o->follower = -1;
                o->leader = -1;
                o->veto = LCP_VETO_SAME_GAP;
                return LCP_BRAKE_INFEASIBLE_MPS2;
            }
            if (!ahead && os > f_s[m]) {
                f_s[m] = os;
                f_v[m] = ov;
                fi[m] = (int)i;
            }
            if (ahead && os < l_s[m]) {
                l_s[m] = os;
                l_v[m] = ov;
                li[m] = (int)i;
            }
        }
    }
    /* A start also needs the follower at the minimum safe distance (d_min, eq. 4) now: a
     * gap that only the host's own acceleration is to open before it crosses rests on the
     * follower not keeping pace - and one that will not pass on the right, or follows the
     * flow, does (its prediction from the history cannot know). */
    if (min_gap_s > LCP_R(0.0) && fi[0] >= 0 &&
        h_s[0] - f_s[0] - LCP_R(0.5) * (cfg->host_length_m + preds[fi[0]].length_m) < cfg->d_min_m) {
        o->follower = fi[2];
        o->leader = li[2];
        o->veto = LCP_VETO_FOLLOWER_DMIN;
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    lcp_real_t worst = LCP_R(0.0);
    for (unsigned m = 1; m < 3; ++m) {
        lcp_real_t t = times[m];
        /* The host behind its new leader first: the braking the following law (the one
         * that will drive it there) asks for must stay small, so that plan and execution
         * agree; the follower is then judged against a host that brakes that much. */
        lcp_real_t b_lead = LCP_R(0.0);
        if (li[m] >= 0) {
            lcp_real_t gap = l_s[m] - h_s[m] - LCP_R(0.5) * (cfg->host_length_m + preds[li[m]].length_m);
            b_lead = gap < LCP_R(0.5) * cfg->d_min_m
                         ? LCP_BRAKE_INFEASIBLE_MPS2
                         : lcp_fmax(LCP_R(0.0), -lcp_ctrl_follow_accel_tg(cfg, cfg->leader_time_gap_s, h_v[m], gap, l_v[m],
                                                                          LCP_R(0.0), cfg->v_max_mps));
            if (b_lead > leader_brake_max_mps2) {
                o->follower = fi[2];
                o->leader = li[2];
                o->veto = LCP_VETO_LEADER_BRAKE;
                return LCP_BRAKE_INFEASIBLE_MPS2;
            }
        }
        if (fi[m] >= 0) {
            lcp_real_t t_stop = b_lead > LCP_R(0.0) ? h_v[m] / b_lead : t;
            lcp_real_t tb = lcp_fmin(t, t_stop);
            lcp_real_t hs_eff = h_s[m] - LCP_R(0.5) * b_lead * tb * tb;
            lcp_real_t hv_eff = lcp_fmax(LCP_R(0.0), h_v[m] - b_lead * t);
            if (host_brake_mps2 > LCP_R(0.0)) {
                /* braking on [0, t_cross] only (the lane it ends in is left there), at most
                 * to a stop; the larger of the two losses counts (the command is the
                 * minimum of the two laws, not their sum) */
                lcp_real_t th = lcp_fmin(lcp_fmin(t, t_cross), h_v[0] / host_brake_mps2);
                lcp_real_t ds = LCP_R(0.5) * host_brake_mps2 * th * th + host_brake_mps2 * th * (t - th);
                hs_eff = lcp_fmin(hs_eff, h_s[m] - ds);
                hv_eff = lcp_fmin(hv_eff, lcp_fmax(LCP_R(0.0), h_v[m] - host_brake_mps2 * th));
            }
            if (m == 2u) {
                /* After the change the host goes back to its set speed: a follower that is
                 * faster than that must be able to live with it, not just with vT. */
                hv_eff = lcp_fmin(hv_eff, cfg->v_set_mps);
            }
            lcp_real_t gap = hs_eff - f_s[m] - LCP_R(0.5) * (cfg->host_length_m + preds[fi[m]].length_m);
            /* A start also needs the new follower's time gap at the crossing (min_gap_s):
             * a follower much slower than the host need not brake, yet a 0.3 s gap is not
             * one a driver leaves (a committed change is judged by the braking alone, so
             * what starts continues). */
            /* ... and a follower that keeps pace with the host now must leave it at least
             * LCP_PACE_MIN_GAP_S (never more than min_gap_s) if it matched the host's
             * acceleration: its predicted motion keeps min_gap_s, the worst case the
             * least a driver leaves (a start that counts on the host's acceleration
             * leaves less than planned behind such a car). Regression: test_decisions
             * test_follower_that_keeps_pace_gains_nothing_from_the_host_acceleration. */
            lcp_real_t gap_p = gap;
            lcp_real_t v_p = f_v[m];
            int paced = m == 1u && min_gap_s > LCP_R(0.0) &&
                        pacing_gap(cfg, &preds[fi[m]], h_s[0], h_v[0], h_v[1], t, min_gap_s, &gap_p, &v_p);
            if (m == 1u && f_v[m] > LCP_R(1.0) &&
                (gap < min_gap_s * f_v[m] || (paced && gap_p < lcp_fmin(min_gap_s, LCP_PACE_MIN_GAP_S) * v_p))) {
                o->follower = fi[2];
                o->leader = li[2];
                o->veto = LCP_VETO_FOLLOWER_GAP;
                return LCP_BRAKE_INFEASIBLE_MPS2;
            }
            worst = lcp_fmax(worst, lcp_follower_brake_need(cfg, gap, f_v[m], hv_eff));
        }
    }
    o->follower = fi[2];
    o->leader = li[2];
    return worst;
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
            if (!lat_eval(cfg, &dp, &traj.lat, T, pb->d_target_m, pb->kappa_road_1pm, 1, &cost)) {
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
static int feasible(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, uint64_t mask, uint64_t judged,
                    const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t *fb, lcp_fb_out_t *fo, lcp_lat_result_t *res)
{
    *fb = lcp_lat_follower_brake(cfg, traj, T, pb->preds, pb->scene->n, judged, pb->target_lane_rel,
                                 LCP_R(0.5) * pb->d_target_m, pb->committed, pb->follower_min_gap_s,
                                 pb->host_brake_mps2, pb->leader_brake_max_mps2, fo);
    lcp_veto_t veto = LCP_VETO_NONE;
    if (*fb > pb->follower_brake_max_mps2) {
        res->rejected_follower = 1;
        veto = fo->veto != LCP_VETO_NONE ? fo->veto : LCP_VETO_FOLLOWER_BRAKE;
    } else if (lcp_lat_conflict(cfg, pb->scene, pb->preds, pb->scene->n, mask, traj, T, pb->extra_margin_m,
                                cfg->horizon_s, cfg->ics_brake_mps2)) {
        veto = LCP_VETO_CONFLICT;
    }
    if (veto != LCP_VETO_NONE && res->veto == LCP_VETO_NONE) {
        res->veto = veto; /* the cheapest candidate's (candidates come in cost order) */
    }
    return veto == LCP_VETO_NONE;
}

uint64_t lcp_lat_reacting_mask(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, int8_t goal_rel,
                               unsigned which)
{
    uint64_t m = 0;
    /* the host lane's followers stay in the scene check */
    const unsigned kinds = goal_rel == 0 ? (which & LCP_REACT_LEADERS) : which;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_prediction_t *q = &preds[i];
        if (q->lane_rel != goal_rel && q->lane_rel_end != goal_rel) {
            continue;
        }
        int behind = q->s0_m < LCP_R(0.0);
        int ahead = q->s0_m - LCP_R(0.5) * (q->length_m + cfg->host_length_m) > LCP_R(0.0);
        if ((behind && (kinds & LCP_REACT_FOLLOWERS)) || (ahead && (kinds & LCP_REACT_LEADERS))) {
            m |= (uint64_t)1 << i;
        }
    }
    return m;
}

int lcp_lat_conflict(const lcp_config_t *cfg, const lcp_scene_t *scene, const lcp_prediction_t *preds, unsigned n,
                     uint64_t mask, const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t margin_m, lcp_real_t horizon_s,
                     lcp_real_t ics_brake_mps2)
{
    if (lcp_collision_ics_at(cfg, ics_brake_mps2, traj, T, preds, n, mask)) {
        return 1;
    }
    const lcp_check_t chk = {mask, margin_m, T};
    return lcp_scene_collides(scene, traj, LCP_R(0.0), horizon_s, &chk, NULL);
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
    const uint64_t judged = pb->mask & followers;
    for (unsigned best; (best = lcp_cand_next(c, done, nc)) < nc;) {
        lcp_host_traj_t traj;
        lcp_real_t T;
        (void)build(pb, offsets, cfg->lat_t_step_s, c[best].i0, (unsigned)c[best].i1, &traj, &T); /* built once above */
        lcp_fb_out_t fo = {-1, -1, LCP_VETO_NONE};
        lcp_real_t fb = LCP_R(0.0);
        if (pb->scene != NULL && !feasible(cfg, pb, mask, judged, &traj, T, &fb, &fo, res)) {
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
