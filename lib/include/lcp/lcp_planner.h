/**
 * @file lcp_planner.h
 * @brief The planner: one deterministic, fixed-allocation tick.
 *
 * Usage:
 * @code
 *   static lcp_planner_t planner;          // ~ sizeof(lcp_planner_t), no heap anywhere
 *   lcp_config_t cfg; lcp_config_default(&cfg);
 *   if (lcp_planner_init(&planner, &cfg) != LCP_OK) { ... }
 *   every tick: lcp_planner_tick(&planner, now_us, &inputs, &outputs);
 * @endcode
 *
 * Worst-case work per tick, bounded by lcp_limits.h:
 *   tracks and predictions      LCP_MAX_OBJECTS fits of LCP_PRED_ROWS x 4 (QR)
 *   scene sampling              LCP_MAX_OBJECTS * LCP_MAX_COLLISION_SAMPLES predictions
 *   pattern                     (1 + LCP_PATTERN_FUT_COLS) columns * LCP_MAX_OBJECTS
 *   segment 1                   up to 4 behaviours * LCP_MAX_LON_T * LCP_MAX_LON_V candidates
 *   segment 2                   up to 3 plans * LCP_MAX_LAT_T * LCP_MAX_LAT_END candidates,
 *                               each checked against <= LCP_MAX_OBJECTS on <= LCP_MAX_COLLISION_SAMPLES
 * In the default mode candidates are checked in cost order and the search stops at the
 * first feasible one; lcp_config_t.full_enumeration switches that (and the category
 * gating) off for benchmarking the baseline.
 *
 * State machine (lcp_segment_t): IDLE -> BEHAVIOUR on a new request (the request must
 * return to NONE after a change completes or is cancelled before another one starts);
 * BEHAVIOUR -> MOTION when the change is feasible for start_confirm_ticks ticks and the
 * classifier does not prefer to wait; BEHAVIOUR -> CANCELLED on withdrawal, input loss,
 * timeout or a deadline that can no longer be met; MOTION -> COMPLETE at the target lane
 * centre; MOTION -> ABORTING (or finish) after abort_confirm_ticks unsafe ticks or on
 * input loss; ABORTING -> CANCELLED (reason ABORT_DONE) back in the origin lane.
 */
#ifndef LCP_PLANNER_H
#define LCP_PLANNER_H

#include <stdint.h>

#include "lcp/lcp_collision.h"
#include "lcp/lcp_config.h"
#include "lcp/lcp_error.h"
#include "lcp/lcp_pattern.h"
#include "lcp/lcp_predict.h"
#include "lcp/lcp_tracking.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Counters kept across ticks (conditions that do not fail a tick are counted here). */
typedef struct {
    uint32_t ticks;
    uint32_t input_errors;     /**< ticks whose inputs were (partly) rejected */
    uint32_t objects_dropped;  /**< objects ignored (bad values, duplicates, overflow) */
    uint32_t time_errors;      /**< now_us went backwards / jumped */
    uint32_t prediction_fallbacks; /**< prediction fits that failed */
    uint32_t lane_changes, aborts, cancels;
    lcp_envelope_stats_t envelope;
} lcp_counters_t;

/**
 * All planner state. Plain data, fixed size; fields are private to lib/ (read
 * `counters` if you like, write nothing).
 */
typedef struct {
    lcp_config_t cfg;
    uint32_t magic;
    uint64_t last_us;
    uint8_t have_last;
    double host_s_road_m;      /* odometry along the lane */
    lcp_track_t tracks[LCP_MAX_OBJECTS];
    lcp_prediction_t preds[LCP_MAX_OBJECTS];
    unsigned n_preds;
    lcp_scene_t scene;
    lcp_pattern_t pattern;
    /* state machine */
    lcp_segment_t segment;
    lcp_side_t side;
    lcp_behaviour_t behaviour;
    lcp_gap_t gap;
    uint8_t armed;             /* a new request may start a change */
    uint64_t seg_start_us;
    unsigned confirm_count, unsafe_count;
    uint8_t lc_feasible_prev;  /* the change-now plan was feasible on the last tick */
    /* committed lateral plan (motion / abort), road frame origin at plan start */
    lcp_host_traj_t plan;
    uint64_t plan_t0_us;
    double plan_s0_road_m, plan_d0_road_m;
    double target_d_road_m, origin_d_road_m;
    double t_lateral_s, t_behaviour_s;
    /* segment-1 plan of this tick */
    lcp_poly_t lon_plan;
    double lon_T_s;
    uint8_t have_lon_plan;
    double follower_brake_mps2;
    uint16_t gap_leader_id, gap_follower_id;
    double prev_accel_mps2, prev_curv_1pm;
    lcp_counters_t counters;
    /* Per-tick workspace (kept here, not on the stack, to bound the stack per tick). */
    lcp_inputs_t work_inputs;
    lcp_object_t work_objects[LCP_MAX_OBJECTS];
} lcp_planner_t;

/**
 * Validate cfg, copy it, and reset all state.
 * @return LCP_OK; LCP_ERR_NULL; LCP_ERR_CONFIG (planner left unusable).
 * Cost O(sizeof(lcp_planner_t)). Memory: *planner only.
 */
lcp_err_t lcp_planner_init(lcp_planner_t *planner, const lcp_config_t *cfg);

/**
 * One planning tick at time now_us (monotonic, microseconds).
 *
 * Inputs are validated first: non-finite or out-of-range host/lane values clear the
 * matching validity bits, bad objects and duplicate ids are dropped, too many objects
 * are cut to LCP_MAX_OBJECTS; outputs.input_error says what was found (first error).
 * The tick always produces finite, enveloped outputs.
 *
 * @return LCP_OK, or LCP_ERR_NULL / LCP_ERR_NOT_INIT (outputs zeroed, if given), or the
 *         input error of this tick (outputs are still valid and safe).
 * Cost: see the bound above (no allocation, no I/O). Stack: a few KiB (see README).
 */
lcp_err_t lcp_planner_tick(lcp_planner_t *planner, uint64_t now_us, const lcp_inputs_t *inputs,
                           lcp_outputs_t *outputs);

/** Static name of a behaviour / segment / reason / category (for logs and tools). */
const char *lcp_behaviour_name(lcp_behaviour_t b);
const char *lcp_segment_name(lcp_segment_t s);
const char *lcp_reason_name(lcp_reason_t r);
const char *lcp_category_name(lcp_category_t c);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PLANNER_H */
