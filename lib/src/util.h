/* SPDX-License-Identifier: Apache-2.0 */
/* Private helpers and named constants shared by lib/src files (not installed). */
#ifndef LCP_UTIL_H
#define LCP_UTIL_H

#include "lcp/lcp_config.h"
#include "math/real.h"

/* ---- named constants (sentinels and fixed model numbers) ------------------------- */

/** Braking (m/s^2) that stands for "infeasible": a gap that needs it is never taken.
 *  Far above any real deceleration, so bounds compare against it without a special case. */
#define LCP_BRAKE_INFEASIBLE_MPS2 LCP_R(1e3)
/** A distance (m) standing for "nobody there" (beyond any sensor range). */
#define LCP_FAR_M LCP_R(1e9)
/* "No limit" from a longitudinal constraint (min() with it changes nothing). */
#define LCP_NO_LIMIT_MPS2 LCP_R(1e9)

/* The behaviour thresholds (follower Schmitt trigger, flow matching, gap position,
 * pacing, yield, adjacent lanes, ...) are lcp_config_t fields, documented with unit
 * and range in lcp_config.h. */

/* Whole ticks in a hysteresis of time_s (rounded; at least 1): configured in seconds,
 * counted in ticks, the same count at any tick period that divides the time. */
static inline unsigned lcp_ticks(lcp_real_t time_s, lcp_real_t tick_s)
{
    unsigned n = (unsigned)(time_s / tick_s + LCP_R(0.5));
    return n < 1u ? 1u : n;
}

static inline lcp_real_t lcp_clamp(lcp_real_t x, lcp_real_t lo, lcp_real_t hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* isfinite() without relying on the -ffinite-math assumptions of any caller. */
static inline int lcp_finite(lcp_real_t x)
{
    return isfinite(x) ? 1 : 0;
}

/* Map x in [0, scale] (clamped) to [-1, 1]. */
static inline lcp_real_t lcp_norm01(lcp_real_t x, lcp_real_t scale)
{
    return LCP_R(2.0) * lcp_clamp(x / scale, LCP_R(0.0), LCP_R(1.0)) - LCP_R(1.0);
}

/* The room (m) a start needs behind the host for a target-lane follower at v_mps: the
 * time gap min_gap_s at that speed (a start's is cfg.follower_min_gap_s; a negative
 * speed counts as standing) plus d_min. One formula for the start check's pacing rule,
 * the wait's gap share and the paper's accelerate past a close follower, so all three
 * judge the same room. */
static inline lcp_real_t lcp_start_room_m(lcp_real_t min_gap_s, lcp_real_t v_mps, lcp_real_t d_min_m)
{
    return min_gap_s * lcp_fmax(v_mps, LCP_R(0.0)) + d_min_m;
}

/* The desired gap s* (m) of the new follower's time-gap law (IDM: s0 + max(0, v T +
 * v dv / (2 sqrt(a b))), plan/follower.c lcp_follower_response_need) for a follower at
 * v_follower_mps behind a host at v_host_mps. */
static inline lcp_real_t lcp_follower_desired_gap_m(const lcp_config_t *cfg, lcp_real_t v_follower_mps,
                                                    lcp_real_t v_host_mps)
{
    lcp_real_t v = lcp_fmax(v_follower_mps, LCP_R(0.0));
    return cfg->follower_model_min_gap_m +
           lcp_fmax(LCP_R(0.0), v * cfg->follower_time_gap_s +
                                    v * (v - v_host_mps) /
                                        (LCP_R(2.0) * lcp_sqrt(cfg->follower_model_accel_mps2 * cfg->follower_model_decel_mps2)));
}

/* The bumper gap (m) behind the host at which the response of a follower at v_mps, at the
 * host's speed, needs b_mps2 (> 0): the IDM interaction term a (s* / s)^2 of
 * lcp_follower_response_need solved for s. */
static inline lcp_real_t lcp_response_room_m(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t b_mps2)
{
    return lcp_follower_desired_gap_m(cfg, v_mps, v_mps) * lcp_sqrt(cfg->follower_model_accel_mps2 / b_mps2);
}

/* The room (m) a start needs behind the host for a target-lane follower at v_mps at the
 * host's speed: the start room of follower_min_gap_s (lcp_start_room_m) or, when larger,
 * the gap at which the follower's response needs no more than follower_response_brake_mps2
 * less the margin (s* sqrt(a / (bound - margin))). The wait's gap share uses it, so the
 * host waits where the start check takes the gap; the pacing rules keep the start room. */
static inline lcp_real_t lcp_follower_room_m(const lcp_config_t *cfg, lcp_real_t v_mps)
{
    lcp_real_t room = lcp_start_room_m(cfg->follower_min_gap_s, v_mps, cfg->d_min_m);
    lcp_real_t b = cfg->follower_response_brake_mps2 - cfg->follower_response_margin_mps2;
    lcp_real_t resp = b > LCP_R(0.01) ? lcp_response_room_m(cfg, v_mps, b) : LCP_FAR_M;
    return lcp_fmax(room, resp);
}

/* The room (m) behind the host inside which a target-lane follower at v_mps, keeping the
 * host's speed, closes the gap ahead of it even for the most urgent start: the start
 * check's own gap rules (follower_min_gap_s at its speed, d_min) or, when larger, the gap
 * at which its response needs follower_response_mandatory_mps2 less the margin. A car
 * further back can be merged ahead of as the end nears; the pacing watch lets pass only
 * a car inside this room (segments/paced.c). */
static inline lcp_real_t lcp_blocking_room_m(const lcp_config_t *cfg, lcp_real_t v_mps)
{
    lcp_real_t v = lcp_fmax(v_mps, LCP_R(0.0));
    lcp_real_t rules = lcp_fmax(cfg->follower_min_gap_s * v, cfg->d_min_m);
    /* a bound at or below the margin leaves no gap acceptable: the room of 0.01 m/s^2 */
    lcp_real_t b = lcp_fmax(cfg->follower_response_mandatory_mps2 - cfg->follower_response_margin_mps2, LCP_R(0.01));
    return lcp_fmax(rules, lcp_response_room_m(cfg, v, b));
}

/* Map x in [-scale, scale] (clamped) to [-1, 1]. */
static inline lcp_real_t lcp_norm_sym(lcp_real_t x, lcp_real_t scale)
{
    return lcp_clamp(x / scale, -LCP_R(1.0), LCP_R(1.0));
}

/* A sampled candidate kept compact: two grid indices and its cost. Segment 1 uses
 * (time index, speed step), segment 2 (time index, end-offset index). */
typedef struct {
    unsigned char i0;
    signed char i1;
    lcp_real_t cost;
} lcp_cand_t;

/* Index of the cheapest candidate not yet done (and mark it done); n if none is left.
 * Selection instead of a sort: the search usually stops after the first one. */
static inline unsigned lcp_cand_next(const lcp_cand_t *c, unsigned char *done, unsigned n)
{
    unsigned best = n;
    for (unsigned i = 0; i < n; ++i) {
        if (!done[i] && (best == n || c[i].cost < c[best].cost)) {
            best = i;
        }
    }
    if (best < n) {
        done[best] = 1;
    }
    return best;
}

#endif /* LCP_UTIL_H */
