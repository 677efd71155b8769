/* SPDX-License-Identifier: Apache-2.0 */
/* The classifier of eq. (10): y_b = sum W[b] . P against a hand sum, and the selection
 * (the highest score among the allowed and not excluded behaviours, the first of equal
 * scores, none when nothing is allowed). */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_real_t W[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
static lcp_real_t P[LCP_PATTERN_ROWS][LCP_PATTERN_COLS];

static void test_scores(void **state)
{
    (void)state;
    memset(W, 0, sizeof W);
    memset(P, 0, sizeof P);
    double want[LCP_BEHAVIOURS] = {0};
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
            P[r][c] = (lcp_real_t)(((r * 7u + c * 3u) % 11u) / 10.0 - 0.5);
            for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
                W[b][r][c] = (lcp_real_t)(((b + 1u) * (r + 2u) + c) % 5u) - LCP_R(2.0);
                want[b] += (double)W[b][r][c] * (double)P[r][c];
            }
        }
    }
    lcp_real_t y[LCP_BEHAVIOURS];
    lcp_behaviour_scores(&W[0][0][0], &P[0][0], y);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        ASSERT_NEAR(y[b], want[b], 1e-9);
    }
    /* the default classifier on an all-ones pattern: the sum of its row weights times the
     * column kernel's sum 1/2 + 3/6 = 1 */
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], cols[LCP_PATTERN_COLS];
    lcp_config_weight_factors_default(rows, cols);
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
            P[r][c] = 1;
        }
    }
    lcp_behaviour_scores(&cfg.weights[0][0][0], &P[0][0], y);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        double s = 0;
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            s += (double)rows[r][b];
        }
        ASSERT_NEAR(y[b], s, 1e-6);
    }
    /* LC's bias row 0.40, WAIT's 0.30, ACC's 0, DEC's -0.30 (behaviour.c's table) on a
     * pattern that is only the bias row */
    memset(P, 0, sizeof P);
    for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
        P[LCP_PR_BIAS][c] = 1;
    }
    lcp_behaviour_scores(&cfg.weights[0][0][0], &P[0][0], y);
    ASSERT_NEAR(y[LCP_BEH_LANE_CHANGE], 0.40, 1e-6);
    ASSERT_NEAR(y[LCP_BEH_WAIT], 0.30, 1e-6);
    ASSERT_NEAR(y[LCP_BEH_ACCELERATE], 0.0, 1e-6);
    ASSERT_NEAR(y[LCP_BEH_DECELERATE], -0.30, 1e-6);
}

static void test_select(void **state)
{
    (void)state;
    const uint8_t all = (uint8_t)(LCP_BEH_BIT(0) | LCP_BEH_BIT(1) | LCP_BEH_BIT(2) | LCP_BEH_BIT(3));
    lcp_real_t y[LCP_BEHAVIOURS] = {0.1, 0.5, 0.3, -0.2};
    assert_int_equal(lcp_behaviour_select(y, all, 0), 1);
    assert_int_equal(lcp_behaviour_select(y, all, LCP_BEH_BIT(1)), 2);
    assert_int_equal(lcp_behaviour_select(y, (uint8_t)(LCP_BEH_BIT(0) | LCP_BEH_BIT(3)), 0), 0);
    assert_int_equal(lcp_behaviour_select(y, LCP_BEH_BIT(3), 0), 3);
    assert_int_equal(lcp_behaviour_select(y, 0, 0), LCP_BEH_NONE);
    assert_int_equal(lcp_behaviour_select(y, LCP_BEH_BIT(2), LCP_BEH_BIT(2)), LCP_BEH_NONE);
    lcp_real_t tie[LCP_BEHAVIOURS] = {0.2, 0.7, 0.7, 0.1}; /* equal scores: the first */
    assert_int_equal(lcp_behaviour_select(tie, all, 0), 1);
    lcp_real_t neg[LCP_BEHAVIOURS] = {-3, -1, -2, -0.5}; /* all negative: still the highest */
    assert_int_equal(lcp_behaviour_select(neg, all, 0), 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scores),
        cmocka_unit_test(test_select),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
