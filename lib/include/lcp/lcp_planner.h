/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_planner.h
 * @brief The planner: one deterministic, fixed-allocation tick.
 *
 * Usage:
 * @code
 *   static lcp_planner_t planner;          // LCP_PLANNER_STORAGE_BYTES, no heap anywhere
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
 * State machine (lcp_segment_t, transition table in lib/src/segments/fsm.c): IDLE ->
 * BEHAVIOUR on a new request (the request must return to NONE after a change completes
 * or is cancelled before another one starts); BEHAVIOUR -> MOTION when the change is
 * feasible for start_confirm_s and the classifier does not prefer to wait;
 * BEHAVIOUR -> CANCELLED on withdrawal, input loss, timeout or a deadline that can no
 * longer be met; MOTION -> COMPLETE at the target lane centre; MOTION -> ABORTING (or a
 * new MOTION plan that finishes) after abort_confirm_s of unsafe ticks or on input loss;
 * MOTION -> CANCELLED (reason ABORT_DONE) when the plan's time has run out with the
 * host's centre still outside the target lane (a request still held is tried again);
 * ABORTING -> CANCELLED (reason ABORT_DONE) back in the origin lane; COMPLETE and
 * CANCELLED last one tick; any -> IDLE when time jumps.
 */
#ifndef LCP_PLANNER_H
#define LCP_PLANNER_H

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Counters of output-envelope interventions (lcp_counters_t.envelope). */
typedef struct {
    uint32_t accel_clipped, jerk_clipped, curvature_clipped, curvature_rate_clipped, not_finite;
} lcp_envelope_stats_t;

/** Counters kept across ticks (conditions that do not fail a tick are counted here). */
typedef struct {
    uint32_t ticks;
    uint32_t input_errors;     /**< ticks whose inputs were (partly) rejected */
    uint32_t objects_dropped;  /**< objects ignored (bad values, duplicates, overflow) */
    uint32_t time_errors;      /**< now_us went backwards / jumped */
    uint32_t prediction_fallbacks; /**< prediction fits that failed */
    uint32_t plan_errors;      /**< segment plans that returned an error (treated as infeasible) */
    uint32_t illegal_transitions; /**< segment changes the transition table refused */
    uint32_t lane_changes, aborts, cancels;
    uint32_t aborts_after_crossing; /**< returns decided after the host's centre crossed the lane line */
    uint32_t no_safe_option;   /**< ticks that found neither finishing nor returning safe (held the lane) */
    uint32_t inputs_invalid;   /**< ticks with an input group the sender marked invalid (a valid bit clear) */
    lcp_envelope_stats_t envelope;
} lcp_counters_t;

/**
 * Bytes of planner state for the compile-time limits: an upper bound of the private
 * state (lib/src/planner_state.h), checked there by _Static_assert. It grows with the
 * config, the inputs, and per object with its track history, prediction and scene
 * samples.
 */
#define LCP_PLANNER_STORAGE_BYTES                                                                      \
    (sizeof(lcp_config_t) + sizeof(lcp_inputs_t) + 8192u +                                              \
     (unsigned)LCP_MAX_OBJECTS * (448u + 8u * (unsigned)LCP_MAX_COLLISION_SAMPLES + 16u * (unsigned)LCP_HISTORY_LEN))

/**
 * All planner state, opaque: plain storage of a fixed size that the caller owns (static,
 * on a stack, in a struct). Only lcp_planner_*() touch it; read the counters with
 * lcp_planner_counters().
 */
typedef union {
    unsigned char opaque_[LCP_PLANNER_STORAGE_BYTES];
    lcp_real_t align_double_;
    uint64_t align_u64_;
    void *align_ptr_;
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

/**
 * The planner's counters, or NULL when planner is NULL or not initialised.
 * Cost O(1). Memory: none (points into *planner).
 */
const lcp_counters_t *lcp_planner_counters(const lcp_planner_t *planner);

/** Static name of a behaviour / segment / reason / category / side / gap / object
 *  behaviour (the X-macro lists of lcp_types.h); "?" out of range, and for every value in
 *  an embedded build (CMake LCP_EMBEDDED=ON: no names carried). Cost O(1). */
const char *lcp_behaviour_name(lcp_behaviour_t b);
const char *lcp_segment_name(lcp_segment_t s);
const char *lcp_reason_name(lcp_reason_t r);
const char *lcp_rule_name(lcp_rule_t r);
const char *lcp_veto_name(lcp_veto_t v);
const char *lcp_category_name(lcp_category_t c);
const char *lcp_side_name(lcp_side_t s);
const char *lcp_gap_name(lcp_gap_t g);
const char *lcp_obj_behaviour_name(lcp_obj_behaviour_t b);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PLANNER_H */
