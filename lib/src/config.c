/* Planner defaults and their validation (table in lcp_config.h). */
#include "lcp/lcp_config.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "decide/behaviour.h"

unsigned lcp_config_lon_t_count(const lcp_config_t *cfg)
{
    return (unsigned)floor((cfg->lon_t_max_s - cfg->lon_t_min_s) / cfg->lon_t_step_s + 1e-9) + 1u;
}

unsigned lcp_config_lat_t_count(const lcp_config_t *cfg)
{
    return (unsigned)floor((cfg->lat_t_max_s - cfg->lat_t_min_s) / cfg->lat_t_step_s + 1e-9) + 1u;
}

/* Every real-valued field once: default and range (the table of lcp_config.h). */
typedef struct {
    size_t offset;
    const char *name;
    double def, lo, hi;
} range_t;

#define R(field, def, lo, hi) {offsetof(lcp_config_t, field), #field, (def), (lo), (hi)}
static const range_t k_ranges[] = {
    R(tick_s, 0.02, 0.005, 0.1), R(host_length_m, 4.7, 2.0, 20.0), R(host_width_m, 1.85, 1.0, 3.0),
    R(wheelbase_m, 2.8, 1.5, 8.0), R(d_min_m, 6.0, 1.0, 50.0), R(alpha_s, 0.8, 0.0, 3.0), R(beta, 1.2, 1.01, 3.0),
    R(back_factor, 1.5, 1.0, 3.0), R(v_max_mps, 36.0, 5.0, 70.0), R(v_set_mps, 30.0, 0.0, 70.0),
    R(a_max_mps2, 2.0, 0.1, 4.0), R(a_min_mps2, -3.5, -8.0, -0.1), R(jerk_max_mps3, 2.5, 0.1, 20.0),
    R(a_lat_max_mps2, 2.0, 0.1, 6.0), R(j_lat_max_mps3, 2.0, 0.1, 20.0), R(time_gap_s, 1.5, 0.5, 4.0),
    R(lon_t_min_s, 1.0, 0.5, 20.0), R(lon_t_max_s, 8.0, 0.5, 20.0), R(lon_t_step_s, 1.0, 0.1, 5.0),
    R(lon_dv_step_mps, 1.0, 0.1, 10.0), R(w_dist, 1.0, 0.0, 1e6), R(w_acc, 4.0, 0.0, 1e6),
    R(lat_t_min_s, 3.0, 1.0, 15.0), R(lat_t_max_s, 7.0, 1.0, 15.0), R(lat_t_step_s, 0.5, 0.1, 5.0),
    R(lat_end_offset_m, 0.2, 0.0, 1.0), R(w_jerk, 1.0, 0.0, 1e6), R(w_time, 5.0, 0.0, 1e6),
    R(w_error, 10.0, 0.0, 1e6), R(w_heading, 100.0, 0.0, 1e6), R(w_smooth, 10.0, 0.0, 1e6),
    R(horizon_s, 8.0, 2.0, 12.0), R(collision_dt_s, 0.2, 0.05, 1.0), R(margin_long_m, 1.0, 0.0, 10.0),
    R(margin_lat_m, 0.3, 0.0, 2.0), R(start_margin_m, 3.0, 0.0, 20.0), R(ics_brake_mps2, -4.0, -10.0, -1.0),
    R(ics_horizon_s, 3.0, 0.5, 10.0), R(follower_brake_max_mps2, 2.0, 0.1, 8.0),
    R(leader_brake_max_mps2, 1.0, 0.1, 4.0), R(history_dt_s, 0.1, 0.005, 1.0), R(track_timeout_s, 0.5, 0.05, 5.0),
    R(max_behaviour_s, 25.0, 1.0, 300.0), R(urgency_dist_m, 1000.0, 10.0, 5000.0),
    R(urgency_time_s, 40.0, 1.0, 600.0), R(invalid_decel_mps2, -1.5, -4.0, 0.0), R(preview_dt_s, 0.5, 0.05, 2.0),
    R(lane_end_margin_m, 10.0, 0.0, 100.0), R(mandatory_urgent_m, 500.0, 10.0, 2000.0),
    R(follower_brake_mandatory_mps2, 3.0, 0.1, 8.0), R(behaviour_hysteresis, 0.05, 0.0, 10.0),
    R(behaviour_dwell_s, 2.0, 0.0, 10.0), R(follower_time_gap_s, 1.0, 0.3, 4.0),
    R(retry_after_cancel_s, 3.0, 0.0, 60.0), R(follower_min_gap_s, 0.6, 0.0, 3.0),
};
#undef R

static double *field_of(lcp_config_t *cfg, size_t offset)
{
    return (double *)(void *)((char *)cfg + offset);
}

void lcp_config_default(lcp_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    for (unsigned i = 0; i < sizeof k_ranges / sizeof k_ranges[0]; ++i) {
        *field_of(cfg, k_ranges[i].offset) = k_ranges[i].def;
    }
    cfg->lon_dv_count = 7;
    cfg->start_confirm_ticks = 3;
    cfg->abort_confirm_ticks = 3;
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
        double v = *(const double *)(const void *)((const char *)cfg + k_ranges[i].offset);
        if (!isfinite(v) || v < k_ranges[i].lo || v > k_ranges[i].hi) {
            return bad(bad_field, k_ranges[i].name);
        }
    }
    if (cfg->v_set_mps > cfg->v_max_mps) {
        return bad(bad_field, "v_set_mps");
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
    if (cfg->horizon_s / cfg->collision_dt_s > (double)(LCP_MAX_COLLISION_SAMPLES - 1)) {
        return bad(bad_field, "collision_dt_s");
    }
    if (cfg->start_confirm_ticks < 1u || cfg->start_confirm_ticks > 50u) {
        return bad(bad_field, "start_confirm_ticks");
    }
    if (cfg->abort_confirm_ticks < 1u || cfg->abort_confirm_ticks > 50u) {
        return bad(bad_field, "abort_confirm_ticks");
    }
    if (cfg->full_enumeration > 1u) {
        return bad(bad_field, "full_enumeration");
    }
    if (cfg->pattern_future > 1u) {
        return bad(bad_field, "pattern_future");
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

void lcp_config_weight_factors_default(double rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], double cols[LCP_PATTERN_COLS])
{
    lcp_behaviour_default_factors(rows, cols);
}

void lcp_config_set_weight_factors(lcp_config_t *cfg, const double rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS],
                                   const double cols[LCP_PATTERN_COLS])
{
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                cfg->weights[b][r][c] = rows[r][b] * cols[c];
            }
        }
    }
}
