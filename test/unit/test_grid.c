/* SPDX-License-Identifier: Apache-2.0 */
/* Adaptive grid (eq. 2), occupancy, and the 64-entry state/category table. */
#include "test_util.h"

#include "lcp/lcp.h"
#include "private_api.h"

static lcp_config_t cfg;

static int setup(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    return 0;
}

static void test_cell_sizes_eq2(void **state)
{
    (void)state;
    lcp_grid_cells_t c;
    /* Centre = beta * L = 1.2 * 4.7 = 5.64 m -> half 2.82 m. */
    lcp_grid_cells(&cfg, 0.0, &c);
    ASSERT_NEAR(c.centre_half_m, 2.82, 1e-12);
    ASSERT_NEAR(c.front_end_m, 2.82 + 6.0, 1e-12);          /* G = d_min */
    ASSERT_NEAR(c.back_end_m, -(2.82 + 1.5 * 6.0), 1e-12);  /* back = 1.5 G */
    /* Host 5 m/s faster than a front neighbour: G_front = 6 + 0.8 * 5 = 10. */
    lcp_grid_cells(&cfg, -5.0, &c);
    ASSERT_NEAR(c.front_end_m - c.centre_half_m, 10.0, 1e-12);
    ASSERT_NEAR(c.back_end_m, -(2.82 + 9.0), 1e-12);
    /* Neighbour 10 m/s faster, approaching from behind: G_back = 1.5 * (6 + 8) = 21. */
    lcp_grid_cells(&cfg, 10.0, &c);
    ASSERT_NEAR(-c.back_end_m - c.centre_half_m, 21.0, 1e-12);
    ASSERT_NEAR(c.front_end_m - c.centre_half_m, 6.0, 1e-12);
    /* Back cells are always longer than front cells at the same closing speed. */
    for (double dv = 0; dv < 20; dv += 2.5) {
        lcp_grid_cells_t f, b;
        lcp_grid_cells(&cfg, -dv, &f);
        lcp_grid_cells(&cfg, dv, &b);
        assert_true(-b.back_end_m - b.centre_half_m > f.front_end_m - f.centre_half_m);
    }
}

static lcp_object_t obj(double s, double d, double dv)
{
    lcp_object_t o = {0};
    o.rel_s_m = s;
    o.rel_d_m = d;
    o.rel_vs_mps = dv;
    o.length_m = 4.5;
    o.width_m = 1.8;
    return o;
}

/* The world's body of an object: d from the host lane centre (world/world.c). */
static unsigned bodies_of(const lcp_host_t *h, const lcp_object_t *o, unsigned n, lcp_body_t *b)
{
    for (unsigned i = 0; i < n; ++i) {
        b[i].s_m = o[i].rel_s_m;
        b[i].d_m = o[i].rel_d_m + h->lat_offset_m;
        b[i].vs_rel_mps = o[i].rel_vs_mps;
        b[i].length_m = o[i].length_m;
        b[i].width_m = o[i].width_m;
    }
    return n;
}

static uint8_t occupancy(const lcp_host_t *h, const lcp_object_t *o, unsigned n)
{
    lcp_body_t b[8];
    return lcp_grid_occupancy(&cfg, h->lane_width_m, b, bodies_of(h, o, n, b));
}

static void test_occupancy(void **state)
{
    (void)state;
    lcp_host_t h = {0};
    h.lane_width_m = 3.5;
    lcp_object_t o[8];
    o[0] = obj(10.0, 0.0, 0.0);    /* own front: rear at 7.75 inside (2.82, 8.82] */
    o[1] = obj(0.5, -3.5, 0.0);    /* right side */
    o[2] = obj(-20.0, 3.5, 10.0);  /* left back: cell reaches -23.82 because it closes at 10 m/s */
    o[3] = obj(-20.0, -3.5, 0.0);  /* right, too far back at equal speed (cell ends -11.82) */
    o[4] = obj(30.0, 0.0, 0.0);    /* own lane, beyond the front cell */
    o[5] = obj(0.0, 7.0, 0.0);     /* two lanes left: outside the grid */
    assert_int_equal(occupancy(&h, o, 6), LCP_CELL_F | LCP_CELL_R | LCP_CELL_LB);
    /* A car straddling the line between own lane and the right lane occupies both. */
    o[0] = obj(0.0, -1.75, 0.0);
    assert_int_equal(occupancy(&h, o, 1), LCP_CELL_R);
    o[0] = obj(-12.0, -1.75, 0.0);
    assert_int_equal(occupancy(&h, o, 1), LCP_CELL_B | LCP_CELL_RB);
    /* The host's own lateral offset shifts lanes: host 1.5 m left in its lane. */
    h.lat_offset_m = 1.5;
    o[0] = obj(0.0, -5.0, 0.0); /* 3.5 m right of the host lane centre */
    assert_int_equal(occupancy(&h, o, 1), LCP_CELL_R);
}

/* Independent statement of the category rules, written from the paper's words. */
static void expected(unsigned s, lcp_category_t *cat, uint8_t *mask)
{
    int F = (s >> 4) & 1, B = (s >> 3) & 1, TF = (s >> 2) & 1, TS = (s >> 1) & 1, TB = s & 1;
    int can_change = !TS;              /* "target side occupied" => category C or D */
    int can_acc = !F && !TF;           /* room ahead in both lanes */
    int can_dec = !B && !TB;           /* room behind in both lanes */
    *mask = LCP_BEH_BIT(LCP_BEH_WAIT);
    if (can_change) *mask |= LCP_BEH_BIT(LCP_BEH_LANE_CHANGE);
    if (can_acc) *mask |= LCP_BEH_BIT(LCP_BEH_ACCELERATE);
    if (can_dec) *mask |= LCP_BEH_BIT(LCP_BEH_DECELERATE);
    if (can_change) *cat = (can_acc || can_dec) ? LCP_CAT_B : LCP_CAT_A;
    else *cat = (can_acc || can_dec) ? LCP_CAT_C : LCP_CAT_D;
}

static void test_state_table_64(void **state)
{
    (void)state;
    unsigned seen[5] = {0};
    for (unsigned side = 0; side < 2; ++side) {
        lcp_side_t sd = side ? LCP_SIDE_LEFT : LCP_SIDE_RIGHT;
        for (unsigned s = 0; s < 32; ++s) {
            /* Build the 8-cell grid that realises state s on this side, plus noise on
             * the other side (which must not matter: the mirror property). */
            uint8_t g = 0;
            if (s & LCP_S5_OWN_FRONT) g |= LCP_CELL_F;
            if (s & LCP_S5_OWN_BACK) g |= LCP_CELL_B;
            if (s & LCP_S5_TGT_FRONT) g |= sd == LCP_SIDE_LEFT ? LCP_CELL_LF : LCP_CELL_RF;
            if (s & LCP_S5_TGT_SIDE) g |= sd == LCP_SIDE_LEFT ? LCP_CELL_L : LCP_CELL_R;
            if (s & LCP_S5_TGT_BACK) g |= sd == LCP_SIDE_LEFT ? LCP_CELL_LB : LCP_CELL_RB;
            uint8_t other = sd == LCP_SIDE_LEFT ? (LCP_CELL_RF | LCP_CELL_R) : (LCP_CELL_L | LCP_CELL_LB);
            if (s % 3 == 0) g |= other;
            assert_int_equal(lcp_grid_state5(g, sd), s);
            uint8_t mask = 0, emask = 0;
            lcp_category_t ecat;
            lcp_category_t cat = lcp_state_category(lcp_grid_state5(g, sd), &mask);
            expected(s, &ecat, &emask);
            if (cat != ecat || mask != emask) {
                fail_msg("side %u state %u: category %d mask 0x%x, expected %d 0x%x", side, s, cat, mask, ecat, emask);
            }
            seen[cat]++;
        }
    }
    /* Every category occurs; D is exactly "side and the ways forward and back all blocked". */
    assert_true(seen[LCP_CAT_A] > 0 && seen[LCP_CAT_B] > 0 && seen[LCP_CAT_C] > 0 && seen[LCP_CAT_D] > 0);
    /* Spot rows against the paper's examples. */
    uint8_t m;
    assert_int_equal(lcp_state_category(0, &m), LCP_CAT_B);                     /* empty: change or adjust */
    assert_int_equal(lcp_state_category(LCP_S5_TGT_SIDE | LCP_S5_TGT_BACK, &m), LCP_CAT_C); /* Fig. 12 */
    assert_true(m & LCP_BEH_BIT(LCP_BEH_ACCELERATE));
    assert_false(m & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE));
    assert_int_equal(lcp_state_category(31, &m), LCP_CAT_D);
    assert_int_equal(m, LCP_BEH_BIT(LCP_BEH_WAIT));
    assert_int_equal(lcp_state_category(LCP_S5_TGT_FRONT | LCP_S5_TGT_BACK, &m), LCP_CAT_A);
    assert_int_equal(lcp_grid_state5(0xFF, LCP_SIDE_NONE), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_cell_sizes_eq2, setup),
        cmocka_unit_test_setup(test_occupancy, setup),
        cmocka_unit_test_setup(test_state_table_64, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
