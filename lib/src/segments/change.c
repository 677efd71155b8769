/* SPDX-License-Identifier: Apache-2.0 */
/* The lateral plan of a change (start, continue, finish or return) and its commitment. */
#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "planner_state.h"
#include "util.h"
#include "control/control.h"

lcp_real_t lcp_change_plan_a0(const lcp_state_t *p)
{
    lcp_real_t a0 = lcp_clamp(p->prev_accel_mps2, -p->cfg.decel_max_mps2, p->cfg.a_max_mps2);
    return p->world.v_mps < p->cfg.standstill_mps ? lcp_fmax(a0, LCP_R(0.0)) : a0;
}

lcp_real_t lcp_change_urgency(const lcp_state_t *p)
{
    const lcp_world_t *w = &p->world;
    const lcp_request_t *rq = &w->in->request;
    if (!w->request_ok || !rq->has_end || !rq->mandatory) {
        return LCP_R(0.0);
    }
    return lcp_clamp(LCP_R(1.0) - rq->dist_to_end_m / p->cfg.mandatory_urgent_m, LCP_R(0.0), LCP_R(1.0));
}

/* A braking bound of gap acceptance raised linearly with the urgency, from base_mps2
 * toward top_mps2 (never below base_mps2). */
static lcp_real_t raised_toward(const lcp_state_t *p, lcp_real_t base_mps2, lcp_real_t top_mps2)
{
    return base_mps2 + lcp_change_urgency(p) * lcp_fmax(LCP_R(0.0), top_mps2 - base_mps2);
}

/* ... toward follower_brake_mandatory_mps2. */
static lcp_real_t raised_with_urgency(const lcp_state_t *p, lcp_real_t base_mps2)
{
    return raised_toward(p, base_mps2, p->cfg.follower_brake_mandatory_mps2);
}

lcp_real_t lcp_change_leader_brake_max(const lcp_state_t *p)
{
    return raised_with_urgency(p, p->cfg.leader_brake_max_mps2);
}

lcp_real_t lcp_change_lane_end_accel(const lcp_state_t *p)
{
    const lcp_world_t *w = &p->world;
    const lcp_request_t *rq = &w->in->request;
    lcp_real_t dist_to_end_m;
    if (w->request_ok && rq->has_end && rq->lane_ends) {
        dist_to_end_m = rq->dist_to_end_m;
    } else if (p->fsm.segment == LCP_SEG_ABORTING && p->seg2.plan.origin_end_s_road_m < LCP_FAR_M &&
               lcp_fabs(p->seg2.plan.origin_d_road_m - p->seg2.plan.origin_end_d_road_m) < LCP_R(0.5) * w->in->host.lane_width_m) {
        /* A return toward a lane that ends, its centre still in the other lane (which the
         * request describes): the end it goes back to is the one the change left (a hold
         * in the lane beside is not held to it). Without it a return at a standing start's
         * stop point would creep past the end. Regression:
         * tools/scenarios/lane_end_standstill_start.yaml. */
        dist_to_end_m = p->seg2.plan.origin_end_s_road_m - w->host_s_road_m;
    } else {
        return LCP_NO_LIMIT_MPS2;
    }
    if (p->fsm.segment == LCP_SEG_MOTION &&
        lcp_fabs(w->lane_d_road_m + w->d_m - p->seg2.plan.origin_d_road_m) >= LCP_R(0.5) * w->in->host.lane_width_m) {
        return LCP_NO_LIMIT_MPS2; /* the centre has left the ending lane */
    }
    /* In the lateral motion the obstacle is the end itself: the host may use the margin
     * to move over (a change started standing at the segment-1 stop point was held there
     * and never moved); it still stops d_min / 2 before the end while its centre is in. */
    const int motion = p->fsm.segment == LCP_SEG_MOTION;
    lcp_real_t margin_m = motion ? LCP_R(0.0) : p->cfg.lane_end_margin_m;
    lcp_real_t gap = dist_to_end_m - margin_m - LCP_R(0.5) * p->cfg.host_length_m;
    lcp_real_t a = lcp_ctrl_follow_accel(&p->cfg, w->v_mps, lcp_fmax(gap, LCP_R(0.0)), LCP_R(0.0), LCP_R(0.0),
                                         p->cfg.v_max_mps);
    /* The following law alone brakes late for a standing obstacle (it saturates at the
     * envelope and overshoots by the actuator lag): at least the constant deceleration
     * that stops at the jam distance d_min / 2 before the point, with room for the lag.
     * That bound is never positive, so it lets no host start: in the motion, below the
     * speed of a cfg.lane_end_motion_decel_mps2 stop there, the host follows that speed. */
    lcp_real_t room = lcp_fmax(gap - LCP_R(0.5) * p->cfg.d_min_m, p->cfg.lane_end_room_min_m);
    lcp_real_t a_end = -p->cfg.lane_end_brake_factor * w->v_mps * w->v_mps / (LCP_R(2.0) * room);
    lcp_real_t v_stop = lcp_sqrt(LCP_R(2.0) * p->cfg.lane_end_motion_decel_mps2 * room);
    if (motion && w->v_mps < v_stop) {
        a_end = -p->cfg.lane_end_motion_decel_mps2 + p->cfg.lane_end_motion_gain_per_s * (v_stop - w->v_mps);
    }
    return lcp_fmin(a, a_end);
}

/* The speed a change ends at: toward the flow of the lane it goes to (its leader within
 * cfg.flow_look_m, else v_set), at most cfg.change_dv_max_mps away from the present
 * speed; the bounds of each candidate and the following law limit it further. Humans
 * adapt to the target lane during the change instead of following the origin lane's
 * slow leader to its speed. */
lcp_real_t lcp_change_end_speed(const lcp_state_t *p, int target_rel)
{
    const lcp_world_t *w = &p->world;
    lcp_real_t v_flow = p->cfg.v_set_mps;
    lcp_real_t gap;
    lcp_real_t vl;
    if (lcp_world_leader(w, target_rel, &gap, &vl) >= 0 && gap < p->cfg.flow_look_m) {
        v_flow = lcp_fmin(v_flow, vl);
    }
    lcp_real_t vT = w->v_mps + lcp_clamp(v_flow - w->v_mps, -p->cfg.change_dv_max_mps, p->cfg.change_dv_max_mps);
    return lcp_clamp(vT, LCP_R(0.0), p->cfg.v_max_mps);
}

void lcp_change_plan(lcp_state_t *p, lcp_real_t d0, lcp_real_t vd0, lcp_real_t ad0, lcp_real_t d_target, int target_rel,
                     lcp_real_t t_min, lcp_real_t t_max, lcp_check_id_t check, lcp_lat_result_t *res)
{
    const lcp_world_t *w = &p->world;
    const lcp_check_profile_t *c = &lcp_check_profiles[check];
    lcp_lat_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.d0_m = d0;
    pb.vd0_mps = vd0;
    pb.ad0_mps2 = ad0;
    pb.d_target_m = d_target;
    pb.v0_mps = w->v_mps;
    pb.a0_mps2 = lcp_change_plan_a0(p);
    pb.vT_mps = lcp_change_end_speed(p, target_rel);
    pb.kappa_road_1pm = w->in->host.curvature_1pm;
    pb.t_min_s = t_min;
    pb.t_max_s = t_max;
    pb.sample_offsets = 1;
    pb.scene = c->scene ? &p->world.scene : NULL;
    pb.committed = c->committed;
    pb.check = c;
    pb.preds = w->preds;
    pb.mask = ~(uint64_t)0;
    pb.target_lane_rel = (int8_t)target_rel;
    pb.extra_margin_m = c->margin ? lcp_check_margin_m(&p->cfg, c, lcp_change_urgency(p)) : LCP_R(0.0);
    pb.follower_min_gap_s = lcp_check_min_gap_s(&p->cfg, c);
    pb.leader_brake_max_mps2 = lcp_change_leader_brake_max(p);
    /* A start from a lane that ends: the stop law stays on until the host's centre has left
     * the lane (control), whatever the plan's speed profile says - the follower is judged
     * against a host that brakes as that law asks now (ignoring it leaves the new follower
     * much closer at the crossing than judged). Regression: test_decisions
     * test_follower_judged_against_the_lane_end_braking. */
    if (pb.follower_min_gap_s > LCP_R(0.0)) {
        lcp_real_t a_end = lcp_change_lane_end_accel(p);
        pb.host_brake_mps2 = a_end < LCP_R(0.0) ? -a_end : LCP_R(0.0);
    }
    /* Schmitt trigger on the follower bound: a change that was not feasible on the last
     * tick becomes feasible only with room to spare, so feasibility does not flicker at
     * the threshold. A mandatory change accepts more braking of the new follower as the
     * end nears (never more than follower_brake_mandatory_mps2). */
    lcp_real_t fb_start = LCP_R(0.0);
    if (!c->hard_bound) {
        fb_start = raised_with_urgency(p, p->cfg.follower_brake_max_mps2) *
                   (p->seg1.lc_feasible_prev ? LCP_R(1.0) : p->cfg.start_follower_share);
    }
    pb.follower_brake_max_mps2 = lcp_check_follower_bound_mps2(&p->cfg, c, fb_start);
    /* The new follower's response (reaction, then its time-gap law) is held to MOBIL's
     * b_safe, raised with urgency as a mandatory change's end nears toward
     * follower_response_mandatory_mps2: without the SUMO-like cooperation of followers that
     * see a blinking car, an exit in dense traffic is reached only by a gap whose follower
     * brakes somewhat harder. Regression: tools/campaigns/mandatory_followers_fresh.yaml. */
    pb.response_brake_mps2 = lcp_check_response_bound_mps2(
        &p->cfg, c, raised_toward(p, p->cfg.follower_response_brake_mps2, p->cfg.follower_response_mandatory_mps2));
    /* A return decided while the host's centre is still on the origin side stays there: its
     * candidates must not carry the centre over the line between the origin lane and the
     * change's target lane (a return that cannot is not found, and the change finishes or
     * holds instead). Regression: tools/scenarios/abort_stays_on_the_origin_side.yaml. */
    if (check == LCP_CHECK_RETURN && (p->fsm.segment == LCP_SEG_MOTION || p->fsm.segment == LCP_SEG_ABORTING)) {
        lcp_real_t line;
        int side = lcp_change_origin_side(p, d0, d_target, &line);
        if (side != 0) {
            pb.stay_line_d_m = line;
            pb.stay_side = side;
        }
    }
    if (lcp_lat_plan(&p->cfg, &pb, (int)p->cfg.full_enumeration, res) != LCP_OK) {
        p->counters.plan_errors++;
        res->found = 0;
    }
}

int lcp_change_origin_side(const lcp_state_t *p, lcp_real_t d_m, lcp_real_t d_to_m, lcp_real_t *line_d_m)
{
    const lcp_commit_t *pl = &p->seg2.plan;
    *line_d_m = LCP_R(0.5) * (pl->origin_d_road_m + pl->target_d_road_m) - p->world.lane_d_road_m;
    int side = pl->target_d_road_m > pl->origin_d_road_m ? 1 : -1;
    lcp_real_t sg = (lcp_real_t)side;
    return sg * (d_m - *line_d_m) < LCP_R(0.0) && sg * (d_to_m - *line_d_m) < LCP_R(0.0) ? side : 0;
}

void lcp_change_commit(lcp_state_t *p, const lcp_host_traj_t *traj, lcp_real_t T_s)
{
    p->seg2.plan.traj = *traj;
    p->seg2.plan.traj.lat.c[0] += p->world.lane_d_road_m;
    p->seg2.plan.t0_us = p->world.now_us;
    p->seg2.plan.T_s = T_s;
}

lcp_real_t lcp_change_t(const lcp_state_t *p)
{
    return (lcp_real_t)(p->world.now_us - p->seg2.plan.t0_us) * LCP_R(1e-6);
}

void lcp_change_from(const lcp_state_t *p, lcp_real_t t, lcp_host_traj_t *h)
{
    const lcp_host_traj_t *pl = &p->seg2.plan.traj;
    memset(h, 0, sizeof *h);
    if (t < pl->lon_T_s) {
        lcp_poly_shift(&pl->lon, t, &h->lon);
        h->lon.c[0] = LCP_R(0.0);
        h->lon_T_s = pl->lon_T_s - t;
    } else {
        lcp_poly_t dv;
        lcp_poly_deriv(&pl->lon, &dv);
        h->lon.n = 2;
        h->lon.c[1] = lcp_poly_eval(&dv, pl->lon_T_s);
        h->lon_T_s = LCP_R(0.0);
    }
    if (t < pl->lat_T_s) {
        lcp_poly_shift(&pl->lat, t, &h->lat);
        h->lat_T_s = pl->lat_T_s - t;
    } else {
        h->lat.n = 1;
        h->lat.c[0] = lcp_poly_eval(&pl->lat, pl->lat_T_s);
        h->lat_T_s = LCP_R(0.0);
    }
    h->lat.c[0] -= p->world.lane_d_road_m;
}

void lcp_change_lat_state(const lcp_state_t *p, lcp_real_t t, lcp_real_t *d, lcp_real_t *vd, lcp_real_t *ad)
{
    const lcp_host_traj_t *pl = &p->seg2.plan.traj;
    lcp_poly_t d1;
    lcp_poly_t d2;
    lcp_real_t tc = lcp_fmin(t, pl->lat_T_s);
    lcp_poly_deriv(&pl->lat, &d1);
    lcp_poly_deriv(&d1, &d2);
    *d = lcp_poly_eval(&pl->lat, tc);
    *vd = t < pl->lat_T_s ? lcp_poly_eval(&d1, tc) : LCP_R(0.0);
    *ad = t < pl->lat_T_s ? lcp_poly_eval(&d2, tc) : LCP_R(0.0);
}
