/* SPDX-License-Identifier: Apache-2.0 */
/* Where segment 1 ends or goes on: the cancel conditions, the reason of a tick that goes
 * on, and the start of the lateral motion. */
#include "math/real.h"
#include <stddef.h>

#include "planner_state.h"
#include "rules/bound.h"
#include "util.h"

/* Why segment 1 must end now (a CANCEL_* reason), or IDLE when it goes on. */
lcp_reason_t lcp_seg1_cancel_reason(const lcp_state_t *p)
{
    const lcp_world_t *w = &p->world;
    const lcp_config_t *cfg = &p->cfg;
    const lcp_request_t *rq = &w->in->request;
    if (!w->request_ok || rq->direction != p->fsm.side) {
        return LCP_REASON_CANCEL_WITHDRAWN;
    }
    if (!w->host_ok || !w->lane_ok || !w->objects_ok) {
        return LCP_REASON_CANCEL_INPUT;
    }
    lcp_real_t t_in = (lcp_real_t)(w->now_us - p->fsm.seg_start_us) * LCP_R(1e-6);
    lcp_real_t need_m = w->v_mps * cfg->lat_t_min_s + cfg->d_min_m;
    int too_late = rq->has_end && (rq->dist_to_end_m < need_m ||
                                   (rq->time_to_end_s > LCP_R(0.0) && rq->time_to_end_s < cfg->lat_t_min_s));
    if (!lcp_world_has_lane(w, p->fsm.side)) {
        return LCP_REASON_CANCEL_NO_GAP;
    }
    /* A mandatory change has no time-out, and an own lane that ends is never too late:
     * the host stops before the end (control) and keeps looking for a gap. */
    if (rq->mandatory && rq->lane_ends) {
        return LCP_REASON_IDLE;
    }
    if ((t_in > cfg->max_behaviour_s && !rq->mandatory) || too_late) {
        return LCP_REASON_CANCEL_NO_GAP;
    }
    return LCP_REASON_IDLE;
}

/* Commit the change-now plan and enter segment 2. */
void lcp_seg1_start_motion(lcp_state_t *p, int tgt, const lcp_lat_result_t *lat)
{
    const lcp_world_t *w = &p->world;
    p->seg1.gap = LCP_GAP_BESIDE;
    if (lat->leader_index >= 0) {
        p->seg1.gap_leader_id = w->preds[lat->leader_index].id;
    }
    if (lat->follower_index >= 0) {
        p->seg1.gap_follower_id = w->preds[lat->follower_index].id;
    }
    lcp_change_commit(p, &lat->traj, lat->T_s);
    p->seg2.plan.origin_d_road_m = w->lane_d_road_m;
    p->seg2.plan.target_d_road_m = w->lane_d_road_m + (lcp_real_t)tgt * w->in->host.lane_width_m;
    const lcp_request_t *rq = &w->in->request;
    p->seg2.plan.origin_end_s_road_m =
        w->request_ok && rq->has_end && rq->lane_ends ? w->host_s_road_m + rq->dist_to_end_m : LCP_FAR_M;
    p->seg2.plan.origin_end_d_road_m = w->lane_d_road_m;
    if (lcp_fsm_set(p, LCP_SEG_MOTION, w->now_us)) {
        p->seg2.unsafe_count = 0;
        p->counters.lane_changes++;
    } else {
        lcp_fsm_safe(p, w->now_us); /* refused (counted in illegal_transitions) */
    }
}

lcp_reason_t lcp_seg1_choice_reason(lcp_behaviour_t first, lcp_behaviour_t b, const lcp_lat_result_t *lat)
{
    if (first == LCP_BEH_LANE_CHANGE && lat != NULL && !lat->found && lat->rejected_follower) {
        return LCP_REASON_FOLLOWER_BRAKE;
    }
    if (b == LCP_BEH_WAIT && first != LCP_BEH_WAIT) {
        return LCP_REASON_NO_FEASIBLE;
    }
    return b == first ? LCP_REASON_SELECTED : LCP_REASON_FALLBACK;
}

/* Segment 1 ends this tick with reason `cancel` (a CANCEL_* reason). */
void lcp_seg1_end(lcp_state_t *p, lcp_reason_t cancel, lcp_step_t *st)
{
    p->counters.cancels++;
    lcp_fsm_go(p, LCP_SEG_CANCELLED, p->world.now_us);
    lcp_fsm_end_segment(p);
    if (cancel == LCP_REASON_CANCEL_INPUT) {
        p->armed = 1; /* retry when the inputs are back */
    } else if (cancel == LCP_REASON_CANCEL_NO_GAP) {
        p->cancel_us = p->world.now_us; /* a request still held is tried again later */
        p->retry_pending = 1;
    }
    lcp_bound_init(&st->cmd, &p->cfg);
    lcp_bound_min(&st->cmd, LCP_RULE_SEGMENT_END, LCP_R(0.0)); /* the segment ends: no acceleration */
    st->reason = cancel;
}
