/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_config.h
 * @brief Planner parameters: one table of defaults with units and ranges.
 *
 * | field                     | default | unit   | range        | meaning |
 * |---------------------------|---------|--------|--------------|---------|
 * | tick_s                    | 0.02    | s      | 0.005..0.1   | nominal tick period |
 * | host_length_m             | 4.7     | m      | 2..20        | host length |
 * | host_width_m              | 1.85    | m      | 1..3         | host width |
 * | wheelbase_m               | 2.8     | m      | 1.5..8       | for steering = atan(L * kappa) |
 * | d_min_m                   | 6.0     | m      | 1..50        | eq. (2)/(4): minimum safe distance |
 * | alpha_s                   | 0.8     | s      | 0..3         | eq. (2)/(4): time constant |
 * | beta                      | 1.2     | -      | 1.01..3      | centre cell = beta * host length |
 * | back_factor               | 1.5     | -      | 1..3         | back cells = back_factor * front size |
 * | v_max_mps                 | 36.0    | m/s    | 5..70        | speed bound |
 * | v_set_mps                 | 30.0    | m/s    | 0..v_max     | cruise speed when free |
 * | a_max_mps2                | 2.0     | m/s^2  | 0.1..4       | acceleration bound (output envelope) |
 * | a_min_mps2                | -3.5    | m/s^2  | -8..-0.1     | deceleration bound (output envelope) |
 * | jerk_max_mps3             | 2.5     | m/s^3  | 0.1..20      | longitudinal jerk bound |
 * | a_lat_max_mps2            | 2.0     | m/s^2  | 0.1..6       | eq. (8) lateral acceleration bound |
 * | j_lat_max_mps3            | 5.0     | m/s^3  | 0.1..20      | lateral jerk bound (output; UN R79's limit for lane-change systems) |
 * | time_gap_s                | 1.5     | s      | 0.5..4       | following time gap in lane keeping |
 * | lon_t_min_s, lon_t_max_s  | 1, 8    | s      | 0.5..20      | segment-1 operation times sampled |
 * | lon_t_step_s              | 1.0     | s      | 0.1..5       | |
 * | lon_dv_step_mps           | 1.0     | m/s    | 0.1..10      | final-speed grid step |
 * | lon_dv_count              | 7       | -      | 1..(LCP_MAX_LON_V+1)/2 | speeds each side of v0 |
 * | w_dist, w_acc             | 1, 4    | -      | >= 0         | eq. (5) weights |
 * | lat_t_min_s, lat_t_max_s  | 3, 7    | s      | 1..15        | segment-2 durations sampled |
 * | lat_t_step_s              | 0.5     | s      | 0.1..5       | |
 * | lat_end_offset_m          | 0.2     | m      | 0..1         | terminal offsets sampled: -x, 0, +x |
 * | w_jerk,w_time,w_error     | 1,5,10  | -      | >= 0         | eq. (7) weights; w_time fitted to NGSIM lane changes (lcp fit) |
 * | w_heading, w_smooth       | 100, 10 | -      | >= 0         | eq. (7) weights |
 * | horizon_s                 | 8.0     | s      | 2..12        | prediction / collision horizon |
 * | collision_dt_s            | 0.2     | s      | 0.05..1      | collision sampling step |
 * | margin_long_m, margin_lat_m | 1.0, 0.3 | m   | 0..10, 0..2  | footprint margins |
 * | start_margin_m            | 3.0     | m      | 0..20        | extra longitudinal margin to start a manoeuvre |
 * | ics_brake_mps2            | -4.0    | m/s^2  | -10..-1      | ICS test: braking manoeuvre |
 * | ics_horizon_s             | 3.0     | s      | 0.5..10      | ICS test: how long after a candidate |
 * | follower_brake_max_mps2   | 2.5     | m/s^2  | 0.1..8       | max braking imposed on new follower (the ACC law's comfortable 1.5 plus 1 of closing; a start takes 80 %) |
 * | leader_brake_max_mps2     | 1.0     | m/s^2  | 0.1..4       | max braking behind the new leader (a mandatory change: raised with urgency toward follower_brake_mandatory_mps2) |
 * | history_dt_s              | 0.1     | s      | tick..1      | prediction history sampling |
 * | track_timeout_s           | 0.5     | s      | 0.05..5      | forget a track not seen this long |
 * | start_confirm_ticks       | 3       | ticks  | 1..50        | hysteresis to start lateral motion |
 * | abort_confirm_ticks       | 3       | ticks  | 1..50        | hysteresis to abort |
 * | max_behaviour_s           | 25      | s      | 1..300       | give up segment 1 after this long |
 * | urgency_dist_m            | 1000    | m      | 10..5000     | distance where urgency starts |
 * | urgency_time_s            | 40      | s      | 1..600       | time where urgency starts |
 * | invalid_decel_mps2        | -1.5    | m/s^2  | -4..0        | comfortable deceleration on input loss |
 * | lane_end_margin_m         | 10.0    | m      | 0..100       | own lane ends: stop this far before the end |
 * | mandatory_urgent_m        | 500.0   | m      | 10..2000     | mandatory change: gap acceptance tightens below this distance |
 * | follower_brake_mandatory_mps2 | 3.0 | m/s^2  | follower_brake_max..8 | new-follower braking accepted at the end of a mandatory change |
 * | behaviour_hysteresis      | 0.05    | -      | 0..10        | score margin a segment-1 behaviour must win by to replace the current one |
 * | behaviour_dwell_s         | 2.0     | s      | 0..10        | minimum time between two segment-1 behaviour switches |
 * | follower_time_gap_s       | 1.0     | s      | 0.3..4       | time gap the new follower is judged to keep (its following law in gap acceptance) |
 * | follower_min_gap_s        | 0.6     | s      | 0..3         | a change starts only with at least this time gap of the new follower at the crossing |
 * | leader_time_gap_s         | 0.7     | s      | 0.3..4       | time gap the host keeps behind its new leader during a change (the check and the lateral motion's following law) |
 * | adjacent_dv_max_mps       | 10.0    | m/s    | 0..40        | lane keeping and segment 1: the host passes a car ahead in a lane beside its own at most this much faster (it brakes to that speed by the time it reaches the car; 0 = no limit) |
 * | wait_patience_s           | 3.0     | s      | 0..60        | a wait that has not started the change after this long gives way to a feasible accelerate / decelerate whatever the scores (0 = never: the classifier alone) |
 * | retry_after_cancel_s      | 3.0     | s      | 0..60        | a request still held after CANCEL_NO_GAP is tried again after this (0 = never) |
 * | preview_dt_s              | 0.5     | s      | 0.05..2      | spacing of the trajectory preview |
 * | lane_hold_s               | 0.3     | s      | 0..2         | a lane field bad while marked valid: the lane state is estimated by odometry this long, then the lane counts as lost (docs/faults.md) |
 * | full_enumeration          | 0       | -      | 0, 1         | baseline: no gating, no pruning |
 * | pattern_future            | 1       | -      | 0, 1         | 1: P over [-t_p, +t_f] (eq. 9, predicted +1..+3 s columns); 0: over [-t_p, 0] (eq. 10), future columns 0 |
 * | rules_disabled            | 0       | -      | LCP_RULES_DISABLEABLE bits | rules that do not bind (bit LCP_RULE_BIT(r), lcp_rules.h; the SAFETY rules cannot be disabled; docs/rules.md) |
 * | weights                   | see below | -      | finite       | classifier W (eq. 10), defaults in lib/src/decide/behaviour.c |
 */
#ifndef LCP_CONFIG_H
#define LCP_CONFIG_H

#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_real.h"
#include "lcp/lcp_rules.h"

#ifdef __cplusplus
extern "C" {
#endif

/** All planner parameters (see the table above). Plain data; copy freely. */
typedef struct {
    lcp_real_t tick_s;
    lcp_real_t host_length_m, host_width_m, wheelbase_m;
    lcp_real_t d_min_m, alpha_s, beta, back_factor;
    lcp_real_t v_max_mps, v_set_mps;
    lcp_real_t a_max_mps2, a_min_mps2, jerk_max_mps3, a_lat_max_mps2, j_lat_max_mps3;
    lcp_real_t time_gap_s;
    lcp_real_t lon_t_min_s, lon_t_max_s, lon_t_step_s, lon_dv_step_mps;
    unsigned lon_dv_count;
    lcp_real_t w_dist, w_acc;
    lcp_real_t lat_t_min_s, lat_t_max_s, lat_t_step_s, lat_end_offset_m;
    lcp_real_t w_jerk, w_time, w_error, w_heading, w_smooth;
    lcp_real_t horizon_s, collision_dt_s, margin_long_m, margin_lat_m, start_margin_m;
    lcp_real_t ics_brake_mps2, ics_horizon_s, follower_brake_max_mps2, leader_brake_max_mps2;
    lcp_real_t history_dt_s, track_timeout_s;
    unsigned start_confirm_ticks, abort_confirm_ticks;
    lcp_real_t max_behaviour_s, urgency_dist_m, urgency_time_s, invalid_decel_mps2;
    lcp_real_t lane_end_margin_m, mandatory_urgent_m, follower_brake_mandatory_mps2;
    lcp_real_t behaviour_hysteresis, behaviour_dwell_s, follower_time_gap_s, retry_after_cancel_s, follower_min_gap_s;
    lcp_real_t leader_time_gap_s, wait_patience_s, adjacent_dv_max_mps;
    lcp_real_t preview_dt_s;
    lcp_real_t lane_hold_s;
    /** 1: benchmark baseline, no category gating and no cost-ordered early stop. */
    unsigned full_enumeration;
    /** 1: the pattern has the predicted columns (eq. 9); 0: history and now only (eq. 10). */
    unsigned pattern_future;
    /** Rules that do not bind (bits LCP_RULE_BIT of lcp_rules.h; only LCP_RULES_DISABLEABLE). */
    unsigned rules_disabled;
    /** Classifier weights W[behaviour][row][column] of eq. (10), y_b = sum W * P. */
    lcp_real_t weights[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
} lcp_config_t;

/**
 * @brief Fill cfg with the documented defaults (the table above; W from lib/src/decide/behaviour.c).
 * Cost: O(size of weights). Memory: none beyond *cfg.
 */
void lcp_config_default(lcp_config_t *cfg);

/**
 * @brief Check every field against its range and the sampling grids against the
 *        compile-time capacities.
 * @param[out] bad_field if not NULL, set to the name of the first bad field (static string).
 * @return LCP_OK, LCP_ERR_NULL or LCP_ERR_CONFIG.
 * Cost: O(size of weights). Memory: none.
 */
lcp_err_t lcp_config_validate(const lcp_config_t *cfg, const char **bad_field);

/**
 * @brief The default classifier in factored form: W[b][r][c] = rows[r][b] * cols[c]
 *        (rows: per-feature weights for LC, WAIT, ACC, DEC; cols: the column kernel,
 *        a ramp over the history towards "now" summing to 1/2 and 1/6 per future column).
 * Cost: O(ROWS * BEHAVIOURS + COLS). Memory: none.
 */
void lcp_config_weight_factors_default(lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], lcp_real_t cols[LCP_PATTERN_COLS]);

/**
 * @brief Set cfg->weights from factors: W[b][r][c] = rows[r][b] * cols[c]. Values are not
 *        checked here (lcp_config_validate() does). Cost: O(size of weights). Memory: none.
 */
void lcp_config_set_weight_factors(lcp_config_t *cfg, const lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS],
                                   const lcp_real_t cols[LCP_PATTERN_COLS]);

/** @brief Static name of pattern row r ("bias", "tgt_side.speed", "host_speed", ... as in
 *  lcp_types.h, LCP_PR_*), "?" out of range. Cost O(1). */
const char *lcp_pattern_row_name(unsigned r);

/** Sampled segment-1 operation times for cfg (floor((max-min)/step)+1). */
unsigned lcp_config_lon_t_count(const lcp_config_t *cfg);
/** Sampled segment-2 durations for cfg. */
unsigned lcp_config_lat_t_count(const lcp_config_t *cfg);

#ifdef __cplusplus
}
#endif
#endif /* LCP_CONFIG_H */
