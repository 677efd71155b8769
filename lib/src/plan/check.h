/* SPDX-License-Identifier: Apache-2.0 */
/* The check profiles: which checks a lateral plan passes, with which parameters, as one
 * const table (START, CONTINUE, FINISH, RETURN, HOLD). */
#ifndef LCP_PLAN_CHECK_H
#define LCP_PLAN_CHECK_H

#include <stdint.h>

#include "lcp/lcp_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The checks of the decision layer, one per kind of lateral plan. */
typedef enum {
    LCP_CHECK_START = 0,  /**< segment 1: a change may start (segments/behaviour_step.c) */
    LCP_CHECK_CONTINUE,   /**< segment 2, every tick: the committed plan goes on (lateral_step.c) */
    LCP_CHECK_FINISH,     /**< an unsafe change past the line: the candidates that finish it */
    LCP_CHECK_RETURN,     /**< an unsafe change: the candidates back to the origin lane (or a hold's lane) */
    LCP_CHECK_HOLD,       /**< a hold with no checked way back: the least lateral motion, unchecked */
    LCP_CHECKS
} lcp_check_id_t;

/**
 * One profile. Every field has a stricter value (noted), so that profile a implies b
 * (lcp_check_implies) when a is at least as strict as b field by field; the resolved
 * parameters are then at least as strict for every valid configuration (lcp_config_validate
 * keeps follower_brake_mandatory_mps2 >= follower_brake_max_mps2, continue_ics_factor >= 1
 * and ics_brake_hardest_mps2 >= ics_decel_mps2).
 */
typedef struct {
    uint8_t scene;       /**< 1 (stricter): judged against the scene; 0: not checked at all */
    uint8_t committed;   /**< 0 (stricter): every vehicle is an obstacle; 1: the new follower and
                              leader react (judged by the braking they need, not as obstacles) */
    uint8_t hard_bound;  /**< 0 (stricter): the start's follower bound (follower_brake_max_mps2 raised
                              with urgency, start_follower_share of it after an infeasible tick);
                              1: follower_brake_mandatory_mps2 */
    uint8_t margin;      /**< 1 (stricter): the extra margin start_margin_m (less with urgency); 0: none */
    uint8_t min_gap;     /**< 1 (stricter): the new follower at least follower_min_gap_s behind at the
                              crossing, judged against the lane end's braking; 0: no such gap */
    uint8_t look;        /**< 0 (stricter): collisions over horizon_s; 1: over the manoeuvre plus
                              continue_look_s (at most horizon_s) */
    uint8_t hard_ics;    /**< 0 (stricter): the ICS test brakes at ics_decel_mps2; 1: continue_ics_factor
                              times that, at most ics_brake_hardest_mps2 */
    uint8_t response;    /**< 1 (stricter): the new follower's response model (reaction time, then its
                              time-gap law) within follower_response_brake_mps2 less the margin; 0: not judged */
} lcp_check_profile_t;

/** The table (plan/check.c), indexed by lcp_check_id_t. */
extern const lcp_check_profile_t lcp_check_profiles[LCP_CHECKS];

/** 1 when profile a is at least as strict as b in every field (a passed implies b passes);
 *  the property the table is built to (the tests check it, the planner needs no code). O(1). */
static inline int lcp_check_implies(const lcp_check_profile_t *a, const lcp_check_profile_t *b)
{
    return a->scene >= b->scene && a->committed <= b->committed && a->hard_bound <= b->hard_bound &&
           a->margin >= b->margin && a->min_gap >= b->min_gap && a->look <= b->look && a->hard_ics <= b->hard_ics &&
           a->response >= b->response;
}

/** Extra longitudinal margin (m) of c at the urgency urgency (0..1). O(1). */
lcp_real_t lcp_check_margin_m(const lcp_config_t *cfg, const lcp_check_profile_t *c, lcp_real_t urgency);
/** The new follower's least time gap at the crossing (s), 0 for none. O(1). */
lcp_real_t lcp_check_min_gap_s(const lcp_config_t *cfg, const lcp_check_profile_t *c);
/** Bound on the new follower's braking (m/s^2, > 0): start_bound_mps2 (the start's, computed
 *  by the caller from urgency and the last tick; at most follower_brake_mandatory_mps2) or
 *  follower_brake_mandatory_mps2. O(1). */
lcp_real_t lcp_check_follower_bound_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c,
                                         lcp_real_t start_bound_mps2);
/** Bound (m/s^2) on the new follower's response of c: start_bound_mps2 (the caller's
 *  follower_response_brake_mps2 raised with urgency toward follower_brake_mandatory_mps2)
 *  when c judges it, else 0 (not judged). O(1). */
lcp_real_t lcp_check_response_bound_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c,
                                         lcp_real_t start_bound_mps2);
/** Collision horizon (s) for a manoeuvre of lateral duration T_s; c NULL: horizon_s. O(1). */
lcp_real_t lcp_check_horizon_s(const lcp_config_t *cfg, const lcp_check_profile_t *c, lcp_real_t T_s);
/** Deceleration (m/s^2, magnitude > 0) of the ICS test; c NULL: ics_decel_mps2. O(1). */
lcp_real_t lcp_check_ics_decel_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PLAN_CHECK_H */
