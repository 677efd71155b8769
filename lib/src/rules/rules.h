/* SPDX-License-Identifier: Apache-2.0 */
/* The decision layer's rule sets (lcp_rules.h): segment 1's command (rules/seg1.c, the
 * wait's placement laws in rules/wait.c) and segment 2's (rules/seg2.c). Not installed. */
#ifndef LCP_RULES_RULES_H
#define LCP_RULES_RULES_H

#include "lcp/lcp_real.h"

#include "planner_state.h"
#include "rules/bound.h"
#include "rules/follow.h"

/** What segment 1's rules read besides the world: the behaviour in effect and its gap. */
typedef struct {
    lcp_behaviour_t behaviour;        /* the behaviour in effect this tick */
    int tgt;                          /* target lane, relative (+1 left, -1 right) */
    const lcp_prediction_t *leader;   /* the behaviour's gap (NULL: open end) */
    const lcp_prediction_t *follower;
    lcp_real_t a_plan_mps2;           /* accelerate / decelerate: its plan at the look-ahead */
    int pacing;                       /* a target-lane car that keeps pace is let pass ... */
    lcp_real_t a_pass_mps2;           /* ... with this acceleration (segments/paced.c) */
} lcp_seg1_view_t;

/** Segment 1's command: the minimum over the bounds of its active rules (rules/seg1.c:
 *  PACED_PASS, BEHAVIOUR_PLAN, LANE_LAW, GAP_POSITION, FLOW_UP, OWN_LEADER, GAP_LEADER,
 *  FLOW_MATCH), and the rule that set it. Cost O(objects). */
void lcp_seg1_command(const lcp_state_t *p, const lcp_seg1_view_t *v, lcp_bound_t *cmd);

/** What segment 2's rules read besides the world and the committed plan. */
typedef struct {
    lcp_real_t t_s;                   /* time on the committed plan */
    int lane_goal;                    /* lane the plan goes to, relative to the host's now */
    int brake;                        /* inputs lost or no safe option: brake */
} lcp_seg2_view_t;

/** Segment 2's (and a return's) command: MOTION_PLAN, TARGET_LEADER, NEW_LEADER_CAP,
 *  LEAVING_LEADER, HOLD_BRAKE (rules/seg2.c). Cost O(objects). */
void lcp_seg2_command(const lcp_state_t *p, const lcp_seg2_view_t *v, lcp_bound_t *cmd);

/** The time gap segment 1 keeps to the own lane's leader while it moves the host for a
 *  gap: a discretionary change closes up to the gap the change itself keeps behind a
 *  leader (leader_time_gap_s), so the gap in front of a car just behind the host's rear
 *  is in reach; a mandatory one keeps the cruise gap (time_gap_s) and slows to the
 *  target lane's flow instead. Cost O(1). */
lcp_real_t lcp_own_leader_time_gap_s(const lcp_state_t *p);

/** The wait beside a gap that moves at about the host's speed (within
 *  cfg.gap_pos_dv_max_mps): nothing brings that gap to the host, so it moves gently to
 *  the place that splits the room as the start check needs it (in a wide discretionary
 *  gap only as far as it is short of the follower's or the leader's share). A mandatory
 *  change keeps to gaps with a leader and at most cfg.gap_pos_room_m (it slows to the
 *  flow and drops back instead). 1 and *a_mps2 when it applies; 0 with no follower
 *  beside, a gap much faster or slower, or one too small for the two time gaps.
 *  Regression: tools/scenarios/rule_gap_position.yaml. Cost O(objects). */
int lcp_gap_position_accel(const lcp_state_t *p, const lcp_prediction_t *L, const lcp_prediction_t *F,
                           lcp_real_t *a_mps2);

/** The discretionary wait beside a faster target lane: the host matches the speed of
 *  the car it is to change in front of (at most v_set, gain cfg.flow_match_gain_per_s, at
 *  most cfg.flow_match_accel_mps2), once that car is far enough back for the start and
 *  the gap's leader is no longer beside the host. 1 and *a_mps2 (before the own
 *  leader's cap) when it applies; 0 for a mandatory change, no follower, not in the gap
 *  or a target lane not faster. Regression: tools/scenarios/rule_flow_up.yaml.
 *  Cost O(1). */
int lcp_flow_up_accel(const lcp_state_t *p, const lcp_prediction_t *L, const lcp_prediction_t *F, lcp_real_t *a_mps2);

/** A lane-0 law (LANE_LAW, OWN_LEADER, TARGET_LEADER toward the host's lane) that is bound
 *  by the yield to a car beside moving in (lcp_rules_yield_accel) reports YIELD. */
static inline void lcp_bound_attribute_yield(const lcp_world_t *w, lcp_bound_t *cmd)
{
    if ((cmd->rule == LCP_RULE_LANE_LAW || cmd->rule == LCP_RULE_OWN_LEADER || cmd->rule == LCP_RULE_TARGET_LEADER) &&
        cmd->a_mps2 == lcp_rules_yield_accel(w)) {
        cmd->rule = LCP_RULE_YIELD;
    }
}

#endif /* LCP_RULES_RULES_H */
