/* SPDX-License-Identifier: Apache-2.0 */
/**
 * Host candidate trajectories and sampled collision checking against the
 *        predicted neighbours (sec. II-F), with an inevitable-collision-state test
 *        in the spirit of Fraichard & Asama [18] and the new follower's braking.
 *
 * Footprints are lane-aligned rectangles (length x width) grown by the configured
 * margins; two footprints collide when they overlap in s and in d at a sample.
 */
#ifndef LCP_WORLD_COLLISION_H
#define LCP_WORLD_COLLISION_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "math/poly.h"
#include "world/predict.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * A host trajectory in the tick frame: s(t) = lon(t) on [0, lon_T], then constant
 * speed; d(t) = lat(t) on [0, lat_T], then constant.
 */
typedef struct {
    lcp_poly_t lon;
    lcp_real_t lon_T_s;
    lcp_poly_t lat;
    lcp_real_t lat_T_s;
} lcp_host_traj_t;

/** Position and speeds of the host trajectory at t >= 0. Cost O(degree). */
void lcp_host_traj_at(const lcp_host_traj_t *h, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *d_m,
                      lcp_real_t *v_mps, lcp_real_t *vd_mps);

/** d of lcp_host_traj_at (the same bits) alone, without the speeds and s. Cost O(degree). */
lcp_real_t lcp_host_traj_d_at(const lcp_host_traj_t *h, lcp_real_t t);

/** What lcp_host_traj_at holds after the ends of a trajectory's two parts: s and speed
 *  at lon_T, d at lat_T (lcp_host_traj_end). */
typedef struct {
    lcp_real_t s_T_m, v_T_mps, d_T_m;
} lcp_host_end_t;

/** The end state of h, for lcp_host_traj_pos_at. Cost O(degree). */
void lcp_host_traj_end(const lcp_host_traj_t *h, lcp_host_end_t *e);

/** s and d of lcp_host_traj_at (the same bits) without the speeds, given the end state
 *  e of h (lcp_host_traj_end): the scene check's position at each sample. Cost O(degree). */
void lcp_host_traj_pos_at(const lcp_host_traj_t *h, const lcp_host_end_t *e, lcp_real_t t, lcp_real_t *s_m,
                          lcp_real_t *d_m);

/** The first collision found, if any. */
typedef struct {
    lcp_real_t t_s;     /**< time of the first overlapping sample */
    int index;      /**< index into the prediction array, -1 if none */
} lcp_hit_t;

/** Do a host footprint at (s,d) and the prediction p at time t overlap (with margins)? */
int lcp_collision_overlap(const lcp_config_t *cfg, lcp_real_t hs, lcp_real_t hd, const lcp_prediction_t *p,
                          lcp_real_t t);

/**
 * Inevitable collision state test at the end t_end of a candidate: from the host's
 * state at t_end, brake at cfg->ics_decel_mps2 keeping d until stopped (at least
 * cfg->ics_horizon_s) and
 * check against the neighbours that are not behind the host (those behind are bound
 * by lcp_follower_brake()), among those whose bit is set in mask. @return 1 when that
 * braking manoeuvre still collides.
 * Cost: O(samples * n).
 */
static inline int lcp_collision_ics(const lcp_config_t *cfg, const lcp_host_traj_t *h, lcp_real_t t_end,
                                    const lcp_prediction_t *preds, unsigned n, uint64_t mask);

/** lcp_collision_ics() braking at ics_decel_mps2 (magnitude, > 0) instead of cfg->ics_decel_mps2:
 * no copy of the configuration (6-12 KiB) on the stack. Cost as lcp_collision_ics(). */
int lcp_collision_ics_at(const lcp_config_t *cfg, lcp_real_t ics_decel_mps2, const lcp_host_traj_t *h,
                         lcp_real_t t_end, const lcp_prediction_t *preds, unsigned n, uint64_t mask);

static inline int lcp_collision_ics(const lcp_config_t *cfg, const lcp_host_traj_t *h, lcp_real_t t_end,
                                    const lcp_prediction_t *preds, unsigned n, uint64_t mask)
{
    return lcp_collision_ics_at(cfg, cfg->ics_decel_mps2, h, t_end, preds, n, mask);
}

/**
 * Braking (m/s^2, >= 0) a follower at distance gap_m (bumper to bumper, >= 0) behind the
 * host needs to keep d_min_m when it closes at v_follower - v_host > 0 with constant
 * deceleration: dv^2 / (2 (gap - d_min)). Returns LCP_BRAKE_INFEASIBLE_MPS2 (util.h) when
 * the gap is below d_min and it closes in, or below d_min/2 at all; 0 when it does not
 * close in. Cost O(1).
 */
lcp_real_t lcp_follower_brake(lcp_real_t gap_m, lcp_real_t v_follower_mps, lcp_real_t v_host_mps, lcp_real_t d_min_m);

/**
 * Predicted neighbour positions on the fixed sample grid t_k = k * dt_s, sampled once per
 * tick where a check first needs them - a prediction's s when a check first looks at it,
 * its d at a sample only where s overlaps the host - so that each candidate check is a
 * table scan and a tick samples only what its checks look at (float keeps it at
 * 2 * 4 * LCP_MAX_OBJECTS * LCP_MAX_COLLISION_SAMPLES bytes).
 */
typedef struct {
    unsigned n;            /**< predictions of the scene */
    unsigned samples;      /**< samples per prediction, <= LCP_MAX_COLLISION_SAMPLES */
    lcp_real_t dt_s;
    const lcp_prediction_t *preds; /**< the n predictions (they must not change while the scene is used) */
    uint64_t sampled;      /**< bit i: s_m[i] holds prediction i's samples */
    uint32_t d_done[LCP_MAX_OBJECTS][(LCP_MAX_COLLISION_SAMPLES + 31) / 32]; /**< bit k: d_m[i][k] is set */
    float s_m[LCP_MAX_OBJECTS][LCP_MAX_COLLISION_SAMPLES];
    float d_m[LCP_MAX_OBJECTS][LCP_MAX_COLLISION_SAMPLES];
    float half_len_m[LCP_MAX_OBJECTS];   /**< half footprint length incl. host and margin */
    float half_wid_m[LCP_MAX_OBJECTS];
} lcp_scene_t;

/**
 * The scene of n (<= LCP_MAX_OBJECTS) predictions over [0, cfg->horizon_s]: their grid
 * and footprints; their samples are taken by lcp_scene_collides when first needed.
 * Cost O(n). Memory: *scene only (it refers to preds).
 */
void lcp_scene_build(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, lcp_scene_t *scene);

/** What a scene check looks at. */
typedef struct {
    uint64_t mask;         /**< scene objects to check (bit i = prediction i; ~0 for all) */
    lcp_real_t extra_long_m;   /**< added longitudinal margin: manoeuvres start only with room to
                                spare and continue with the nominal margin (no chatter) */
    lcp_real_t behind_until_s; /**< objects behind the host at this time (its followers then) are
                                checked only up to it: after the host has moved over, keeping
                                the distance is the follower's job (lcp_follower_brake) */
} lcp_check_t;

/**
 * Check h against the scene on the grid samples inside [t0, t1] (clipped to the
 * horizon) as `chk` says; the masked predictions not sampled yet are sampled into the
 * scene first. @return 1 and *hit (may be NULL) at the first overlap, else 0.
 * Cost O(samples * popcount(mask)).
 */
int lcp_scene_collides(lcp_scene_t *scene, const lcp_host_traj_t *h, lcp_real_t t0, lcp_real_t t1,
                       const lcp_check_t *chk, lcp_hit_t *hit);

/**
 * Braking (m/s^2, >= 0) a new follower needs behind the host: the larger of the
 * kinematic bound lcp_follower_brake() and the braking the following law of
 * control/control.h (the ACC model) would apply at that gap and speed difference. The
 * second is MOBIL's safety criterion (Kesting et al.) with that model: drivers keep a
 * time gap, they do not just avoid contact. Cost O(1).
 */
lcp_real_t lcp_follower_brake_need(const lcp_config_t *cfg, lcp_real_t gap_m, lcp_real_t v_follower_mps, lcp_real_t v_host_mps);

#ifdef __cplusplus
}
#endif
#endif /* LCP_WORLD_COLLISION_H */
