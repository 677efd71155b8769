/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2's judgement of the target lane's vehicles: the new follower's braking and
 * time gap and the host's braking behind its new leader (lcp_lat_follower_brake; the
 * follower's response model and the reacting vehicles: plan/response.c). */
#include "plan/lateral.h"

#include "math/real.h"
#include <stddef.h>

#include "control/control.h"
#include "plan/longitudinal.h"
#include "util.h"

/* A start's follower that keeps pace with the host now - closer than the start's room
 * behind it (min_gap_s at its speed plus d_min) at the host's speed within
 * cfg.pace_dv_mps: the gap at the crossing (time t, host at v_cross_mps) if it matched
 * the host's speed changes - the gap of now plus what the speed difference of now adds -
 * in *gap_m, and its speed then (the host's) in *v_mps; returns 1. The host's own
 * acceleration opens no gap in front of a car that follows it (one that does not pass
 * on the right does). Returns 0 for any other follower. */
static int pacing_gap(const lcp_config_t *cfg, const lcp_prediction_t *f, lcp_real_t host_s0_m, lcp_real_t host_v0_mps,
                      lcp_real_t v_cross_mps, lcp_real_t t, lcp_real_t min_gap_s, lcp_real_t *gap_m, lcp_real_t *v_mps)
{
    lcp_real_t v_f = lcp_fmax(f->v0_mps, f->v_pace_mps);
    lcp_real_t gap0 = host_s0_m - f->s0_m - LCP_R(0.5) * (cfg->host_length_m + f->length_m);
    if (gap0 < LCP_R(0.0) || gap0 >= lcp_start_room_m(min_gap_s, v_f, cfg->d_min_m) || lcp_fabs(v_f - host_v0_mps) >= cfg->pace_dv_mps) {
        return 0;
    }
    *gap_m = gap0 + (host_v0_mps - v_f) * t;
    *v_mps = lcp_fmax(v_f, v_cross_mps);
    return 1;
}

/* Moment the host centre crosses the lane line: between the first sample past it and the
 * one before, linearly interpolated (else T/2). Not the first sample itself: a symmetric
 * change crosses exactly at T/2, a sample, where rounding decided which sample counted -
 * and the follower was judged 1/N of T apart in float and double. */
lcp_real_t lcp_lat_crossing_time(const lcp_host_traj_t *traj, lcp_real_t T, int8_t target_lane_rel,
                                 lcp_real_t lane_line_d_m)
{
    lcp_real_t t_cross = LCP_R(0.5) * T;
    lcp_real_t t_prev = LCP_R(0.0);
    lcp_real_t past_prev = LCP_R(0.0);
    const lcp_real_t side = target_lane_rel > 0 ? LCP_R(1.0) : -LCP_R(1.0);
    /* 1/N is exact (N a power of two), so t is the same as T k / N without a divide. */
    const lcp_real_t inv_n = LCP_R(1.0) / (lcp_real_t)LCP_LAT_SIMPSON_N;
    const int quintic = traj->lat.n == 6u;
    for (unsigned k = 0; k <= LCP_LAT_SIMPSON_N && target_lane_rel != 0; ++k) {
        lcp_real_t t = T * (lcp_real_t)k * inv_n;
        /* lcp_host_traj_d_at, written out for a quintic */
        lcp_real_t hd = quintic ? lcp_poly_eval6(traj->lat.c, t <= traj->lat_T_s ? t : traj->lat_T_s)
                                : lcp_host_traj_d_at(traj, t);
        lcp_real_t past = side * (hd - lane_line_d_m); /* >= 0: at or past the line */
        if (past >= LCP_R(0.0)) {
            t_cross = k == 0u ? t : t_prev + (t - t_prev) * (-past_prev / (past - past_prev));
            break;
        }
        t_prev = t;
        past_prev = past;
    }
    return t_cross;
}

/* The host and the target lane's new follower / leader at now, the crossing and the end. */
typedef struct {
    lcp_real_t times[3], h_s[3], h_v[3];
    int fi[3], li[3];
    lcp_real_t f_s[3], l_s[3], f_v[3], l_v[3];
} gap3_t;

void lcp_fb_lane_build(const lcp_prediction_t *preds, unsigned n, uint64_t mask, int8_t target_lane_rel, int reacting,
                       lcp_fb_lane_t *lane)
{
    lane->n = 0;
    for (unsigned i = 0; i < n; ++i) {
        /* In the target lane now or at the end of its prediction: nobody is counted on
         * to leave the lane (a drift within it looks like a change to the fit). */
        if (!((mask >> i) & 1u) || (preds[i].lane_rel_end != target_lane_rel && preds[i].lane_rel != target_lane_rel)) {
            continue;
        }
        unsigned j = lane->n++;
        lane->idx[j] = (uint8_t)i;
        lcp_predict_lon_at(&preds[i], LCP_R(0.0), &lane->s0_m[j], &lane->v0_mps[j]);
        /* A start takes a vehicle behind at its pace (mean speed over its history)
         * when that is faster than its speed now: a dawdling follower's dip is not a
         * gap. Regression: test_decisions test_start_takes_the_follower_at_its_pace.
         * reacting = 1 (a committed change): followers keep their present speed, they
         * have the host ahead of them and react to it (no extrapolated speeding up). */
        lane->v_cv_mps[j] = reacting ? preds[i].v0_mps : lcp_fmax(preds[i].v0_mps, preds[i].v_pace_mps);
    }
    lane->reacting = reacting;
}

/* Lane vehicle j at time t (t > 0), behind the host now unless ahead0: its prediction, or
 * for a vehicle behind the closer of it and its speed taken constant (lcp_fb_lane_build;
 * nobody is counted on to brake for the host: if it would then pass the host, the gap is
 * not the same gap), or that speed alone for a reacting one. */
static void lane_vehicle_at(const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, unsigned j, int ahead0,
                            lcp_real_t t, lcp_real_t *os, lcp_real_t *ov)
{
    const lcp_prediction_t *q = &preds[lane->idx[j]];
    lcp_predict_lon_at(q, t, os, ov);
    lcp_real_t v_cv = lane->v_cv_mps[j];
    lcp_real_t os_cv = q->s0_m + v_cv * t;
    if (!ahead0 && (os_cv > *os || lane->reacting)) {
        *os = os_cv;
        *ov = v_cv;
    }
}

/* Target-lane vehicles at time index m of g (0 now, 1 the crossing, 2 the end; m = 0
 * first): the nearest behind / ahead of the host are the new follower / leader then. The
 * gap must stay the same gap: 0 when a vehicle is on the other side of the host than now
 * (squeezing past a car diagonally is not a lane change anyone expects). */
static int gap_vehicles_at(const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, unsigned m, gap3_t *g)
{
    if (m > 2u) {
        return 0; /* the three times only: now, the crossing, the end */
    }
    g->fi[m] = -1;
    g->li[m] = -1;
    g->f_s[m] = -LCP_FAR_M;
    g->l_s[m] = LCP_FAR_M;
    g->f_v[m] = 0;
    g->l_v[m] = 0;
    for (unsigned j = 0; j < lane->n; ++j) {
        const unsigned i = lane->idx[j];
        lcp_real_t os = lane->s0_m[j];
        lcp_real_t ov = lane->v0_mps[j];
        const int ahead0 = os > g->h_s[0];
        if (m > 0u) {
            lane_vehicle_at(preds, lane, j, ahead0, g->times[m], &os, &ov);
        }
        int ahead = os > g->h_s[m];
        if (ahead != ahead0) {
            return 0;
        }
        if (!ahead && os > g->f_s[m]) {
            g->f_s[m] = os;
            g->f_v[m] = ov;
            g->fi[m] = (int)i;
        }
        if (ahead && os < g->l_s[m]) {
            g->l_s[m] = os;
            g->l_v[m] = ov;
            g->li[m] = (int)i;
        }
    }
    return 1;
}

/* The bounds at time index m (1: the crossing, 2: the end): the host behind its new
 * leader, then the new follower behind the host, whose braking goes to *need (*judged =
 * 1; 0 without a new follower). The check that rejects, or LCP_VETO_NONE. */
static lcp_veto_t judge_at(const lcp_config_t *cfg, const lcp_prediction_t *preds, const gap3_t *g, unsigned m,
                           lcp_real_t min_gap_s, lcp_real_t host_brake_mps2, lcp_real_t leader_brake_max_mps2,
                           int *judged, lcp_real_t *need)
{
    *judged = 0;
    lcp_real_t t = g->times[m];
    /* The host behind its new leader first: the braking the following law (the one that
     * will drive it there) asks for must stay small, so that plan and execution agree;
     * the follower is then judged against a host that brakes that much. */
    lcp_real_t b_lead = LCP_R(0.0);
    if (g->li[m] >= 0) {
        lcp_real_t gap = g->l_s[m] - g->h_s[m] - LCP_R(0.5) * (cfg->host_length_m + preds[g->li[m]].length_m);
        b_lead = gap < LCP_R(0.5) * cfg->d_min_m
                     ? LCP_BRAKE_INFEASIBLE_MPS2
                     : lcp_fmax(LCP_R(0.0), -lcp_ctrl_follow_accel_tg(cfg, cfg->leader_time_gap_s, g->h_v[m], gap,
                                                                      g->l_v[m], LCP_R(0.0), cfg->v_max_mps));
        if (b_lead > leader_brake_max_mps2) {
            return LCP_VETO_LEADER_BRAKE;
        }
    }
    if (g->fi[m] < 0) {
        return LCP_VETO_NONE;
    }
    lcp_real_t t_stop = b_lead > LCP_R(0.0) ? g->h_v[m] / b_lead : t;
    lcp_real_t tb = lcp_fmin(t, t_stop);
    lcp_real_t hs_eff = g->h_s[m] - LCP_R(0.5) * b_lead * tb * tb;
    lcp_real_t hv_eff = lcp_fmax(LCP_R(0.0), g->h_v[m] - b_lead * t);
    if (host_brake_mps2 > LCP_R(0.0)) {
        /* braking on [0, t_cross] only (the lane it ends in is left there), at most to a
         * stop; the larger of the two losses counts (the command is the minimum of the
         * two laws, not their sum) */
        lcp_real_t th = lcp_fmin(lcp_fmin(t, g->times[1]), g->h_v[0] / host_brake_mps2);
        lcp_real_t ds = LCP_R(0.5) * host_brake_mps2 * th * th + host_brake_mps2 * th * (t - th);
        hs_eff = lcp_fmin(hs_eff, g->h_s[m] - ds);
        hv_eff = lcp_fmin(hv_eff, lcp_fmax(LCP_R(0.0), g->h_v[m] - host_brake_mps2 * th));
    }
    if (m == 2u) {
        /* After the change the host goes back to its set speed: a follower that is faster
         * than that must be able to live with it, not just with vT. */
        hv_eff = lcp_fmin(hv_eff, cfg->v_set_mps);
    }
    lcp_real_t gap = hs_eff - g->f_s[m] - LCP_R(0.5) * (cfg->host_length_m + preds[g->fi[m]].length_m);
    /* A start also needs the new follower's time gap at the crossing (min_gap_s): a
     * follower much slower than the host need not brake, yet a 0.3 s gap is not one a
     * driver leaves (a committed change is judged by the braking alone, so what starts
     * continues) ... and a follower that keeps pace with the host now must leave it at
     * least cfg.pace_min_gap_s (never more than min_gap_s) if it matched the host's
     * acceleration: its predicted motion keeps min_gap_s, the worst case the least a
     * driver leaves. Regression: test_decisions test_follower_min_gap_at_the_crossing,
     * test_follower_that_keeps_pace_gains_nothing_from_the_host_acceleration. */
    lcp_real_t gap_p = gap;
    lcp_real_t v_p = g->f_v[m];
    int paced = m == 1u && min_gap_s > LCP_R(0.0) &&
                pacing_gap(cfg, &preds[g->fi[m]], g->h_s[0], g->h_v[0], g->h_v[1], t, min_gap_s, &gap_p, &v_p);
    if (m == 1u && g->f_v[m] > LCP_R(1.0) &&
        (gap < min_gap_s * g->f_v[m] || (paced && gap_p < lcp_fmin(min_gap_s, cfg->pace_min_gap_s) * v_p))) {
        return LCP_VETO_FOLLOWER_GAP;
    }
    *judged = 1;
    *need = lcp_follower_brake_need(cfg, gap, g->f_v[m], hv_eff);
    return LCP_VETO_NONE;
}

lcp_real_t lcp_lat_follower_brake(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                              const lcp_prediction_t *preds, unsigned n, uint64_t mask,
                              int8_t target_lane_rel, lcp_real_t lane_line_d_m, int reacting, lcp_real_t min_gap_s,
                              lcp_real_t host_brake_mps2, lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o)
{
    lcp_fb_lane_t lane;
    lcp_fb_lane_build(preds, n, mask, target_lane_rel, reacting, &lane);
    return lcp_lat_follower_brake_in(cfg, traj, T, preds, &lane, target_lane_rel, lane_line_d_m, min_gap_s,
                                     host_brake_mps2, leader_brake_max_mps2, o);
}

/* The host at time index m of g. */
static void host_at(const lcp_host_traj_t *traj, unsigned m, gap3_t *g)
{
    lcp_real_t hd;
    lcp_real_t hvd;
    lcp_host_traj_at(traj, g->times[m], &g->h_s[m], &hd, &g->h_v[m], &hvd);
}

void lcp_fb_end_fill(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T, const lcp_prediction_t *preds,
                     const lcp_fb_lane_t *lane, lcp_real_t leader_brake_max_mps2, lcp_fb_end_t *e)
{
    gap3_t g;
    g.times[0] = LCP_R(0.0);
    g.times[2] = T;
    host_at(traj, 0u, &g);
    host_at(traj, 2u, &g);
    e->filled = 1;
    e->same_gap = !gap_vehicles_at(preds, lane, 2u, &g);
    e->h_s_m = g.h_s[2];
    e->h_v_mps = g.h_v[2];
    e->fi = g.fi[2];
    e->li = g.li[2];
    e->f_s_m = g.f_s[2];
    e->l_s_m = g.l_s[2];
    e->f_v_mps = g.f_v[2];
    e->l_v_mps = g.l_v[2];
    e->leader_veto = LCP_VETO_NONE;
    e->judged = 0;
    e->need_mps2 = LCP_R(0.0);
    if (!e->same_gap) {
        /* the follower's part with no braking imposed on the host (host_brake_mps2 = 0) */
        e->leader_veto = judge_at(cfg, preds, &g, 2u, LCP_R(0.0), LCP_R(0.0), leader_brake_max_mps2, &e->judged,
                                  &e->need_mps2);
    }
}

int lcp_fb_end_rejects(const lcp_fb_end_t *e, lcp_real_t host_brake_mps2, lcp_real_t follower_brake_max_mps2)
{
    return e->same_gap || e->leader_veto != LCP_VETO_NONE ||
           (!(host_brake_mps2 > LCP_R(0.0)) && e->judged && e->need_mps2 > follower_brake_max_mps2);
}

lcp_real_t lcp_lat_follower_brake_in(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                     const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, int8_t target_lane_rel,
                                     lcp_real_t lane_line_d_m, lcp_real_t min_gap_s, lcp_real_t host_brake_mps2,
                                     lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o)
{
    lcp_fb_end_t e;
    lcp_fb_cand_t k;
    lcp_fb_end_fill(cfg, traj, T, preds, lane, leader_brake_max_mps2, &e);
    lcp_fb_cand_fill(cfg, traj, T, preds, &e, target_lane_rel, lane_line_d_m, host_brake_mps2, leader_brake_max_mps2, &k);
    return lcp_lat_follower_brake_end(cfg, traj, T, preds, lane, &e, &k, min_gap_s, host_brake_mps2, leader_brake_max_mps2,
                                      o);
}

/* A start also needs the follower at the minimum safe distance (d_min, eq. 4) now (g at
 * m = 0): a gap that only the host's own acceleration is to open before it crosses rests
 * on the follower not keeping pace - and one that will not pass on the right, or follows
 * the flow, does (its prediction from the history cannot know). */
static int too_close_now(const lcp_config_t *cfg, const lcp_prediction_t *preds, const gap3_t *g, lcp_real_t min_gap_s)
{
    return min_gap_s > LCP_R(0.0) && g->fi[0] >= 0 &&
           g->h_s[0] - g->f_s[0] - LCP_R(0.5) * (cfg->host_length_m + preds[g->fi[0]].length_m) < cfg->d_min_m;
}

int lcp_fb_now_rejects(const lcp_config_t *cfg, const lcp_host_traj_t *traj, const lcp_prediction_t *preds,
                       const lcp_fb_lane_t *lane, lcp_real_t min_gap_s)
{
    gap3_t g;
    g.times[0] = LCP_R(0.0);
    host_at(traj, 0u, &g);
    (void)gap_vehicles_at(preds, lane, 0u, &g); /* at m = 0 every vehicle is on its own side */
    return too_close_now(cfg, preds, &g, min_gap_s);
}

/* The times (the crossing at t_cross_s) and the end's part of g for a candidate of *e's
 * duration T (the host now and at the crossing and the vehicles then are left to the
 * caller). */
static void end_into(lcp_real_t T, const lcp_fb_end_t *e, lcp_real_t t_cross_s, gap3_t *g)
{
    g->times[0] = LCP_R(0.0);
    g->times[1] = t_cross_s;
    g->times[2] = T;
    g->h_s[2] = e->h_s_m;
    g->h_v[2] = e->h_v_mps;
    g->fi[2] = e->fi;
    g->li[2] = e->li;
    g->f_s[2] = e->f_s_m;
    g->l_s[2] = e->l_s_m;
    g->f_v[2] = e->f_v_mps;
    g->l_v[2] = e->l_v_mps;
}

void lcp_fb_cand_fill(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T, const lcp_prediction_t *preds,
                      const lcp_fb_end_t *e, int8_t target_lane_rel, lcp_real_t lane_line_d_m, lcp_real_t host_brake_mps2,
                      lcp_real_t leader_brake_max_mps2, lcp_fb_cand_t *k)
{
    gap3_t g;
    end_into(T, e, lcp_lat_crossing_time(traj, T, target_lane_rel, lane_line_d_m), &g);
    k->filled = 1;
    k->t_cross_s = g.times[1];
    if (host_brake_mps2 > LCP_R(0.0)) {
        host_at(traj, 0u, &g);
        k->judged = 0;
        k->need_mps2 = LCP_R(0.0);
        k->end_veto = judge_at(cfg, preds, &g, 2u, LCP_R(0.0), host_brake_mps2, leader_brake_max_mps2, &k->judged,
                               &k->need_mps2);
    } else {
        k->end_veto = e->leader_veto; /* the end's judgement, made without host braking */
        k->judged = e->judged;
        k->need_mps2 = e->need_mps2;
    }
}

int lcp_fb_cand_rejects(const lcp_fb_cand_t *k, lcp_real_t follower_brake_max_mps2)
{
    /* lcp_lat_follower_brake_end returns LCP_BRAKE_INFEASIBLE_MPS2 on any veto, else the
     * larger of the needs at the crossing and at the end */
    return k->end_veto != LCP_VETO_NONE || (k->judged && k->need_mps2 > follower_brake_max_mps2);
}

lcp_real_t lcp_lat_follower_brake_end(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                      const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, const lcp_fb_end_t *e,
                                      const lcp_fb_cand_t *k, lcp_real_t min_gap_s, lcp_real_t host_brake_mps2,
                                      lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o)
{
    gap3_t g;
    end_into(T, e, k->t_cross_s, &g);
    host_at(traj, 0u, &g);
    host_at(traj, 1u, &g);
    o->follower = -1;
    o->leader = -1;
    o->veto = LCP_VETO_NONE;
    if (e->same_gap || !gap_vehicles_at(preds, lane, 0u, &g) || !gap_vehicles_at(preds, lane, 1u, &g)) {
        o->veto = LCP_VETO_SAME_GAP;
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    o->follower = g.fi[2];
    o->leader = g.li[2];
    if (too_close_now(cfg, preds, &g, min_gap_s)) {
        o->veto = LCP_VETO_FOLLOWER_DMIN;
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    lcp_real_t worst = LCP_R(0.0);
    for (unsigned m = 1; m < 3; ++m) {
        int judged = 0;
        lcp_real_t need = LCP_R(0.0);
        if (m == 2u) {
            o->veto = k->end_veto; /* the end's judgement (lcp_fb_cand_fill) */
            judged = k->judged;
            need = k->need_mps2;
        } else {
            o->veto = judge_at(cfg, preds, &g, m, min_gap_s, host_brake_mps2, leader_brake_max_mps2, &judged, &need);
        }
        if (o->veto != LCP_VETO_NONE) {
            return LCP_BRAKE_INFEASIBLE_MPS2;
        }
        if (judged) {
            worst = lcp_fmax(worst, need);
        }
    }
    return worst;
}
