/* SPDX-License-Identifier: Apache-2.0 */
/* Private helpers and named constants shared by lib/src files (not installed). */
#ifndef LCP_UTIL_H
#define LCP_UTIL_H

#include "math/real.h"

/* ---- named constants (sentinels and fixed model numbers) ------------------------- */

/** Braking (m/s^2) that stands for "infeasible": a gap that needs it is never taken.
 *  Far above any real deceleration, so bounds compare against it without a special case. */
#define LCP_BRAKE_INFEASIBLE_MPS2 LCP_R(1e3)
/** A distance (m) standing for "nobody there" (beyond any sensor range). */
#define LCP_FAR_M LCP_R(1e9)
/** Schmitt trigger of the follower bound: a change that was infeasible on the last tick
 *  becomes feasible only when the new follower needs at most this share of the bound. */
#define LCP_START_FOLLOWER_SHARE LCP_R(0.8)
/** Share of the lateral move after which an unsafe change finishes rather than returns. */
#define LCP_FINISH_PROGRESS LCP_R(0.5)
/** Speed (m/s) below which the curvature bounds of the envelope are taken at this speed
 *  (kappa limits ~ 1 / v^2 would allow any steering near standstill). */
#define LCP_ENVELOPE_V_FLOOR_MPS LCP_R(5.0)

/* A change ends at most this much faster or slower than it starts (m/s), toward the
 * flow of the lane it goes to, judged by that lane's leader within LCP_FLOW_LOOK_M. */
#define LCP_CHANGE_DV_MAX_MPS LCP_R(3.0)
/* Below this speed the host is standing (m/s): a plan starts from no deceleration. */
#define LCP_STANDSTILL_MPS LCP_R(0.5)
#define LCP_FLOW_LOOK_M LCP_R(100.0)
/* Waiting for a gap, the host drifts to the target lane's flow (a mandatory change
 * down to a slower lane's, a discretionary one up to a faster lane's follower): gain
 * (1/s) on the speed difference, at most this acceleration either way. */
#define LCP_FLOW_MATCH_GAIN_PER_S LCP_R(0.5)
#define LCP_FLOW_MATCH_ACCEL_MPS2 LCP_R(1.0)
/* Waiting beside a gap that moves at about the host's speed (within
 * LCP_GAP_POS_DV_MAX_MPS), the host moves to the place in it that splits the room as the
 * start check needs it (follower_min_gap_s : leader_time_gap_s): gains on the position
 * error (1/s^2) and on the speed difference to the gap (1/s; together damping 0.8),
 * at most LCP_GAP_POS_ACCEL_MPS2 either way, for gaps with room for both time gaps (in a
 * wide one, the follower's time gap plus d_min behind the host; a mandatory change only
 * in gaps with a leader and at most LCP_GAP_POS_ROOM_M). */
#define LCP_GAP_POS_DV_MAX_MPS LCP_R(2.0)
#define LCP_GAP_POS_K_POS LCP_R(0.1)
#define LCP_GAP_POS_K_VEL LCP_R(0.5)
#define LCP_GAP_POS_ACCEL_MPS2 LCP_R(0.5)
#define LCP_GAP_POS_ROOM_M LCP_R(80.0)

/* Lateral clearance (m) beyond the two half widths within which a body ahead counts as
 * the host's leader whatever lane its centre is in. */
#define LCP_CORRIDOR_MARGIN_M LCP_R(0.3)
/* A car beside the host predicted to move into its lane (a turn signal, a drift) is let
 * in: the host slows at this comfortable deceleration while it is beside (m/s^2). */
#define LCP_YIELD_DECEL_MPS2 LCP_R(1.0)

/* A target-lane follower keeps pace with the host (segments/paced.c) when it is
 * alongside the host or behind it (its centre behind the host's) with its front short of
 * the room the start needs behind the host (follower_min_gap_s at its speed plus d_min),
 * at the host's speed within
 * LCP_PACE_DV_MPS, for LCP_PACE_TIME_S on end - and once the host's speed had changed
 * by LCP_PACE_HOST_DV_MPS or more, the car's had changed the same way by at least
 * LCP_PACE_FOLLOW_SHARE of that: it adapts to the host, not the host to it (a host that slowed
 * to a platoon's speed has cars just behind at its speed too). A car that does not pass
 * on the right speeds up and slows down with the host, so neither the wait nor the
 * paper's accelerate or decelerate ever opens that gap. In a mandatory change the host
 * then lets it pass: it holds LCP_PACE_PASS_DV_MPS below the car's speed (gain
 * LCP_PACE_GAIN_PER_S, braking at most LCP_PACE_DECEL_MPS2, speeding up at most
 * LCP_FLOW_MATCH_ACCEL_MPS2) but not below LCP_PACE_V_MIN_MPS, until the car's rear is
 * ahead of the host's front, for at most LCP_PACE_PASS_MAX_S. A car is watched only while
 * the host is faster than LCP_PACE_V_WATCH_MPS: in slow traffic (up to 60 km/h, German
 * StVO sec. 7 (2a)) passing on the right is allowed, so
 * equal speeds there are a queue's, and a car held behind above it passes below it. */
#define LCP_PACE_DV_MPS LCP_R(1.5)
#define LCP_PACE_TIME_S LCP_R(3.0)
#define LCP_PACE_HOST_DV_MPS LCP_R(1.0)
#define LCP_PACE_FOLLOW_SHARE LCP_R(0.5)
#define LCP_PACE_PASS_DV_MPS LCP_R(2.5)
#define LCP_PACE_GAIN_PER_S LCP_R(1.0)
#define LCP_PACE_DECEL_MPS2 LCP_R(2.5)
#define LCP_PACE_V_WATCH_MPS LCP_R(16.7)
#define LCP_PACE_V_MIN_MPS LCP_R(10.0)
#define LCP_PACE_PASS_MAX_S LCP_R(15.0)
/* A start's follower that keeps pace with the host now (closer than the start's room, at
 * its speed within LCP_PACE_DV_MPS) is also judged as if it matched the host's speed
 * changes: then it must still be at least this time gap behind at the crossing (s; the
 * least a driver leaves, where follower_min_gap_s is planned on its predicted motion;
 * plan/lateral.c). */
#define LCP_PACE_MIN_GAP_S LCP_R(0.5)

/* A new leader braking less than this is "not braking" for the pre-crossing cap on the
 * following law (rule NEW_LEADER_CAP; a dawdling driver reads up to ~0.5 m/s^2). */
#define LEADER_STEADY_DECEL_MPS2 LCP_R(0.5)
/* Time gap kept to the leader of the lane the host is leaving (s; rule LEAVING_LEADER). */
#define LCP_LEAVING_TIME_GAP_S LCP_R(0.6)

/* "No limit" from a longitudinal constraint (min() with it changes nothing). */
#define LCP_NO_LIMIT_MPS2 LCP_R(1e9)
/* lcp_world_adjacent_accel(): below this bumper gap (m) a body counts as beside the host,
 * and the host's excess over the bound is taken out at this rate (1/s). */
#define LCP_ADJ_MIN_GAP_M LCP_R(1.0)
#define LCP_ADJ_GAIN_PER_S LCP_R(1.0)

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
 * the wait's gap share, the paper's accelerate past a close follower and the pacing
 * watch, so all four judge the same room. */
static inline lcp_real_t lcp_start_room_m(lcp_real_t min_gap_s, lcp_real_t v_mps, lcp_real_t d_min_m)
{
    return min_gap_s * lcp_fmax(v_mps, LCP_R(0.0)) + d_min_m;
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
