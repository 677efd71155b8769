/* SPDX-License-Identifier: Apache-2.0 */
/* The bounds of the longitudinal command in segment 2 and in a return, as one table
 * (lcp_rules.h), folded as the minimum over the active ones (rules/bound.h). */
#include "rules/rules.h"

#include "math/real.h"
#include <stddef.h>

#include "control/control.h"
#include "util.h"

/* Look-ahead of the acceleration command (actuator lag). */

typedef struct {
    const lcp_state_t *p;
    const lcp_seg2_view_t *v;
    lcp_real_t law_mps2;       /* the following law in the lane the plan goes to */
    int capped;                /* ... asks for more braking than NEW_LEADER_CAP allows */
} seg2_eval_t;

/* The committed speed profile at the look-ahead (0 once it has ended). */
static lcp_real_t rule_motion_plan(const seg2_eval_t *e)
{
    const lcp_host_traj_t *pl = &e->p->seg2.plan.traj;
    lcp_poly_t a;
    lcp_poly_deriv(&pl->lon, &a);
    lcp_poly_deriv(&a, &a);
    lcp_real_t t = e->v->t_s;
    return t + e->p->cfg.cmd_look_s < pl->lon_T_s ? lcp_poly_eval(&a, t + e->p->cfg.cmd_look_s) : LCP_R(0.0);
}

static lcp_real_t rule_target_leader(const seg2_eval_t *e)
{
    return e->capped ? LCP_NO_LIMIT_MPS2 : e->law_mps2;
}

/* Before the crossing, behind a new leader that is not braking, the host brakes at most
 * as its start check bounded it (lcp_change_leader_brake_max): braking harder there
 * slows it in front of its new follower; the motion's own check still judges every
 * tick. Regression: test_decisions test_motion_brakes_behind_a_steady_new_leader_as_checked. */
static lcp_real_t rule_new_leader_cap(const seg2_eval_t *e)
{
    return e->capped ? -lcp_change_leader_brake_max(e->p) : LCP_NO_LIMIT_MPS2;
}

/* The lane it leaves is led by the body in it now (or in the host's corridor): one
 * predicted to enter it later - a neighbour moving over into the lane the host
 * vacates - arrives after the host has gone (the motion's check judges that path).
 * Only keep clear of it (a short time gap), not slow down to it: a change that brakes
 * for the old leader is not the change its checks judged. */
static lcp_real_t rule_leaving_leader(const seg2_eval_t *e)
{
    const lcp_world_t *w = &e->p->world;
    if (e->v->lane_goal == 0) {
        return LCP_NO_LIMIT_MPS2;
    }
    lcp_real_t gap;
    lcp_real_t vl;
    int li = lcp_world_leader_now(w, 0, &gap, &vl);
    if (li < 0) {
        return LCP_NO_LIMIT_MPS2;
    }
    return lcp_ctrl_follow_accel_tg(&e->p->cfg, e->p->cfg.leaving_time_gap_s, w->v_mps, gap, vl, w->preds[li].a_mps2,
                                    e->p->cfg.v_max_mps);
}

static lcp_real_t rule_hold_brake(const seg2_eval_t *e)
{
    return e->v->brake || e->p->seg2.hold_brake ? -e->p->cfg.input_loss_decel_mps2 : LCP_NO_LIMIT_MPS2;
}

typedef struct {
    lcp_rule_t id;
    lcp_real_t (*bound)(const seg2_eval_t *e);
} seg2_rule_t;

/* The rule set of segment 2's command, in the order the bounds are folded. */
static const seg2_rule_t k_seg2_rules[] = {
    {LCP_RULE_MOTION_PLAN, rule_motion_plan},       {LCP_RULE_TARGET_LEADER, rule_target_leader},
    {LCP_RULE_NEW_LEADER_CAP, rule_new_leader_cap}, {LCP_RULE_LEAVING_LEADER, rule_leaving_leader},
    {LCP_RULE_HOLD_BRAKE, rule_hold_brake},
};

void lcp_seg2_command(const lcp_state_t *p, const lcp_seg2_view_t *v, lcp_bound_t *cmd)
{
    const lcp_world_t *w = &p->world;
    seg2_eval_t e;
    e.p = p;
    e.v = v;
    /* A change keeps the gap its check judged behind the new leader (leader_time_gap_s),
     * before the crossing and after it; the lane law re-opens it to time_gap_s once the
     * change is complete, gently (planner.c, cfg.gap_relax_s). A return keeps its lane's law. */
    lcp_real_t tg = v->lane_goal != 0 || p->fsm.segment == LCP_SEG_MOTION ? p->cfg.leader_time_gap_s
                                                                          : p->world.lane_time_gap_s;
    e.law_mps2 = lcp_rules_follow_accel_tg(w, v->lane_goal, v->lane_goal, p->cfg.v_max_mps, tg);
    e.capped = 0;
    if (p->fsm.segment == LCP_SEG_MOTION && v->lane_goal != 0 && (p->cfg.rules_disabled & LCP_RULE_BIT(LCP_RULE_NEW_LEADER_CAP)) == 0u) {
        lcp_real_t gl;
        lcp_real_t vl;
        int ti = lcp_world_leader(w, v->lane_goal, &gl, &vl);
        e.capped = ti >= 0 && w->preds[ti].a_mps2 >= -p->cfg.leader_steady_decel_mps2 &&
                   e.law_mps2 < -lcp_change_leader_brake_max(p);
    }
    lcp_bound_init(cmd, &p->cfg);
    for (unsigned i = 0; i < sizeof k_seg2_rules / sizeof k_seg2_rules[0]; ++i) {
        lcp_bound_min(cmd, k_seg2_rules[i].id, k_seg2_rules[i].bound(&e));
    }
    if (v->lane_goal == 0) {
        lcp_bound_attribute_yield(w, cmd);
    }
}
