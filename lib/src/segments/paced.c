/* SPDX-License-Identifier: Apache-2.0 */
/* A target-lane follower that keeps pace just behind the host (segment 1 of a mandatory
 * change): found by watching it, then let pass (the pace_* fields of lcp_config_t).
 *
 * Why: a car that does not pass on the right sits a few metres behind the host's rear
 * and speeds up and slows down with it. The wait keeps speed, the accelerate it follows,
 * and the gentle decelerate of the cheapest plan it follows too, so the gap beside never
 * opens and the host drives past its exit. Rule PACED_PASS (docs/rules.md). Regression:
 * tools/scenarios/exit_car_keeps_pace.yaml, pacing_car_behind.yaml; test_decisions
 * test_car_that_keeps_pace_is_let_pass. */
#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "planner_state.h"
#include "rules/rules.h"
#include "util.h"

/* The follower of the gap beside the host in lane tgt (the last car there whose centre is
 * behind the host's: alongside it or behind) when it keeps pace with the host this tick
 * (its front inside the room where it blocks even the most urgent start,
 * lcp_blocking_room_m, at its speed within cfg.pace_dv_mps), else NULL. A car further back
 * is not let pass: slowing for it would only close the gap ahead of it, which the start
 * takes as the end nears. Regression: tools/scenarios/exit_car_holds_back.yaml. */
static const lcp_prediction_t *pacing_now(const lcp_state_t *p, int tgt)
{
    const lcp_world_t *w = &p->world;
    const lcp_config_t *cfg = &p->cfg;
    const lcp_prediction_t *L = NULL;
    const lcp_prediction_t *F = NULL;
    if (!w->request_ok || !w->in->request.mandatory || w->v_mps <= p->cfg.pace_v_watch_mps) {
        return NULL;
    }
    (void)lcp_world_gap(w, tgt, LCP_BEH_WAIT, &L, &F);
    if (F == NULL) {
        return NULL;
    }
    lcp_real_t behind_m = -(F->s0_m + LCP_R(0.5) * (F->length_m + cfg->host_length_m)); /* its front to the host's rear */
    lcp_real_t room_m = lcp_blocking_room_m(cfg, F->v0_mps);
    if (behind_m >= room_m || lcp_fabs(F->v0_mps - w->v_mps) >= p->cfg.pace_dv_mps) {
        return NULL;
    }
    return F;
}

/* This tick's prediction of the object with track id `id`, or NULL when it is gone. */
static const lcp_prediction_t *find(const lcp_world_t *w, uint16_t id)
{
    for (unsigned i = 0; i < w->n; ++i) {
        if (w->preds[i].id == id) {
            return &w->preds[i];
        }
    }
    return NULL;
}

void lcp_pacing_reset(lcp_pacing_t *pace)
{
    pace->id = LCP_NO_ID;
    pace->pass_since_us = 0;
    pace->has_paced = 0;
}

int lcp_paced_step(lcp_state_t *p, int tgt, const lcp_prediction_t **follower, lcp_real_t *a_mps2)
{
    const lcp_world_t *w = &p->world;
    const uint64_t now = w->now_us;
    const lcp_prediction_t *F = pacing_now(p, tgt);
    *follower = NULL;
    *a_mps2 = LCP_NO_LIMIT_MPS2;
    if (F == NULL || F->id != p->pace.id) {
        p->pace.id = F != NULL ? F->id : LCP_NO_ID;
        p->pace.since_us = now;
        p->pace.v_host0_mps = w->v_mps;
        p->pace.v0_mps = F != NULL ? F->v0_mps : LCP_R(0.0);
        p->pace.adapted = 0u;
    }
    if (p->pace.pass_since_us == 0u) {
        lcp_real_t dv_host = w->v_mps - p->pace.v_host0_mps;
        /* It adapts when its speed moved the way the host's did, by at least
         * cfg.pace_follow_share of it (a car that stays behind slows even more); seen once,
         * it counts for the rest of the watch (its measured speed is noisy). */
        lcp_real_t dv_car = F != NULL ? F->v0_mps - p->pace.v0_mps : LCP_R(0.0);
        if (F != NULL && lcp_fabs(dv_host) >= p->cfg.pace_host_dv_mps && dv_car * dv_host > LCP_R(0.0) &&
            lcp_fabs(dv_car) >= p->cfg.pace_follow_share * lcp_fabs(dv_host)) {
            p->pace.adapted = 1u;
        }
        int adapts = F != NULL && p->pace.adapted;
        /* A behaviour lasts behaviour_dwell_s: the switch into this decelerate waits for it. */
        lcp_real_t dwell_s = (lcp_real_t)(now - p->seg1.behaviour_since_us) * LCP_R(1e-6);
        if (!adapts || (lcp_real_t)(now - p->pace.since_us) * LCP_R(1e-6) < p->cfg.pace_time_s ||
            (p->seg1.behaviour != LCP_BEH_DECELERATE && dwell_s < p->cfg.behaviour_dwell_s)) {
            return 0;
        }
        p->pace.pass_since_us = now;
        p->pace.paced_id = F->id; /* F != NULL: adapts */
        p->pace.has_paced = 1u;
    }
    /* Letting it pass: until its rear is ahead of the host's front (then the gap behind it
     * is the decelerate's), it is gone, or cfg.pace_pass_max_s is over - and for at least
     * behaviour_dwell_s while it is there (a behaviour lasts long enough to act: a car
     * alongside that starts to pass at once had the host switch twice within 2 s). */
    const lcp_prediction_t *G = find(w, p->pace.paced_id);
    lcp_real_t passing_s = (lcp_real_t)(now - p->pace.pass_since_us) * LCP_R(1e-6);
    int by = G != NULL && G->s0_m - LCP_R(0.5) * (G->length_m + p->cfg.host_length_m) > LCP_R(0.0);
    if (G == NULL || ((by || passing_s > p->cfg.pace_pass_max_s) && passing_s >= p->cfg.behaviour_dwell_s)) {
        p->pace.pass_since_us = 0u;
        p->pace.id = LCP_NO_ID;
        return 0;
    }
    lcp_real_t v_hold = lcp_fmax(G->v0_mps - p->cfg.pace_pass_dv_mps, p->cfg.pace_v_min_mps);
    *a_mps2 = lcp_clamp(p->cfg.pace_gain_per_s * (v_hold - w->v_mps), -p->cfg.pace_decel_mps2, p->cfg.flow_match_accel_mps2);
    *follower = G;
    return 1;
}

/* Letting a car that keeps pace pass (rule PACED_PASS): the gap behind it, the command. */
void lcp_paced_command(lcp_state_t *p, int tgt, lcp_behaviour_t act, const lcp_prediction_t *paced,
                       lcp_real_t a_pass, lcp_bound_t *cmd)
{
    p->seg1.gap = LCP_GAP_BEHIND;
    p->seg1.have_lon_plan = 0;
    p->seg1.t_behaviour_s = LCP_R(0.0);
    p->seg1.gap_leader_id = paced->id;
    p->seg1.gap_follower_id = LCP_NO_ID;
    p->seg1.follower_brake_mps2 = LCP_R(0.0);
    lcp_seg1_view_t v;
    memset(&v, 0, sizeof v);
    v.behaviour = act;
    v.tgt = tgt;
    v.pacing = 1;
    v.a_pass_mps2 = a_pass;
    lcp_seg1_command(p, &v, cmd);
}
