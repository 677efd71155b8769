/* SPDX-License-Identifier: Apache-2.0 */
/**
 * Segment 1 ("behaviour segment"): quartic longitudinal profiles sampled over
 *        operation time T and final speed, cost eq. (5) in closed form, safety reserve
 *        eq. (4), bounds, and the choice of the cheapest feasible one.
 *
 * Eq. (6) as printed, dd(t) = x_lead(t) - r + t * xdot_lead(t) - x(t), mixes a time and
 * a speed into a distance that grows without bound; we read it as the distance error
 * to the place the host should hold relative to the reference vehicle of the gap:
 *   behind a gap leader:      dd(t) = x_lead(t) - r - l - x(t)
 *   ahead of a gap follower:  dd(t) = x_fol(t) + r + l - x(t)
 * with r = d_min + alpha * xdot_ref(T) (eq. 4) and l the half lengths of both cars.
 * x_ref(t) is the reference's constant-acceleration polynomial, so dd is a quartic and
 * J = integral(w_dist dd^2 + w_acc a^2) is integrated exactly.
 */
#ifndef LCP_PLAN_LONGITUDINAL_H
#define LCP_PLAN_LONGITUDINAL_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "world/collision.h"
#include "lcp/lcp_config.h"
#include "math/poly.h"
#include "world/predict.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Reference vehicle of the cost: constant-acceleration motion in the tick frame. */
typedef struct {
    int kind;          /**< 0 none (cost is acceleration only), +1 leader, -1 follower */
    lcp_real_t s0_m, v0_mps, a_mps2;
    lcp_real_t half_lengths_m; /**< (host length + its length) / 2 */
} lcp_lon_ref_t;

/** Safety reserve r = d_min + alpha * v_ref(T) (eq. 4). */
lcp_real_t lcp_lon_reserve(const lcp_config_t *cfg, lcp_real_t v_ref_T_mps);

/** Cost eq. (5) of profile s on [0, T] against ref, exactly. */
lcp_real_t lcp_lon_cost(const lcp_config_t *cfg, const lcp_poly_t *s, lcp_real_t T, const lcp_lon_ref_t *ref);

/** 1 when s keeps a in [a_min, a_max] and v in [0, v_max] on [0, T] (exact ranges). */
int lcp_lon_within_bounds(const lcp_config_t *cfg, const lcp_poly_t *s, lcp_real_t T);

/** One segment-1 problem. */
typedef struct {
    lcp_real_t v0_mps, a0_mps2;
    int dv_sign;                 /**< +1 only faster final speeds, -1 only slower, 0 keep speed */
    lcp_lon_ref_t ref;
    const lcp_prediction_t *gap_leader;   /**< NULL when the gap has none */
    const lcp_prediction_t *gap_follower; /**< NULL when the gap has none */
    lcp_scene_t *scene;          /**< predictions sampled for the collision check (sampled into as checked) */
    uint64_t own_lane_mask;      /**< scene objects in the host lane */
    lcp_real_t lat_d_m;              /**< host lateral position held during segment 1 */
    lcp_real_t t_min_s;              /**< shortest operation time taken (0: every sampled one) */
    lcp_real_t a_floor_mps2;         /**< strongest deceleration the plan may use (0: -decel_max_mps2, the envelope) */
} lcp_lon_problem_t;

/** The cheapest feasible segment-1 candidate. */
typedef struct {
    int found;
    lcp_poly_t s;
    lcp_real_t T_s, vT_mps, cost;
    uint16_t evaluated, feasible;
} lcp_lon_result_t;

/**
 * Sample T in [lon_t_min, lon_t_max] and v(T) = v0 + k dv (k per dv_sign), reject
 * profiles out of bounds (or braking beyond a_floor_mps2 when it is set), colliding with
 * own-lane neighbours on [0, T], or that do not end inside the gap (>= d_min to both,
 * follower braking <= follower_brake_max); return the cheapest. With `exhaustive` = 0, candidates are evaluated in cost order
 * and the search stops at the first feasible one (same answer, fewer collision checks).
 * Cost: O(LCP_MAX_LON_T * LCP_MAX_LON_V * samples * objects) worst case.
 * @return LCP_OK; LCP_ERR_NULL; LCP_ERR_SINGULAR when an operation time <= 0 was sampled
 *         (those candidates are skipped; *res holds the rest).
 * Memory: O(LCP_MAX_LON_T * LCP_MAX_LON_V) on the stack.
 */
lcp_err_t lcp_lon_plan(const lcp_config_t *cfg, const lcp_lon_problem_t *pb, int exhaustive, lcp_lon_result_t *res);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PLAN_LONGITUDINAL_H */
