/* SPDX-License-Identifier: Apache-2.0 */
/* The wait's placement laws (rules GAP_POSITION and FLOW_UP, rules/seg1.c): where the
 * host keeps itself beside the gap while it waits for the change to become feasible. */
#include "rules/rules.h"

#include "math/real.h"
#include <stddef.h>

#include "util.h"

/* The gap beside the host, as the wait's rules read it: the follower's front to the
 * host's rear (*g_f) and the host's front to the leader's rear (*g_l, LCP_FAR_M without
 * a leader). */
static void gap_edges(const lcp_config_t *cfg, const lcp_prediction_t *L, const lcp_prediction_t *F, lcp_real_t *g_f,
                      lcp_real_t *g_l)
{
    lcp_real_t hl = LCP_R(0.5) * cfg->host_length_m;
    *g_f = -F->s0_m - LCP_R(0.5) * F->length_m - hl;
    *g_l = L != NULL ? L->s0_m - LCP_R(0.5) * L->length_m - hl : LCP_FAR_M;
}

/* The room the start needs behind the host for follower F (lcp_follower_room_m). */
static lcp_real_t follower_share_m(const lcp_config_t *cfg, const lcp_prediction_t *F)
{
    return lcp_follower_room_m(cfg, F->v0_mps);
}

/* Where the host should be in a gap (*place_m, as the follower's edge g_f) and the speed
 * it moves with there (*v_gap): the split the start check needs (the follower's room :
 * the leader's time gap); in a wide discretionary gap only as far as the host is short of
 * the follower's or the leader's share. Returns 0 when it is in a place already. */
static int gap_place(const lcp_config_t *cfg, const lcp_prediction_t *L, const lcp_prediction_t *F, int mandatory,
                     lcp_real_t g_f, lcp_real_t g_l, lcp_real_t *place_m, lcp_real_t *v_gap, int *behind_leader)
{
    lcp_real_t room = g_f + g_l;
    lcp_real_t fol_need = follower_share_m(cfg, F);
    lcp_real_t lead_need = L != NULL ? cfg->leader_time_gap_s * L->v0_mps + cfg->d_min_m : LCP_R(0.0);
    lcp_real_t fol_time = fol_need / lcp_fmax(F->v0_mps, LCP_R(1.0));
    lcp_real_t share = fol_time / (fol_time + cfg->leader_time_gap_s);
    *place_m = share * room;
    *behind_leader = 0;
    if (mandatory || room < fol_need + lead_need) {
        return 1;
    }
    if (g_f < fol_need) {
        *place_m = fol_need;
        *v_gap = F->v0_mps;
        return 1;
    }
    if (L != NULL && g_l < lead_need) {
        /* too close to the leader: drop back to its share whatever its speed (a faster
         * one opens the gap itself, the command only stops the host following it in) */
        *place_m = room - lead_need;
        *v_gap = L->v0_mps;
        *behind_leader = 1;
        return 1;
    }
    return 0;
}

int lcp_gap_position_accel(const lcp_state_t *p, const lcp_prediction_t *L, const lcp_prediction_t *F,
                           lcp_real_t *a_mps2)
{
    if (F == NULL) {
        return 0;
    }
    const lcp_config_t *cfg = &p->cfg;
    lcp_real_t v = p->world.v_mps;
    lcp_real_t v_gap = L != NULL ? LCP_R(0.5) * (L->v0_mps + F->v0_mps) : F->v0_mps;
    lcp_real_t g_f;
    lcp_real_t g_l;
    gap_edges(cfg, L, F, &g_f, &g_l);
    lcp_real_t room = g_f + g_l;
    /* Only a gap that is acceptable once the host is in its place (the follower's and the
     * leader's time gaps both fit): beside a smaller one, keep speed and let gaps pass. */
    lcp_real_t need = lcp_follower_room_m(cfg, v_gap) + cfg->leader_time_gap_s * v_gap;
    int mandatory = p->world.in->request.mandatory != 0;
    if (room < need || (mandatory && (L == NULL || room > p->cfg.gap_pos_room_m))) {
        return 0;
    }
    lcp_real_t place;
    int behind_leader;
    if (!gap_place(cfg, L, F, mandatory, g_f, g_l, &place, &v_gap, &behind_leader)) {
        return 0;
    }
    lcp_real_t e = place - g_f; /* > 0: the host should be further forward */
    if (!behind_leader && lcp_fabs(v_gap - v) > p->cfg.gap_pos_dv_max_mps) {
        return 0;
    }
    /* A place ahead that the own lane's leader keeps out of reach (it would have to close
     * up beyond its own leader's time gap): no place; the host keeps its lane's law, and
     * a target lane faster than its own brings the gap. */
    lcp_real_t g_own;
    lcp_real_t v_own;
    if (e > LCP_R(0.0) && lcp_world_leader(&p->world, 0, &g_own, &v_own) >= 0 &&
        e > g_own - LCP_R(0.5) * cfg->d_min_m - lcp_own_leader_time_gap_s(p) * v_own) {
        return 0;
    }
    *a_mps2 = lcp_clamp(p->cfg.gap_pos_k_pos_per_s2 * e + p->cfg.gap_pos_k_vel_per_s * (v_gap - v), -p->cfg.gap_pos_accel_mps2,
                        p->cfg.gap_pos_accel_mps2);
    return 1;
}

int lcp_flow_up_accel(const lcp_state_t *p, const lcp_prediction_t *L, const lcp_prediction_t *F, lcp_real_t *a_mps2)
{
    const lcp_world_t *w = &p->world;
    const lcp_config_t *cfg = &p->cfg;
    if (w->in->request.mandatory || F == NULL) {
        return 0;
    }
    lcp_real_t g_f;
    lcp_real_t g_l;
    gap_edges(cfg, L, F, &g_f, &g_l);
    lcp_real_t v_flow = lcp_fmin(F->v0_mps, cfg->v_set_mps);
    if (g_f < follower_share_m(cfg, F) || g_l < LCP_R(0.0) || v_flow <= w->v_mps) {
        return 0;
    }
    *a_mps2 = lcp_fmin(p->cfg.flow_match_accel_mps2, p->cfg.flow_match_gain_per_s * (v_flow - w->v_mps));
    return 1;
}
