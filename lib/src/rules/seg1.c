/* SPDX-License-Identifier: Apache-2.0 */
/* The bounds of segment 1's longitudinal command as one table (lcp_rules.h): each rule
 * a predicate over the world and the behaviour in effect, folded into the command as the
 * minimum over the active ones (rules/bound.h). */
#include "rules/rules.h"

#include "math/real.h"
#include <stddef.h>

#include "control/control.h"
#include "util.h"

/* What the rules of one tick read: the view the behaviour step gives, and the laws that
 * more than one rule needs (each computed once, and only when a rule reads it). */
typedef struct {
    const lcp_state_t *p;
    const lcp_seg1_view_t *v;
    int move;                  /* accelerate or decelerate (a segment-1 plan) */
    lcp_real_t lane_mps2;      /* the lane's own law at v_set (pacing, or no move) */
    lcp_real_t own_mps2;       /* the own-lane leader at own_leader_time_gap_s, v_max */
    int gap_pos;               /* the wait's gap-position law applies ... */
    lcp_real_t gap_pos_mps2;   /* ... with this acceleration */
    int flow_up;               /* the wait's flow-up law asks for more than the lane's law ... */
    lcp_real_t flow_up_mps2;   /* ... with this acceleration (before the own leader's cap) */
} seg1_eval_t;

lcp_real_t lcp_own_leader_time_gap_s(const lcp_state_t *p)
{
    return p->world.in->request.mandatory ? p->cfg.time_gap_s : p->cfg.leader_time_gap_s;
}

/* Waiting in a mandatory change: a host faster than the target lane's flow (its leader
 * within cfg.flow_look_m) passes every gap at the speed difference and then needs to
 * brake behind the new leader that the start check bounds; a driver who must merge
 * slows to the flow first. The gentle deceleration toward that speed, or no limit
 * (discretionary changes keep the paper's wait: keep speed). Regression:
 * tools/scenarios/lane_end_no_gap.yaml; test_decisions test_mandatory_wait_slows_to_the_target_flow. */
static lcp_real_t flow_match_accel(const lcp_state_t *p, int tgt)
{
    const lcp_world_t *w = &p->world;
    const lcp_request_t *rq = &w->in->request;
    lcp_real_t gap;
    lcp_real_t vl;
    if (!w->request_ok || !rq->mandatory || !rq->has_end || lcp_world_leader(w, tgt, &gap, &vl) < 0 ||
        gap > p->cfg.flow_look_m || vl >= w->v_mps) {
        return LCP_NO_LIMIT_MPS2;
    }
    return lcp_fmax(-p->cfg.flow_match_accel_mps2, p->cfg.flow_match_gain_per_s * (vl - w->v_mps));
}

/* A mandatory accelerate toward a gap whose leader is slower than the host: the plan's
 * end state sits in the gap, but at its own speed the host would run into that leader's
 * place, and every gap of the lane after it passes at the speed difference. The gap's
 * leader is followed as from the target lane (the following law at leader_time_gap_s,
 * the gap the change keeps), braking at most cfg.flow_match_accel_mps2. No limit
 * otherwise. Regression: tools/scenarios/rule_gap_leader.yaml; test_decisions
 * test_mandatory_accelerate_follows_its_gaps_leader. */
static lcp_real_t gap_leader_accel(const lcp_state_t *p, const lcp_prediction_t *L)
{
    const lcp_world_t *w = &p->world;
    if (!w->request_ok || !w->in->request.mandatory || L == NULL || L->v0_mps >= w->v_mps) {
        return LCP_NO_LIMIT_MPS2;
    }
    lcp_real_t gap_m = L->s0_m - LCP_R(0.5) * (p->cfg.host_length_m + L->length_m);
    lcp_real_t a = lcp_ctrl_follow_accel_tg(&p->cfg, p->cfg.leader_time_gap_s, w->v_mps, gap_m, L->v0_mps,
                                            L->a_mps2, p->cfg.v_max_mps);
    return lcp_fmax(-p->cfg.flow_match_accel_mps2, a);
}

/* ---- the rules: each returns its bound, or LCP_NO_LIMIT_MPS2 when it is not active - */

static lcp_real_t rule_paced_pass(const seg1_eval_t *e)
{
    return e->v->pacing ? e->v->a_pass_mps2 : LCP_NO_LIMIT_MPS2;
}

static lcp_real_t rule_behaviour_plan(const seg1_eval_t *e)
{
    return !e->v->pacing && e->move ? e->v->a_plan_mps2 : LCP_NO_LIMIT_MPS2;
}

/* The lane's own law yields to a move's plan, to the gap position and to a flow-up that
 * asks for more (those are capped by the own leader instead). */
static lcp_real_t rule_lane_law(const seg1_eval_t *e)
{
    int yields = !e->v->pacing && (e->move || e->gap_pos || e->flow_up);
    return yields ? LCP_NO_LIMIT_MPS2 : e->lane_mps2;
}

static lcp_real_t rule_gap_position(const seg1_eval_t *e)
{
    return !e->v->pacing && e->gap_pos ? e->gap_pos_mps2 : LCP_NO_LIMIT_MPS2;
}

static lcp_real_t rule_flow_up(const seg1_eval_t *e)
{
    return !e->v->pacing && e->flow_up ? e->flow_up_mps2 : LCP_NO_LIMIT_MPS2;
}

static lcp_real_t rule_own_leader(const seg1_eval_t *e)
{
    int on = !e->v->pacing && (e->move || e->gap_pos || e->flow_up);
    return on ? e->own_mps2 : LCP_NO_LIMIT_MPS2;
}

static lcp_real_t rule_gap_leader(const seg1_eval_t *e)
{
    int on = !e->v->pacing && e->v->behaviour == LCP_BEH_ACCELERATE;
    return on ? gap_leader_accel(e->p, e->v->leader) : LCP_NO_LIMIT_MPS2;
}

static lcp_real_t rule_flow_match(const seg1_eval_t *e)
{
    return !e->v->pacing && !e->move ? flow_match_accel(e->p, e->v->tgt) : LCP_NO_LIMIT_MPS2;
}

typedef struct {
    lcp_rule_t id;
    lcp_real_t (*bound)(const seg1_eval_t *e);
} seg1_rule_t;

/* The rule set of segment 1's command, in the order the bounds are folded. */
static const seg1_rule_t k_seg1_rules[] = {
    {LCP_RULE_PACED_PASS, rule_paced_pass},   {LCP_RULE_BEHAVIOUR_PLAN, rule_behaviour_plan},
    {LCP_RULE_LANE_LAW, rule_lane_law},       {LCP_RULE_GAP_POSITION, rule_gap_position},
    {LCP_RULE_FLOW_UP, rule_flow_up},         {LCP_RULE_OWN_LEADER, rule_own_leader},
    {LCP_RULE_GAP_LEADER, rule_gap_leader},   {LCP_RULE_FLOW_MATCH, rule_flow_match},
};

static int enabled(const lcp_state_t *p, lcp_rule_t r)
{
    return (p->cfg.rules_disabled & LCP_RULE_BIT(r)) == 0u;
}

/* The laws the rules share, each computed once and only when a rule reads it. */
static void prepare(const lcp_state_t *p, const lcp_seg1_view_t *v, seg1_eval_t *e)
{
    const lcp_world_t *w = &p->world;
    e->p = p;
    e->v = v;
    e->move = v->behaviour == LCP_BEH_ACCELERATE || v->behaviour == LCP_BEH_DECELERATE;
    e->lane_mps2 = LCP_NO_LIMIT_MPS2;
    e->own_mps2 = LCP_NO_LIMIT_MPS2;
    e->gap_pos = 0;
    e->flow_up = 0;
    if (v->pacing || !e->move) {
        e->lane_mps2 = lcp_rules_follow_accel(w, 0, 0, p->cfg.v_set_mps);
    }
    if (v->pacing) {
        return;
    }
    int wait = v->behaviour == LCP_BEH_WAIT;
    e->gap_pos = wait && enabled(p, LCP_RULE_GAP_POSITION) &&
                 lcp_gap_position_accel(p, v->leader, v->follower, &e->gap_pos_mps2);
    lcp_real_t a_up = LCP_R(0.0);
    int up = wait && !e->gap_pos && enabled(p, LCP_RULE_FLOW_UP) &&
             lcp_flow_up_accel(p, v->leader, v->follower, &a_up);
    if (e->move || e->gap_pos || up) {
        /* The plan may leave v_set on purpose; only the own-lane leader limits it. */
        e->own_mps2 = lcp_rules_follow_accel_tg(w, 0, 0, p->cfg.v_max_mps, lcp_own_leader_time_gap_s(p));
    }
    /* The flow-up law applies where it asks for more than the lane's own law. */
    if (up && lcp_fmin(a_up, e->own_mps2) > e->lane_mps2) {
        e->flow_up = 1;
        e->flow_up_mps2 = a_up;
    }
}

void lcp_seg1_command(const lcp_state_t *p, const lcp_seg1_view_t *v, lcp_bound_t *cmd)
{
    seg1_eval_t e;
    prepare(p, v, &e);
    lcp_bound_init(cmd, &p->cfg);
    for (unsigned i = 0; i < sizeof k_seg1_rules / sizeof k_seg1_rules[0]; ++i) {
        lcp_bound_min(cmd, k_seg1_rules[i].id, k_seg1_rules[i].bound(&e));
    }
    lcp_bound_attribute_yield(&p->world, cmd);
}
