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

/* Candidates are kept compact (lcp_cand_t: time index, end-offset index, cost; their
 * state in the search and their part of the follower check) and rebuilt when needed, so
 * the search needs a few dozen bytes of stack per candidate. */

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

/* Sample every (duration, end offset) and keep those whose longitudinal part is within
 * its bounds, each with the part of its cost that needs no sampling
 * (lcp_lat_cost_head): a bound below its cost, which lcp_lat_plan makes exact
 * (lcp_lat_eval) only when the candidate's place in the cost order matters. */
static lcp_err_t collect(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_real_t *offsets,
                         lcp_cand_t *c, unsigned *nc, lcp_lat_result_t *res)
{
    lcp_err_t first_err = LCP_OK;
    unsigned n_off = pb->sample_offsets ? LCP_MAX_LAT_END : 1u;
    for (unsigned it = 0; it < LCP_MAX_LAT_T; ++it) {
        if (pb->t_min_s + cfg->lat_t_step_s * (lcp_real_t)it > pb->t_max_s + LCP_R(1e-9)) {
            break;
        }
        int lon_ok = -1; /* the longitudinal part depends on the duration alone */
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
            }
            if (!lon_ok) {
                continue;
            }
            lcp_lat_derivs_t dp;
            lcp_lat_derivs_lat(&traj.lat, &dp);
            c[*nc].i0 = (unsigned char)it;
            c[*nc].i1 = (signed char)io;
            c[*nc].cost = lcp_lat_cost_head(cfg, &dp, &traj.lat, T, pb->d_target_m);
            ++*nc;
        }
    }
    return first_err;
}

/* The longitudinal part of the evaluations of one duration (index it, -1 none yet): it
 * depends on the duration alone, so its derivatives and samples are computed once and
 * read by every end offset evaluated after it. */
typedef struct {
    int it;
    lcp_lat_derivs_t dp;
    lcp_lat_lon_samples_t ls;
} lon_part_t;

/* The bounds and the exact cost of candidate traj of duration index it (lcp_lat_eval),
 * *cost its head before, its cost after: 1 when within them. */
static int evaluate(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_host_traj_t *traj, lcp_real_t T,
                    unsigned it, lon_part_t *lp, lcp_real_t *cost)
{
    if (lp->it != (int)it) {
        lp->it = (int)it;
        lp->ls.filled = 0;
        lcp_lat_derivs_lon(&traj->lon, &lp->dp);
    }
    lcp_lat_derivs_lat(&traj->lat, &lp->dp);
    return lcp_lat_eval(cfg, &lp->dp, *cost, T, pb->kappa_road_1pm, 1, &lp->ls, cost);
}

/* What the candidates checked so far tell the next ones (lcp_lat_plan, cost order, not
 * exhaustive). The first one checked is the cheapest: its veto is the result's, so its
 * checks run in the order of feasible(). A later one has only to be found feasible or
 * not, and whether a follower check rejected it (rejected_follower), which the same
 * checks decide in any order (later_rejects): the judgement at its end first (one per
 * duration, lcp_fb_end_rejects), the one now (one per plan, lcp_fb_now_rejects), the
 * end's with the host braking until the crossing (per candidate, lcp_fb_cand_rejects) -
 * all before the vehicles at the crossing - then, when the first was rejected by the new
 * follower's response, that test on the new follower at its end (the one
 * lcp_lat_follower_brake_end names whenever it passes). */
typedef struct {
    int later;          /* a candidate has been checked */
    int response_first;
    int now_rejects;    /* lcp_fb_now_rejects, the same for every candidate (-1: not yet asked) */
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

/* The end's judgement of duration index it (filled when first asked). */
static const lcp_fb_end_t *end_of(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_fb_lane_t *lane,
                                  const lcp_host_traj_t *traj, lcp_real_t T, unsigned it, lat_order_t *ord)
{
    lcp_fb_end_t *e = &ord->end[it];
    if (!e->filled) {
        lcp_fb_end_fill(cfg, traj, T, pb->preds, lane, pb->leader_brake_max_mps2, e);
    }
    return e;
}

/* The candidate's part of the follower check, *k (filled when first asked). */
static const lcp_fb_cand_t *cand_of(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_host_traj_t *traj,
                                    lcp_real_t T, const lcp_fb_end_t *e, lcp_fb_cand_t *k)
{
    if (!k->filled) {
        lcp_fb_cand_fill(cfg, traj, T, pb->preds, e, pb->target_lane_rel, LCP_R(0.5) * pb->d_target_m,
                         pb->host_brake_mps2, pb->leader_brake_max_mps2, k);
    }
    return k;
}

/* 1 when a later candidate (its part of the follower check in *k) is rejected by a
 * follower check that needs neither the vehicles at its crossing nor the scene (see
 * lat_order_t). */
static int later_rejects(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_fb_lane_t *lane,
                         const lcp_host_traj_t *traj, lcp_real_t T, unsigned it, lat_order_t *ord, lcp_fb_cand_t *k)
{
    const lcp_fb_end_t *e = end_of(cfg, pb, lane, traj, T, it, ord);
    if (ord->now_rejects < 0) {
        ord->now_rejects = lcp_fb_now_rejects(cfg, traj, pb->preds, lane, pb->follower_min_gap_s);
    }
    return lcp_fb_end_rejects(e, pb->host_brake_mps2, pb->follower_brake_max_mps2) || ord->now_rejects ||
           (pb->host_brake_mps2 > LCP_R(0.0) && /* else *k holds the end's judgement, asked above */
            lcp_fb_cand_rejects(cand_of(cfg, pb, traj, T, e, k), pb->follower_brake_max_mps2)) ||
           (ord->response_first && e->fi >= 0 && response_rejects(cfg, pb, traj, T, e->fi));
}

/* The checks of candidate (duration index it) against the scene, cheapest first (a
 * candidate must pass all three, so the order does not change the answer): the gap and
 * its follower/leader bounds, then the inevitable-collision test, then the sampled
 * collision check over the whole horizon (the host keeps its end speed after T in the new
 * lane). mask: the scene objects checked as obstacles; judged: those the follower/leader
 * bounds judge. */
static int feasible(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, uint64_t mask, const lcp_fb_lane_t *lane,
                    const lcp_host_traj_t *traj, lcp_real_t T, unsigned it, int passed_later, lat_order_t *ord,
                    lcp_fb_cand_t *k, lcp_real_t *fb, lcp_fb_out_t *fo, lcp_lat_result_t *res)
{
    lcp_scene_t *scene = pb->scene; /* sampled into as checked (the problem itself is const) */
    const lcp_fb_end_t *e = end_of(cfg, pb, lane, traj, T, it, ord);
    if (ord->later && !passed_later && later_rejects(cfg, pb, lane, traj, T, it, ord, k)) {
        res->rejected_follower = 1;
        return 0;
    }
    /* a later one after a first rejected by the response: its follower's passed above */
    const int response_known = ord->later && ord->response_first;
    *fb = lcp_lat_follower_brake_end(cfg, traj, T, pb->preds, lane, e, cand_of(cfg, pb, traj, T, e, k),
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

/* A candidate's key in lcp_lat_plan: the head of its cost, its exact cost, or its exact
 * cost with later_rejects asked and passed. */
enum { CAND_HEAD, CAND_EXACT, CAND_PASSED };

/* Once the first checked candidate was rejected: the exact cost of every candidate left
 * in line, or out of it (out of the bounds of eq. 8, or rejected by a follower check
 * that can change nothing, see lcp_lat_plan). */
static void settle(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, const lcp_real_t *offsets,
                   const lcp_fb_lane_t *lane, lat_order_t *ord, const lcp_lat_result_t *res, lon_part_t *lp,
                   lcp_cand_t *c, unsigned char *done, unsigned char *st, lcp_fb_cand_t *k, unsigned nc)
{
    for (unsigned i = 0; i < nc; ++i) {
        if (done[i] || st[i] != CAND_HEAD) {
            continue;
        }
        lcp_host_traj_t traj;
        lcp_real_t T;
        (void)build(pb, offsets, cfg->lat_t_step_s, c[i].i0, (unsigned)c[i].i1, &traj, &T);
        if (res->rejected_follower) {
            if (later_rejects(cfg, pb, lane, &traj, T, c[i].i0, ord, &k[i])) {
                done[i] = 1;
                continue;
            }
            st[i] = CAND_PASSED;
        }
        if (!evaluate(cfg, pb, &traj, T, c[i].i0, lp, &c[i].cost)) {
            done[i] = 1;
        } else if (st[i] == CAND_HEAD) {
            st[i] = CAND_EXACT;
        }
    }
}

/* What lcp_lat_plan computes once per plan: the scene mask of the candidates' check
 * (returned), the judged vehicles' part of the follower check that no candidate changes
 * (*lane) and the order's state before the first candidate (*ord). Committed: segment 2's
 * own check (lateral_step.c plan_unsafe) - the followers by their braking, the leaders
 * followed, neither as obstacles of the scene check. */
static uint64_t plan_setup(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, lcp_fb_lane_t *lane, lat_order_t *ord)
{
    const int committed = pb->scene != NULL && pb->committed;
    const uint64_t reacting =
        committed ? lcp_lat_reacting_mask(cfg, pb->preds, pb->scene->n, pb->target_lane_rel, LCP_REACT_BOTH) : 0u;
    const uint64_t followers =
        committed ? lcp_lat_reacting_mask(cfg, pb->preds, pb->scene->n, pb->target_lane_rel, LCP_REACT_FOLLOWERS)
                  : ~(uint64_t)0;
    lane->n = 0;
    if (pb->scene != NULL) {
        lcp_fb_lane_build(pb->preds, pb->scene->n, pb->mask & followers, pb->target_lane_rel, pb->committed, lane);
    }
    ord->later = 0;
    ord->response_first = 0;
    ord->now_rejects = -1;
    for (unsigned it = 0; it < LCP_MAX_LAT_T; ++it) {
        ord->end[it].filled = 0;
    }
    return pb->mask & ~reacting;
}

/* A feasible candidate: counted, and the result when it is the cheapest so far. */
static void take(lcp_lat_result_t *res, const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t cost, lcp_real_t fb,
                 const lcp_fb_out_t *fo)
{
    res->feasible++;
    if (!res->found || cost < res->cost) {
        res->found = 1;
        res->veto = LCP_VETO_NONE;
        res->traj = *traj;
        res->T_s = T;
        res->cost = cost;
        res->follower_brake_mps2 = fb;
        res->follower_index = fo->follower;
        res->leader_index = fo->leader;
    }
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
    lcp_fb_lane_t lane;
    lat_order_t ord;
    const uint64_t mask = plan_setup(cfg, pb, &lane, &ord);
    /* The cost order by bounds: a candidate's key is its cost's head (a bound below its
     * cost: the other terms of eq. (7) are finite, >= 0 and added after it) until it
     * comes first; then it gets its exact cost and goes back in line (or out, when it is
     * out of the bounds of eq. (8)). One taken at its exact cost is then the cheapest of
     * those left (every rival's cost is at least its key; ties to the lower index): the
     * order of lcp_cand_next over exact costs. Once the first checked one is rejected,
     * every candidate left gets its exact cost at once (settle) - except one that a
     * follower check rejects (later_rejects) when rejected_follower is set already: it
     * can change nothing wherever it is in the order, and is dropped without its cost. */
    unsigned char st[LCP_MAX_LAT_T * LCP_MAX_LAT_END]; /* CAND_HEAD, CAND_EXACT, CAND_PASSED */
    lcp_fb_cand_t k[LCP_MAX_LAT_T * LCP_MAX_LAT_END];
    for (unsigned i = 0; i < nc; ++i) {
        st[i] = CAND_HEAD;
        k[i].filled = 0;
    }
    lon_part_t lp;
    lp.it = -1;
    int settled = 0;
    for (unsigned best; (best = lcp_cand_next(c, done, nc)) < nc;) {
        lcp_host_traj_t traj;
        lcp_real_t T;
        (void)build(pb, offsets, cfg->lat_t_step_s, c[best].i0, (unsigned)c[best].i1, &traj, &T); /* built once above */
        if (st[best] == CAND_HEAD) {
            if (evaluate(cfg, pb, &traj, T, c[best].i0, &lp, &c[best].cost)) {
                st[best] = CAND_EXACT;
                done[best] = 0;
            }
            continue;
        }
        if (pb->stay_side != 0 && passes_line(&traj, T, pb->stay_line_d_m, pb->stay_side)) {
            continue;
        }
        lcp_fb_out_t fo = {-1, -1, LCP_VETO_NONE};
        lcp_real_t fb = LCP_R(0.0);
        if (pb->scene != NULL &&
            !feasible(cfg, pb, mask, &lane, &traj, T, c[best].i0, st[best] == CAND_PASSED, &ord, &k[best], &fb, &fo, res)) {
            ord.later = !exhaustive;
            ord.response_first = res->veto == LCP_VETO_FOLLOWER_RESPONSE;
            if (ord.later && !settled) {
                settle(cfg, pb, offsets, &lane, &ord, res, &lp, c, done, st, k, nc);
                settled = 1;
            }
            continue;
        }
        take(res, &traj, T, c[best].cost, fb, &fo);
        if (!exhaustive) {
            break;
        }
    }
    return err;
}
