/* SPDX-License-Identifier: Apache-2.0 */
/* Neighbour tracks of the world model: history by id, and their predictions this tick. */
#include "math/real.h"
#include <string.h>

#include "util.h"
#include "world/world.h"

static lcp_track_t *find_or_alloc(lcp_world_t *w, uint16_t id, uint64_t now_us)
{
    lcp_track_t *free_slot = NULL;
    for (unsigned i = 0; i < LCP_MAX_OBJECTS; ++i) {
        lcp_track_t *t = &w->tracks[i];
        if (t->used && t->id == id) {
            return t;
        }
        if (!t->used && free_slot == NULL) {
            free_slot = t;
        }
    }
    if (free_slot != NULL) {
        memset(free_slot, 0, sizeof *free_slot);
        free_slot->used = 1;
        free_slot->id = id;
        free_slot->last_seen_us = now_us;
        free_slot->phase = (uint8_t)((unsigned)(free_slot - w->tracks) % LCP_TRACK_PHASES);
    }
    return free_slot;
}

/* A track's pace: its mean speed over the history (samples period_s apart), which a
 * driver's momentary dips (Krauss' dawdling, +-1 m/s within a second) do not hide; v0
 * while the history holds fewer than min_samples samples (cfg.pace_min_samples). */
static lcp_real_t track_pace_mps(const lcp_track_t *t, unsigned min_samples, lcp_real_t period_s, lcp_real_t v0_mps)
{
    if (t == NULL || t->count < min_samples || !(period_s > LCP_R(0.0))) {
        return v0_mps;
    }
    unsigned oldest = (t->head + LCP_HISTORY_LEN - (t->count - 1u)) % LCP_HISTORY_LEN;
    lcp_real_t v = (t->hist[t->head].s_m - t->hist[oldest].s_m) / (period_s * (lcp_real_t)(t->count - 1u));
    return lcp_finite(v) ? lcp_fmax(v, LCP_R(0.0)) : v0_mps;
}

/* The prediction of an object whose lateral fit is kept: its longitudinal state now, the
 * track's road-frame fit moved to this tick's frame. */
static void reuse_fit(const lcp_world_t *w, const lcp_object_t *o, const lcp_track_t *t, lcp_prediction_t *pr)
{
    const lcp_host_t *h = &w->in->host;
    lcp_real_t lane_d = w->lane_d_road_m;
    memset(pr, 0, sizeof *pr);
    pr->id = o->id;
    pr->s0_m = o->rel_s_m;
    pr->v0_mps = lcp_fmax(LCP_R(0.0), h->speed_mps + o->rel_vs_mps);
    pr->a_mps2 = o->accel_mps2;
    lcp_object_extent(o, &pr->length_m, &pr->width_m);
    pr->d_of_s = t->fit_d;
    pr->d_of_s.c[0] -= lane_d;
    pr->s_poly0_m = t->fit_s_road_m - w->host_s_road_m;
    pr->s_span_m = t->fit_span_m;
    pr->d_end_m = t->fit_d_end_road_m - lane_d;
    pr->lane_rel = (int8_t)lcp_lround((o->rel_d_m + h->lat_offset_m) / h->lane_width_m);
    pr->lane_rel_end = (int8_t)lcp_lround(pr->d_end_m / h->lane_width_m);
}

void lcp_world_tracks_update(lcp_world_t *w, uint64_t now_us, uint32_t *fallbacks)
{
    const lcp_inputs_t *in = w->in;
    const lcp_host_t *h = &in->host;
    /* lround's long holds these: the config ranges keep them below 2^31 us */
    const uint64_t hist_us = (uint64_t)lcp_lround(w->cfg->history_dt_s * LCP_R(1e6));
    const uint64_t timeout_us = (uint64_t)lcp_lround(w->cfg->track_timeout_s * LCP_R(1e6));
    lcp_real_t lane_d = w->lane_d_road_m;
    /* samples are taken on ticks: history_dt_s rounded up to whole ticks apart */
    const lcp_real_t period_s = lcp_ceil(w->cfg->history_dt_s / w->cfg->tick_s - LCP_R(1e-6)) * w->cfg->tick_s;

    for (unsigned i = 0; i < LCP_MAX_OBJECTS; ++i) {
        w->tracks[i].seen = 0;
    }
    w->n = 0;
    for (unsigned i = 0; i < in->object_count; ++i) {
        const lcp_object_t *o = &in->objects[i];
        /* Sanitised inputs have at most LCP_MAX_OBJECTS unique ids, and stale tracks
         * are freed below, so a slot exists unless all are held by recently seen ids. */
        lcp_track_t *t = find_or_alloc(w, o->id, now_us);
        if (t != NULL) {
            t->seen = 1;
            t->last_seen_us = now_us;
            if (t->count == 0u || now_us - t->last_sample_us >= hist_us) {
                t->has_fit = 0; /* a new sample: refit */
                unsigned slot = t->count == 0u ? 0u : (t->head + 1u) % LCP_HISTORY_LEN;
                t->hist[slot].s_m = w->host_s_road_m + o->rel_s_m;
                t->hist[slot].d_m = lane_d + h->lat_offset_m + o->rel_d_m;
                t->head = (uint8_t)slot;
                if (t->count < LCP_HISTORY_LEN) {
                    t->count++;
                }
                /* Sampling phase by slot: after its first sample a track's next samples
                 * (and so its refits) fall on its own ticks, spreading the fits. */
                uint64_t phase_us = t->count == 1u ? (uint64_t)t->phase * (uint64_t)lcp_lround(w->cfg->tick_s * LCP_R(1e6)) : 0u;
                t->last_sample_us = now_us - phase_us;
            }
        }
        lcp_prediction_t *pr = &w->preds[w->n++];
        if (t == NULL || !t->has_fit || t->fit_behaviour != (uint8_t)o->behaviour) {
            /* The current position enters the fit with its own (higher) weight; the
             * newest history sample may repeat it, which only adds cfg.pred_w_history. */
            if (lcp_predict_fit(w->cfg, o, t, h->speed_mps, w->host_s_road_m, lane_d, h->lat_offset_m, h->lane_width_m,
                                pr) != LCP_OK) {
                (*fallbacks)++;
            }
            if (t != NULL) { /* keep the fit in the road frame */
                t->has_fit = 1;
                t->fit_behaviour = (uint8_t)o->behaviour;
                t->fit_d = pr->d_of_s;
                t->fit_d.c[0] += lane_d;
                t->fit_s_road_m = w->host_s_road_m + pr->s_poly0_m;
                t->fit_span_m = pr->s_span_m;
                t->fit_d_end_road_m = pr->d_end_m + lane_d;
            }
        } else {
            /* Reuse the fit: current longitudinal state, lateral curve moved to this frame. */
            reuse_fit(w, o, t, pr);
        }
        pr->v_pace_mps = track_pace_mps(t, w->cfg->pace_min_samples, period_s, pr->v0_mps);
    }
    for (unsigned i = 0; i < LCP_MAX_OBJECTS; ++i) {
        lcp_track_t *t = &w->tracks[i];
        if (t->used && !t->seen && now_us - t->last_seen_us > timeout_us) {
            t->used = 0;
        }
    }
}
