/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2: quintic lateral profiles sampled, checked and chosen (the evaluation of one
 * candidate: plan/lat_eval.c). */
#include "plan/lateral.h"
#include "plan/lat_eval.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"
#include "plan/longitudinal.h"
#include "control/control.h"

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
        /* The longitudinal part depends on the duration alone: its bounds, derivatives
         * and samples are computed by the first end offset and read by the others. */
        lcp_lat_lon_samples_t ls;
        ls.filled = 0;
        int lon_ok = -1;
        lcp_lat_derivs_t dp;
        for (unsigned io = 0; io < n_off; ++io) {
            lcp_host_traj_t traj;
            lcp_real_t T;
            lcp_err_t err = build(pb, offsets, cfg->lat_t_step_s, it, io, &traj, &T);
            if (err != LCP_OK) {
                first_err = first_err == LCP_OK ? err : first_err;
                continue;
            }
            res->evaluated++;
            if (lon_ok < 0) {
                lon_ok = lcp_lon_within_bounds(cfg, &traj.lon, T);
                lcp_lat_derivs_lon(&traj.lon, &dp);
            }
            if (!lon_ok) {
                continue;
            }
            lcp_lat_derivs_lat(&traj.lat, &dp);
            lcp_real_t cost;
            if (!lcp_lat_eval(cfg, &dp, &traj.lat, T, pb->d_target_m, pb->kappa_road_1pm, 1, &ls, &cost)) {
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

/* What the candidates checked so far tell the next ones (lcp_lat_plan, cost order, not
 * exhaustive). The first one checked is the cheapest: its veto is the result's, so its
 * checks run in the order of feasible(). A later one has only to be found feasible or
 * not, and whether a follower check rejected it (rejected_follower), which the same
 * checks decide in any order: the judgement at its end first (one per duration,
 * lcp_fb_end_rejects), then, when the first was rejected by the new follower's response,
 * that test on the new follower at its end (the one lcp_lat_follower_brake_end names
 * whenever it passes). */
typedef struct {
    int later;          /* a candidate has been checked */
    int response_first;
    lcp_fb_end_t end[LCP_MAX_LAT_T]; /* per duration index */
} lat_order_t;

/* 1 when the new follower f's response to traj needs more than the problem's bound. */
static int response_rejects(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_host_traj_t *traj,
                            lcp_real_t T, int f)
{
    return lcp_lat_follower_response(cfg, traj, T, &pb->preds[f], pb->target_lane_rel, LCP_R(0.5) * pb->d_target_m,
                                     pb->host_brake_mps2) +
               cfg->follower_response_margin_mps2 >
           pb->response_brake_mps2;
}

/* The checks of candidate (duration index it) against the scene, cheapest first (a
 * candidate must pass all three, so the order does not change the answer): the gap and
 * its follower/leader bounds, then the inevitable-collision test, then the sampled
 * collision check over the whole horizon (the host keeps its end speed after T in the new
 * lane). mask: the scene objects checked as obstacles; judged: those the follower/leader
 * bounds judge. */
static int feasible(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, uint64_t mask, const lcp_fb_lane_t *lane,
                    const lcp_host_traj_t *traj, lcp_real_t T, unsigned it, lat_order_t *ord, lcp_real_t *fb,
                    lcp_fb_out_t *fo, lcp_lat_result_t *res)
{
    lcp_scene_t *scene = pb->scene; /* sampled into as checked (the problem itself is const) */
    lcp_fb_end_t *e = &ord->end[it];
    if (!e->filled) {
        lcp_fb_end_fill(cfg, traj, T, pb->preds, lane, pb->leader_brake_max_mps2, e);
    }
    int response_known = 0;
    if (ord->later && lcp_fb_end_rejects(e, pb->host_brake_mps2, pb->follower_brake_max_mps2)) {
        res->rejected_follower = 1;
        return 0;
    }
    if (ord->later && ord->response_first) {
        if (e->fi >= 0 && response_rejects(cfg, pb, traj, T, e->fi)) {
            res->rejected_follower = 1;
            return 0;
        }
        response_known = 1;
    }
    *fb = lcp_lat_follower_brake_end(cfg, traj, T, pb->preds, lane, e, pb->target_lane_rel, LCP_R(0.5) * pb->d_target_m,
                                     pb->follower_min_gap_s, pb->host_brake_mps2, pb->leader_brake_max_mps2, fo);
    lcp_veto_t veto = LCP_VETO_NONE;
    if (*fb > pb->follower_brake_max_mps2) {
        res->rejected_follower = 1;
        veto = fo->veto != LCP_VETO_NONE ? fo->veto : LCP_VETO_FOLLOWER_BRAKE;
    } else if (!response_known && pb->response_brake_mps2 > LCP_R(0.0) && fo->follower >= 0 &&
               response_rejects(cfg, pb, traj, T, fo->follower)) {
        res->rejected_follower = 1;
        veto = LCP_VETO_FOLLOWER_RESPONSE;
    } else if (lcp_lat_conflict(cfg, scene, pb->preds, scene->n, mask, traj, T, pb->extra_margin_m,
                                lcp_check_horizon_s(cfg, pb->check, T), lcp_check_ics_decel_mps2(cfg, pb->check))) {
        veto = LCP_VETO_CONFLICT;
    }
    if (veto != LCP_VETO_NONE && res->veto == LCP_VETO_NONE) {
        res->veto = veto; /* the cheapest candidate's (candidates come in cost order) */
    }
    return veto == LCP_VETO_NONE;
}

int lcp_lat_conflict(const lcp_config_t *cfg, lcp_scene_t *scene, const lcp_prediction_t *preds, unsigned n,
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
        lcp_real_t d = traj->lat.n == 6u ? lcp_poly_eval_d6(traj->lat.c, t, &vd) : lcp_poly_eval_d(&traj->lat, t, &vd);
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
    lat_order_t ord;
    ord.later = 0;
    ord.response_first = 0;
    for (unsigned it = 0; it < LCP_MAX_LAT_T; ++it) {
        ord.end[it].filled = 0;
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
        if (pb->scene != NULL && !feasible(cfg, pb, mask, &lane, &traj, T, c[best].i0, &ord, &fb, &fo, res)) {
            ord.later = !exhaustive;
            ord.response_first = res->veto == LCP_VETO_FOLLOWER_RESPONSE;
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
