/* SPDX-License-Identifier: Apache-2.0 */
/* The planner tick, one pass: sanitise -> world -> grid/state/pattern -> segment step
 * (state machine) -> guards -> control and envelope -> outputs. */
#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "control/control.h"
#include "decide/behaviour.h"
#include "decide/grid.h"
#include "decide/pattern.h"
#include "planner_state.h"
#include "rules/rules.h"
#include "util.h"

_Static_assert(sizeof(lcp_state_t) <= sizeof(lcp_planner_t), "LCP_PLANNER_STORAGE_BYTES is too small");
_Static_assert(_Alignof(lcp_state_t) <= _Alignof(lcp_planner_t), "lcp_planner_t is not aligned enough");

static lcp_state_t *state_of(lcp_planner_t *planner)
{
    return (lcp_state_t *)(void *)planner;
}

lcp_err_t lcp_planner_init(lcp_planner_t *planner, const lcp_config_t *cfg)
{
    if (planner == NULL || cfg == NULL) {
        return LCP_ERR_NULL;
    }
    lcp_err_t err = lcp_config_validate(cfg, NULL);
    memset(planner, 0, sizeof *planner);
    if (err != LCP_OK) {
        return err;
    }
    lcp_state_t *p = state_of(planner);
    p->cfg = *cfg;
    p->magic = LCP_PLANNER_MAGIC;
    p->armed = 1;
    p->fsm.segment = LCP_SEG_IDLE;
    p->seg1.behaviour = LCP_BEH_NONE;
    p->seg1.gap_leader_id = LCP_NO_ID;
    p->seg1.gap_follower_id = LCP_NO_ID;
    lcp_pacing_reset(&p->pace);
    return LCP_OK;
}

const lcp_counters_t *lcp_planner_counters(const lcp_planner_t *planner)
{
    const lcp_state_t *p = (const lcp_state_t *)(const void *)planner;
    return p != NULL && p->magic == LCP_PLANNER_MAGIC ? &p->counters : NULL;
}

/* A time jump: forget everything that assumed continuous time. */
static void reset_state(lcp_state_t *p)
{
    lcp_fsm_go(p, LCP_SEG_IDLE, p->last_us);
    p->seg1.behaviour = LCP_BEH_NONE;
    p->seg1.gap = LCP_GAP_NONE;
    lcp_fsm_end_segment(p);
    lcp_world_forget(&p->world);
    lcp_pattern_reset(&p->pattern);
}

/* Sanitise the inputs and check the clock; the error of this tick and its dt. */
static lcp_err_t take_inputs(lcp_state_t *p, uint64_t now_us, const lcp_inputs_t *inputs, lcp_real_t *dt_s)
{
    uint8_t bad = 0;
    lcp_err_t ierr = lcp_inputs_sanitize(inputs, &p->work_inputs, &p->counters.objects_dropped, &bad);
    *dt_s = p->cfg.tick_s;
    if (p->have_last) {
        if (now_us <= p->last_us) {
            /* Time went backwards: nothing that assumed continuous time holds. */
            ierr = ierr == LCP_OK ? LCP_ERR_TIME : ierr;
            p->counters.time_errors++;
            reset_state(p);
        } else if (now_us - p->last_us > LCP_MAX_TICK_GAP_US) {
            /* A gap (lost syncs, a stalled bus): a fault of this tick, not a reset. The
             * neighbour histories are forgotten and the object list counts as lost, so
             * segment 1 cancels, a lateral motion finishes or returns, and the host
             * slows down (control()); the next tick goes on normally. */
            ierr = ierr == LCP_OK ? LCP_ERR_TIME : ierr;
            p->counters.time_errors++;
            lcp_world_forget(&p->world);
            p->work_inputs.valid = (uint8_t)(p->work_inputs.valid & ~LCP_VALID_OBJECTS);
            p->work_inputs.object_count = 0;
        } else {
            *dt_s = (lcp_real_t)(now_us - p->last_us) * LCP_R(1e-6);
        }
    }
    lcp_input_hold_apply(&p->input_hold, &p->cfg, inputs->valid, bad, *dt_s, &p->work_inputs);
    p->last_us = now_us;
    p->have_last = 1;
    p->counters.ticks++;
    if (ierr != LCP_OK) {
        p->counters.input_errors++;
    }
    if ((inputs->valid & LCP_VALID_ALL) != LCP_VALID_ALL) {
        p->counters.inputs_invalid++;
    }
    return ierr;
}

/* Idle: a new request (re-armed since the last change) starts segment 1. The reason
 * of an idle tick. */
static lcp_reason_t idle_step(lcp_state_t *p, lcp_err_t ierr)
{
    const lcp_world_t *w = &p->world;
    const lcp_request_t *rq = &w->in->request;
    /* A request held through a CANCEL_NO_GAP is tried again after retry_after_cancel_s
     * (0: never; the driver releases and asks again). */
    if (p->retry_pending && p->cfg.retry_after_cancel_s > LCP_R(0.0) &&
        (lcp_real_t)(w->now_us - p->cancel_us) * LCP_R(1e-6) >= p->cfg.retry_after_cancel_s) {
        p->armed = 1;
        p->retry_pending = 0;
    }
    if (w->request_ok && rq->direction != LCP_SIDE_NONE && p->armed) {
        if (!lcp_world_has_lane(w, rq->direction)) {
            return LCP_REASON_NO_TARGET_LANE;
        }
        /* An estimated lane (lcp_input_hold_apply) bridges a change under way, never starts one. */
        if (!w->host_ok || !w->lane_ok || !w->objects_ok || p->input_hold.lane_held_s > LCP_R(0.0)) {
            return LCP_REASON_INPUT_INVALID;
        }
        if (lcp_fsm_begin(p, rq->direction, w->now_us)) {
            p->seg1.confirm_count = 0;
            p->armed = 0;
        }
    }
    return ierr != LCP_OK ? LCP_REASON_BAD_INPUT : LCP_REASON_IDLE;
}

/* Grid, 5-cell state, category and pattern of this tick; the allowed behaviours. */
static uint8_t read_scene(lcp_state_t *p, lcp_outputs_t *out)
{
    const lcp_world_t *w = &p->world;
    const lcp_request_t *rq = &w->in->request;
    out->grid8 = lcp_grid_occupancy(&p->cfg, w->in->host.lane_width_m, w->now, w->n);
    if (!w->request_ok || rq->direction == LCP_SIDE_NONE) {
        p->armed = 1;
        p->retry_pending = 0;
    }
    lcp_side_t side = p->fsm.segment != LCP_SEG_IDLE ? p->fsm.side : (w->request_ok ? rq->direction : LCP_SIDE_NONE);
    out->state5 = lcp_grid_state5(out->grid8, side);
    uint8_t allowed = 0;
    int passes = side != LCP_SIDE_NONE &&
                 lcp_grid_back_passes(&p->cfg, w->in->host.lane_width_m, w->now, w->n, side, p->cfg.pass_dv_mps);
    out->category = (uint8_t)(side != LCP_SIDE_NONE ? lcp_state_category_passing(out->state5, passes, &allowed) : LCP_CAT_NONE);
    out->allowed = allowed;
    lcp_pattern_step(&p->pattern, &p->cfg, w, side, out->pattern_now);
    lcp_behaviour_scores(&p->cfg.weights[0][0][0], &p->pattern.P[0][0], out->scores);
    return allowed;
}

/* Guards, tracking and the envelope: the commands of this tick. */
static void control(lcp_state_t *p, const lcp_step_t *st, lcp_outputs_t *out)
{
    const lcp_world_t *w = &p->world;
    const lcp_host_t *h = &w->in->host;
    /* The rules of every segment, after the segment's own (lcp_rules.h). */
    lcp_bound_t cmd = st->cmd;
    /* The own lane ends: whatever the segment chose, stop before the end (a no-op when
     * the lane does not end or the host has left it). */
    lcp_bound_min(&cmd, LCP_RULE_LANE_END, lcp_change_lane_end_accel(p));
    /* A slow car ahead beside the own lane: pass it at most adjacent_dv_max_mps faster.
     * In lane keeping every lane beside; in segment 1 the lane other than the target (the
     * behaviours set the speed against the target lane: a mandatory wait matches its flow,
     * an exit beside a standing queue still reaches its exit point); not in the lateral
     * motion (it keeps the speed profile its check judged). */
    if (p->fsm.segment == LCP_SEG_IDLE || p->fsm.segment == LCP_SEG_BEHAVIOUR) {
        int skip = p->fsm.segment == LCP_SEG_BEHAVIOUR ? lcp_side_sign(p->fsm.side) : 0;
        lcp_bound_min(&cmd, LCP_RULE_ADJACENT, lcp_rules_adjacent_accel(w, skip));
    }
    /* Input loss, in every segment: without its own motion the host cannot follow
     * anything (the comfortable deceleration exactly, whatever the other rules say);
     * without lane or objects it cannot see where it goes or what is ahead (at most that
     * deceleration). A lost request only ends the change (segments); it does not slow
     * the car. */
    if (!w->host_ok) {
        lcp_bound_only(&cmd, LCP_RULE_INPUT_LOSS, -p->cfg.input_loss_decel_mps2);
    } else if (!w->lane_ok || !w->objects_ok) {
        lcp_bound_min(&cmd, LCP_RULE_INPUT_LOSS, -p->cfg.input_loss_decel_mps2);
    }
    lcp_real_t a = cmd.a_mps2;
    lcp_real_t kappa = lcp_ctrl_pursuit(&p->cfg, w->v_mps, w->d_m, w->lane_ok ? h->heading_err_rad : LCP_R(0.0), st->d_ref_preview_m,
                                    p->cfg.pursuit_preview_s, h->curvature_1pm);
    if (!w->lane_ok) {
        kappa = p->prev_curv_1pm; /* no lane: hold the wheel */
    }
    lcp_ctrl_envelope(&p->cfg, w->v_mps, w->dt_s, p->prev_accel_mps2, p->prev_curv_1pm, &a, &kappa,
                      &p->counters.envelope);
    out->limiting_rule = (uint8_t)(a != cmd.a_mps2 ? LCP_RULE_ENVELOPE : cmd.rule);
    p->prev_accel_mps2 = a;
    p->prev_curv_1pm = kappa;
    out->accel_mps2 = a;
    out->curvature_1pm = kappa;
    out->steer_angle_rad = lcp_ctrl_steer(&p->cfg, kappa);
}

/* Headway relaxation (Schakel, Knoop and van Arem 2012): after a completed change the
 * host keeps the time gap it accepted behind its new leader (leader_time_gap_s) and lets
 * it grow back to time_gap_s over cfg.gap_relax_s, instead of braking at once to open the
 * whole difference - braking the new follower pays for. Regression:
 * tools/scenarios/gap_relaxes_after_the_change.yaml. */
static lcp_real_t lane_time_gap(lcp_state_t *p, uint64_t now_us)
{
    lcp_real_t tg = p->cfg.time_gap_s;
    /* unsigned difference: a clock that went back reads as long past (the relaxation is
     * over); gap_relax_s = 0 ends it at once */
    lcp_real_t since_s = (lcp_real_t)(now_us - p->relax_from_us) * LCP_R(1e-6);
    if (!p->relax_on || since_s >= p->cfg.gap_relax_s) {
        p->relax_on = 0;
        return tg;
    }
    return p->cfg.leader_time_gap_s + (tg - p->cfg.leader_time_gap_s) * (since_s / p->cfg.gap_relax_s);
}

lcp_err_t lcp_planner_tick(lcp_planner_t *planner, uint64_t now_us, const lcp_inputs_t *inputs, lcp_outputs_t *out)
{
    if (planner == NULL || inputs == NULL || out == NULL) {
        if (out != NULL) {
            memset(out, 0, sizeof *out);
        }
        return LCP_ERR_NULL;
    }
    memset(out, 0, sizeof *out);
    lcp_state_t *p = state_of(planner);
    if (p->magic != LCP_PLANNER_MAGIC) {
        out->reason = LCP_REASON_BAD_INPUT;
        out->input_error = LCP_ERR_NOT_INIT;
        return LCP_ERR_NOT_INIT;
    }
    lcp_real_t dt_s;
    lcp_err_t ierr = take_inputs(p, now_us, inputs, &dt_s);
    out->input_error = (uint8_t)ierr;
    out->tick = p->counters.ticks;
    (void)lcp_world_build(&p->world, &p->cfg, now_us, dt_s, &p->work_inputs, &p->counters.prediction_fallbacks);
    p->world.lane_time_gap_s = lane_time_gap(p, now_us);
    if (p->seg2.plan.origin_end_s_road_m < LCP_FAR_M) {
        p->seg2.plan.origin_end_s_road_m -= p->world.rebased_m; /* kept on the world's odometry */
    }

    /* One-tick segments fall back to idle. */
    if (p->fsm.segment == LCP_SEG_COMPLETE || p->fsm.segment == LCP_SEG_CANCELLED) {
        lcp_fsm_go(p, LCP_SEG_IDLE, now_us);
        p->seg1.behaviour = LCP_BEH_NONE;
        p->seg1.gap = LCP_GAP_NONE;
    }
    uint8_t allowed = read_scene(p, out);

    lcp_step_t st;
    memset(&st, 0, sizeof st);
    st.reason = p->fsm.segment == LCP_SEG_IDLE ? idle_step(p, ierr) : LCP_REASON_IDLE;
    switch (p->fsm.segment) {
    case LCP_SEG_BEHAVIOUR:
        lcp_behaviour_step(p, allowed, out->scores, &st);
        break;
    case LCP_SEG_MOTION:
    case LCP_SEG_ABORTING:
        lcp_lateral_step(p, &st);
        break;
    default:
        lcp_bound_init(&st.cmd, &p->cfg);
        lcp_bound_min(&st.cmd, LCP_RULE_LANE_LAW, lcp_rules_follow_accel(&p->world, 0, 0, p->cfg.v_set_mps));
        lcp_bound_attribute_yield(&p->world, &st.cmd);
        break;
    }
    out->reason = (uint8_t)st.reason;
    out->check_rule = (uint8_t)st.check;
    out->candidates = st.candidates;
    out->feasible = st.feasible;
    control(p, &st, out);
    lcp_outputs_state(p, out);
    lcp_outputs_preview(p, out);
    return ierr;
}
