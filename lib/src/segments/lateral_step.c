/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2 (the lateral motion) and the abort back to the origin lane. */
#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "plan/longitudinal.h"
#include "planner_state.h"
#include "rules/rules.h"
#include "util.h"
#include "control/control.h"

/* Hold the lane the host's centre is in (no safe option): a checked move to that lane's
 * centre if there is one, else the least lateral motion (the lateral speed brought to
 * zero where the host is); the host brakes (track()) until the segment ends. */
static void hold_lane(lcp_state_t *p, lcp_real_t d_tick, lcp_real_t vd, lcp_real_t ad, lcp_real_t to_lane, int lane_rel,
                      const lcp_lat_result_t *planned, uint32_t planned_errors, lcp_step_t *st)
{
    const lcp_world_t *w = &p->world;
    lcp_lat_result_t h;
    /* The checked move to the lane's centre is a return search; when the caller has just
     * run that very search (same start, goal and durations), its result is taken, and
     * counted as if run again (candidates and plan errors), so nothing reported changes. */
    if (planned != NULL) {
        h = *planned;
        p->counters.plan_errors += planned_errors;
    } else {
        lcp_change_plan(p, d_tick, vd, ad, to_lane, lane_rel, p->cfg.abort_t_min_s, p->cfg.abort_t_max_s, LCP_CHECK_RETURN,
                        &h);
    }
    st->candidates = (uint16_t)(st->candidates + h.evaluated);
    if (!h.found) {
        /* The least lateral motion; held to the origin side of the change's line while the
         * centre is still there (a hold never carries the host over the line it was
         * turned back from). Regression: tools/scenarios/abort_stays_on_the_origin_side.yaml. */
        lcp_real_t to = d_tick + p->cfg.hold_drift_s * vd;
        lcp_real_t line;
        int side = lcp_change_origin_side(p, d_tick, to_lane, &line);
        if (side != 0) {
            lcp_real_t sg = (lcp_real_t)side;
            to = line - sg * lcp_fmax(sg * (line - to), LCP_R(0.5) * sg * (line - d_tick));
        }
        lcp_change_plan(p, d_tick, vd, ad, to, lane_rel, p->cfg.abort_t_min_s, p->cfg.abort_t_min_s, LCP_CHECK_HOLD, &h);
    }
    if (h.found) {
        lcp_change_commit(p, &h.traj, h.T_s);
    }
    /* The segment ends where the host holds: the centre of its lane. */
    p->seg2.plan.origin_d_road_m = w->lane_d_road_m + to_lane;
    p->seg2.hold_brake = 1;
}

/* Decide between finishing and returning; commit the choice; the reason it gives.
 * Once the host's centre has crossed the lane line the change finishes unless finishing
 * is checked unsafe and returning checked safe; before it, a checked return is
 * preferred. With neither checked safe, the host keeps to the lane its centre is in
 * and brakes (it never moves back into space whose check failed). */
static lcp_reason_t finish_or_abort(lcp_state_t *p, lcp_reason_t abort_reason, lcp_step_t *st)
{
    const lcp_world_t *w = &p->world;
    lcp_real_t t = lcp_change_t(p);
    lcp_real_t d;
    lcp_real_t vd;
    lcp_real_t ad;
    lcp_change_lat_state(p, t, &d, &vd, &ad);
    lcp_real_t d_tick = d - w->lane_d_road_m;
    lcp_real_t to_target = p->seg2.plan.target_d_road_m - w->lane_d_road_m;
    lcp_real_t to_origin = p->seg2.plan.origin_d_road_m - w->lane_d_road_m;
    int tgt_rel = (int)lcp_lround(to_target / w->in->host.lane_width_m);
    int org_rel = (int)lcp_lround(to_origin / w->in->host.lane_width_m);
    lcp_real_t host_road = w->lane_d_road_m + w->d_m;
    lcp_real_t progress = lcp_fabs(host_road - p->seg2.plan.origin_d_road_m) /
                      lcp_fmax(lcp_fabs(p->seg2.plan.target_d_road_m - p->seg2.plan.origin_d_road_m), LCP_R(0.1));
    int crossed = progress >= p->cfg.finish_progress;

    lcp_lat_result_t fin;
    lcp_lat_result_t ab;
    lcp_real_t rest = lcp_fmax(LCP_R(1.0), p->seg2.plan.T_s - t);
    /* Finishing is judged as segment 2 judges the committed plan (FINISH: committed, hard bound). */
    lcp_change_plan(p, d_tick, vd, ad, to_target, tgt_rel, lcp_fmax(LCP_R(1.0), rest - LCP_R(1.0)), rest + LCP_R(1.0), LCP_CHECK_FINISH, &fin);
    const uint32_t errors_before = p->counters.plan_errors;
    lcp_change_plan(p, d_tick, vd, ad, to_origin, org_rel, p->cfg.abort_t_min_s, p->cfg.abort_t_max_s, LCP_CHECK_RETURN, &ab);
    const uint32_t ab_errors = p->counters.plan_errors - errors_before;
    st->candidates = (uint16_t)(st->candidates + fin.evaluated + ab.evaluated);
    st->feasible = (uint16_t)(st->feasible + fin.feasible + ab.feasible);
    lcp_reason_t why;
    if (fin.found && (crossed || !ab.found)) {
        lcp_change_commit(p, &fin.traj, fin.T_s);
        lcp_fsm_go(p, LCP_SEG_MOTION, w->now_us);
        why = LCP_REASON_FINISH_SAFER;
    } else if (ab.found) {
        lcp_change_commit(p, &ab.traj, ab.T_s);
        lcp_fsm_go(p, LCP_SEG_ABORTING, w->now_us);
        p->counters.aborts++;
        if (crossed) {
            p->counters.aborts_after_crossing++;
        }
        why = abort_reason;
    } else {
        /* Short of the line the hold goes to the origin lane: its return search is ab. */
        if (crossed) {
            hold_lane(p, d_tick, vd, ad, to_target, tgt_rel, NULL, 0u, st);
        } else {
            hold_lane(p, d_tick, vd, ad, to_origin, org_rel, &ab, ab_errors, st);
        }
        lcp_fsm_go(p, LCP_SEG_ABORTING, w->now_us);
        p->counters.aborts++;
        p->counters.no_safe_option++;
        why = LCP_REASON_NO_SAFE_OPTION;
    }
    p->seg2.unsafe_count = 0;
    return why;
}

/* A tick-frame plan h (from now) against the scene: the check segment 2 runs every tick
 * on the committed plan (a motion, a return or a hold), the start's check with less
 * (see lcp_lat_conflict). */
static lcp_veto_t traj_unsafe(lcp_state_t *p, const lcp_host_traj_t *h)
{
    const lcp_world_t *w = &p->world;
    lcp_real_t goal = p->fsm.segment == LCP_SEG_ABORTING ? p->seg2.plan.origin_d_road_m : p->seg2.plan.target_d_road_m;
    lcp_real_t to_goal = goal - w->lane_d_road_m;
    int goal_rel = (int)lcp_lround(to_goal / w->in->host.lane_width_m);
    /* Vehicles behind the host in the lane it goes to are judged by the braking they
     * need (they see the host ahead and react), not as if they would drive into it: the
     * same bound segment 1 applied with room to spare (cfg.start_follower_share), here
     * at the hard bound of a committed change. Vehicles entirely ahead of it there are
     * the ones the host follows (track()): a leader that slows - or only reads a dip in
     * its acceleration - is braked for, not a collision of the committed speed profile.
     * finish_or_abort's finishing candidates are judged by the same rules. */
    const lcp_check_profile_t *c = &lcp_check_profiles[LCP_CHECK_CONTINUE];
    const uint64_t followers = lcp_lat_reacting_mask(&p->cfg, w->preds, w->n, (int8_t)goal_rel, LCP_REACT_FOLLOWERS);
    uint64_t mask = ~lcp_lat_reacting_mask(&p->cfg, w->preds, w->n, (int8_t)goal_rel, LCP_REACT_BOTH);
    if (goal_rel != 0) {
        lcp_fb_out_t fo;
        lcp_real_t fb = lcp_lat_follower_brake(&p->cfg, h, h->lat_T_s, w->preds, w->n, followers, (int8_t)goal_rel,
                                           LCP_R(0.5) * to_goal, c->committed, lcp_check_min_gap_s(&p->cfg, c), LCP_R(0.0),
                                           lcp_change_leader_brake_max(p), &fo);
        if (fb > lcp_check_follower_bound_mps2(&p->cfg, c, LCP_R(0.0))) {
            return fo.veto != LCP_VETO_NONE ? fo.veto : LCP_VETO_FOLLOWER_BRAKE;
        }
    }
    int conflict = lcp_lat_conflict(&p->cfg, &p->world.scene, w->preds, w->n, mask, h, h->lat_T_s,
                                    lcp_check_margin_m(&p->cfg, c, LCP_R(0.0)), lcp_check_horizon_s(&p->cfg, c, h->lat_T_s),
                                    lcp_check_ics_decel_mps2(&p->cfg, c));
    return conflict ? LCP_VETO_CONFLICT : LCP_VETO_NONE;
}

/* The committed plan from its time t on, checked as traj_unsafe() does. */
static lcp_veto_t plan_unsafe(lcp_state_t *p)
{
    lcp_host_traj_t h;
    lcp_change_from(p, lcp_change_t(p), &h);
    return traj_unsafe(p, &h);
}

/* A change in motion keeps adapting its speed to the lane it goes to (humans do; the
 * start fixed the end speed to that lane's flow as it was then): when the flow now
 * differs from the plan's end speed by more than cfg.refresh_dv_mps, the speed profile
 * from here is planned again (a quartic from the present speed and acceleration to the
 * flow, over the lateral time left, when at least cfg.refresh_t_min_s), the lateral path
 * kept. It is committed only within the envelope and when it passes the same check as
 * the plan it replaces (a target lane that speeds up no longer closes its follower in
 * on a host that holds the speed of the start); not from a lane that ends until the
 * host's centre has left it. Returns 1 when committed. */
static int refresh_speed(lcp_state_t *p)
{
    const lcp_world_t *w = &p->world;
    lcp_real_t t = lcp_change_t(p);
    lcp_real_t rest = p->seg2.plan.T_s - t;
    /* Not while the stop law of an ending lane holds the host (control): it would not
     * drive the new profile, and its check would judge a host that is not there. */
    if (p->fsm.segment != LCP_SEG_MOTION || rest < p->cfg.refresh_t_min_s ||
        lcp_change_lane_end_accel(p) < LCP_NO_LIMIT_MPS2) {
        return 0;
    }
    const lcp_host_traj_t *pl = &p->seg2.plan.traj;
    lcp_poly_t v;
    lcp_poly_deriv(&pl->lon, &v);
    lcp_real_t v_plan = lcp_poly_eval(&v, pl->lon_T_s);
    int tgt_rel = (int)lcp_lround((p->seg2.plan.target_d_road_m - w->lane_d_road_m) / w->in->host.lane_width_m);
    lcp_real_t v_flow = lcp_change_end_speed(p, tgt_rel);
    if (lcp_fabs(v_flow - v_plan) <= p->cfg.refresh_dv_mps) {
        return 0;
    }
    lcp_host_traj_t h;
    lcp_change_from(p, t, &h);
    lcp_real_t a0 = lcp_change_plan_a0(p);
    if (lcp_quartic_lon(w->v_mps, a0, v_flow, LCP_R(0.0), rest, &h.lon) != LCP_OK ||
        !lcp_lon_within_bounds(&p->cfg, &h.lon, rest)) {
        return 0;
    }
    h.lon_T_s = rest;
    if (traj_unsafe(p, &h) != LCP_VETO_NONE) {
        return 0;
    }
    /* Only the speed profile is replaced, in the plan's own time base (the lateral path,
     * its start time and its duration stay as they were committed). */
    lcp_poly_shift(&h.lon, -t, &p->seg2.plan.traj.lon);
    p->seg2.plan.traj.lon_T_s = t + rest;
    return 1;
}

/* The reason of a motion tick that goes on: check the committed plan, finish or abort. */
static lcp_reason_t check_motion(lcp_state_t *p, int inputs_lost, lcp_step_t *st)
{
    const lcp_world_t *w = &p->world;
    int withdrawn = !w->request_ok || w->in->request.direction != p->fsm.side;
    st->check = plan_unsafe(p);
    int unsafe = st->check != LCP_VETO_NONE;
    p->seg2.unsafe_count = unsafe ? p->seg2.unsafe_count + 1u : 0u;
    if (!unsafe && !inputs_lost && !withdrawn) {
        (void)refresh_speed(p);
    }
    if (inputs_lost) {
        return finish_or_abort(p, LCP_REASON_ABORT_INPUT, st);
    }
    if (withdrawn) {
        return finish_or_abort(p, LCP_REASON_CANCEL_WITHDRAWN, st);
    }
    if (p->seg2.unsafe_count >= lcp_ticks(p->cfg.abort_confirm_s, p->cfg.tick_s)) {
        return finish_or_abort(p, LCP_REASON_ABORT_GAP_CLOSED, st);
    }
    return unsafe ? LCP_REASON_UNSAFE_CONFIRMING : LCP_REASON_MOTION;
}

/* The reason of a return (or hold) tick: its path is checked every tick as well; a
 * return that turns unsafe is decided again (finish, another return, or hold). */
static lcp_reason_t check_return(lcp_state_t *p, lcp_step_t *st)
{
    st->check = p->seg2.hold_brake ? LCP_VETO_NONE : plan_unsafe(p);
    int unsafe = st->check != LCP_VETO_NONE;
    p->seg2.unsafe_count = unsafe ? p->seg2.unsafe_count + 1u : 0u;
    if (p->seg2.unsafe_count >= lcp_ticks(p->cfg.abort_confirm_s, p->cfg.tick_s)) {
        return finish_or_abort(p, LCP_REASON_ABORT_GAP_CLOSED, st);
    }
    return unsafe ? LCP_REASON_UNSAFE_CONFIRMING : LCP_REASON_ABORTING;
}

/* Track the committed plan: acceleration command (the rule set of rules/seg2.c) and the
 * pursuit reference. */
static void track(const lcp_state_t *p, int brake, lcp_step_t *st)
{
    const lcp_world_t *w = &p->world;
    const lcp_host_traj_t *pl = &p->seg2.plan.traj;
    lcp_seg2_view_t v;
    v.t_s = lcp_change_t(p);
    lcp_real_t goal = p->fsm.segment == LCP_SEG_ABORTING ? p->seg2.plan.origin_d_road_m : p->seg2.plan.target_d_road_m;
    v.lane_goal = (int)lcp_lround((goal - w->lane_d_road_m) / w->in->host.lane_width_m);
    v.brake = brake;
    lcp_seg2_command(p, &v, &st->cmd);
    lcp_real_t tp = v.t_s + p->cfg.pursuit_preview_s;
    lcp_real_t d_ref = tp < pl->lat_T_s ? lcp_poly_eval(&pl->lat, tp) : lcp_poly_eval(&pl->lat, pl->lat_T_s);
    st->d_ref_preview_m = d_ref - w->lane_d_road_m;
}

void lcp_seg2_reset(lcp_seg2_state_t *s)
{
    s->unsafe_count = 0;
    s->hold_brake = 0;
}

void lcp_lateral_step(lcp_state_t *p, lcp_step_t *st)
{
    const lcp_world_t *w = &p->world;
    int aborting = p->fsm.segment == LCP_SEG_ABORTING;
    lcp_real_t t = lcp_change_t(p);
    lcp_real_t goal = aborting ? p->seg2.plan.origin_d_road_m : p->seg2.plan.target_d_road_m;
    lcp_real_t d_host_road = w->lane_d_road_m + w->d_m;
    int inputs_lost = !w->host_ok || !w->lane_ok || !w->objects_ok;

    if (t >= p->seg2.plan.T_s && (lcp_fabs(d_host_road - goal) < p->cfg.done_tol_m || t >= p->seg2.plan.T_s + p->cfg.done_grace_s)) {
        /* Judged by where the host is, not where the plan aimed: a return or hold that
         * ends with the host's centre in the target lane is a completed change, and a
         * motion whose time ran out with the centre short of it is none (a host held
         * standing at a lane end reported one it never made). */
        int done_in_target = lcp_fabs(d_host_road - p->seg2.plan.target_d_road_m) < LCP_R(0.5) * w->in->host.lane_width_m;
        int cancelled = !done_in_target;
        lcp_fsm_go(p, cancelled ? LCP_SEG_CANCELLED : LCP_SEG_COMPLETE, w->now_us);
        lcp_fsm_end_segment(p);
        if (cancelled) {
            p->armed = 1; /* the request still stands: try again from the origin lane */
        }
        st->reason = cancelled ? LCP_REASON_ABORT_DONE : LCP_REASON_COMPLETE;
        if (!cancelled) {
            p->relax_on = 1; /* the lane law starts from the change's gap (planner.c) */
            p->relax_from_us = w->now_us;
            p->world.lane_time_gap_s = p->cfg.leader_time_gap_s;
        }
        lcp_bound_init(&st->cmd, &p->cfg);
        lcp_bound_min(&st->cmd, LCP_RULE_LANE_LAW, lcp_rules_follow_accel(w, 0, 0, p->cfg.v_set_mps));
        lcp_bound_attribute_yield(w, &st->cmd);
        st->d_ref_preview_m = LCP_R(0.0);
        return;
    }
    lcp_reason_t reason = aborting ? check_return(p, st) : check_motion(p, inputs_lost, st);
    track(p, inputs_lost || reason == LCP_REASON_NO_SAFE_OPTION, st);
    st->reason = reason;
}
