/* SPDX-License-Identifier: Apache-2.0 */
/* Pattern (features in [-1, 1], history columns) and the restricted linear classifier. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"

static lcp_config_t cfg;

static int setup(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    return 0;
}

static void test_select_respects_mask(void **state)
{
    (void)state;
    double y[4] = {0.5, 2.0, 1.0, -1.0};
    assert_int_equal(lcp_behaviour_select(y, 0x0F, 0), LCP_BEH_WAIT);
    assert_int_equal(lcp_behaviour_select(y, LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_ACCELERATE), 0),
                     LCP_BEH_ACCELERATE);
    assert_int_equal(lcp_behaviour_select(y, 0x0F, LCP_BEH_BIT(LCP_BEH_WAIT)), LCP_BEH_ACCELERATE);
    assert_int_equal(lcp_behaviour_select(y, 0, 0), LCP_BEH_NONE);
    double tie[4] = {1, 1, 1, 1};
    assert_int_equal(lcp_behaviour_select(tie, 0x0C, 0), LCP_BEH_ACCELERATE);
}

static void test_scores_are_the_dot_product(void **state)
{
    (void)state;
    static double P[LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
    uint32_t seed = 5;
    double ref[4] = {0};
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r)
        for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) P[r][c] = 2 * test_rand(&seed) - 1;
    for (unsigned b = 0; b < 4; ++b)
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r)
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) ref[b] += cfg.weights[b][r][c] * P[r][c];
    double y[4];
    lcp_behaviour_scores(&cfg.weights[0][0][0], &P[0][0], y);
    for (unsigned b = 0; b < 4; ++b) ASSERT_NEAR(y[b], ref[b], 1e-12);
    /* Default column weights: history and future halves each sum to 1/2 of a row weight. */
    double hsum = 0, fsum = 0;
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) hsum += cfg.weights[0][LCP_PR_BIAS][c];
    for (unsigned c = LCP_PATTERN_HIST_COLS; c < LCP_PATTERN_COLS; ++c) fsum += cfg.weights[0][LCP_PR_BIAS][c];
    ASSERT_NEAR(hsum, fsum, 1e-12);
}

static void test_pattern_column_features(void **state)
{
    (void)state;
    lcp_host_t h = {0};
    h.speed_mps = 18.0;
    h.lane_width_m = 3.5;
    h.lane_count = 3;
    h.lane_index = 1;
    h.curvature_1pm = 0.02; /* beyond scale: clamps to 1 */
    lcp_request_t rq = {LCP_SIDE_RIGHT, 1, 200.0, 0.0, 0, 0};
    lcp_object_t o[2];
    memset(o, 0, sizeof o);
    o[0].rel_s_m = 0.0;
    o[0].rel_d_m = -3.5;
    o[0].rel_vs_mps = 10.0;  /* faster car beside, right */
    o[0].length_m = 4.5;
    o[0].width_m = 1.8;
    o[1] = o[0];
    o[1].rel_s_m = 12.0;     /* own lane front: rear 9.75 m inside the cell (ends 2.82 + 6 + 0.8 * 4) */
    o[1].rel_d_m = 0.0;
    o[1].rel_vs_mps = -4.0;  /* closing */
    double col[LCP_PATTERN_ROWS];
    lcp_body_t bodies[2];
    for (unsigned i = 0; i < 2; ++i) { /* the world's bodies: d from the host lane centre */
        bodies[i].s_m = o[i].rel_s_m;
        bodies[i].d_m = o[i].rel_d_m + h.lat_offset_m;
        bodies[i].vs_rel_mps = o[i].rel_vs_mps;
        bodies[i].length_m = o[i].length_m;
        bodies[i].width_m = o[i].width_m;
    }
    lcp_pattern_column(&cfg, &h, &rq, bodies, 2, LCP_SIDE_RIGHT, col);
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) assert_true(col[r] >= -1.0 && col[r] <= 1.0);
    ASSERT_NEAR(col[LCP_PR_BIAS], 1.0, 0);
    ASSERT_NEAR(col[LCP_PR_OCC(LCP_PC_TGT_SIDE)], 1.0, 0);
    ASSERT_NEAR(col[LCP_PR_SPEED(LCP_PC_TGT_SIDE)], 0.5, 1e-12);       /* 10 / 20 */
    ASSERT_NEAR(col[LCP_PR_OCC(LCP_PC_TGT_BACK)], -1.0, 0);
    ASSERT_NEAR(col[LCP_PR_OCC(LCP_PC_OWN_FRONT)], 1.0, 0);
    ASSERT_NEAR(col[LCP_PR_DIST(LCP_PC_OWN_FRONT)], 2.0 * (12.0 - 4.6) / 100.0 - 1.0, 1e-12);
    ASSERT_NEAR(col[LCP_PR_SPEED(LCP_PC_OWN_FRONT)], -0.2, 1e-12);
    ASSERT_NEAR(col[LCP_PR_CURVATURE], 1.0, 0);
    ASSERT_NEAR(col[LCP_PR_HOST_SPEED], 2.0 * 18.0 / 36.0 - 1.0, 1e-12);
    ASSERT_NEAR(col[LCP_PR_URGENCY_DIST], -(2.0 * 200.0 / 1000.0 - 1.0), 1e-12); /* 200 of 1000 m: 0.6 */
    /* time urgency from distance / speed = 11.1 s of 40 s */
    ASSERT_NEAR(col[LCP_PR_URGENCY_TIME], -(2.0 * (200.0 / 18.0) / 40.0 - 1.0), 1e-12);
    /* eq. (9) lateral rows: towards the target (right) +, / (2 lane widths); free cells
     * at their nominal place (own 0, target +0.5) */
    ASSERT_NEAR(col[LCP_PR_LAT(LCP_PC_TGT_SIDE)], (3.5 - h.lat_offset_m) / (2.0 * h.lane_width_m), 1e-12);
    ASSERT_NEAR(col[LCP_PR_LAT(LCP_PC_OWN_FRONT)], -h.lat_offset_m / (2.0 * h.lane_width_m), 1e-12);
    ASSERT_NEAR(col[LCP_PR_LAT(LCP_PC_TGT_BACK)], 0.5, 0);
    ASSERT_NEAR(col[LCP_PR_LAT(LCP_PC_OWN_BACK)], 0.0, 0);
}

static void test_pattern_history(void **state)
{
    (void)state;
    lcp_pattern_t p;
    lcp_pattern_reset(&p);
    double col[LCP_PATTERN_ROWS], fut[LCP_PATTERN_FUT_COLS][LCP_PATTERN_ROWS];
    memset(fut, 0, sizeof fut);
    /* Push one column per 0.5 s whose row 0 holds the time; after 6 s the history
     * columns hold -5 .. -0.5 s and the "now" column holds now. */
    for (unsigned k = 0; k <= 300; ++k) {
        uint64_t now = (uint64_t)k * 20000u;
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) col[r] = (double)now * 1e-6;
        lcp_pattern_update(&p, now, col, &fut[0][0]);
    }
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS - 1; ++c) {
        ASSERT_NEAR(p.P[0][c], 6.0 - 0.5 * (LCP_PATTERN_HIST_COLS - 1 - c), 1e-9);
    }
    ASSERT_NEAR(p.P[0][LCP_PATTERN_HIST_COLS - 1], 6.0, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_select_respects_mask, setup),
        cmocka_unit_test_setup(test_scores_are_the_dot_product, setup),
        cmocka_unit_test_setup(test_pattern_column_features, setup),
        cmocka_unit_test_setup(test_pattern_history, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
