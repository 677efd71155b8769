/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 1, the behaviour segment: wait, accelerate or decelerate for a gap, then start
 * the lateral motion when the change is feasible (paper sec. III). */
#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "decide/behaviour.h"
#include "plan/longitudinal.h"
#include "planner_state.h"
#include "rules/rules.h"
#include "util.h"

/* Plans of one tick, computed lazily: a behaviour's plan only when the choice reaches it. */
typedef struct {
    lcp_lat_result_t lat;                   /* change now (segment 2 from here) */
    int lat_done;
    lcp_lon_result_t lon[LCP_BEHAVIOURS];   /* accelerate / decelerate toward their gap */
    uint8_t lon_done;
    const lcp_prediction_t *gl[LCP_BEHAVIOURS];
    const lcp_prediction_t *gf[LCP_BEHAVIOURS];
    lcp_gap_t gaps[LCP_BEHAVIOURS];
    int keep_plan;                          /* follow the last accelerate / decelerate plan */
} seg1_options_t;

void lcp_seg1_reset(lcp_seg1_state_t *s)
{
    s->have_lon_plan = 0;
    s->confirm_count = 0;
    s->pending_count = 0;
}

/* Segment 2 from the current state into the target lane, fully checked, start margin. */
static void plan_change_now(lcp_state_t *p, int tgt, seg1_options_t *o)
{
    const lcp_world_t *w = &p->world;
    /* The start margin shrinks with the urgency of a mandatory change (the collision
     * check with its footprint margins stays whole: the safety bound). */
    lcp_change_plan(p, w->d_m, w->vd_mps, LCP_R(0.0), (lcp_real_t)tgt * w->in->host.lane_width_m, tgt, p->cfg.lat_t_min_s,
                    p->cfg.lat_t_max_s, LCP_CHECK_START, &o->lat);
    p->seg1.lc_feasible_prev = (uint8_t)(o->lat.found != 0);
    o->lat_done = 1;
}

/* Segment-1 plan for accelerate or decelerate toward its gap. */
static void plan_adjust(lcp_state_t *p, int tgt, lcp_behaviour_t b, seg1_options_t *o)
{
    const lcp_config_t *cfg = &p->cfg;
    const lcp_world_t *w = &p->world;
    o->gaps[b] = lcp_world_gap_paced(w, tgt, b, p->pace.has_paced, p->pace.paced_id, &o->gl[b], &o->gf[b]);
    lcp_lon_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.v0_mps = w->v_mps;
    pb.a0_mps2 = lcp_change_plan_a0(p);
    pb.dv_sign = b == LCP_BEH_ACCELERATE ? 1 : -1;
    const lcp_prediction_t *ref = b == LCP_BEH_ACCELERATE ? o->gf[b] : o->gl[b];
    if (ref != NULL) {
        pb.ref.kind = b == LCP_BEH_ACCELERATE ? -1 : 1;
        pb.ref.s0_m = ref->s0_m;
        pb.ref.v0_mps = ref->v0_mps;
        pb.ref.a_mps2 = ref->a_mps2;
        pb.ref.half_lengths_m = LCP_R(0.5) * (cfg->host_length_m + ref->length_m);
    }
    pb.gap_leader = o->gl[b];
    pb.gap_follower = o->gf[b];
    pb.scene = &p->world.scene;
    pb.own_lane_mask = lcp_world_lane_mask(w, 0, 0);
    pb.lat_d_m = w->d_m;
    /* A behaviour entered must be able to last its dwell: a new accelerate / decelerate
     * takes only plans that outlast behaviour_dwell_s (plus the rest it keeps them for),
     * so it is not left again after a 1 s plan ends; a running one takes any. */
    if (b != p->seg1.behaviour) {
        pb.t_min_s = cfg->behaviour_dwell_s + cfg->keep_plan_min_s;
    } else {
        /* A running one within its dwell: plans that last to the dwell's end (a stopping
         * plan at a crawl would otherwise end, and the behaviour with it, within it). */
        lcp_real_t left_s = cfg->behaviour_dwell_s - (lcp_real_t)(w->now_us - p->seg1.behaviour_since_us) * LCP_R(1e-6);
        pb.t_min_s = left_s > LCP_R(0.0) ? left_s + cfg->keep_plan_min_s : LCP_R(0.0);
    }
    /* A discretionary move is a comfort manoeuvre: it brakes at most as hard as the
     * envelope lets it accelerate (the cheapest profile of eq. 5 that drops back behind a
     * car beside took -3.5 m/s^2 in traffic); a mandatory one may use the envelope. */
    if (!w->in->request.mandatory) {
        pb.a_floor_mps2 = -cfg->a_max_mps2;
    }
    if (lcp_lon_plan(cfg, &pb, (int)cfg->full_enumeration, &o->lon[b]) != LCP_OK) {
        p->counters.plan_errors++;
        o->lon[b].found = 0;
    }
    o->lon_done |= LCP_BEH_BIT(b);
}

/* The wait in effect has lasted wait_patience_s and the change has not started. The
 * paper's wait keeps speed until a gap comes by; beside a target-lane car that keeps
 * pace with the host (one that will not pass on the right, say, or follows its own
 * leader at the host's speed) none ever does, however long the classifier prefers it.
 * A driver who has waited that long makes room instead: accelerate or decelerate, if
 * one is allowed and feasible. */
static int wait_expired(const lcp_state_t *p)
{
    if (p->cfg.wait_patience_s <= LCP_R(0.0) || p->seg1.behaviour != LCP_BEH_WAIT) {
        return 0;
    }
    return (lcp_real_t)(p->world.now_us - p->seg1.behaviour_since_us) * LCP_R(1e-6) >= p->cfg.wait_patience_s;
}

/* The classifier's order (restricted to the category), each behaviour checked for
 * feasibility only when reached: the first feasible one is chosen; wait is always
 * feasible, and once it has expired (wait_expired) it comes last. With full_enumeration
 * every plan is computed (the benchmark baseline); the choice is the same. */
static lcp_behaviour_t choose(lcp_state_t *p, int tgt, uint8_t allowed, const lcp_real_t scores[LCP_BEHAVIOURS],
                              seg1_options_t *o)
{
    if (p->cfg.full_enumeration != 0u) {
        plan_change_now(p, tgt, o);
        for (unsigned b = LCP_BEH_ACCELERATE; b <= LCP_BEH_DECELERATE; ++b) {
            plan_adjust(p, tgt, (lcp_behaviour_t)b, o);
        }
    }
    uint8_t excluded = 0;
    lcp_behaviour_t b = LCP_BEH_WAIT;
    const int patience_over = wait_expired(p);
    for (unsigned round = 0; round < LCP_BEHAVIOURS; ++round) {
        lcp_behaviour_t cand = lcp_behaviour_select(scores, allowed, excluded);
        if (cand == LCP_BEH_WAIT && patience_over) {
            excluded |= LCP_BEH_BIT(cand); /* the fallback, after the moves */
            continue;
        }
        if (cand == LCP_BEH_NONE || cand == LCP_BEH_WAIT) {
            break;
        }
        if (cand == LCP_BEH_LANE_CHANGE) {
            if (!o->lat_done) {
                plan_change_now(p, tgt, o);
            }
            if (o->lat.found) {
                b = cand;
                break;
            }
        } else {
            if (!(o->lon_done & LCP_BEH_BIT(cand))) {
                plan_adjust(p, tgt, cand, o);
            }
            if (o->lon[cand].found) {
                b = cand;
                break;
            }
        }
        excluded |= LCP_BEH_BIT(cand);
    }
    /* Accelerate and decelerate end in a change: check it each tick so it starts as soon
     * as it is feasible. */
    if ((b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) && (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) &&
        !o->lat_done) {
        plan_change_now(p, tgt, o);
    }
    return b;
}

/* Whether behaviour b has a feasible plan this tick (computing it if needed). */
static int feasible_now(lcp_state_t *p, int tgt, lcp_behaviour_t b, seg1_options_t *o)
{
    if (b == LCP_BEH_WAIT) {
        return 1;
    }
    if (b == LCP_BEH_LANE_CHANGE) {
        if (!o->lat_done) {
            plan_change_now(p, tgt, o);
        }
        return o->lat.found != 0;
    }
    if (!(o->lon_done & LCP_BEH_BIT(b))) {
        plan_adjust(p, tgt, b, o);
    }
    return o->lon[b].found != 0;
}

/* An accelerate / decelerate just entered goes on along the plan it committed to (the
 * own-lane leader still caps it) until the dwell is over, rather than being left the
 * tick after its plan turns infeasible: a behaviour lasts long enough to act. */
static int keeps_plan(const lcp_state_t *p)
{
    lcp_real_t dwell_s = (lcp_real_t)(p->world.now_us - p->seg1.behaviour_since_us) * LCP_R(1e-6);
    lcp_real_t rest_s = p->seg1.lon_T_s - (lcp_real_t)(p->world.now_us - p->seg1.lon_t0_us) * LCP_R(1e-6);
    return (p->seg1.behaviour == LCP_BEH_ACCELERATE || p->seg1.behaviour == LCP_BEH_DECELERATE) && p->seg1.have_lon_plan &&
           dwell_s < p->cfg.behaviour_dwell_s && rest_s > p->cfg.keep_plan_min_s;
}

/* Stable choice: the behaviour of the last tick is kept, while it is allowed and
 * feasible, unless the new one wins by behaviour_hysteresis in score (or replaces a wait
 * that has expired) and the last switch is behaviour_dwell_s old. Starting the change
 * (lane change feasible) is not held back: a gap is taken when it is there. */
static lcp_behaviour_t hold_behaviour(lcp_state_t *p, int tgt, uint8_t allowed, const lcp_real_t scores[LCP_BEHAVIOURS],
                                      lcp_behaviour_t b, seg1_options_t *o)
{
    lcp_behaviour_t prev = p->seg1.behaviour;
    if (b == prev || b == LCP_BEH_LANE_CHANGE || (unsigned)prev >= (unsigned)LCP_BEH_NONE ||
        prev == LCP_BEH_LANE_CHANGE) {
        return b;
    }
    if (!(allowed & LCP_BEH_BIT(prev))) {
        /* The state's cells changed under it (a car crossing a cell edge): the table's
         * rule is a decision, not a safety bound - the committed longitudinal plan in the
         * own lane (capped by its leader) goes on for the dwell. */
        if (keeps_plan(p)) {
            o->keep_plan = 1;
            o->gaps[prev] = lcp_world_gap_paced(&p->world, tgt, prev, p->pace.has_paced, p->pace.paced_id, &o->gl[prev],
                                                &o->gf[prev]); /* for the report */
            return prev;
        }
        return b;
    }
    lcp_real_t dwell_s = (lcp_real_t)(p->world.now_us - p->seg1.behaviour_since_us) * LCP_R(1e-6);
    if (!feasible_now(p, tgt, prev, o)) {
        p->seg1.pending_count = 0;
        if (keeps_plan(p)) {
            o->keep_plan = 1;
            return prev;
        }
        return b; /* forced: the last behaviour has no feasible plan any more */
    }
    int better = scores[b] - scores[prev] > p->cfg.behaviour_hysteresis || (b != LCP_BEH_WAIT && wait_expired(p));
    int wins = better && dwell_s >= p->cfg.behaviour_dwell_s;
    if (!wins) {
        p->seg1.pending_count = 0;
        return prev;
    }
    /* A voluntary switch must be the choice (allowed, feasible, better) for
     * cfg.behaviour_confirm_s in a row: a plan that is feasible for one tick only would
     * otherwise be entered and left again at once. */
    if (p->seg1.pending_behaviour != b) {
        p->seg1.pending_behaviour = b;
        p->seg1.pending_count = 0;
    }
    if (++p->seg1.pending_count < lcp_ticks(p->cfg.behaviour_confirm_s, p->cfg.tick_s)) {
        return prev;
    }
    p->seg1.pending_count = 0;
    return b;
}

/* The plan a move (accelerate / decelerate) follows from this tick: the one kept from
 * the last tick, shifted to now, or the one chosen now; its acceleration at the
 * look-ahead. */
static lcp_real_t commit_move_plan(lcp_state_t *p, lcp_behaviour_t b, const seg1_options_t *o)
{
    const lcp_world_t *w = &p->world;
    if (o->keep_plan) {
        lcp_real_t el = (lcp_real_t)(w->now_us - p->seg1.lon_t0_us) * LCP_R(1e-6);
        lcp_poly_t shifted;
        lcp_poly_shift(&p->seg1.lon_plan, el, &shifted);
        shifted.c[0] = LCP_R(0.0);
        p->seg1.lon_plan = shifted;
        p->seg1.lon_T_s -= el;
    } else {
        p->seg1.lon_plan = o->lon[b].s;
        p->seg1.lon_T_s = o->lon[b].T_s;
    }
    p->seg1.lon_t0_us = w->now_us;
    p->seg1.t_behaviour_s = p->seg1.lon_T_s;
    p->seg1.have_lon_plan = 1;
    lcp_poly_t a;
    lcp_poly_deriv(&p->seg1.lon_plan, &a);
    lcp_poly_deriv(&a, &a);
    return lcp_poly_eval(&a, lcp_fmin(p->cfg.cmd_look_s, p->seg1.lon_T_s));
}

/* Gap report and the longitudinal command of segment 1 (the rule set of rules/seg1.c). */
static void command(lcp_state_t *p, int tgt, lcp_behaviour_t b, const seg1_options_t *o, lcp_bound_t *cmd)
{
    const lcp_world_t *w = &p->world;
    lcp_seg1_view_t v;
    memset(&v, 0, sizeof v);
    v.behaviour = b;
    v.tgt = tgt;
    if (b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) {
        p->seg1.gap = o->gaps[b];
        v.leader = o->gl[b];
        v.follower = o->gf[b];
        v.a_plan_mps2 = commit_move_plan(p, b, o);
    } else {
        p->seg1.gap = lcp_world_gap(w, tgt, b, &v.leader, &v.follower);
        p->seg1.have_lon_plan = 0;
        p->seg1.t_behaviour_s = LCP_R(0.0);
    }
    lcp_seg1_command(p, &v, cmd);
    p->seg1.gap_leader_id = v.leader != NULL ? v.leader->id : LCP_NO_ID;
    p->seg1.gap_follower_id = v.follower != NULL ? v.follower->id : LCP_NO_ID;
    p->seg1.follower_brake_mps2 = o->lat.found ? o->lat.follower_brake_mps2 : LCP_R(0.0);
}

/* While a change-now is being confirmed (start_confirm_s), the host goes on with the
 * behaviour in effect: the change becomes the behaviour when it starts. A gap that is
 * feasible for a tick or two and then not is no behaviour switch. Regression:
 * test_decisions test_flickering_gap_is_no_behaviour_switch. */
static lcp_behaviour_t while_confirming(lcp_state_t *p, int tgt, lcp_behaviour_t b, seg1_options_t *o)
{
    if (b != LCP_BEH_LANE_CHANGE || !o->lat.found || p->seg1.behaviour == LCP_BEH_LANE_CHANGE ||
        p->seg1.confirm_count + 1u >= lcp_ticks(p->cfg.start_confirm_s, p->cfg.tick_s)) {
        return b;
    }
    if (p->seg1.behaviour == LCP_BEH_NONE || p->seg1.behaviour == LCP_BEH_WAIT) {
        return LCP_BEH_WAIT; /* entering segment 1: the paper's default until a change starts */
    }
    if (feasible_now(p, tgt, p->seg1.behaviour, o)) {
        return p->seg1.behaviour;
    }
    if (keeps_plan(p)) {
        o->keep_plan = 1;
        return p->seg1.behaviour;
    }
    return b;
}

/* The candidate counts of this tick's plans. */
static void count_candidates(const seg1_options_t *o, lcp_step_t *st)
{
    for (unsigned i = 0; i < LCP_BEHAVIOURS; ++i) {
        st->candidates = (uint16_t)(st->candidates + o->lon[i].evaluated);
        st->feasible = (uint16_t)(st->feasible + o->lon[i].feasible);
    }
    st->candidates = (uint16_t)(st->candidates + o->lat.evaluated);
    st->feasible = (uint16_t)(st->feasible + o->lat.feasible);
}

void lcp_behaviour_step(lcp_state_t *p, uint8_t allowed, const lcp_real_t scores[LCP_BEHAVIOURS], lcp_step_t *st)
{
    lcp_reason_t cancel = lcp_seg1_cancel_reason(p);
    if (cancel != LCP_REASON_IDLE) {
        lcp_seg1_end(p, cancel, st);
        return;
    }
    int tgt = lcp_side_sign(p->fsm.side);
    seg1_options_t o;
    memset(&o, 0, sizeof o);
    lcp_behaviour_t first = lcp_behaviour_select(scores, allowed, 0);
    lcp_behaviour_t b = hold_behaviour(p, tgt, allowed, scores, choose(p, tgt, allowed, scores, &o), &o);
    if ((b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) && (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) &&
        !o.lat_done) {
        plan_change_now(p, tgt, &o); /* accelerate / decelerate end in a change: checked each tick */
    }
    lcp_behaviour_t act = while_confirming(p, tgt, b, &o);
    /* A target-lane car that keeps pace just behind the host: the host lets it pass, a
     * decelerate for the gap behind it whatever the table and the classifier say (they
     * cannot know that it mirrors every gentler move; segments/paced.c). A change that is
     * feasible still starts. Decided before the switch is stamped: the dwell it keeps is
     * that of the behaviour in effect until now. */
    const lcp_prediction_t *paced = NULL;
    lcp_real_t a_pass = LCP_NO_LIMIT_MPS2;
    int pacing = b != LCP_BEH_LANE_CHANGE && lcp_paced_step(p, tgt, &paced, &a_pass);
    if (pacing) {
        act = LCP_BEH_DECELERATE;
    }
    if (act != p->seg1.behaviour) {
        p->seg1.behaviour_since_us = p->world.now_us;
    }
    count_candidates(&o, st);
    p->seg1.behaviour = act;
    lcp_reason_t reason = lcp_seg1_choice_reason(first, b, o.lat_done ? &o.lat : NULL);
    if (pacing) {
        lcp_paced_command(p, tgt, act, paced, a_pass, &st->cmd);
        reason = LCP_REASON_PACED_FOLLOWER;
    } else {
        command(p, tgt, act, &o, &st->cmd);
    }
    st->d_ref_preview_m = LCP_R(0.0);
    st->check = o.lat_done ? o.lat.veto : LCP_VETO_NONE;

    /* Start segment 2 when allowed, feasible, not preferring to wait: confirmed N ticks. */
    int start = (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) && o.lat.found && b != LCP_BEH_WAIT;
    if (!start) {
        p->seg1.confirm_count = 0;
    } else if (++p->seg1.confirm_count < lcp_ticks(p->cfg.start_confirm_s, p->cfg.tick_s)) {
        reason = LCP_REASON_GAP_CONFIRMING;
    } else {
        if (p->seg1.behaviour != b) {
            p->seg1.behaviour = b; /* the behaviour that starts the change (lane change, or the move that made room) */
            p->seg1.behaviour_since_us = p->world.now_us;
        }
        lcp_seg1_start_motion(p, tgt, &o.lat);
        reason = LCP_REASON_MOTION_STARTED;
    }
    st->reason = reason;
}
