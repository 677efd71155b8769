/* SPDX-License-Identifier: Apache-2.0 */
/**
 * The world model of one tick: everything the planner knows about the scene, built once
 * per tick from the sanitised inputs, then only read.
 *
 *   tracks       neighbour histories by id (kept across ticks, world/predict.h)
 *   predictions  one Frenet-frame prediction per object (tick frame, world/predict.h)
 *   bodies       each object's body now (as measured) for the grid and the pattern
 *   scene        the predictions sampled on the collision grid (world/collision.h)
 *   host         speed, lane centre, lateral state, validity of each input group
 * and the lane and gap queries that the segments ask (leaders, followers, gaps). The
 * laws that act on them (following, yield, adjacent lanes) are the rules' (rules/follow.h).
 *
 * Frames: the tick frame has s from the host centre now (forward +) and d from the
 * centre of the host's lane now (left +); road-frame d counts from the centre of lane 0.
 */
#ifndef LCP_WORLD_H
#define LCP_WORLD_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "decide/grid.h"
#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"
#include "world/collision.h"
#include "world/predict.h"
#include "math/real.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    /* kept across ticks */
    lcp_track_t tracks[LCP_MAX_OBJECTS];
    lcp_real_t host_s_road_m;               /**< host odometry along the lane, from a base that moves
                                                 with the host (lcp_world_rebase_if_far) */
    lcp_real_t rebased_m;                   /**< how far the base moved this tick (0 or LCP_ODO_REBASE_M) */
    /* this tick (valid after lcp_world_build) */
    const lcp_config_t *cfg;
    const lcp_inputs_t *in;             /**< the sanitised inputs */
    uint64_t now_us;                    /**< time of this tick */
    lcp_real_t dt_s;                        /**< time since the last tick */
    lcp_real_t v_mps;                       /**< host speed */
    lcp_real_t lane_d_road_m;               /**< host lane centre, road frame */
    lcp_real_t d_m, vd_mps;                 /**< host lateral position / speed, tick frame */
    lcp_real_t lane_time_gap_s;             /**< the lane law's time gap: cfg->time_gap_s, less while it
                                                 relaxes after a change (set by the planner after the build) */
    uint8_t host_ok, lane_ok, objects_ok, request_ok; /**< LCP_VALID_* groups valid */
    unsigned n;                         /**< objects = predictions = bodies */
    lcp_prediction_t preds[LCP_MAX_OBJECTS];
    lcp_body_t now[LCP_MAX_OBJECTS];    /**< bodies as measured now */
    lcp_scene_t scene;
} lcp_world_t;

/** Move the odometry base forward when the host is far from it, shifting every position
 *  the world keeps (host, track histories, fits) by the same amount; sets rebased_m, which
 *  positions kept elsewhere must be shifted by. Cost O(tracks x history). */
void lcp_world_rebase_if_far(lcp_world_t *w);

/** Forget every track (a time jump makes their histories meaningless). Cost O(tracks). */
void lcp_world_forget(lcp_world_t *w);

/**
 * Build this tick's world: host values, odometry (advanced by dt_s), tracks and their
 * predictions (world/tracks.c), bodies and the scene (its samples are taken by the
 * checks that need them, lcp_scene_collides). `in` must be sanitised and must outlive the
 * tick. Prediction fits that fail fall back to straight motion and are counted in
 * *fallbacks.
 * @return LCP_OK or LCP_ERR_NULL. Cost: one fit per track that has a new history
 * sample + the scene's footprints, O(LCP_MAX_OBJECTS). Memory: *w only.
 */
lcp_err_t lcp_world_build(lcp_world_t *w, const lcp_config_t *cfg, uint64_t now_us, lcp_real_t dt_s,
                          const lcp_inputs_t *in, uint32_t *fallbacks);

/**
 * Update the tracks with this tick's objects and write one prediction per object into
 * w->preds (world/tracks.c); needs the host fields of *w set. Cost O(n * LCP_MAX_OBJECTS)
 * plus the fits.
 */
void lcp_world_tracks_update(lcp_world_t *w, uint64_t now_us, uint32_t *fallbacks);

/** Bodies of the objects at tau >= 0 s with the host at constant speed: w->now for 0,
 *  the predictions otherwise (written to out, the world is only read). @return the array. Cost O(n). */
const lcp_body_t *lcp_world_bodies_at(const lcp_world_t *w, lcp_real_t tau_s, lcp_body_t out[LCP_MAX_OBJECTS]);

/** +1 left, -1 right, 0 none. */
int lcp_side_sign(lcp_side_t s);

/** Is there a lane on `side` of the host? */
int lcp_world_has_lane(const lcp_world_t *w, lcp_side_t side);

/** Predictions whose lane now or at the end of their prediction is lane a or b
 *  (relative to the host lane), as a bit mask over w->preds. Cost O(n). */
uint64_t lcp_world_lane_mask(const lcp_world_t *w, int lane_a, int lane_b);

/** The nearest body ahead counted in `lane`: by its lane now or predicted (predicted != 0)
 *  or now only (lcp_world_leader, lcp_world_leader_now). Cost O(n). */
int lcp_world_leader_of(const lcp_world_t *w, int lane, int predicted, lcp_real_t *gap_m, lcp_real_t *v_mps);

/** Nearest object ahead in relative lane `lane` (now or predicted) - for the own lane
 *  (lane 0) also any body whose width overlaps the host's corridor now (within
 *  cfg.corridor_margin_m), whatever lane its centre is in: index into w->preds, or -1;
 *  *gap_m bumper to bumper (>= 0) and *v_mps its speed when found. Cost O(n). */
static inline int lcp_world_leader(const lcp_world_t *w, int lane, lcp_real_t *gap_m, lcp_real_t *v_mps)
{
    return lcp_world_leader_of(w, lane, 1, gap_m, v_mps);
}

/** lcp_world_leader() counting a body in `lane` by where its centre is now, not where its
 *  prediction ends (the corridor rule for lane 0 kept): the leader of a lane the host is
 *  leaving, which a body only predicted to enter it later does not lead. Cost O(n). */
static inline int lcp_world_leader_now(const lcp_world_t *w, int lane, lcp_real_t *gap_m, lcp_real_t *v_mps)
{
    return lcp_world_leader_of(w, lane, 0, gap_m, v_mps);
}

/** Whether body i overlaps the host's corridor laterally now (within
 *  cfg.corridor_margin_m): a vehicle straddling the lane line ahead (a sublane merge, a
 *  change half done) blocks the host whatever lane its centre is counted in. O(1). */
static inline int lcp_world_in_corridor(const lcp_world_t *w, unsigned i)
{
    return lcp_fabs(w->now[i].d_m - w->d_m) <
           LCP_R(0.5) * (w->now[i].width_m + w->cfg->host_width_m) + w->cfg->corridor_margin_m;
}

/**
 * The gap in target lane `tgt` (relative) a behaviour aims for: its leader and follower
 * predictions (NULL at an open end). Gaps are the spaces between consecutive target-lane
 * vehicles (sorted by s) plus the open ends. Lane change and wait aim for the gap beside
 * the host. Accelerate, in a mandatory change, aims for the gap beside when its follower
 * is behind the host's rear but closer than the start needs (follower_min_gap_s at its
 * speed plus d_min) and the gap holds that room, the host and the leader's share
 * (leader_time_gap_s at its speed plus d_min): LCP_GAP_BESIDE, get ahead of that car;
 * otherwise for the nearest gap ahead of the vehicles beside/ahead of the host that is
 * long enough (host length + 2 d_min). Decelerate aims for the nearest long-enough gap
 * behind.
 * Cost O(n^2) (insertion sort of <= LCP_MAX_OBJECTS).
 */
lcp_gap_t lcp_world_gap(const lcp_world_t *w, int tgt, lcp_behaviour_t b, const lcp_prediction_t **leader,
                        const lcp_prediction_t **follower);

/** lcp_world_gap() where the car with track id paced_id (has_paced != 0: a follower found
 *  keeping pace with the host, segments/paced.c) is no follower to get ahead of. */
lcp_gap_t lcp_world_gap_paced(const lcp_world_t *w, int tgt, lcp_behaviour_t b, int has_paced, uint16_t paced_id,
                              const lcp_prediction_t **leader, const lcp_prediction_t **follower);

#ifdef __cplusplus
}
#endif
#endif /* LCP_WORLD_H */
