/* SPDX-License-Identifier: Apache-2.0 */
/**
 * Segment 2 ("motion segment"): quintic lateral profiles sampled over the
 *        lateral duration T and a few terminal offsets, cost eq. (7), slip bound eq. (8),
 *        collision / ICS / follower-braking checks, cheapest feasible choice.
 *
 * Path curvature of the host in the road frame (x along the lane, y = d):
 *   kappa(t) = kappa_road + (x' y'' - y' x'') / (x'^2 + y'^2)^(3/2).
 * Eq. (7) terms: jerk integral of d (closed form), w_time * T, terminal error
 * (d(T) - d_target)^2, heading/curvature error (kappa(T) - kappa_road)^2, and the
 * smoothness integral of kappa'(t)^2 / speed (composite Simpson, LCP_LAT_SIMPSON_N).
 * Eq. (8) as printed bounds kappa by ydd_max / x(t)^2; dimensionally that is the
 * lateral-acceleration (slip) limit |kappa(t)| <= a_lat_max / v(t)^2, used here.
 */
#ifndef LCP_PLAN_LATERAL_H
#define LCP_PLAN_LATERAL_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "world/collision.h"
#include "lcp/lcp_config.h"
#include "lcp/lcp_rules.h"
#include "math/poly.h"
#include "plan/check.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Simpson intervals of the smoothness integral (even). */
#define LCP_LAT_SIMPSON_N 16
#if (LCP_LAT_SIMPSON_N & (LCP_LAT_SIMPSON_N - 1)) != 0 || LCP_LAT_SIMPSON_N < 2
#error "LCP_LAT_SIMPSON_N must be an even power of two (Simpson pairs; 1/N exact)"
#endif

/** kappa(t) - kappa_road of the host path (s, d) at t. */
lcp_real_t lcp_lat_curvature(const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t t);

/** Cost eq. (7) of (s, d) on [0, T] towards d_target, whatever the bounds say (the same
 *  evaluation lcp_lat_plan uses, lateral.c lat_eval). Cost O(LCP_LAT_SIMPSON_N). */
lcp_real_t lcp_lat_cost(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                    lcp_real_t d_target_m, lcp_real_t kappa_road_1pm);

/**
 * 1 when |d''| <= a_lat_max on [0, T] (exact) and the slip bound
 * |kappa_road + kappa(t)| <= a_lat_max / v(t)^2 holds on LCP_LAT_SIMPSON_N + 1 samples
 * (the same evaluation lcp_lat_plan uses). Cost O(LCP_LAT_SIMPSON_N).
 */
int lcp_lat_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, const lcp_poly_t *d, lcp_real_t T,
                          lcp_real_t kappa_road_1pm);

/** One segment-2 problem. */
typedef struct {
    lcp_real_t d0_m, vd0_mps, ad0_mps2;  /**< host lateral state in the tick frame */
    lcp_real_t d_target_m;               /**< target lane centre (tick frame) */
    lcp_real_t v0_mps, a0_mps2, vT_mps;  /**< longitudinal: quartic to vT over each T */
    lcp_real_t kappa_road_1pm;
    lcp_real_t t_min_s, t_max_s;         /**< durations to sample (cfg step) */
    int sample_offsets;              /**< 1: also d_target +- lat_end_offset */
    lcp_scene_t *scene;              /**< NULL: no collision / ICS / follower checks at all (sampled into as checked) */
    const lcp_prediction_t *preds;   /**< the predictions of the scene (ICS, follower) */
    uint64_t mask;                   /**< scene objects to check */
    int8_t target_lane_rel;          /**< lane the host ends in, relative to the host lane now */
    lcp_real_t extra_margin_m;           /**< longitudinal margin added for a start (0 to continue) */
    lcp_real_t follower_brake_max_mps2;  /**< bound on the new follower's braking for this plan */
    lcp_real_t follower_min_gap_s;       /**< a start: new follower's time gap at the crossing at least this (0: none) */
    lcp_real_t host_brake_mps2;          /**< braking the host is held to until it crosses the line (>= 0; the lane end's stop) */
    lcp_real_t leader_brake_max_mps2;    /**< bound on the host's own braking behind its new leader for this plan (> 0) */
    lcp_real_t stay_line_d_m;            /**< with stay_side: the lane line a return stays behind (tick frame) */
    int stay_side;                   /**< +1 / -1: candidates whose centre passes stay_line_d_m toward
                                          this side are not taken (a return before the crossing); 0: none */
    lcp_real_t response_brake_mps2;      /**< a start: bound on the new follower's response
                                              (lcp_lat_follower_response, plus
                                              follower_response_margin_mps2); 0: not judged */
    int committed;                   /**< 1: a committed change going on (finishing): vehicles of the target
                                          lane behind the host and entirely ahead of it are judged by the
                                          braking they / the host need (reacting followers), not as obstacles
                                          of the scene check - the rules of segment 2's own check */
    const lcp_check_profile_t *check; /**< the profile's horizon and ICS braking (plan/check.h); NULL:
                                          horizon_s and ics_decel_mps2 */
} lcp_lat_problem_t;

typedef struct {
    int found;
    lcp_host_traj_t traj;
    lcp_real_t T_s, cost;
    lcp_real_t follower_brake_mps2;  /**< braking the new follower needs on the chosen one */
    int follower_index;          /**< prediction index of the new follower, -1 none */
    int leader_index;            /**< prediction index of the new leader, -1 none */
    int rejected_follower;       /**< some candidate failed only on the follower bound */
    lcp_veto_t veto;            /**< not found: the check that rejected the cheapest candidate */
    uint16_t evaluated, feasible;
} lcp_lat_result_t;

/**
 * Sample, check and choose as described above. exhaustive = 0 evaluates in cost order
 * and stops at the first feasible candidate.
 * @return LCP_OK; LCP_ERR_NULL; LCP_ERR_SINGULAR when a duration <= 0 was sampled
 *         (those candidates are skipped; *res holds the rest).
 * Cost: O(LCP_MAX_LAT_T * LCP_MAX_LAT_END * (LCP_LAT_SIMPSON_N + samples * objects)).
 * Memory: O(LCP_MAX_LAT_T * LCP_MAX_LAT_END) on the stack.
 */
lcp_err_t lcp_lat_plan(const lcp_config_t *cfg, const lcp_lat_problem_t *pb, int exhaustive, lcp_lat_result_t *res);

/**
 * The one conflict check of a lateral plan, shared by the start (segment 1, inside
 * lcp_lat_plan) and the continuation (segment 2, every tick): the inevitable-collision
 * test at the plan's end and the sampled check against the scene on [0, horizon_s] with
 * margin_m of extra longitudinal margin, the ICS braking at ics_decel_mps2. Segment 1
 * calls it with the start margin, the full horizon and cfg->ics_decel_mps2, segment 2
 * with no extra margin, the manoeuvre's own time (its rest + cfg.continue_look_s) and
 * cfg.continue_ics_factor times that braking: whatever segment 2 rejects, segment 1
 * rejected in the same world, so a change that starts continues unless the world changes.
 * @return 1 on a conflict. Cost O(samples * n).
 */
/** lcp_lat_reacting_mask(): which vehicles. */
#define LCP_REACT_FOLLOWERS 1u
#define LCP_REACT_LEADERS 2u
#define LCP_REACT_BOTH 3u

/**
 * The vehicles of lane goal_rel (now or at the end of their prediction) that a committed
 * change judges by braking rather than by the scene check: those behind the host
 * (s0 < 0: followers, they react to it; LCP_REACT_FOLLOWERS) and those entirely ahead of
 * it (leaders: the host follows them; LCP_REACT_LEADERS). Bit i = prediction i. For the
 * host lane (goal_rel 0: a change past its crossing, where the target lane is the host's
 * in the tick frame, or a return) only the leaders: its followers stay in the scene check.
 * Masking none there would judge the new leader, which the host follows, as an obstacle
 * of the committed speed profile once the centre has crossed, and a braking leader would
 * turn the change back after its crossing. Regression: test_decisions test_reacting_mask,
 * test_change_past_its_crossing_follows_a_braking_leader. Cost O(n).
 */
uint64_t lcp_lat_reacting_mask(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, int8_t goal_rel,
                               unsigned which);

int lcp_lat_conflict(const lcp_config_t *cfg, lcp_scene_t *scene, const lcp_prediction_t *preds, unsigned n,
                     uint64_t mask, const lcp_host_traj_t *traj, lcp_real_t T, lcp_real_t margin_m, lcp_real_t horizon_s,
                     lcp_real_t ics_decel_mps2);

/**
 * New follower and leader in the target lane (in it now or at the end of the
 * prediction, masked) and the braking the new follower needs, judged at the moment the
 * host centre crosses the lane line at lane_line_d_m and at the end T
 * (lcp_follower_brake_need, the host at most at v_set after the change). A vehicle
 * behind is taken at the closer of its prediction and its present speed, at a start its
 * pace (v_pace_mps) where that is faster (nobody is counted on to brake); reacting = 1
 * (a committed change) takes it at its present speed (it has the host ahead and reacts). LCP_BRAKE_INFEASIBLE_MPS2 when a target-lane
 * vehicle changes from ahead of the host to behind it or back (squeezing past
 * diagonally), when the host itself would have to brake more than leader_brake_max_mps2
 * behind its new leader, or when the new follower's time gap at the crossing is below
 * min_gap_s (a start passes cfg->follower_min_gap_s, everything else 0). host_brake_mps2
 * (>= 0): braking the host is held to until its centre crosses the line whatever its plan
 * says (its own lane's end: the stop law stays on until it has left the lane); the
 * follower is judged against a host that brakes that much (or behind its new leader,
 * whichever takes more). o: the follower / leader prediction indices at T and, for
 * LCP_BRAKE_INFEASIBLE_MPS2, which check it was (LCP_VETO_*). Cost O(n).
 */
/** What lcp_lat_follower_brake() found besides the braking. */
typedef struct {
    int follower;              /**< prediction index of the new follower at T, -1 none */
    int leader;                /**< prediction index of the new leader at T, -1 none */
    lcp_veto_t veto;          /**< why LCP_BRAKE_INFEASIBLE_MPS2 was returned (LCP_VETO_NONE otherwise) */
} lcp_fb_out_t;

lcp_real_t lcp_lat_follower_brake(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                              const lcp_prediction_t *preds, unsigned n, uint64_t mask,
                              int8_t target_lane_rel, lcp_real_t lane_line_d_m, int reacting, lcp_real_t min_gap_s,
                              lcp_real_t host_brake_mps2, lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o);

/**
 * The vehicles lcp_lat_follower_brake judges (masked, in target_lane_rel now or at the end
 * of their prediction) and what of them does not depend on the candidate: their position
 * and speed now (lcp_predict_lon_at at 0) and the speed they are taken at besides their
 * prediction (reacting: the present one, else the faster of it and their pace). Built once
 * per plan, read by every candidate. Memory: LCP_MAX_OBJECTS * (1 + 3 lcp_real_t) + a few
 * bytes (420 B float, 804 B double).
 */
typedef struct {
    unsigned n;                                /**< vehicles, in prediction order */
    int reacting;
    uint8_t idx[LCP_MAX_OBJECTS];              /**< their prediction indices */
    lcp_real_t s0_m[LCP_MAX_OBJECTS], v0_mps[LCP_MAX_OBJECTS], v_cv_mps[LCP_MAX_OBJECTS];
} lcp_fb_lane_t;

/** Fill *lane for lcp_lat_follower_brake_in (arguments as lcp_lat_follower_brake; n <=
 *  LCP_MAX_OBJECTS). Cost O(n). */
void lcp_fb_lane_build(const lcp_prediction_t *preds, unsigned n, uint64_t mask, int8_t target_lane_rel, int reacting,
                       lcp_fb_lane_t *lane);

/**
 * What lcp_lat_follower_brake_in judges at a candidate's end T, which depends on its
 * longitudinal profile alone (every end offset of a duration shares it): the host and the
 * lane's vehicles at T, the new follower / leader there and the bounds judged there with
 * no braking imposed on the host. Filled once per duration (lcp_fb_end_fill), read by each
 * candidate of it (lcp_lat_follower_brake_end). Memory: ~48 B float.
 */
typedef struct {
    int filled;                  /**< set by lcp_fb_end_fill */
    int same_gap;                /**< a vehicle is on the other side of the host at T than now */
    lcp_real_t h_s_m, h_v_mps;   /**< the host at T */
    int fi, li;                  /**< new follower / leader at T (prediction indices, -1 none) */
    lcp_real_t f_s_m, l_s_m, f_v_mps, l_v_mps;
    lcp_veto_t leader_veto;      /**< LCP_VETO_LEADER_BRAKE: the host brakes beyond the bound behind its leader at T */
    int judged;                  /**< a new follower at T: need_mps2 is its braking there */
    lcp_real_t need_mps2;
} lcp_fb_end_t;

/** Fill *e for candidates of duration T (traj one of them; lane and leader bound as for
 *  lcp_lat_follower_brake_in). Cost O(lane->n). */
void lcp_fb_end_fill(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T, const lcp_prediction_t *preds,
                     const lcp_fb_lane_t *lane, lcp_real_t leader_brake_max_mps2, lcp_fb_end_t *e);

/** 1 when *e alone shows that lcp_lat_follower_brake_end of each candidate of its duration
 *  returns more than follower_brake_max_mps2 (the same gap lost, the leader bound, or the
 *  follower's braking at T when the host is not held to host_brake_mps2 > 0). O(1). */
int lcp_fb_end_rejects(const lcp_fb_end_t *e, lcp_real_t host_brake_mps2, lcp_real_t follower_brake_max_mps2);

/** 1 when the lane's vehicles now (the host at traj's start) show that
 *  lcp_lat_follower_brake_end returns LCP_BRAKE_INFEASIBLE_MPS2 for a start (min_gap_s >
 *  0): the new follower closer than d_min now. Every candidate of a plan starts at the
 *  host's state now (s = 0 in the tick frame), so the answer is the same for all of them.
 *  Arguments as lcp_lat_follower_brake_end. Cost O(lane->n). */
int lcp_fb_now_rejects(const lcp_config_t *cfg, const lcp_host_traj_t *traj, const lcp_prediction_t *preds,
                       const lcp_fb_lane_t *lane, lcp_real_t min_gap_s);

/**
 * One candidate's part of lcp_lat_follower_brake_end that needs neither the vehicles now
 * nor those at its crossing: the crossing time and the judgement at its end T - with the
 * host braking host_brake_mps2 until the crossing when that is > 0, else *e's (made
 * without). Filled once per candidate (lcp_fb_cand_fill), read by lcp_fb_cand_rejects
 * and lcp_lat_follower_brake_end. Memory: ~20 B float.
 */
typedef struct {
    int filled;                  /**< set by lcp_fb_cand_fill */
    lcp_real_t t_cross_s;        /**< the crossing (lcp_lat_crossing_time) */
    lcp_veto_t end_veto;         /**< LCP_VETO_LEADER_BRAKE: the host brakes beyond the bound behind its leader at T */
    int judged;                  /**< a new follower at T: need_mps2 is its braking there */
    lcp_real_t need_mps2;
} lcp_fb_cand_t;

/** Fill *k for candidate traj of *e's duration T (the other arguments as
 *  lcp_lat_follower_brake_in). Cost O(LCP_LAT_SIMPSON_N). */
void lcp_fb_cand_fill(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T, const lcp_prediction_t *preds,
                      const lcp_fb_end_t *e, int8_t target_lane_rel, lcp_real_t lane_line_d_m, lcp_real_t host_brake_mps2,
                      lcp_real_t leader_brake_max_mps2, lcp_fb_cand_t *k);

/** 1 when *k alone shows that lcp_lat_follower_brake_end of its candidate returns more
 *  than follower_brake_max_mps2 (the leader bound or the follower's braking at T), without
 *  the vehicles now or at the crossing. O(1). */
int lcp_fb_cand_rejects(const lcp_fb_cand_t *k, lcp_real_t follower_brake_max_mps2);

/** lcp_lat_follower_brake_in with the end's part from *e (filled for this duration) and
 *  the candidate's from *k (filled for traj): the same result bit for bit. Cost
 *  O(lane->n). */
lcp_real_t lcp_lat_follower_brake_end(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                      const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, const lcp_fb_end_t *e,
                                      const lcp_fb_cand_t *k, lcp_real_t min_gap_s, lcp_real_t host_brake_mps2,
                                      lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o);

/** lcp_lat_follower_brake on a lane made by lcp_fb_lane_build from the same preds (the same
 *  result bit for bit). Cost O(lane->n + LCP_LAT_SIMPSON_N). */
lcp_real_t lcp_lat_follower_brake_in(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                     const lcp_prediction_t *preds, const lcp_fb_lane_t *lane, int8_t target_lane_rel,
                                     lcp_real_t lane_line_d_m, lcp_real_t min_gap_s, lcp_real_t host_brake_mps2,
                                     lcp_real_t leader_brake_max_mps2, lcp_fb_out_t *o);

/** Moment (s, in [0, T]) the host centre on traj crosses the lane line at lane_line_d_m
 *  toward target_lane_rel: between the first of LCP_LAT_SIMPSON_N + 1 samples past it and
 *  the one before, linearly interpolated; T/2 when it does not cross (or target_lane_rel
 *  is 0). Cost O(LCP_LAT_SIMPSON_N). */
lcp_real_t lcp_lat_crossing_time(const lcp_host_traj_t *traj, lcp_real_t T, int8_t target_lane_rel,
                                 lcp_real_t lane_line_d_m);

/**
 * The new follower's response to the host entering its lane: the deceleration
 * (m/s^2, >= 0) its time-gap law asks for when it starts to respond. The follower f
 * perceives the host when the host's body begins to enter the target lane (the host's
 * side at lane_line_d_m; time t_p), keeps its predicted motion for follower_reaction_s,
 * and then follows the host by IDM at its desired speed (time gap follower_time_gap_s,
 * a = follower_model_accel_mps2, b = follower_model_decel_mps2, s0 =
 * follower_model_min_gap_m): need = a (s* / s)^2, s* = s0 + max(0, v T + v dv / (2
 * sqrt(a b))). Taken at t_p (a follower that responds at once) and at t_p +
 * follower_reaction_s (one that reacts late), the larger; the follower at the closer of
 * its prediction and its pace (no follower is counted on to slow down), the host on its
 * plan, braking at least host_brake_mps2 (>= 0) until then. LCP_BRAKE_INFEASIBLE_MPS2
 * when the host and the follower overlap then. Validated against the Krauss safe speed
 * and IDM / EIDM in test_follower_response. Cost O(LCP_LAT_SIMPSON_N).
 */
lcp_real_t lcp_lat_follower_response(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                     const lcp_prediction_t *f, int8_t target_lane_rel, lcp_real_t lane_line_d_m,
                                     lcp_real_t host_brake_mps2);

/**
 * The time-gap law of lcp_lat_follower_response for one state: the deceleration
 * (m/s^2, >= 0) a follower at v_follower_mps needs gap_m (bumper to bumper) behind a
 * host at v_host_mps; LCP_BRAKE_INFEASIBLE_MPS2 for gap_m <= 0. Cost O(1).
 */
lcp_real_t lcp_follower_response_need(const lcp_config_t *cfg, lcp_real_t gap_m, lcp_real_t v_follower_mps,
                                      lcp_real_t v_host_mps);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PLAN_LATERAL_H */
