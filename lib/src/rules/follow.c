/* SPDX-License-Identifier: Apache-2.0 */
/* The following laws over the world's scene: lane leaders, the yield, adjacent lanes
 * (rules/follow.h). */
#include "rules/follow.h"

#include "math/real.h"

#include "control/control.h"
#include "util.h"

lcp_real_t lcp_rules_follow_accel(const lcp_world_t *w, int lane_a, int lane_b, lcp_real_t v_desired_mps)
{
    return lcp_rules_follow_accel_tg(w, lane_a, lane_b, v_desired_mps, w->lane_time_gap_s);
}

/* Rule YIELD: a body beside the host (its centre ahead of the host's, its rear behind the
 * host's front) predicted to move into the host's lane is no leader (lcp_world_leader_of) - it
 * cannot move in there - but a driver lets it in: cfg.yield_decel_mps2 while one is
 * there, else no limit. As a leader at a gap of 0 it would have the host brake at the
 * envelope; ignored, a host beside a car that keeps pace and wants the host's lane never
 * resolves the standoff. Regression: tools/scenarios/rule_yield.yaml. */
lcp_real_t lcp_rules_yield_accel(const lcp_world_t *w)
{
    if ((w->cfg->rules_disabled & LCP_RULE_BIT(LCP_RULE_YIELD)) != 0u) {
        return LCP_NO_LIMIT_MPS2; /* rule YIELD disabled */
    }
    for (unsigned i = 0; i < w->n; ++i) {
        const lcp_prediction_t *pr = &w->preds[i];
        lcp_real_t rear_ahead_m = pr->s0_m - LCP_R(0.5) * (w->cfg->host_length_m + pr->length_m);
        if (pr->lane_rel != 0 && pr->lane_rel_end == 0 && !lcp_world_in_corridor(w, i) && pr->s0_m > LCP_R(0.0) &&
            rear_ahead_m <= LCP_R(0.0)) {
            return -w->cfg->yield_decel_mps2;
        }
    }
    return LCP_NO_LIMIT_MPS2;
}

/* The following law behind the leaders of one lane: the nearest body counted in it by
 * prediction and the nearest in it now, when they differ. The nearest by prediction can be
 * a faster car predicted to cut in between the host and a slower leader; followed alone,
 * the host would speed up toward the slower leader of its lane. Regression:
 * test_decisions test_cut_in_does_not_hide_the_slower_leader. */
static lcp_real_t follow_lane(const lcp_world_t *w, int lane, lcp_real_t v_desired_mps, lcp_real_t time_gap_s,
                              lcp_real_t a_in)
{
    lcp_real_t a = lane == 0 ? lcp_fmin(a_in, lcp_rules_yield_accel(w)) : a_in;
    lcp_real_t gap;
    lcp_real_t vl;
    int li = lcp_world_leader(w, lane, &gap, &vl);
    if (li >= 0) {
        a = lcp_fmin(a, lcp_ctrl_follow_accel_tg(w->cfg, time_gap_s, w->v_mps, gap, vl, w->preds[li].a_mps2,
                                                 v_desired_mps));
    }
    int ln = lcp_world_leader_now(w, lane, &gap, &vl);
    if (ln >= 0 && ln != li) {
        a = lcp_fmin(a, lcp_ctrl_follow_accel_tg(w->cfg, time_gap_s, w->v_mps, gap, vl, w->preds[ln].a_mps2,
                                                 v_desired_mps));
    }
    if (lane == 0) {
        /* Every body ahead in the host's corridor, not only the nearest: a lane is wide
         * enough for a car to pass one standing at its edge, and following only the one
         * that passed, the host would run into the standing one. Regression:
         * test_decisions test_standing_car_beyond_the_leader_in_the_corridor. */
        for (unsigned i = 0; i < w->n; ++i) {
            const lcp_prediction_t *pr = &w->preds[i];
            if ((int)i == li || (int)i == ln || pr->s0_m <= LCP_R(0.0) || !lcp_world_in_corridor(w, i)) {
                continue;
            }
            lcp_real_t g = lcp_fmax(LCP_R(0.0), pr->s0_m - LCP_R(0.5) * (w->cfg->host_length_m + pr->length_m));
            a = lcp_fmin(a, lcp_ctrl_follow_accel_tg(w->cfg, time_gap_s, w->v_mps, g, pr->v0_mps, pr->a_mps2,
                                                     v_desired_mps));
        }
    }
    return a;
}

lcp_real_t lcp_rules_adjacent_accel(const lcp_world_t *w, int skip_lane)
{
    const lcp_config_t *cfg = w->cfg;
    lcp_real_t a = LCP_NO_LIMIT_MPS2;
    if (!(cfg->adjacent_dv_max_mps > LCP_R(0.0))) {
        return a;
    }
    for (unsigned i = 0; i < w->n; ++i) {
        const lcp_prediction_t *pr = &w->preds[i];
        lcp_real_t half = LCP_R(0.5) * (cfg->host_length_m + pr->length_m);
        lcp_real_t closing = w->v_mps - pr->v0_mps;
        if ((pr->lane_rel != 1 && pr->lane_rel != -1) || pr->lane_rel == skip_lane || pr->s0_m + half <= LCP_R(0.0) ||
            closing <= cfg->adjacent_dv_max_mps) {
            continue; /* not beside the own lane, passed already, or slow enough */
        }
        lcp_real_t gap = pr->s0_m - half;
        lcp_real_t need = closing * closing - cfg->adjacent_dv_max_mps * cfg->adjacent_dv_max_mps;
        lcp_real_t ai = gap > cfg->adj_min_gap_m ? -need / (LCP_R(2.0) * gap)
                                                 : -cfg->adj_gain_per_s * (closing - cfg->adjacent_dv_max_mps);
        a = lcp_fmin(a, ai);
    }
    return a;
}

lcp_real_t lcp_rules_follow_accel_tg(const lcp_world_t *w, int lane_a, int lane_b, lcp_real_t v_desired_mps,
                                     lcp_real_t time_gap_s)
{
    lcp_real_t a = lcp_ctrl_follow_accel_tg(w->cfg, time_gap_s, w->v_mps, -LCP_R(1.0), LCP_R(0.0), LCP_R(0.0),
                                            v_desired_mps);
    a = follow_lane(w, lane_a, v_desired_mps, time_gap_s, a);
    return lane_b != lane_a ? follow_lane(w, lane_b, v_desired_mps, time_gap_s, a) : a;
}
