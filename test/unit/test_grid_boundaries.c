/* SPDX-License-Identifier: Apache-2.0 */
/* The cell-membership rule at its boundaries (grid.h: centre [-h, h], front (h, f],
 * back [b, -h); a body's extent [s - L/2, s + L/2] is in every row it overlaps): a body
 * whose end lies exactly on a cell end, and one a rounding step beyond it (L = 0.5 m:
 * the centre and the end share a binade, so an exact centre exists). Lanes: a body counts
 * in a lane it overlaps by more than 0.3 m. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_grid_place_t place_at(const lcp_config_t *cfg, double s, double d, double vs)
{
    lcp_body_t b = {(lcp_real_t)s, (lcp_real_t)d, (lcp_real_t)vs, LCP_R(0.5), LCP_R(1.8)};
    return lcp_grid_place(cfg, LCP_R(3.5), &b);
}

static lcp_real_t up(lcp_real_t x) { return nextafter(x, (lcp_real_t)INFINITY); }
static lcp_real_t down(lcp_real_t x) { return nextafter(x, -(lcp_real_t)INFINITY); }

/* A centre s whose rear end s - 0.25 (lo = 1) or front end s + 0.25 (lo = 0) is exactly e. */
static double centre_for(lcp_real_t e, int lo)
{
    lcp_real_t s = lo ? e + LCP_R(0.25) : e - LCP_R(0.25);
    for (int k = 0; k < 8; ++k) {
        lcp_real_t end = lo ? s - LCP_R(0.5) * LCP_R(0.5) : s + LCP_R(0.5) * LCP_R(0.5);
        if (end == e) {
            return (double)s;
        }
        s = end > e ? down(s) : up(s);
    }
    fail_msg("no centre puts an end exactly on %.17g", (double)e);
    return 0;
}

static unsigned rows_lo(const lcp_config_t *cfg, lcp_real_t lo, double vs) { return place_at(cfg, centre_for(lo, 1), 0, vs).rows; }
static unsigned rows_hi(const lcp_config_t *cfg, lcp_real_t hi, double vs) { return place_at(cfg, centre_for(hi, 0), 0, vs).rows; }

static void test_row_boundaries(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    for (int k = 0; k < 3; ++k) {
        const double vs = k == 0 ? 0.0 : (k == 1 ? -5.0 : 4.0);
        lcp_grid_cells_t c;
        lcp_grid_cells(&cfg, (lcp_real_t)vs, &c);
        const lcp_real_t h = c.centre_half_m, f = c.front_end_m, b = c.back_end_m;
        /* the front row (h, f]: a rear end on f is in, one a step beyond it out */
        assert_int_equal(rows_lo(&cfg, f, vs), LCP_ROW_FRONT);
        assert_int_equal(rows_lo(&cfg, up(f), vs), 0);
        /* a rear end on h: in the centre [-h, h] and the front; a step beyond: front only */
        assert_int_equal(rows_lo(&cfg, h, vs), LCP_ROW_CENTRE | LCP_ROW_FRONT);
        assert_int_equal(rows_lo(&cfg, up(h), vs), LCP_ROW_FRONT);
        /* a front end on h: not in the front row, a step beyond it is */
        assert_int_equal(rows_hi(&cfg, h, vs) & LCP_ROW_FRONT, 0);
        assert_true(rows_hi(&cfg, up(h), vs) & LCP_ROW_FRONT);
        /* a front end on -h: in the centre and the back [b, -h); a step below: back only */
        assert_int_equal(rows_hi(&cfg, -h, vs), LCP_ROW_CENTRE | LCP_ROW_BACK);
        assert_int_equal(rows_hi(&cfg, down(-h), vs), LCP_ROW_BACK);
        /* a rear end on -h: not in the back row, a step below it is */
        assert_int_equal(rows_lo(&cfg, -h, vs) & LCP_ROW_BACK, 0);
        assert_true(rows_lo(&cfg, down(-h), vs) & LCP_ROW_BACK);
        /* a front end on b is in the back row, a step below it out */
        assert_int_equal(rows_hi(&cfg, b, vs), LCP_ROW_BACK);
        assert_int_equal(rows_hi(&cfg, down(b), vs), 0);
    }
}

static void test_lane_overlap(void **state)
{
    (void)state;
    /* own lane [-1.75, 1.75]; a 1.8 m wide body at d: the left lane counts once
     * d + 0.9 - 1.75 > 0.3, i.e. d > 1.15 */
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(1.1), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_OWN);
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(1.2), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_OWN | LCP_LANE_LEFT);
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(-1.2), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_OWN | LCP_LANE_RIGHT);
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(3.5), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_LEFT);
    /* and leaves the own lane once 1.75 - (d - 0.9) <= 0.3, i.e. d >= 2.35 */
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(2.3), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_OWN | LCP_LANE_LEFT);
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(2.4), LCP_R(1.8), LCP_R(0.3)), LCP_LANE_LEFT);
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(9.0), LCP_R(1.8), LCP_R(0.3)), 0); /* two lanes away */
    /* a body wider than a lane across all three */
    assert_int_equal(lcp_grid_lanes(LCP_R(3.5), LCP_R(0.0), LCP_R(6.0), LCP_R(0.3)), LCP_LANE_OWN | LCP_LANE_LEFT | LCP_LANE_RIGHT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_row_boundaries),
        cmocka_unit_test(test_lane_overlap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
