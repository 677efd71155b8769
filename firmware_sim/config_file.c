/* SPDX-License-Identifier: Apache-2.0 */
/* Config file parsing: key = value overrides of lcp_config_t. */
#include "config_file.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { K_DOUBLE, K_UNSIGNED, K_ECU_DOUBLE } kind_t;
typedef struct {
    const char *name;
    size_t offset;
    kind_t kind;
} key_t_;

#define D(f) {#f, offsetof(lcp_config_t, f), K_DOUBLE}
#define U(f) {#f, offsetof(lcp_config_t, f), K_UNSIGNED}
static const key_t_ k_keys[] = {
    D(tick_s), D(host_length_m), D(host_width_m), D(wheelbase_m), D(d_min_m), D(alpha_s), D(beta),
    D(back_factor), D(v_max_mps), D(v_set_mps), D(a_max_mps2), D(decel_max_mps2), D(jerk_max_mps3),
    D(a_lat_max_mps2), D(j_lat_max_mps3), D(time_gap_s), D(lon_t_min_s), D(lon_t_max_s), D(lon_t_step_s),
    D(lon_dv_step_mps), U(lon_dv_count), D(w_dist), D(w_acc), D(lat_t_min_s), D(lat_t_max_s), D(lat_t_step_s),
    D(lat_end_offset_m), D(w_jerk), D(w_time), D(w_error), D(w_heading), D(w_smooth), D(horizon_s),
    D(collision_dt_s), D(margin_long_m), D(margin_lat_m), D(start_margin_m), D(ics_decel_mps2), D(ics_horizon_s),
    D(follower_brake_max_mps2), D(leader_brake_max_mps2), D(history_dt_s), D(track_timeout_s), D(start_confirm_s),
    D(abort_confirm_s), D(max_behaviour_s), D(urgency_dist_m), D(urgency_time_s), D(input_loss_decel_mps2),
    D(preview_dt_s), U(full_enumeration), D(lane_end_margin_m), D(mandatory_urgent_m),
    D(follower_brake_mandatory_mps2), D(behaviour_hysteresis), D(behaviour_dwell_s), D(follower_time_gap_s), D(retry_after_cancel_s), D(follower_min_gap_s), D(leader_time_gap_s), D(wait_patience_s), D(adjacent_dv_max_mps), D(lane_hold_s),
    D(start_follower_share), D(finish_progress), D(envelope_v_floor_mps), D(change_dv_max_mps),
    D(standstill_mps), D(flow_look_m), D(flow_match_gain_per_s), D(flow_match_accel_mps2),
    D(gap_pos_dv_max_mps), D(gap_pos_k_pos_per_s2), D(gap_pos_k_vel_per_s), D(gap_pos_accel_mps2),
    D(gap_pos_room_m), D(corridor_margin_m), D(yield_decel_mps2), D(pace_dv_mps), D(pace_time_s),
    D(pace_host_dv_mps), D(pace_follow_share), D(pace_pass_dv_mps), D(pace_gain_per_s), D(pace_decel_mps2),
    D(pace_v_watch_mps), D(pace_v_min_mps), D(pace_pass_max_s), D(pace_min_gap_s),
    D(leader_steady_decel_mps2), D(leaving_time_gap_s), D(gap_relax_s), D(adj_min_gap_m), D(adj_gain_per_s),
    D(continue_ics_factor), D(continue_look_s), D(ics_brake_hardest_mps2), D(abort_t_min_s),
    D(abort_t_max_s), D(hold_drift_s), D(done_tol_m), D(done_grace_s), D(refresh_dv_mps),
    D(refresh_t_min_s), D(pursuit_preview_s), D(cmd_look_s), D(behaviour_confirm_s), D(keep_plan_min_s),
    D(lane_end_brake_factor), D(lane_end_room_min_m), D(lane_end_motion_decel_mps2),
    D(lane_end_motion_gain_per_s), D(grid_lane_overlap_m), D(pass_dv_mps), D(pattern_dist_scale_m),
    D(pattern_speed_scale_mps), D(pattern_curv_scale_1pm), D(pattern_accel_scale_mps2),
    D(pattern_lat_speed_scale_mps),
    D(idm_b_comf_mps2), D(acc_coolness), D(pursuit_min_lookahead_m), D(pred_w_now), D(pred_w_history), D(pred_w_anchor),
    D(follower_reaction_s), D(follower_response_brake_mps2), D(follower_response_margin_mps2),
    D(follower_response_mandatory_mps2), D(follower_model_accel_mps2), D(follower_model_decel_mps2),
    D(follower_model_min_gap_m),
    U(pace_min_samples), U(pattern_future), U(rules_disabled),
    {"gate_steer_rate_max_radps", offsetof(lcp_ecu_file_opts_t, gate_steer_rate_max_radps), K_ECU_DOUBLE},
};
#undef D
#undef U

/* Classifier weights (see config_file.h): the factored form, applied when any of its keys
 * appears, then the full rows on top. Kept outside lcp_config_t until the file is read. */
typedef struct {
    lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS];
    lcp_real_t cols[LCP_PATTERN_COLS];
    uint8_t factored_set;
    lcp_real_t full[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
    uint8_t full_set[LCP_BEHAVIOURS][LCP_PATTERN_ROWS];
} weights_in_t;

static const char *const k_beh_keys[LCP_BEHAVIOURS] = {"lc", "wait", "acc", "dec"};

/* Exactly n finite numbers separated by blanks or commas into out; -1 with msg otherwise. */
/* A finite number that the core's real type holds (float: |v| <= FLT_MAX). */
static int real_fits(double v)
{
    return isfinite(v) && fabs(v) <= (double)LCP_REAL_MAX;
}

/* Digits that print an lcp_real_t so that it reads back identically. */
#define REAL_DIGITS (LCP_REAL_FLOAT ? 9 : 17)

static int parse_list(const char *name, unsigned lineno, const char *key, char *val, lcp_real_t *out, unsigned n,
                      char *msg, size_t msg_len)
{
    unsigned got = 0;
    char *p = val;
    for (;;) {
        while (isspace((unsigned char)*p) || *p == ',') {
            ++p;
        }
        if (*p == '\0') {
            break;
        }
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno != 0 || !real_fits(v) || (*end != '\0' && *end != ',' && !isspace((unsigned char)*end))) {
            snprintf(msg, msg_len, "%s:%u: key '%s': value %u is not a finite number", name, lineno, key, got + 1u);
            return -1;
        }
        if (got < n) {
            out[got] = (lcp_real_t)v;
        }
        ++got;
        p = end;
    }
    if (got != n) {
        snprintf(msg, msg_len, "%s:%u: key '%s': expected %u numbers, got %u", name, lineno, key, n, got);
        return -1;
    }
    return 0;
}

/* A `weights...` key: 1 handled, 0 not a weights key, -1 error (msg set). */
static int parse_weights_key(const char *name, unsigned lineno, const char *key, char *val, weights_in_t *w,
                             char *msg, size_t msg_len)
{
    static const char prefix[] = "weights.";
    if (strncmp(key, prefix, sizeof prefix - 1u) != 0) {
        return 0;
    }
    const char *rest = key + sizeof prefix - 1u;
    if (strcmp(rest, "columns") == 0) {
        w->factored_set = 1;
        return parse_list(name, lineno, key, val, w->cols, LCP_PATTERN_COLS, msg, msg_len) == 0 ? 1 : -1;
    }
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        const char *rn = lcp_pattern_row_name(r);
        size_t len = strlen(rn);
        if (strncmp(rest, rn, len) != 0) {
            continue;
        }
        if (rest[len] == '\0') {
            w->factored_set = 1;
            return parse_list(name, lineno, key, val, w->rows[r], LCP_BEHAVIOURS, msg, msg_len) == 0 ? 1 : -1;
        }
        if (rest[len] != '.') {
            continue;
        }
        for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
            if (strcmp(rest + len + 1u, k_beh_keys[b]) == 0) {
                w->full_set[b][r] = 1;
                return parse_list(name, lineno, key, val, w->full[b][r], LCP_PATTERN_COLS, msg, msg_len) == 0 ? 1 : -1;
            }
        }
    }
    snprintf(msg, msg_len, "%s:%u: unknown key '%s' (weights.columns, weights.<row>, weights.<row>.<lc|wait|acc|dec>)",
             name, lineno, key);
    return -1;
}

/* A `secoc.*` path key: 1 handled, 0 not one, -1 error (msg set). A relative path is
 * taken from the folder of the file `name`. */
static int parse_path_key(const char *name, unsigned lineno, const char *key, const char *val,
                          lcp_ecu_file_opts_t *opts, char *msg, size_t msg_len)
{
    char *dst;
    if (strcmp(key, "secoc.key_file") == 0) {
        dst = opts->secoc_key_file;
    } else if (strcmp(key, "secoc.state_file") == 0) {
        dst = opts->secoc_state_file;
    } else if (strncmp(key, "secoc.", 6) == 0) {
        snprintf(msg, msg_len, "%s:%u: unknown key '%s' (secoc.key_file, secoc.state_file)", name, lineno, key);
        return -1;
    } else {
        return 0;
    }
    if (*val == '\0') {
        snprintf(msg, msg_len, "%s:%u: key '%s': a path is needed", name, lineno, key);
        return -1;
    }
    const char *slash = strrchr(name, '/');
    int dir_len = val[0] != '/' && slash != NULL ? (int)(slash - name) + 1 : 0;
    int n = snprintf(dst, LCP_CONFIG_PATH_MAX, "%.*s%s", dir_len, name, val);
    if (n < 0 || (size_t)n >= LCP_CONFIG_PATH_MAX) {
        dst[0] = '\0';
        snprintf(msg, msg_len, "%s:%u: key '%s': path longer than %u characters", name, lineno, key,
                 LCP_CONFIG_PATH_MAX - 1u);
        return -1;
    }
    return 1;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) {
        ++s;
    }
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) {
        *--e = '\0';
    }
    return s;
}

int lcp_config_parse(const char *name, const char *text, lcp_config_t *cfg, lcp_ecu_file_opts_t *opts, char *msg,
                     size_t msg_len)
{
    char line[1024];
    unsigned lineno = 0;
    static weights_in_t w; /* 13 KiB: static, lcp-ecu parses one file at a time */
    memset(&w, 0, sizeof w);
    lcp_config_weight_factors_default(w.rows, w.cols);
    const char *p = text;
    while (*p != '\0') {
        const char *nl = strchr(p, '\n');
        size_t len = nl != NULL ? (size_t)(nl - p) : strlen(p);
        ++lineno;
        if (len >= sizeof line) {
            snprintf(msg, msg_len, "%s:%u: line too long", name, lineno);
            return -1;
        }
        memcpy(line, p, len);
        line[len] = '\0';
        p += len + (nl != NULL ? 1u : 0u);
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *s = trim(line);
        if (*s == '\0') {
            continue;
        }
        char *eq = strchr(s, '=');
        if (eq == NULL) {
            snprintf(msg, msg_len, "%s:%u: expected 'key = value', got '%s'", name, lineno, s);
            return -1;
        }
        *eq = '\0';
        char *key = trim(s);
        char *val = trim(eq + 1);
        int wk = parse_weights_key(name, lineno, key, val, &w, msg, msg_len);
        if (wk < 0) {
            return -1;
        }
        if (wk > 0) {
            continue;
        }
        int pk = parse_path_key(name, lineno, key, val, opts, msg, msg_len);
        if (pk < 0) {
            return -1;
        }
        if (pk > 0) {
            continue;
        }
        const key_t_ *k = NULL;
        for (size_t i = 0; i < sizeof k_keys / sizeof k_keys[0]; ++i) {
            if (strcmp(k_keys[i].name, key) == 0) {
                k = &k_keys[i];
            }
        }
        if (k == NULL) {
            snprintf(msg, msg_len, "%s:%u: unknown key '%s'", name, lineno, key);
            return -1;
        }
        char *end = NULL;
        errno = 0;
        double v = strtod(val, &end);
        if (*val == '\0' || end == NULL || *end != '\0' || errno != 0 || !real_fits(v)) {
            snprintf(msg, msg_len, "%s:%u: key '%s': '%s' is not a finite number (%s)", name, lineno, key, val,
                     LCP_REAL_NAME);
            return -1;
        }
        if (k->kind == K_UNSIGNED) {
            if (v < 0.0 || v > 4294967295.0 || floor(v) != v) {
                snprintf(msg, msg_len, "%s:%u: key '%s': '%s' is not a whole number >= 0", name, lineno, key, val);
                return -1;
            }
            *(unsigned *)(void *)((char *)cfg + k->offset) = (unsigned)v;
        } else if (k->kind == K_ECU_DOUBLE) {
            *(double *)(void *)((char *)opts + k->offset) = v;
        } else {
            *(lcp_real_t *)(void *)((char *)cfg + k->offset) = (lcp_real_t)v;
        }
        if (strcmp(key, "tick_s") == 0) {
            opts->tick_s_set = 1;
        }
    }
    if (w.factored_set) {
        lcp_config_set_weight_factors(cfg, (const lcp_real_t(*)[LCP_BEHAVIOURS])w.rows, w.cols);
    }
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            if (w.full_set[b][r]) {
                memcpy(cfg->weights[b][r], w.full[b][r], sizeof cfg->weights[b][r]);
            }
        }
    }
    const char *bad = NULL;
    if (lcp_config_validate(cfg, &bad) != LCP_OK) {
        snprintf(msg, msg_len, "%s: key '%s' is out of its range (see lcp_config.h)", name, bad != NULL ? bad : "?");
        return -1;
    }
    if (!(opts->gate_steer_rate_max_radps > 0.0 && opts->gate_steer_rate_max_radps <= 5.0)) {
        snprintf(msg, msg_len, "%s: key 'gate_steer_rate_max_radps' must be in (0, 5]", name);
        return -1;
    }
    return 0;
}

int lcp_config_load(const char *path, lcp_config_t *cfg, lcp_ecu_file_opts_t *opts, char *msg, size_t msg_len)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(msg, msg_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    static char buf[65536]; /* config files are small; larger is an error */
    size_t n = fread(buf, 1, sizeof buf - 1u, f);
    int too_big = !feof(f);
    fclose(f);
    if (too_big) {
        snprintf(msg, msg_len, "%s: larger than %zu bytes", path, sizeof buf - 1u);
        return -1;
    }
    buf[n] = '\0';
    return lcp_config_parse(path, buf, cfg, opts, msg, msg_len);
}

int lcp_config_print(FILE *out, const lcp_config_t *cfg, const lcp_ecu_file_opts_t *opts)
{
    for (size_t i = 0; i < sizeof k_keys / sizeof k_keys[0]; ++i) {
        const key_t_ *k = &k_keys[i];
        int r;
        if (k->kind == K_UNSIGNED) {
            r = fprintf(out, "%s = %u\n", k->name, *(const unsigned *)(const void *)((const char *)cfg + k->offset));
        } else if (k->kind == K_ECU_DOUBLE) {
            r = fprintf(out, "%s = %.17g\n", k->name, *(const double *)(const void *)((const char *)opts + k->offset));
        } else {
            r = fprintf(out, "%s = %.*g\n", k->name, REAL_DIGITS,
                        (double)*(const lcp_real_t *)(const void *)((const char *)cfg + k->offset));
        }
        if (r < 0) {
            return -1;
        }
    }
    if (opts->secoc_key_file[0] != '\0' && fprintf(out, "secoc.key_file = %s\n", opts->secoc_key_file) < 0) {
        return -1;
    }
    if (opts->secoc_state_file[0] != '\0' && fprintf(out, "secoc.state_file = %s\n", opts->secoc_state_file) < 0) {
        return -1;
    }
    /* W in the full form: one line per behaviour and row, LCP_PATTERN_COLS numbers. */
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
            if (fprintf(out, "weights.%s.%s =", lcp_pattern_row_name(r), k_beh_keys[b]) < 0) {
                return -1;
            }
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                if (fprintf(out, " %.*g", REAL_DIGITS, (double)cfg->weights[b][r][c]) < 0) {
                    return -1;
                }
            }
            if (fputc('\n', out) == EOF) {
                return -1;
            }
        }
    }
    return 0;
}
