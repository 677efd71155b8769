/* SPDX-License-Identifier: Apache-2.0 */
/* The driving-scene pattern column row by row against the row table of lcp_types.h
 * (scales 100 m, 20 m/s, 0.01 1/m, 3 m/s^2, 2 m/s, v_max, urgency_dist / urgency_time,
 * 2 lane widths), for a hand-placed scene with a body in each of the five cells, the
 * cells free, and the urgency rows with and without an end, a time and a speed. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_host_t host(void)
{
    lcp_host_t h;
    memset(&h, 0, sizeof h);
    h.speed_mps = LCP_R(20.0);
    h.accel_mps2 = LCP_R(1.5);
    h.yaw_rate_radps = LCP_R(0.05);
    h.heading_err_rad = LCP_R(0.1);
    h.lane_width_m = LCP_R(3.5);
    h.curvature_1pm = LCP_R(0.004);
    h.lane_index = 1;
    h.lane_count = 3;
    return h;
}

static lcp_body_t body(double s, double d, double vs)
{
    lcp_body_t b = {(lcp_real_t)s, (lcp_real_t)d, (lcp_real_t)vs, LCP_R(4.5), LCP_R(1.8)};
    return b;
}

#define NEAR(row, want) ASSERT_NEAR(col[row], (want), 1e-9)

static void test_five_cells_and_host_rows(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_host_t h = host();
    lcp_request_t rq;
    memset(&rq, 0, sizeof rq);
    rq.direction = LCP_SIDE_LEFT;
    rq.has_end = 1;
    rq.dist_to_end_m = LCP_R(500.0);
    /* cells (eq. 2): centre half 1.2 * 4.7 / 2 = 2.82 m; a body's front cell ends at
     * 2.82 + 6 + 0.8 max(0, -vs), its back cell at -2.82 - 1.5 (6 + 0.8 max(0, vs)) */
    const lcp_body_t b[] = {
        body(10, 0.2, -5),  /* own front, gap 10 - 4.6 = 5.4 */
        body(11, 0.0, -5),  /* own front too, farther: not the nearest */
        body(-12, -0.3, 3), /* own back, gap 7.4 */
        body(8, 3.6, -2),   /* target front, gap 3.4 */
        body(1, 3.4, -1),   /* target side (centre row first), gap 0 */
        body(-14, 3.5, 4),  /* target back, gap 9.4 */
    };
    lcp_real_t col[LCP_PATTERN_ROWS];
    lcp_pattern_column(&cfg, &h, &rq, b, 6, LCP_SIDE_LEFT, col);
    NEAR(LCP_PR_BIAS, 1);
    static const int cells[5] = {LCP_PC_OWN_FRONT, LCP_PC_OWN_BACK, LCP_PC_TGT_FRONT, LCP_PC_TGT_SIDE, LCP_PC_TGT_BACK};
    static const double gap[5] = {5.4, 7.4, 3.4, 0.0, 9.4};
    /* opening speed: front and side v_obj - v_host, back v_host - v_obj */
    static const double opening[5] = {-5, -3, -2, -1, -4};
    static const double d[5] = {0.2, -0.3, 3.6, 3.4, 3.5};
    for (unsigned k = 0; k < 5; ++k) {
        NEAR(LCP_PR_OCC(cells[k]), 1);
        NEAR(LCP_PR_DIST(cells[k]), 2.0 * gap[k] / 100.0 - 1.0);
        NEAR(LCP_PR_SPEED(cells[k]), opening[k] / 20.0);
        NEAR(LCP_PR_LAT(cells[k]), d[k] / 7.0);
    }
    NEAR(LCP_PR_CURVATURE, 0.4);
    NEAR(LCP_PR_HOST_SPEED, 2.0 * 20.0 / 36.0 - 1.0);
    NEAR(LCP_PR_HOST_ACCEL, 0.5);
    NEAR(LCP_PR_HOST_LAT_SPEED, 20.0 * sin(0.1) / 2.0);
    NEAR(LCP_PR_HOST_LAT_ACCEL, 0.05 * 20.0 / 3.0);
    NEAR(LCP_PR_URGENCY_DIST, -(2.0 * 500.0 / 1000.0 - 1.0));
    NEAR(LCP_PR_URGENCY_TIME, -(2.0 * (500.0 / 20.0) / 40.0 - 1.0)); /* no time: distance / speed */
    /* the same scene for a change to the right: the target cells are in the right lane,
     * empty here; the lateral rows turn toward the right */
    lcp_pattern_column(&cfg, &h, &rq, b, 6, LCP_SIDE_RIGHT, col);
    NEAR(LCP_PR_OCC(LCP_PC_TGT_FRONT), -1);
    NEAR(LCP_PR_OCC(LCP_PC_TGT_SIDE), -1);
    NEAR(LCP_PR_OCC(LCP_PC_TGT_BACK), -1);
    NEAR(LCP_PR_LAT(LCP_PC_OWN_FRONT), -0.2 / 7.0);
    NEAR(LCP_PR_LAT(LCP_PC_OWN_BACK), 0.3 / 7.0);
    NEAR(LCP_PR_SPEED(LCP_PC_OWN_BACK), -3.0 / 20.0);
}

static void test_free_cells_and_urgency(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_host_t h = host();
    h.speed_mps = LCP_R(45.0); /* above v_max: clamped to +1 */
    h.accel_mps2 = LCP_R(-7.0);
    h.curvature_1pm = LCP_R(-0.02);
    lcp_real_t col[LCP_PATTERN_ROWS];
    lcp_pattern_column(&cfg, &h, NULL, NULL, 0, LCP_SIDE_NONE, col);
    for (unsigned k = 0; k < LCP_PC_COUNT; ++k) {
        int target = k == LCP_PC_TGT_FRONT || k == LCP_PC_TGT_SIDE || k == LCP_PC_TGT_BACK;
        NEAR(LCP_PR_OCC(k), -1);
        NEAR(LCP_PR_DIST(k), 1);
        NEAR(LCP_PR_SPEED(k), 0);
        NEAR(LCP_PR_LAT(k), target ? 0.5 : 0.0);
    }
    NEAR(LCP_PR_HOST_SPEED, 1);
    NEAR(LCP_PR_HOST_ACCEL, -1);
    NEAR(LCP_PR_CURVATURE, -1);
    NEAR(LCP_PR_URGENCY_DIST, -1);
    NEAR(LCP_PR_URGENCY_TIME, -1);
    lcp_request_t rq;
    memset(&rq, 0, sizeof rq);
    lcp_pattern_column(&cfg, &h, &rq, NULL, 0, LCP_SIDE_NONE, col); /* no end */
    NEAR(LCP_PR_URGENCY_DIST, -1);
    NEAR(LCP_PR_URGENCY_TIME, -1);
    rq.has_end = 1;
    rq.dist_to_end_m = LCP_R(100.0);
    rq.time_to_end_s = LCP_R(10.0);
    lcp_pattern_column(&cfg, &h, &rq, NULL, 0, LCP_SIDE_NONE, col);
    NEAR(LCP_PR_URGENCY_DIST, -(2.0 * 100.0 / 1000.0 - 1.0));
    NEAR(LCP_PR_URGENCY_TIME, -(2.0 * 10.0 / 40.0 - 1.0));
    rq.dist_to_end_m = LCP_R(2000.0); /* beyond urgency_dist: -1 */
    rq.time_to_end_s = LCP_R(0.0);
    h.speed_mps = LCP_R(0.4); /* standing: no time from distance / speed */
    lcp_pattern_column(&cfg, &h, &rq, NULL, 0, LCP_SIDE_NONE, col);
    NEAR(LCP_PR_URGENCY_DIST, -1);
    NEAR(LCP_PR_URGENCY_TIME, -1);
    h.speed_mps = LCP_R(0.6);
    rq.dist_to_end_m = LCP_R(6.0); /* 10 s at 0.6 m/s */
    lcp_pattern_column(&cfg, &h, &rq, NULL, 0, LCP_SIDE_NONE, col);
    NEAR(LCP_PR_URGENCY_DIST, -(2.0 * 6.0 / 1000.0 - 1.0));
    NEAR(LCP_PR_URGENCY_TIME, -(2.0 * 10.0 / 40.0 - 1.0));
}

static void test_history_columns(void **state)
{
    (void)state;
    static lcp_pattern_t p;
    lcp_pattern_reset(&p);
    lcp_real_t col[LCP_PATTERN_ROWS], fut[LCP_PATTERN_FUT_COLS * LCP_PATTERN_ROWS];
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS * LCP_PATTERN_ROWS; ++f) {
        fut[f] = (lcp_real_t)(100 + f);
    }
    /* one column a tick of 0.1 s, value = tick number; the history keeps one per 0.5 s */
    for (unsigned k = 0; k < 60; ++k) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            col[r] = (lcp_real_t)k;
        }
        lcp_pattern_update(&p, 1000000u + 100000u * k, col, fut);
        const unsigned nh = LCP_PATTERN_HIST_COLS - 1u;
        assert_true(p.P[3][nh] == (lcp_real_t)k); /* now */
        /* column c is (nh - c) stored samples back (one per 0.5 s, the oldest one while the
         * ring is shorter); P is assembled before this tick's column is stored, and before
         * anything is stored every column is "now" */
        for (unsigned c = 0; c < nh; ++c) {
            double want = 0.0;
            if (k > 0) {
                unsigned newest = 5u * ((k - 1u) / 5u);
                unsigned count = (k - 1u) / 5u + 1u > nh ? nh : (k - 1u) / 5u + 1u;
                unsigned age = nh - c;
                unsigned a = age <= count ? age : count;
                want = (double)newest - 5.0 * (double)(a - 1u);
            }
            ASSERT_NEAR(p.P[3][c], want, 0);
        }
        ASSERT_NEAR(p.P[2][LCP_PATTERN_HIST_COLS + 1], 100 + LCP_PATTERN_ROWS + 2, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_five_cells_and_host_rows),
        cmocka_unit_test(test_free_cells_and_urgency),
        cmocka_unit_test(test_history_columns),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
