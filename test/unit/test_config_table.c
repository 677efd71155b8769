/* SPDX-License-Identifier: Apache-2.0 */
/* Every documented default and range of lcp_config.h, field by field: the default is the
 * table's value, the range ends are accepted and the next representable value outside
 * each end is refused with the field's name; the cross-field checks at their boundaries;
 * the default classifier's factored form (a history ramp summing to 1/2, 1/6 per future
 * column). The reference values are the table in lcp_config.h, not the code. */
#include "test_util.h"

#include <stdio.h>
#include <string.h>

#include "lcp/lcp.h"

typedef struct {
    size_t offset;
    const char *name;
    double def, lo, hi;
} doc_row_t;

#define D(field, def, lo, hi) {offsetof(lcp_config_t, field), #field, (def), (lo), (hi)}
/* lcp_config.h's table; relative ranges as absolute ends (v_set_mps: 0..70 with v_max at
 * 70, history_dt_s: 0.005..1 with tick_s at 0.005, follower_brake_mandatory: 0.1..8). */
static const doc_row_t k_doc[] = {
    D(tick_s, 0.02, 0.005, 0.1), D(host_length_m, 4.7, 2, 20), D(host_width_m, 1.85, 1, 3),
    D(wheelbase_m, 2.8, 1.5, 8), D(d_min_m, 6.0, 1, 50), D(alpha_s, 0.8, 0, 3), D(beta, 1.2, 1.01, 3),
    D(back_factor, 1.5, 1, 3), D(v_max_mps, 36.0, 5, 70), D(v_set_mps, 30.0, 0, 70),
    D(a_max_mps2, 2.0, 0.1, 4), D(decel_max_mps2, 3.5, 0.1, 8), D(jerk_max_mps3, 2.5, 0.1, 20),
    D(a_lat_max_mps2, 2.0, 0.1, 6), D(j_lat_max_mps3, 5.0, 0.1, 20), D(time_gap_s, 1.5, 0.5, 4),
    D(lon_t_min_s, 1, 0.5, 20), D(lon_t_max_s, 8, 0.5, 20), D(lon_t_step_s, 1.0, 0.1, 5),
    D(lon_dv_step_mps, 1.0, 0.1, 10), D(w_dist, 1, 0, 1e6), D(w_acc, 4, 0, 1e6),
    D(lat_t_min_s, 3, 1, 15), D(lat_t_max_s, 7, 1, 15), D(lat_t_step_s, 0.5, 0.1, 5),
    D(lat_end_offset_m, 0.2, 0, 1), D(w_jerk, 1, 0, 1e6), D(w_time, 5, 0, 1e6), D(w_error, 10, 0, 1e6),
    D(w_heading, 100, 0, 1e6), D(w_smooth, 10, 0, 1e6), D(horizon_s, 8.0, 2, 12),
    D(collision_dt_s, 0.2, 0.05, 1), D(margin_long_m, 1.0, 0, 10), D(margin_lat_m, 0.3, 0, 2),
    D(start_margin_m, 3.0, 0, 20), D(ics_decel_mps2, 4.0, 1, 10), D(ics_horizon_s, 3.0, 0.5, 10),
    D(follower_brake_max_mps2, 2.5, 0.1, 8), D(leader_brake_max_mps2, 1.0, 0.1, 4),
    D(history_dt_s, 0.1, 0.005, 1), D(track_timeout_s, 0.5, 0.05, 5), D(max_behaviour_s, 25, 1, 300),
    D(urgency_dist_m, 1000, 10, 5000), D(urgency_time_s, 40, 1, 600), D(input_loss_decel_mps2, 1.5, 0, 4),
    D(lane_end_margin_m, 10.0, 0, 100), D(mandatory_urgent_m, 500.0, 10, 2000),
    D(follower_brake_mandatory_mps2, 3.0, 0.1, 8), D(behaviour_hysteresis, 0.05, 0, 10),
    D(behaviour_dwell_s, 2.0, 0, 10), D(follower_time_gap_s, 1.0, 0.3, 4), D(follower_min_gap_s, 0.6, 0, 3),
    D(leader_time_gap_s, 0.7, 0.3, 4), D(adjacent_dv_max_mps, 10.0, 0, 40), D(wait_patience_s, 3.0, 0, 60),
    D(retry_after_cancel_s, 3.0, 0, 60), D(preview_dt_s, 0.5, 0.05, 2), D(lane_hold_s, 0.3, 0, 2),
    D(pred_w_now, 10.0, 0.01, 1000), D(pred_w_history, 1.0, 0, 1000), D(pred_w_anchor, 3.0, 0.01, 1000),
};
#undef D
#define N_DOC (sizeof k_doc / sizeof k_doc[0])

static lcp_real_t *fld(lcp_config_t *c, size_t off) { return (lcp_real_t *)(void *)((char *)c + off); }

/* The partners of a cross-field check moved so that only the field's own range is tested. */
static void make_room(lcp_config_t *c, const char *name, double v)
{
    if (strcmp(name, "v_set_mps") == 0) {
        c->v_max_mps = 70;
    } else if (strcmp(name, "v_max_mps") == 0) {
        c->v_set_mps = 0;
    } else if (strcmp(name, "lon_t_min_s") == 0 || strcmp(name, "lon_t_max_s") == 0) {
        c->lon_t_min_s = (lcp_real_t)v;
        c->lon_t_max_s = (lcp_real_t)v;
    } else if (strcmp(name, "lat_t_min_s") == 0 || strcmp(name, "lat_t_max_s") == 0) {
        c->lat_t_min_s = (lcp_real_t)v;
        c->lat_t_max_s = (lcp_real_t)v;
    } else if (strcmp(name, "lon_t_step_s") == 0) {
        c->lon_t_max_s = c->lon_t_min_s;
    } else if (strcmp(name, "lat_t_step_s") == 0) {
        c->lat_t_max_s = c->lat_t_min_s;
    } else if (strcmp(name, "history_dt_s") == 0 || strcmp(name, "tick_s") == 0) {
        c->tick_s = LCP_R(0.005);
        c->history_dt_s = LCP_R(1.0);
    } else if (strcmp(name, "collision_dt_s") == 0) {
        c->horizon_s = LCP_R(2.0);
    } else if (strcmp(name, "follower_brake_max_mps2") == 0 || strcmp(name, "follower_brake_mandatory_mps2") == 0) {
        c->follower_brake_max_mps2 = LCP_R(0.1);
        c->follower_brake_mandatory_mps2 = LCP_R(8.0);
    } else if (strcmp(name, "ics_decel_mps2") == 0 || strcmp(name, "ics_brake_hardest_mps2") == 0) {
        /* a continuation never brakes softer than a start: hardest >= ics_decel */
        c->ics_decel_mps2 = LCP_R(1.0);
        c->ics_brake_hardest_mps2 = LCP_R(20.0);
    }
}

static void test_every_default_is_the_table(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    for (unsigned i = 0; i < N_DOC; ++i) {
        double v = (double)*fld(&c, k_doc[i].offset);
        if (fabs(v - k_doc[i].def) > 1e-6 * fmax(1.0, fabs(k_doc[i].def))) {
            fail_msg("default %s = %.9g, lcp_config.h says %.9g", k_doc[i].name, v, k_doc[i].def);
        }
    }
    assert_int_equal(c.lon_dv_count, 7);
    ASSERT_NEAR(c.start_confirm_s, 0.06, 1e-7);
    ASSERT_NEAR(c.abort_confirm_s, 0.06, 1e-7);
    assert_int_equal(c.full_enumeration, 0);
    assert_int_equal(c.pattern_future, 1);
    assert_int_equal(c.rules_disabled, 0);
    /* the sampling grids: floor((max - min) / step) + 1 */
    assert_int_equal(lcp_config_lon_t_count(&c), 8);  /* 1..8 s by 1 */
    assert_int_equal(lcp_config_lat_t_count(&c), 9);  /* 3..7 s by 0.5 */
    c.lat_t_step_s = LCP_R(0.3);                     /* 4 / 0.3 = 13.3 */
    assert_int_equal(lcp_config_lat_t_count(&c), 14);
    c.lon_t_step_s = LCP_R(0.7);                     /* 7 / 0.7 = 10 exactly (within rounding) */
    assert_int_equal(lcp_config_lon_t_count(&c), 11);
}

static void expect(const lcp_config_t *c, const char *want, const char *what)
{
    const char *bad = "x";
    lcp_err_t e = lcp_config_validate(c, &bad);
    if (want == NULL) {
        if (e != LCP_OK) {
            fail_msg("%s: refused (%s), expected accepted", what, bad != NULL ? bad : "?");
        }
        assert_null(bad);
    } else {
        if (e != LCP_ERR_CONFIG || bad == NULL || strcmp(bad, want) != 0) {
            fail_msg("%s: got %d (%s), expected refused naming %s", what, (int)e, bad != NULL ? bad : "-", want);
        }
    }
}

static void test_range_ends(void **state)
{
    (void)state;
    char what[96];
    for (unsigned i = 0; i < N_DOC; ++i) {
        const double ends[2] = {k_doc[i].lo, k_doc[i].hi};
        for (int e = 0; e < 2; ++e) {
            lcp_config_t c;
            lcp_config_default(&c);
            make_room(&c, k_doc[i].name, ends[e]);
            lcp_real_t v = (lcp_real_t)ends[e];
            *fld(&c, k_doc[i].offset) = v;
            snprintf(what, sizeof what, "%s = %s end %.9g", k_doc[i].name, e ? "high" : "low", ends[e]);
            expect(&c, NULL, what);
            /* the next value outside the end (well outside the rounding of the literal) */
            lcp_real_t out = e ? v + (lcp_real_t)(1e-4 * fmax(1.0, fabs(ends[e])))
                               : v - (lcp_real_t)(1e-4 * fmax(1.0, fabs(ends[e])));
            *fld(&c, k_doc[i].offset) = out;
            snprintf(what, sizeof what, "%s just %s %.9g", k_doc[i].name, e ? "above" : "below", ends[e]);
            expect(&c, k_doc[i].name, what);
            *fld(&c, k_doc[i].offset) = (lcp_real_t)NAN;
            expect(&c, k_doc[i].name, "NaN");
            *fld(&c, k_doc[i].offset) = (lcp_real_t)INFINITY;
            expect(&c, k_doc[i].name, "inf");
        }
    }
}

static void test_cross_field_boundaries(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    c.v_set_mps = c.v_max_mps;                 /* equal: accepted */
    expect(&c, NULL, "v_set = v_max");
    c.v_set_mps = c.v_max_mps + LCP_R(0.01);
    expect(&c, "v_set_mps", "v_set > v_max");

    lcp_config_default(&c);
    c.follower_brake_mandatory_mps2 = c.follower_brake_max_mps2;
    expect(&c, NULL, "mandatory = max braking");
    c.follower_brake_mandatory_mps2 = c.follower_brake_max_mps2 - LCP_R(0.01);
    expect(&c, "follower_brake_mandatory_mps2", "mandatory < max braking");

    lcp_config_default(&c);
    c.lon_t_max_s = c.lon_t_min_s;
    expect(&c, NULL, "lon_t_max = lon_t_min");
    c.lon_t_max_s = c.lon_t_min_s - LCP_R(0.01);
    expect(&c, "lon_t_max_s", "lon_t_max < lon_t_min");
    lcp_config_default(&c);
    c.lon_t_min_s = LCP_R(1.0);
    c.lon_t_max_s = LCP_R(10.0); /* 10 times: LCP_MAX_LON_T */
    expect(&c, NULL, "LCP_MAX_LON_T times");
    c.lon_t_max_s = LCP_R(11.0);
    expect(&c, "lon_t_max_s", "LCP_MAX_LON_T + 1 times");

    lcp_config_default(&c);
    c.lat_t_max_s = c.lat_t_min_s;
    expect(&c, NULL, "lat_t_max = lat_t_min");
    c.lat_t_max_s = c.lat_t_min_s - LCP_R(0.01);
    expect(&c, "lat_t_max_s", "lat_t_max < lat_t_min");
    lcp_config_default(&c);
    c.lat_t_min_s = LCP_R(1.0);
    c.lat_t_step_s = LCP_R(1.0);
    c.lat_t_max_s = LCP_R(12.0); /* LCP_MAX_LAT_T */
    expect(&c, NULL, "LCP_MAX_LAT_T durations");
    c.lat_t_max_s = LCP_R(13.0);
    expect(&c, "lat_t_max_s", "LCP_MAX_LAT_T + 1 durations");

    lcp_config_default(&c);
    c.lon_dv_count = 7; /* 2 * 7 + 1 = LCP_MAX_LON_V */
    expect(&c, NULL, "lon_dv_count 7");
    c.lon_dv_count = 8;
    expect(&c, "lon_dv_count", "lon_dv_count 8");
    c.lon_dv_count = 1;
    expect(&c, NULL, "lon_dv_count 1");
    c.lon_dv_count = 0;
    expect(&c, "lon_dv_count", "lon_dv_count 0");

    lcp_config_default(&c);
    c.history_dt_s = c.tick_s;
    expect(&c, NULL, "history_dt = tick");
    c.history_dt_s = c.tick_s - LCP_R(0.001);
    expect(&c, "history_dt_s", "history_dt < tick");

    lcp_config_default(&c);
    c.horizon_s = LCP_R(6.3);
    c.collision_dt_s = LCP_R(0.1); /* 63 intervals: LCP_MAX_COLLISION_SAMPLES - 1 */
    expect(&c, NULL, "63 collision intervals");
    c.horizon_s = LCP_R(6.5);
    expect(&c, "collision_dt_s", "65 collision intervals");

    /* the hysteresis times: 0..1 s, both ends included */
    static const struct { double v; int ok; } conf[] = {{-0.01, 0}, {0.0, 1}, {1.0, 1}, {1.01, 0}};
    for (unsigned i = 0; i < 4; ++i) {
        lcp_config_default(&c);
        c.start_confirm_s = (lcp_real_t)conf[i].v;
        expect(&c, conf[i].ok ? NULL : "start_confirm_s", "start_confirm_s");
        lcp_config_default(&c);
        c.abort_confirm_s = (lcp_real_t)conf[i].v;
        expect(&c, conf[i].ok ? NULL : "abort_confirm_s", "abort_confirm_s");
    }
    lcp_config_default(&c);
    c.full_enumeration = 1;
    expect(&c, NULL, "full_enumeration 1");
    c.full_enumeration = 2;
    expect(&c, "full_enumeration", "full_enumeration 2");
    lcp_config_default(&c);
    c.pattern_future = 0;
    expect(&c, NULL, "pattern_future 0");
    c.pattern_future = 2;
    expect(&c, "pattern_future", "pattern_future 2");
    lcp_config_default(&c);
    c.rules_disabled = LCP_RULES_DISABLEABLE;
    expect(&c, NULL, "every disableable rule");
    c.rules_disabled = ~(unsigned)LCP_RULES_DISABLEABLE;
    expect(&c, "rules_disabled", "a safety rule disabled");
    lcp_config_default(&c);
    c.weights[LCP_BEHAVIOURS - 1][LCP_PATTERN_ROWS - 1][LCP_PATTERN_COLS - 1] = (lcp_real_t)NAN;
    expect(&c, "weights", "last weight NaN");
    /* validate with no bad_field pointer */
    assert_int_equal(lcp_config_validate(&c, NULL), LCP_ERR_CONFIG);
}

static void test_default_classifier_factors(void **state)
{
    (void)state;
    lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS];
    lcp_real_t cols[LCP_PATTERN_COLS];
    lcp_config_weight_factors_default(rows, cols);
    double hist = 0;
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) {
        /* ramp 1..11 over its sum 66, scaled to 1/2 */
        ASSERT_NEAR(cols[c], 0.5 * (c + 1) / 66.0, 1e-6);
        hist += (double)cols[c];
    }
    ASSERT_NEAR(hist, 0.5, 1e-6);
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
        ASSERT_NEAR(cols[LCP_PATTERN_HIST_COLS + f], 1.0 / 6.0, 1e-6);
    }
    /* a few rows of the documented reading guide: LC dislikes an occupied target side,
     * DEC answers urgency, WAIT likes faster traffic beside */
    assert_true(rows[LCP_PR_OCC(LCP_PC_TGT_SIDE)][0] < 0);
    assert_true(rows[LCP_PR_URGENCY_DIST][3] > 0);
    assert_true(rows[LCP_PR_SPEED(LCP_PC_TGT_SIDE)][1] > 0);
    lcp_config_t a, b;
    lcp_config_default(&a);
    memset(&b, 0, sizeof b);
    lcp_config_set_weight_factors(&b, (const lcp_real_t(*)[LCP_BEHAVIOURS])rows, cols);
    for (unsigned k = 0; k < LCP_BEHAVIOURS; ++k) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                ASSERT_NEAR(b.weights[k][r][c], (double)rows[r][k] * (double)cols[c], 1e-9);
                ASSERT_NEAR(a.weights[k][r][c], b.weights[k][r][c], 1e-9);
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_default_is_the_table),
        cmocka_unit_test(test_range_ends),
        cmocka_unit_test(test_cross_field_boundaries),
        cmocka_unit_test(test_default_classifier_factors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
