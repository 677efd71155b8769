/* SPDX-License-Identifier: Apache-2.0 */
/* The world model: built once per tick, then lane and gap queries on it. */
#include "world/world.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"

void lcp_world_forget(lcp_world_t *w)
{
    memset(w->tracks, 0, sizeof w->tracks);
}

lcp_err_t lcp_world_build(lcp_world_t *w, const lcp_config_t *cfg, uint64_t now_us, lcp_real_t dt_s,
                          const lcp_inputs_t *in, uint32_t *fallbacks)
{
    if (w == NULL || cfg == NULL || in == NULL || fallbacks == NULL) {
        return LCP_ERR_NULL;
    }
    const lcp_host_t *h = &in->host;
    w->cfg = cfg;
    w->lane_time_gap_s = cfg->time_gap_s;
    w->in = in;
    w->now_us = now_us;
    w->dt_s = dt_s;
    w->host_ok = (in->valid & LCP_VALID_HOST) != 0u;
    w->lane_ok = (in->valid & LCP_VALID_LANE) != 0u;
    w->objects_ok = (in->valid & LCP_VALID_OBJECTS) != 0u;
    w->request_ok = (in->valid & LCP_VALID_REQUEST) != 0u;
    w->v_mps = h->speed_mps;
    w->lane_d_road_m = (lcp_real_t)h->lane_index * h->lane_width_m;
    w->d_m = h->lat_offset_m;
    w->vd_mps = h->speed_mps * lcp_sin(h->heading_err_rad);
    w->host_s_road_m += w->v_mps * dt_s;
    lcp_world_rebase_if_far(w);
    lcp_world_tracks_update(w, now_us, fallbacks);
    for (unsigned i = 0; i < w->n; ++i) {
        const lcp_object_t *o = &in->objects[i];
        lcp_body_t *b = &w->now[i];
        b->s_m = o->rel_s_m;
        b->d_m = o->rel_d_m + h->lat_offset_m;
        b->vs_rel_mps = o->rel_vs_mps;
        lcp_object_extent(o, &b->length_m, &b->width_m);
    }
    lcp_scene_build(cfg, w->preds, w->n, &w->scene);
    return LCP_OK;
}

const lcp_body_t *lcp_world_bodies_at(const lcp_world_t *w, lcp_real_t tau_s, lcp_body_t out[LCP_MAX_OBJECTS])
{
    if (!(tau_s > LCP_R(0.0))) {
        return w->now;
    }
    for (unsigned i = 0; i < w->n; ++i) {
        lcp_real_t s;
        lcp_real_t d;
        lcp_real_t v;
        lcp_predict_at(&w->preds[i], tau_s, &s, &d, &v);
        lcp_body_t *b = &out[i];
        b->s_m = s - w->v_mps * tau_s;
        b->d_m = d;
        b->vs_rel_mps = v - w->v_mps;
        b->length_m = w->now[i].length_m;
        b->width_m = w->now[i].width_m;
    }
    return out;
}

int lcp_side_sign(lcp_side_t s)
{
    return s == LCP_SIDE_LEFT ? 1 : (s == LCP_SIDE_RIGHT ? -1 : 0);
}

int lcp_world_has_lane(const lcp_world_t *w, lcp_side_t side)
{
    if (side == LCP_SIDE_LEFT) {
        return w->in->host.lane_index + 1u < w->in->host.lane_count;
    }
    if (side == LCP_SIDE_RIGHT) {
        return w->in->host.lane_index > 0u;
    }
    return 0;
}

static int in_lane(const lcp_prediction_t *p, int lane)
{
    return p->lane_rel == lane || p->lane_rel_end == lane;
}

uint64_t lcp_world_lane_mask(const lcp_world_t *w, int lane_a, int lane_b)
{
    uint64_t m = 0;
    for (unsigned i = 0; i < w->n; ++i) {
        if (in_lane(&w->preds[i], lane_a) || in_lane(&w->preds[i], lane_b)) {
            m |= (uint64_t)1u << i;
        }
    }
    return m;
}

/* The nearest body ahead counted in `lane`: by its lane now or predicted (predicted != 0)
 * or now only, and for lane 0 any body in the host's corridor. A body counted by its
 * prediction alone leads only once its rear is ahead of the host's front: beside the
 * host it cannot move in (its own job is to wait), and followed at a gap of 0 it would
 * have the law brake at the envelope (the yield, lcp_rules_yield_accel, lets it in
 * instead). Regression: test_decisions test_signalling_car_beside_is_no_leader. */
int lcp_world_leader_of(const lcp_world_t *w, int lane, int predicted, lcp_real_t *gap_m, lcp_real_t *v_mps)
{
    int best = -1;
    lcp_real_t best_s = LCP_FAR_M;
    for (unsigned i = 0; i < w->n; ++i) {
        const lcp_prediction_t *pr = &w->preds[i];
        int now = pr->lane_rel == lane || (lane == 0 && lcp_world_in_corridor(w, i));
        int ahead = pr->s0_m - LCP_R(0.5) * (w->cfg->host_length_m + pr->length_m) > LCP_R(0.0);
        int counted = now || (predicted && in_lane(pr, lane) && ahead);
        if (counted && pr->s0_m > LCP_R(0.0) && pr->s0_m < best_s) {
            best_s = pr->s0_m;
            best = (int)i;
        }
    }
    if (best >= 0) {
        *gap_m = lcp_fmax(LCP_R(0.0), best_s - LCP_R(0.5) * (w->cfg->host_length_m + w->preds[best].length_m));
        *v_mps = w->preds[best].v0_mps;
    }
    return best;
}

/* Whether the follower of the beside gap (vehicle beside - 1 of the sorted target lane)
 * is behind the host's rear but short of the room the start needs behind the host (its
 * time gap at the crossing, follower_min_gap_s, plus d_min), in a gap that holds that
 * room, the host and the leader's share (leader_time_gap_s at its speed plus d_min; a
 * smaller one is the wait's to place the host in, gap_position_accel). Accelerating
 * ahead of that car is the paper's accelerate (Fig. 7): aiming past the next car ahead
 * instead sends the host for a far gap that is often infeasible, while the one beside
 * needs only a little more room. Mandatory changes only: a discretionary wait moves the
 * host to that place itself (rule GAP_POSITION, wide gaps included), where a mandatory
 * one keeps to narrow gaps with a leader (it drops back behind a car that mirrors it).
 * Not for a follower found keeping pace (segments/paced.c). Regression: test_decisions
 * test_accelerate_gets_ahead_of_the_car_just_behind, tools/scenarios/exit_car_just_behind.yaml. */
static int beside_follower_close(const lcp_world_t *w, const lcp_prediction_t *pr, const unsigned *idx, unsigned m,
                                 unsigned beside, int has_paced, uint16_t paced_id)
{
    if (beside == 0u) {
        return 0;
    }
    const lcp_config_t *cfg = w->cfg;
    const lcp_prediction_t *F = &pr[idx[beside - 1u]];
    if (has_paced && F->id == paced_id) {
        return 0; /* it keeps pace with the host: getting ahead of it never works */
    }
    const lcp_real_t hl = LCP_R(0.5) * cfg->host_length_m;
    lcp_real_t behind_m = -(F->s0_m + LCP_R(0.5) * F->length_m + hl); /* F's front to the host's rear */
    lcp_real_t share_m = lcp_start_room_m(cfg->follower_min_gap_s, F->v0_mps, cfg->d_min_m);
    if (behind_m < LCP_R(0.0) || behind_m >= share_m) {
        return 0;
    }
    if (beside >= m) {
        return 1; /* no leader: open road ahead of it */
    }
    const lcp_prediction_t *L = &pr[idx[beside]];
    lcp_real_t size_m = L->s0_m - F->s0_m - LCP_R(0.5) * (L->length_m + F->length_m);
    lcp_real_t lead_share_m = cfg->leader_time_gap_s * lcp_fmax(L->v0_mps, LCP_R(0.0)) + cfg->d_min_m;
    return size_m >= share_m + cfg->host_length_m + lead_share_m;
}

/* The leader and follower of gap j of the sorted target lane (NULL at an open end). */
static lcp_gap_t gap_at(const lcp_prediction_t *pr, const unsigned *idx, unsigned m, unsigned j,
                            const lcp_prediction_t **leader, const lcp_prediction_t **follower)
{
    *follower = j > 0u ? &pr[idx[j - 1u]] : NULL;
    *leader = j < m ? &pr[idx[j]] : NULL;
    return LCP_GAP_BESIDE;
}

lcp_gap_t lcp_world_gap(const lcp_world_t *w, int tgt, lcp_behaviour_t b, const lcp_prediction_t **leader,
                        const lcp_prediction_t **follower)
{
    return lcp_world_gap_paced(w, tgt, b, 0, 0u, leader, follower);
}

lcp_gap_t lcp_world_gap_paced(const lcp_world_t *w, int tgt, lcp_behaviour_t b, int has_paced, uint16_t paced_id,
                              const lcp_prediction_t **leader, const lcp_prediction_t **follower)
{
    const lcp_prediction_t *pr = w->preds;
    unsigned idx[LCP_MAX_OBJECTS] = {0};
    unsigned m = 0;
    for (unsigned i = 0; i < w->n; ++i) {
        if (in_lane(&pr[i], tgt)) {
            unsigned j = m++;
            while (j > 0 && pr[idx[j - 1]].s0_m > pr[i].s0_m) {
                idx[j] = idx[j - 1];
                --j;
            }
            idx[j] = i;
        }
    }
    const lcp_real_t hl = LCP_R(0.5) * w->cfg->host_length_m;
    const lcp_real_t need = w->cfg->host_length_m + LCP_R(2.0) * w->cfg->d_min_m;
    /* gap j: follower = vehicle j-1, leader = vehicle j; j = 0 .. m */
    unsigned beside = m;
    for (unsigned j = 0; j < m; ++j) {
        if (pr[idx[j]].s0_m >= LCP_R(0.0)) {
            beside = j;
            break;
        }
    }
    unsigned pick = beside;
    lcp_gap_t kind = LCP_GAP_BESIDE;
    if (b == LCP_BEH_ACCELERATE && w->in->request.mandatory && beside_follower_close(w, pr, idx, m, beside, has_paced, paced_id)) {
        return gap_at(pr, idx, m, beside, leader, follower); /* get ahead of the car behind */
    }
    if (b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) {
        int up = b == LCP_BEH_ACCELERATE;
        for (unsigned n = 0; n <= m; ++n) {
            unsigned j = up ? n : m - n;
            const lcp_prediction_t *F = j > 0u ? &pr[idx[j - 1u]] : NULL;
            const lcp_prediction_t *L = j < m ? &pr[idx[j]] : NULL;
            int placed = up ? (F != NULL && F->s0_m + LCP_R(0.5) * F->length_m + hl > LCP_R(0.0))
                            : (L != NULL && L->s0_m - LCP_R(0.5) * L->length_m - hl < LCP_R(0.0));
            lcp_real_t size = (F != NULL && L != NULL) ? L->s0_m - F->s0_m - LCP_R(0.5) * (L->length_m + F->length_m) : LCP_FAR_M;
            if (placed && size >= need) {
                pick = j;
                kind = up ? LCP_GAP_AHEAD : LCP_GAP_BEHIND;
                break;
            }
        }
    }
    (void)gap_at(pr, idx, m, pick, leader, follower);
    return kind;
}
