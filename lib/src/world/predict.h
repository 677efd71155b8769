/* SPDX-License-Identifier: Apache-2.0 */
/**
 * Neighbour tracks and their Frenet-frame polynomial prediction (sec. II-E).
 *
 * Each neighbour keeps a short history of road-frame positions. Its lateral motion
 * is a cubic d(s) fitted by weighted least squares (Givens QR, Eigen fixed-size
 * behind a C ABI, math/lsq.h) to its current position (weight 10), its history (weight 1) and
 * LCP_PRED_ANCHORS points on the centre line of the lane it is assumed to follow
 * (weight 3): its own lane when keeping, the adjacent lane when changing. Beyond
 * the last anchor it stays on that centre line. Its longitudinal motion keeps its
 * measured acceleration for LCP_PRED_ACCEL_S, then its speed; it never reverses.
 *
 * The prediction frame of a tick: s from the host centre now (forward +), d from
 * the centre of the host's lane now (left +). It does not move with the host.
 */
#ifndef LCP_WORLD_PREDICT_H
#define LCP_WORLD_PREDICT_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "math/poly.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Track slots are spread over this many tick phases for their history samples. */
#define LCP_TRACK_PHASES 5u

/** How long a neighbour's measured acceleration is assumed to last (s). */
#define LCP_PRED_ACCEL_S LCP_R(2.0)

/**
 * The extent of object o's box along the lane (*length_m) and across it (*width_m): the
 * lane-aligned rectangle around its length x width box turned by heading_rad,
 * L |cos| + W |sin| and W |cos| + L |sin|. Every footprint of the world (grid cells,
 * gaps, collision checks) is lane-aligned, so a car standing angled across a lane line
 * is counted with the room it takes in both lanes. Cost O(1).
 */
void lcp_object_extent(const lcp_object_t *o, lcp_real_t *length_m, lcp_real_t *width_m);

/** One history sample in the road frame (s by host odometry, d from lane 0 centre). */
typedef struct {
    lcp_real_t s_m, d_m;
} lcp_hist_sample_t;

/** A neighbour track: identity and history ring. */
typedef struct {
    uint16_t id;
    uint8_t used;
    uint8_t count;           /**< samples in hist, <= LCP_HISTORY_LEN */
    uint8_t head;            /**< index of the newest sample */
    uint8_t seen;            /**< seen in the current tick */
    uint8_t phase;           /**< sampling phase in ticks (slot % LCP_TRACK_PHASES) */
    uint64_t last_seen_us;
    uint64_t last_sample_us;
    lcp_hist_sample_t hist[LCP_HISTORY_LEN];
    /* The last lateral fit, in the road frame, reused until the next history sample
     * (refits are spread over ticks by the sampling phase of each track slot). */
    uint8_t has_fit;
    uint8_t fit_behaviour;
    lcp_poly_t fit_d;              /* d_road(x), x = s_road - fit_s_road_m */
    lcp_real_t fit_s_road_m, fit_span_m, fit_d_end_road_m;
} lcp_track_t;

/** A neighbour's predicted motion in the tick frame. */
typedef struct {
    uint16_t id;
    lcp_real_t s0_m, v0_mps, a_mps2;   /**< longitudinal start, speed, acceleration */
    lcp_real_t v_pace_mps;             /**< mean speed over its track's history (v0_mps without one) */
    lcp_poly_t d_of_s;             /**< d(x) with x = s - s_poly0_m, valid for x <= s_span_m */
    lcp_real_t s_poly0_m;              /**< origin of d_of_s (tick frame; = s0_m when just fitted) */
    lcp_real_t s_span_m;
    lcp_real_t d_end_m;                /**< lane centre followed beyond s_span_m */
    lcp_real_t length_m, width_m;
    int8_t lane_rel;               /**< lane now relative to the host's (-1 right, 0 own, +1 left) */
    int8_t lane_rel_end;           /**< lane it is predicted to end in */
} lcp_prediction_t;

/**
 * Fit the prediction of one object from its track history: a weighted least-squares cubic
 * d(s) through its position now (weight cfg->pred_w_now), its history (cfg->pred_w_history
 * each) and lane-centre anchors ahead (cfg->pred_w_anchor each).
 * @param host_s_road_m host odometry now; @param host_lane_d_m d of the host lane centre
 *        in the road frame; @param lane_width_m lane width.
 * Cost: one lcp_lsq_poly_fit. Memory: none beyond *out.
 */
lcp_err_t lcp_predict_fit(const lcp_config_t *cfg, const lcp_object_t *obj, const lcp_track_t *track,
                          lcp_real_t host_speed_mps, lcp_real_t host_s_road_m, lcp_real_t host_lane_d_m, lcp_real_t host_offset_m,
                          lcp_real_t lane_width_m, lcp_prediction_t *out);

/** Predicted position (tick frame) and speed of p at time t >= 0. Cost O(1). */
void lcp_predict_at(const lcp_prediction_t *p, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *d_m, lcp_real_t *v_mps);

/** The longitudinal part of lcp_predict_at (the same bits of *s_m and *v_mps) without the
 *  lateral polynomial, for checks that need only s and v. Cost O(1). */
void lcp_predict_lon_at(const lcp_prediction_t *p, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *v_mps);

/** The lateral part of lcp_predict_at: *d_m of the time at which lcp_predict_lon_at gave
 *  s_m (the same bits), for checks that need d only where s says it matters. Cost O(1). */
lcp_real_t lcp_predict_d_of_s(const lcp_prediction_t *p, lcp_real_t s_m);

/** s_m[k] and d_m[k] (k < ns) = lcp_predict_at of p at t = dt_s k, rounded to float (the
 *  same bits as calling it for each k): the scene's sampling, made of the two below.
 *  Cost O(ns). */
void lcp_predict_samples(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned ns, float *s_m, float *d_m);

/** The s_m[k] of lcp_predict_samples alone (the same bits). Cost O(ns). */
void lcp_predict_samples_s(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned ns, float *s_m);

/** The d_m[k] of lcp_predict_samples for one k (the same bits): the scene takes d only
 *  where s says it matters. Cost O(1). */
float lcp_predict_sample_d(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned k);

#ifdef __cplusplus
}
#endif
#endif /* LCP_WORLD_PREDICT_H */
