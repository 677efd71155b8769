/* SPDX-License-Identifier: Apache-2.0 */
/* Planner defaults and their validation (table in lcp_config.h). */
#include "lcp/lcp_config.h"

#include "math/real.h"
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "decide/behaviour.h"

unsigned lcp_config_lon_t_count(const lcp_config_t *cfg)
{
    return (unsigned)lcp_floor((cfg->lon_t_max_s - cfg->lon_t_min_s) / cfg->lon_t_step_s + LCP_R(1e-9)) + 1u;
}

unsigned lcp_config_lat_t_count(const lcp_config_t *cfg)
{
    return (unsigned)lcp_floor((cfg->lat_t_max_s - cfg->lat_t_min_s) / cfg->lat_t_step_s + LCP_R(1e-9)) + 1u;
}

/* Every real-valued field once: default and range (the table of lcp_config.h), as an
 * X-macro that makes parallel arrays: no pointer per field, names in one block. */
#define LCP_CONFIG_REALS(X) \
    X(tick_s, 0.02, 0.005, 0.1) \
    X(host_length_m, 4.7, 2.0, 20.0) \
    X(host_width_m, 1.85, 1.0, 3.0) \
    X(wheelbase_m, 2.8, 1.5, 8.0) \
    X(d_min_m, 6.0, 1.0, 50.0) \
    X(alpha_s, 0.8, 0.0, 3.0) \
    X(beta, 1.2, 1.01, 3.0) \
    X(back_factor, 1.5, 1.0, 3.0) \
    X(v_max_mps, 36.0, 5.0, 70.0) \
    X(v_set_mps, 30.0, 0.0, 70.0) \
    X(a_max_mps2, 2.0, 0.1, 4.0) \
    X(decel_max_mps2, 3.5, 0.1, 8.0) \
    X(jerk_max_mps3, 2.5, 0.1, 20.0) \
    X(a_lat_max_mps2, 2.0, 0.1, 6.0) \
    X(j_lat_max_mps3, 5.0, 0.1, 20.0) \
    X(time_gap_s, 1.5, 0.5, 4.0) \
    X(lon_t_min_s, 1.0, 0.5, 20.0) \
    X(lon_t_max_s, 8.0, 0.5, 20.0) \
    X(lon_t_step_s, 1.0, 0.1, 5.0) \
    X(lon_dv_step_mps, 1.0, 0.1, 10.0) \
    X(w_dist, 1.0, 0.0, 1e6) \
    X(w_acc, 4.0, 0.0, 1e6) \
    X(lat_t_min_s, 3.0, 1.0, 15.0) \
    X(lat_t_max_s, 7.0, 1.0, 15.0) \
    X(lat_t_step_s, 0.5, 0.1, 5.0) \
    X(lat_end_offset_m, 0.2, 0.0, 1.0) \
    X(w_jerk, 1.0, 0.0, 1e6) \
    X(w_time, 5.0, 0.0, 1e6) \
    X(w_error, 10.0, 0.0, 1e6) \
    X(w_heading, 100.0, 0.0, 1e6) \
    X(w_smooth, 10.0, 0.0, 1e6) \
    X(horizon_s, 8.0, 2.0, 12.0) \
    X(collision_dt_s, 0.2, 0.05, 1.0) \
    X(margin_long_m, 1.0, 0.0, 10.0) \
    X(margin_lat_m, 0.3, 0.0, 2.0) \
    X(start_margin_m, 3.0, 0.0, 20.0) \
    X(ics_decel_mps2, 4.0, 1.0, 10.0) \
    X(ics_horizon_s, 3.0, 0.5, 10.0) \
    X(start_confirm_s, 0.06, 0.0, 1.0) \
    X(abort_confirm_s, 0.06, 0.0, 1.0) \
    X(follower_brake_max_mps2, 2.5, 0.1, 8.0) \
    X(leader_brake_max_mps2, 1.0, 0.1, 4.0) \
    X(history_dt_s, 0.1, 0.005, 1.0) \
    X(track_timeout_s, 0.5, 0.05, 5.0) \
    X(max_behaviour_s, 25.0, 1.0, 300.0) \
    X(urgency_dist_m, 1000.0, 10.0, 5000.0) \
    X(urgency_time_s, 40.0, 1.0, 600.0) \
    X(input_loss_decel_mps2, 1.5, 0.0, 4.0) \
    X(preview_dt_s, 0.5, 0.05, 2.0) \
    X(lane_end_margin_m, 10.0, 0.0, 100.0) \
    X(mandatory_urgent_m, 500.0, 10.0, 2000.0) \
    X(follower_brake_mandatory_mps2, 3.0, 0.1, 8.0) \
    X(behaviour_hysteresis, 0.05, 0.0, 10.0) \
    X(behaviour_dwell_s, 2.0, 0.0, 10.0) \
    X(follower_time_gap_s, 1.0, 0.3, 4.0) \
    X(retry_after_cancel_s, 3.0, 0.0, 60.0) \
    X(follower_min_gap_s, 0.6, 0.0, 3.0) \
    X(leader_time_gap_s, 0.7, 0.3, 4.0) \
    X(wait_patience_s, 3.0, 0.0, 60.0) \
    X(adjacent_dv_max_mps, 10.0, 0.0, 40.0) \
    X(lane_hold_s, 0.3, 0.0, 2.0) \
    X(start_follower_share, 0.8, 0.1, 1.0) \
    X(finish_progress, 0.5, 0.0, 1.0) \
    X(envelope_v_floor_mps, 5.0, 0.5, 30.0) \
    X(change_dv_max_mps, 3.0, 0.0, 20.0) \
    X(standstill_mps, 0.5, 0.0, 5.0) \
    X(flow_look_m, 100.0, 0.0, 1000.0) \
    X(flow_match_gain_per_s, 0.5, 0.0, 10.0) \
    X(flow_match_accel_mps2, 1.0, 0.0, 4.0) \
    X(gap_pos_dv_max_mps, 2.0, 0.0, 20.0) \
    X(gap_pos_k_pos_per_s2, 0.1, 0.0, 10.0) \
    X(gap_pos_k_vel_per_s, 0.5, 0.0, 10.0) \
    X(gap_pos_accel_mps2, 0.5, 0.0, 4.0) \
    X(gap_pos_room_m, 80.0, 0.0, 1000.0) \
    X(corridor_margin_m, 0.3, 0.0, 2.0) \
    X(yield_decel_mps2, 1.0, 0.0, 8.0) \
    X(pace_dv_mps, 1.5, 0.0, 10.0) \
    X(pace_time_s, 3.0, 0.0, 60.0) \
    X(pace_host_dv_mps, 1.0, 0.0, 20.0) \
    X(pace_follow_share, 0.5, 0.0, 1.0) \
    X(pace_pass_dv_mps, 2.5, 0.0, 20.0) \
    X(pace_gain_per_s, 1.0, 0.0, 10.0) \
    X(pace_decel_mps2, 2.5, 0.0, 8.0) \
    X(pace_v_watch_mps, 16.7, 0.0, 70.0) \
    X(pace_v_min_mps, 10.0, 0.0, 70.0) \
    X(pace_pass_max_s, 15.0, 0.0, 300.0) \
    X(pace_min_gap_s, 0.5, 0.0, 3.0) \
    X(leader_steady_decel_mps2, 0.5, 0.0, 8.0) \
    X(leaving_time_gap_s, 0.6, 0.0, 4.0) \
    X(gap_relax_s, 10.0, 0.0, 120.0) \
    X(adj_min_gap_m, 1.0, 0.0, 50.0) \
    X(adj_gain_per_s, 1.0, 0.0, 10.0) \
    X(continue_ics_factor, 1.5, 1.0, 5.0) \
    X(continue_look_s, 1.0, 0.0, 10.0) \
    X(ics_brake_hardest_mps2, 8.0, 1.0, 20.0) \
    X(abort_t_min_s, 2.0, 0.5, 15.0) \
    X(abort_t_max_s, 4.0, 0.5, 15.0) \
    X(hold_drift_s, 0.5, 0.0, 5.0) \
    X(done_tol_m, 0.3, 0.0, 2.0) \
    X(done_grace_s, 2.0, 0.0, 20.0) \
    X(refresh_dv_mps, 1.0, 0.0, 20.0) \
    X(refresh_t_min_s, 1.0, 0.0, 15.0) \
    X(pursuit_preview_s, 1.0, 0.1, 5.0) \
    X(cmd_look_s, 0.1, 0.0, 1.0) \
    X(behaviour_confirm_s, 0.2, 0.0, 10.0) \
    X(keep_plan_min_s, 0.5, 0.0, 10.0) \
    X(lane_end_brake_factor, 1.15, 1.0, 3.0) \
    X(lane_end_room_min_m, 0.5, 0.1, 10.0) \
    X(lane_end_motion_decel_mps2, 1.0, 0.0, 8.0) \
    X(lane_end_motion_gain_per_s, 1.0, 0.0, 10.0) \
    X(grid_lane_overlap_m, 0.3, 0.0, 2.0) \
    X(pass_dv_mps, 1.0, 0.0, 20.0) \
    X(pattern_dist_scale_m, 100.0, 1.0, 1000.0) \
    X(pattern_speed_scale_mps, 20.0, 1.0, 100.0) \
    X(pattern_curv_scale_1pm, 0.01, 0.0001, 1.0) \
    X(pattern_accel_scale_mps2, 3.0, 0.1, 20.0) \
    X(pattern_lat_speed_scale_mps, 2.0, 0.1, 20.0) \
    X(idm_b_comf_mps2, 1.5, 0.1, 8.0) \
    X(acc_coolness, 0.99, 0.0, 1.0) \
    X(pursuit_min_lookahead_m, 5.0, 0.5, 50.0) \
    X(pred_w_now, 10.0, 0.01, 1000.0) \
    X(pred_w_history, 1.0, 0.0, 1000.0) \
    X(pred_w_anchor, 3.0, 0.01, 1000.0) \
    X(follower_reaction_s, 1.0, 0.0, 3.0) \
    X(follower_response_brake_mps2, 2.0, 0.1, 8.0) \
    X(follower_response_margin_mps2, 0.25, 0.0, 2.0) \
    X(follower_response_mandatory_mps2, 4.0, 0.1, 8.0) \
    X(follower_model_accel_mps2, 1.75, 0.1, 5.0) \
    X(follower_model_decel_mps2, 3.0, 0.1, 9.0) \
    X(follower_model_min_gap_m, 2.5, 0.0, 10.0)

/* The fields that are not real-valued, in the order lcp_config_validate() checks them
 * after the real ones. */
#define LCP_CONFIG_OTHERS(X) \
    X(lon_dv_count) X(pace_min_samples) X(full_enumeration) X(pattern_future) X(rules_disabled) X(weights)

/* A field's index (lcp_config_check): the real-valued ones in table order, then the others. */
#define IDX_REAL(f, def, lo, hi) CFG_##f,
#define IDX_OTHER(f) CFG_##f,
typedef enum { LCP_CONFIG_REALS(IDX_REAL) LCP_CONFIG_OTHERS(IDX_OTHER) CFG_COUNT } cfg_field_t;

/* A real field's place in lcp_config_t in units of lcp_real_t (8 bits: every real field
 * lies in the first 256 slots, checked below). */
#define FIELD_OFF(f, def, lo, hi) (uint8_t)(offsetof(lcp_config_t, f) / sizeof(lcp_real_t)),
#define FIELD_CHECK(f, def, lo, hi) \
    _Static_assert(offsetof(lcp_config_t, f) % sizeof(lcp_real_t) == 0u && \
                   offsetof(lcp_config_t, f) / sizeof(lcp_real_t) < 256u, "field " #f " in an 8-bit slot");
#define DEF(f, def, lo, hi) LCP_R(def),
#define LO(f, def, lo, hi) LCP_R(lo),
#define HI(f, def, lo, hi) LCP_R(hi),
static const uint8_t k_off[] = {LCP_CONFIG_REALS(FIELD_OFF)};
LCP_CONFIG_REALS(FIELD_CHECK)
static const lcp_real_t k_def[] = {LCP_CONFIG_REALS(DEF)};
static const lcp_real_t k_lo[] = {LCP_CONFIG_REALS(LO)};
static const lcp_real_t k_hi[] = {LCP_CONFIG_REALS(HI)};
#define REALS (sizeof k_off / sizeof k_off[0])
_Static_assert((unsigned)CFG_COUNT < (unsigned)LCP_CONFIG_FIELD_NONE, "field indices below the none value");

#ifndef LCP_EMBEDDED
#define LCP_EMBEDDED 0
#endif
#if !LCP_EMBEDDED
/* The names in one block (no pointer per field), found by 16-bit offsets. */
#define NAME_REAL(f, def, lo, hi) char f[sizeof #f];
#define NAME_OTHER(f) char f[sizeof #f];
#define INIT_REAL(f, def, lo, hi) #f,
#define INIT_OTHER(f) #f,
#define OFF_REAL(f, def, lo, hi) (uint16_t)offsetof(names_t, f),
#define OFF_OTHER(f) (uint16_t)offsetof(names_t, f),
typedef struct {
    LCP_CONFIG_REALS(NAME_REAL)
    LCP_CONFIG_OTHERS(NAME_OTHER)
} names_t;
static const names_t k_names = {LCP_CONFIG_REALS(INIT_REAL) LCP_CONFIG_OTHERS(INIT_OTHER)};
static const uint16_t k_name_off[] = {LCP_CONFIG_REALS(OFF_REAL) LCP_CONFIG_OTHERS(OFF_OTHER)};
_Static_assert(sizeof(names_t) <= 65535u, "name offsets fit 16 bits");
#endif

const char *lcp_config_field_name(unsigned index)
{
#if !LCP_EMBEDDED
    if (index < (unsigned)CFG_COUNT) {
        return &((const char *)&k_names)[k_name_off[index]]; /* indexing, not pointer arithmetic (MISRA 18.4) */
    }
#else
    (void)index;
#endif
    return NULL;
}

/* Real field i of the table. */
static lcp_real_t *field_of(lcp_config_t *cfg, unsigned i)
{
    return (lcp_real_t *)(void *)((char *)cfg + (size_t)k_off[i] * sizeof(lcp_real_t));
}

void lcp_config_default(lcp_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    for (unsigned i = 0; i < REALS; ++i) {
        *field_of(cfg, i) = k_def[i];
    }
    cfg->lon_dv_count = 7; /* full_enumeration and rules_disabled stay 0 */
    cfg->pace_min_samples = 5;
    cfg->pattern_future = 1;
    lcp_behaviour_default_weights(cfg->weights);
}

/* The first bad field's index, CFG_COUNT when every field is good. */
static cfg_field_t first_bad(const lcp_config_t *cfg)
{
    for (unsigned i = 0; i < REALS; ++i) {
        lcp_real_t v = *(const lcp_real_t *)(const void *)((const char *)cfg + (size_t)k_off[i] * sizeof(lcp_real_t));
        if (!isfinite(v) || v < k_lo[i] || v > k_hi[i]) {
            return (cfg_field_t)i;
        }
    }
    if (cfg->v_set_mps > cfg->v_max_mps) {
        return CFG_v_set_mps;
    }
    if (cfg->ics_brake_hardest_mps2 < cfg->ics_decel_mps2) {
        return CFG_ics_brake_hardest_mps2; /* a continuation never brakes softer than a start (plan/check.h) */
    }
    if (cfg->abort_t_max_s < cfg->abort_t_min_s) {
        return CFG_abort_t_max_s;
    }
    if (cfg->follower_brake_mandatory_mps2 < cfg->follower_brake_max_mps2) {
        return CFG_follower_brake_mandatory_mps2;
    }
    if (cfg->lon_t_max_s < cfg->lon_t_min_s || lcp_config_lon_t_count(cfg) > LCP_MAX_LON_T) {
        return CFG_lon_t_max_s;
    }
    if (cfg->lon_dv_count < 1u || 2u * cfg->lon_dv_count + 1u > LCP_MAX_LON_V) {
        return CFG_lon_dv_count;
    }
    if (cfg->lat_t_max_s < cfg->lat_t_min_s || lcp_config_lat_t_count(cfg) > LCP_MAX_LAT_T) {
        return CFG_lat_t_max_s;
    }
    if (cfg->history_dt_s < cfg->tick_s) {
        return CFG_history_dt_s;
    }
    if (cfg->horizon_s / cfg->collision_dt_s > (lcp_real_t)(LCP_MAX_COLLISION_SAMPLES - 1)) {
        return CFG_collision_dt_s;
    }
    if (cfg->pace_min_samples < 2u || cfg->pace_min_samples > LCP_HISTORY_LEN) {
        return CFG_pace_min_samples;
    }
    if (cfg->full_enumeration > 1u) {
        return CFG_full_enumeration;
    }
    if (cfg->pattern_future > 1u) {
        return CFG_pattern_future;
    }
    if ((cfg->rules_disabled & ~(unsigned)LCP_RULES_DISABLEABLE) != 0u) {
        return CFG_rules_disabled;
    }
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                if (!isfinite(cfg->weights[b][r][c])) {
                    return CFG_weights;
                }
            }
        }
    }
    return CFG_COUNT;
}

lcp_err_t lcp_config_check(const lcp_config_t *cfg, unsigned *bad_index)
{
    if (bad_index != NULL) {
        *bad_index = LCP_CONFIG_FIELD_NONE;
    }
    if (cfg == NULL) {
        return LCP_ERR_NULL;
    }
    cfg_field_t f = first_bad(cfg);
    if (f == CFG_COUNT) {
        return LCP_OK;
    }
    if (bad_index != NULL) {
        *bad_index = (unsigned)f;
    }
    return LCP_ERR_CONFIG;
}

lcp_err_t lcp_config_validate(const lcp_config_t *cfg, const char **bad_field)
{
    unsigned i;
    lcp_err_t e = lcp_config_check(cfg, &i);
    if (bad_field != NULL && e != LCP_ERR_NULL) {
        *bad_field = lcp_config_field_name(i);
    }
    return e;
}

void lcp_config_weight_factors_default(lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], lcp_real_t cols[LCP_PATTERN_COLS])
{
    lcp_behaviour_default_factors(rows, cols);
}

void lcp_config_set_weight_factors(lcp_config_t *cfg, const lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS],
                                   const lcp_real_t cols[LCP_PATTERN_COLS])
{
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                cfg->weights[b][r][c] = rows[r][b] * cols[c];
            }
        }
    }
}
