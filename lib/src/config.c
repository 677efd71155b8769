/* SPDX-License-Identifier: Apache-2.0 */
/* Planner defaults and their validation (table in lcp_config.h). */
#include "lcp/lcp_config.h"

#include "math/real.h"
#include <stddef.h>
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

/* Every real-valued field once: default and range (the table of lcp_config.h). */
typedef struct {
    size_t offset;
    const char *name;
    lcp_real_t def, lo, hi;
} range_t;

#define R(field, def, lo, hi) {offsetof(lcp_config_t, field), #field, (def), (lo), (hi)}
static const range_t k_ranges[] = {
    R(tick_s, LCP_R(0.02), LCP_R(0.005), LCP_R(0.1)), R(host_length_m, LCP_R(4.7), LCP_R(2.0), LCP_R(20.0)), R(host_width_m, LCP_R(1.85), LCP_R(1.0), LCP_R(3.0)),
    R(wheelbase_m, LCP_R(2.8), LCP_R(1.5), LCP_R(8.0)), R(d_min_m, LCP_R(6.0), LCP_R(1.0), LCP_R(50.0)), R(alpha_s, LCP_R(0.8), LCP_R(0.0), LCP_R(3.0)), R(beta, LCP_R(1.2), LCP_R(1.01), LCP_R(3.0)),
    R(back_factor, LCP_R(1.5), LCP_R(1.0), LCP_R(3.0)), R(v_max_mps, LCP_R(36.0), LCP_R(5.0), LCP_R(70.0)), R(v_set_mps, LCP_R(30.0), LCP_R(0.0), LCP_R(70.0)),
    R(a_max_mps2, LCP_R(2.0), LCP_R(0.1), LCP_R(4.0)), R(a_min_mps2, -LCP_R(3.5), -LCP_R(8.0), -LCP_R(0.1)), R(jerk_max_mps3, LCP_R(2.5), LCP_R(0.1), LCP_R(20.0)),
    R(a_lat_max_mps2, LCP_R(2.0), LCP_R(0.1), LCP_R(6.0)), R(j_lat_max_mps3, LCP_R(5.0), LCP_R(0.1), LCP_R(20.0)), R(time_gap_s, LCP_R(1.5), LCP_R(0.5), LCP_R(4.0)),
    R(lon_t_min_s, LCP_R(1.0), LCP_R(0.5), LCP_R(20.0)), R(lon_t_max_s, LCP_R(8.0), LCP_R(0.5), LCP_R(20.0)), R(lon_t_step_s, LCP_R(1.0), LCP_R(0.1), LCP_R(5.0)),
    R(lon_dv_step_mps, LCP_R(1.0), LCP_R(0.1), LCP_R(10.0)), R(w_dist, LCP_R(1.0), LCP_R(0.0), LCP_R(1e6)), R(w_acc, LCP_R(4.0), LCP_R(0.0), LCP_R(1e6)),
    R(lat_t_min_s, LCP_R(3.0), LCP_R(1.0), LCP_R(15.0)), R(lat_t_max_s, LCP_R(7.0), LCP_R(1.0), LCP_R(15.0)), R(lat_t_step_s, LCP_R(0.5), LCP_R(0.1), LCP_R(5.0)),
    R(lat_end_offset_m, LCP_R(0.2), LCP_R(0.0), LCP_R(1.0)), R(w_jerk, LCP_R(1.0), LCP_R(0.0), LCP_R(1e6)), R(w_time, LCP_R(5.0), LCP_R(0.0), LCP_R(1e6)),
    R(w_error, LCP_R(10.0), LCP_R(0.0), LCP_R(1e6)), R(w_heading, LCP_R(100.0), LCP_R(0.0), LCP_R(1e6)), R(w_smooth, LCP_R(10.0), LCP_R(0.0), LCP_R(1e6)),
    R(horizon_s, LCP_R(8.0), LCP_R(2.0), LCP_R(12.0)), R(collision_dt_s, LCP_R(0.2), LCP_R(0.05), LCP_R(1.0)), R(margin_long_m, LCP_R(1.0), LCP_R(0.0), LCP_R(10.0)),
    R(margin_lat_m, LCP_R(0.3), LCP_R(0.0), LCP_R(2.0)), R(start_margin_m, LCP_R(3.0), LCP_R(0.0), LCP_R(20.0)), R(ics_brake_mps2, -LCP_R(4.0), -LCP_R(10.0), -LCP_R(1.0)),
    R(ics_horizon_s, LCP_R(3.0), LCP_R(0.5), LCP_R(10.0)), R(start_confirm_s, LCP_R(0.06), LCP_R(0.0), LCP_R(1.0)),
    R(abort_confirm_s, LCP_R(0.06), LCP_R(0.0), LCP_R(1.0)), R(follower_brake_max_mps2, LCP_R(2.5), LCP_R(0.1), LCP_R(8.0)),
    R(leader_brake_max_mps2, LCP_R(1.0), LCP_R(0.1), LCP_R(4.0)), R(history_dt_s, LCP_R(0.1), LCP_R(0.005), LCP_R(1.0)), R(track_timeout_s, LCP_R(0.5), LCP_R(0.05), LCP_R(5.0)),
    R(max_behaviour_s, LCP_R(25.0), LCP_R(1.0), LCP_R(300.0)), R(urgency_dist_m, LCP_R(1000.0), LCP_R(10.0), LCP_R(5000.0)),
    R(urgency_time_s, LCP_R(40.0), LCP_R(1.0), LCP_R(600.0)), R(invalid_decel_mps2, -LCP_R(1.5), -LCP_R(4.0), LCP_R(0.0)), R(preview_dt_s, LCP_R(0.5), LCP_R(0.05), LCP_R(2.0)),
    R(lane_end_margin_m, LCP_R(10.0), LCP_R(0.0), LCP_R(100.0)), R(mandatory_urgent_m, LCP_R(500.0), LCP_R(10.0), LCP_R(2000.0)),
    R(follower_brake_mandatory_mps2, LCP_R(3.0), LCP_R(0.1), LCP_R(8.0)), R(behaviour_hysteresis, LCP_R(0.05), LCP_R(0.0), LCP_R(10.0)),
    R(behaviour_dwell_s, LCP_R(2.0), LCP_R(0.0), LCP_R(10.0)), R(follower_time_gap_s, LCP_R(1.0), LCP_R(0.3), LCP_R(4.0)),
    R(retry_after_cancel_s, LCP_R(3.0), LCP_R(0.0), LCP_R(60.0)), R(follower_min_gap_s, LCP_R(0.6), LCP_R(0.0), LCP_R(3.0)),
    R(leader_time_gap_s, LCP_R(0.7), LCP_R(0.3), LCP_R(4.0)), R(wait_patience_s, LCP_R(3.0), LCP_R(0.0), LCP_R(60.0)),
    R(adjacent_dv_max_mps, LCP_R(10.0), LCP_R(0.0), LCP_R(40.0)), R(lane_hold_s, LCP_R(0.3), LCP_R(0.0), LCP_R(2.0)),
    R(start_follower_share, LCP_R(0.8), LCP_R(0.1), LCP_R(1.0)),
    R(finish_progress, LCP_R(0.5), LCP_R(0.0), LCP_R(1.0)),
    R(envelope_v_floor_mps, LCP_R(5.0), LCP_R(0.5), LCP_R(30.0)),
    R(change_dv_max_mps, LCP_R(3.0), LCP_R(0.0), LCP_R(20.0)),
    R(standstill_mps, LCP_R(0.5), LCP_R(0.0), LCP_R(5.0)),
    R(flow_look_m, LCP_R(100.0), LCP_R(0.0), LCP_R(1000.0)),
    R(flow_match_gain_per_s, LCP_R(0.5), LCP_R(0.0), LCP_R(10.0)),
    R(flow_match_accel_mps2, LCP_R(1.0), LCP_R(0.0), LCP_R(4.0)),
    R(gap_pos_dv_max_mps, LCP_R(2.0), LCP_R(0.0), LCP_R(20.0)),
    R(gap_pos_k_pos_per_s2, LCP_R(0.1), LCP_R(0.0), LCP_R(10.0)),
    R(gap_pos_k_vel_per_s, LCP_R(0.5), LCP_R(0.0), LCP_R(10.0)),
    R(gap_pos_accel_mps2, LCP_R(0.5), LCP_R(0.0), LCP_R(4.0)),
    R(gap_pos_room_m, LCP_R(80.0), LCP_R(0.0), LCP_R(1000.0)),
    R(corridor_margin_m, LCP_R(0.3), LCP_R(0.0), LCP_R(2.0)),
    R(yield_decel_mps2, LCP_R(1.0), LCP_R(0.0), LCP_R(8.0)),
    R(pace_dv_mps, LCP_R(1.5), LCP_R(0.0), LCP_R(10.0)),
    R(pace_time_s, LCP_R(3.0), LCP_R(0.0), LCP_R(60.0)),
    R(pace_host_dv_mps, LCP_R(1.0), LCP_R(0.0), LCP_R(20.0)),
    R(pace_follow_share, LCP_R(0.5), LCP_R(0.0), LCP_R(1.0)),
    R(pace_pass_dv_mps, LCP_R(2.5), LCP_R(0.0), LCP_R(20.0)),
    R(pace_gain_per_s, LCP_R(1.0), LCP_R(0.0), LCP_R(10.0)),
    R(pace_decel_mps2, LCP_R(2.5), LCP_R(0.0), LCP_R(8.0)),
    R(pace_v_watch_mps, LCP_R(16.7), LCP_R(0.0), LCP_R(70.0)),
    R(pace_v_min_mps, LCP_R(10.0), LCP_R(0.0), LCP_R(70.0)),
    R(pace_pass_max_s, LCP_R(15.0), LCP_R(0.0), LCP_R(300.0)),
    R(pace_min_gap_s, LCP_R(0.5), LCP_R(0.0), LCP_R(3.0)),
    R(leader_steady_decel_mps2, LCP_R(0.5), LCP_R(0.0), LCP_R(8.0)),
    R(leaving_time_gap_s, LCP_R(0.6), LCP_R(0.0), LCP_R(4.0)),
    R(adj_min_gap_m, LCP_R(1.0), LCP_R(0.0), LCP_R(50.0)),
    R(adj_gain_per_s, LCP_R(1.0), LCP_R(0.0), LCP_R(10.0)),
    R(continue_ics_factor, LCP_R(1.5), LCP_R(1.0), LCP_R(5.0)),
    R(continue_look_s, LCP_R(1.0), LCP_R(0.0), LCP_R(10.0)),
    R(ics_brake_hardest_mps2, LCP_R(8.0), LCP_R(1.0), LCP_R(20.0)),
    R(abort_t_min_s, LCP_R(2.0), LCP_R(0.5), LCP_R(15.0)),
    R(abort_t_max_s, LCP_R(4.0), LCP_R(0.5), LCP_R(15.0)),
    R(hold_drift_s, LCP_R(0.5), LCP_R(0.0), LCP_R(5.0)),
    R(done_tol_m, LCP_R(0.3), LCP_R(0.0), LCP_R(2.0)),
    R(done_grace_s, LCP_R(2.0), LCP_R(0.0), LCP_R(20.0)),
    R(refresh_dv_mps, LCP_R(1.0), LCP_R(0.0), LCP_R(20.0)),
    R(refresh_t_min_s, LCP_R(1.0), LCP_R(0.0), LCP_R(15.0)),
    R(pursuit_preview_s, LCP_R(1.0), LCP_R(0.1), LCP_R(5.0)),
    R(cmd_look_s, LCP_R(0.1), LCP_R(0.0), LCP_R(1.0)),
    R(behaviour_confirm_s, LCP_R(0.2), LCP_R(0.0), LCP_R(10.0)),
    R(keep_plan_min_s, LCP_R(0.5), LCP_R(0.0), LCP_R(10.0)),
    R(lane_end_brake_factor, LCP_R(1.15), LCP_R(1.0), LCP_R(3.0)),
    R(lane_end_room_min_m, LCP_R(0.5), LCP_R(0.1), LCP_R(10.0)),
    R(lane_end_motion_decel_mps2, LCP_R(1.0), LCP_R(0.0), LCP_R(8.0)),
    R(lane_end_motion_gain_per_s, LCP_R(1.0), LCP_R(0.0), LCP_R(10.0)),
    R(grid_lane_overlap_m, LCP_R(0.3), LCP_R(0.0), LCP_R(2.0)),
    R(pass_dv_mps, LCP_R(1.0), LCP_R(0.0), LCP_R(20.0)),
    R(pattern_dist_scale_m, LCP_R(100.0), LCP_R(1.0), LCP_R(1000.0)),
    R(pattern_speed_scale_mps, LCP_R(20.0), LCP_R(1.0), LCP_R(100.0)),
    R(pattern_curv_scale_1pm, LCP_R(0.01), LCP_R(0.0001), LCP_R(1.0)),
    R(pattern_accel_scale_mps2, LCP_R(3.0), LCP_R(0.1), LCP_R(20.0)),
    R(pattern_lat_speed_scale_mps, LCP_R(2.0), LCP_R(0.1), LCP_R(20.0)),
    R(idm_b_comf_mps2, LCP_R(1.5), LCP_R(0.1), LCP_R(8.0)),
    R(acc_coolness, LCP_R(0.99), LCP_R(0.0), LCP_R(1.0)),
    R(pursuit_min_lookahead_m, LCP_R(5.0), LCP_R(0.5), LCP_R(50.0)),
};
#undef R

static lcp_real_t *field_of(lcp_config_t *cfg, size_t offset)
{
    return (lcp_real_t *)(void *)((char *)cfg + offset);
}

void lcp_config_default(lcp_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    for (unsigned i = 0; i < sizeof k_ranges / sizeof k_ranges[0]; ++i) {
        *field_of(cfg, k_ranges[i].offset) = k_ranges[i].def;
    }
    cfg->lon_dv_count = 7;
    cfg->full_enumeration = 0;
    cfg->pattern_future = 1;
    lcp_behaviour_default_weights(cfg->weights);
}

static lcp_err_t bad(const char **bad_field, const char *name)
{
    if (bad_field != NULL) {
        *bad_field = name;
    }
    return LCP_ERR_CONFIG;
}

lcp_err_t lcp_config_validate(const lcp_config_t *cfg, const char **bad_field)
{
    if (cfg == NULL) {
        return LCP_ERR_NULL;
    }
    if (bad_field != NULL) {
        *bad_field = NULL;
    }
    for (unsigned i = 0; i < sizeof k_ranges / sizeof k_ranges[0]; ++i) {
        lcp_real_t v = *(const lcp_real_t *)(const void *)((const char *)cfg + k_ranges[i].offset);
        if (!isfinite(v) || v < k_ranges[i].lo || v > k_ranges[i].hi) {
            return bad(bad_field, k_ranges[i].name);
        }
    }
    if (cfg->v_set_mps > cfg->v_max_mps) {
        return bad(bad_field, "v_set_mps");
    }
    if (-cfg->ics_brake_hardest_mps2 > cfg->ics_brake_mps2) {
        return bad(bad_field, "ics_brake_hardest_mps2"); /* a continuation never brakes softer than a start (plan/check.h) */
    }
    if (cfg->abort_t_max_s < cfg->abort_t_min_s) {
        return bad(bad_field, "abort_t_max_s");
    }
    if (cfg->follower_brake_mandatory_mps2 < cfg->follower_brake_max_mps2) {
        return bad(bad_field, "follower_brake_mandatory_mps2");
    }
    if (cfg->lon_t_max_s < cfg->lon_t_min_s || lcp_config_lon_t_count(cfg) > LCP_MAX_LON_T) {
        return bad(bad_field, "lon_t_max_s");
    }
    if (cfg->lon_dv_count < 1u || 2u * cfg->lon_dv_count + 1u > LCP_MAX_LON_V) {
        return bad(bad_field, "lon_dv_count");
    }
    if (cfg->lat_t_max_s < cfg->lat_t_min_s || lcp_config_lat_t_count(cfg) > LCP_MAX_LAT_T) {
        return bad(bad_field, "lat_t_max_s");
    }
    if (cfg->history_dt_s < cfg->tick_s) {
        return bad(bad_field, "history_dt_s");
    }
    if (cfg->horizon_s / cfg->collision_dt_s > (lcp_real_t)(LCP_MAX_COLLISION_SAMPLES - 1)) {
        return bad(bad_field, "collision_dt_s");
    }
    if (cfg->full_enumeration > 1u) {
        return bad(bad_field, "full_enumeration");
    }
    if (cfg->pattern_future > 1u) {
        return bad(bad_field, "pattern_future");
    }
    if ((cfg->rules_disabled & ~(unsigned)LCP_RULES_DISABLEABLE) != 0u) {
        return bad(bad_field, "rules_disabled");
    }
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                if (!isfinite(cfg->weights[b][r][c])) {
                    return bad(bad_field, "weights");
                }
            }
        }
    }
    return LCP_OK;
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
