/* SPDX-License-Identifier: Apache-2.0 */
/* The error paths and bounds of lib/'s private functions, each with its documented
 * answer: NULL arguments, out-of-capacity sizes, singular problems, every cross-field
 * check of the config, out-of-range enum names. (Intrusive: lib/src/private_api.h.) */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"
#include "pred_helper.h"

static lcp_config_t cfg;

static int setup(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    return 0;
}

static void test_lsq_errors(void **state)
{
    (void)state;
    double x[LCP_PRED_ROWS] = {0, 1, 2, 3};
    double y[LCP_PRED_ROWS] = {1, 3, 5, 7};
    double w[LCP_PRED_ROWS] = {1, 1, 1, 1};
    double c[LCP_PRED_DEGREE + 1];
    assert_int_equal(lcp_lsq_poly_fit(NULL, y, w, 4, 1, c), LCP_ERR_NULL);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 0, 1, c), LCP_ERR_RANGE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS + 1, 1, c), LCP_ERR_RANGE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, LCP_PRED_DEGREE + 1, c), LCP_ERR_RANGE);
    /* y = 1 + 2x exactly, degree 1 */
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 1, c), LCP_OK);
    ASSERT_NEAR(c[0], 1.0, 1e-12);
    ASSERT_NEAR(c[1], 2.0, 1e-12);
    ASSERT_NEAR(c[2], 0.0, 0.0);
    /* one distinct abscissa: the slope is not determined and comes out 0 */
    double xs[4] = {2, 2, 2, 2};
    assert_int_equal(lcp_lsq_poly_fit(xs, y, w, 4, 1, c), LCP_OK);
    ASSERT_NEAR(c[1], 0.0, 0.0);
    ASSERT_NEAR(c[0], 4.0, 1e-12); /* the mean of y */
    x[2] = NAN;
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 1, c), LCP_ERR_NOT_FINITE);
    x[2] = 2.0;
    w[1] = -1.0;
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 1, c), LCP_ERR_NOT_FINITE);
}

static void test_poly_errors(void **state)
{
    (void)state;
    lcp_poly_t a = {{0}, LCP_POLY_MAX_COEF};
    lcp_poly_t b = {{0}, 3};
    lcp_poly_t out;
    assert_int_equal(lcp_poly_mul(&a, &b, &out), LCP_ERR_RANGE);
    double mn;
    double mx;
    lcp_poly_t q = {{0, 0, 0, 0, 1}, 5}; /* t^4: beyond the exact range of degree <= 3 */
    assert_int_equal(lcp_poly_range(&q, 0.0, 1.0, &mn, &mx), LCP_ERR_RANGE);
    assert_int_equal(lcp_quartic_lon(20, 0, 20, 0, 0.0, &out), LCP_ERR_SINGULAR);
    assert_int_equal(lcp_quintic(0, 0, 0, 1, 0, 0, -1.0, &out), LCP_ERR_SINGULAR);
}

static void test_config_cross_checks(void **state)
{
    (void)state;
    const char *bad = "x";
    assert_int_equal(lcp_config_validate(NULL, &bad), LCP_ERR_NULL);
    assert_int_equal(lcp_config_validate(&cfg, NULL), LCP_OK);
    struct {
        const char *field;
        void (*set)(lcp_config_t *);
    } cases[] = {
        {"v_set_mps", NULL}, {"lon_t_max_s", NULL}, {"lon_dv_count", NULL}, {"lat_t_max_s", NULL},
        {"history_dt_s", NULL}, {"collision_dt_s", NULL}, {"start_confirm_s", NULL},
        {"abort_confirm_s", NULL}, {"full_enumeration", NULL}, {"weights", NULL}, {"tick_s", NULL},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        lcp_config_t c = cfg;
        switch (i) {
        case 0: c.v_set_mps = c.v_max_mps + 1.0; break;
        case 1: c.lon_t_max_s = c.lon_t_min_s - 0.5; break;
        case 2: c.lon_dv_count = (LCP_MAX_LON_V + 1u) / 2u + 1u; break;
        case 3: c.lat_t_max_s = c.lat_t_min_s - 0.5; break;
        case 4: c.history_dt_s = c.tick_s / 2.0; break;
        case 5: c.collision_dt_s = 0.05; c.horizon_s = 12.0; break; /* 240 samples > capacity */
        case 6: c.start_confirm_s = -0.02; break;
        case 7: c.abort_confirm_s = 1.5; break;
        case 8: c.full_enumeration = 2; break;
        case 9: c.weights[1][2][3] = NAN; break;
        default: c.tick_s = INFINITY; break;
        }
        bad = NULL;
        assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
        assert_non_null(bad);
        assert_string_equal(bad, cases[i].field);
    }
    /* Sampling grids over the capacity */
    lcp_config_t c = cfg;
    c.lon_t_min_s = 0.5;
    c.lon_t_max_s = 20.0;
    c.lon_t_step_s = 0.5;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "lon_t_max_s");
    c = cfg;
    c.lat_t_min_s = 1.0;
    c.lat_t_max_s = 15.0;
    c.lat_t_step_s = 0.1;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "lat_t_max_s");
    c = cfg;
    c.lon_dv_count = 0;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    c = cfg;
    c.start_confirm_s = 1.02;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    c = cfg;
    c.abort_confirm_s = -1.0;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    static lcp_planner_t p;
    assert_int_equal(lcp_planner_init(NULL, &cfg), LCP_ERR_NULL);
    assert_int_equal(lcp_planner_init(&p, NULL), LCP_ERR_NULL);
    assert_int_equal(lcp_planner_init(&p, &c), LCP_ERR_CONFIG);
    assert_null(lcp_planner_counters(&p)); /* left unusable */
}

static void test_names_out_of_range(void **state)
{
    (void)state;
    assert_string_equal(lcp_behaviour_name(LCP_BEH_COUNT_), "?");
    assert_string_equal(lcp_segment_name(LCP_SEG_COUNT_), "?");
    assert_string_equal(lcp_category_name(LCP_CAT_COUNT_), "?");
    assert_string_equal(lcp_side_name(LCP_SIDE_COUNT_), "?");
    assert_string_equal(lcp_gap_name(LCP_GAP_COUNT_), "?");
    assert_string_equal(lcp_obj_behaviour_name(LCP_OBJ_COUNT_), "?");
    assert_string_equal(lcp_obj_behaviour_name(LCP_OBJ_CHANGE_LEFT), "change_left");
    assert_string_equal(lcp_side_name(LCP_SIDE_RIGHT), "right");
    assert_string_equal(lcp_gap_name(LCP_GAP_BEHIND), "behind");
    assert_string_equal(lcp_err_str(LCP_ERR_COUNT_), "unknown error");
}

static lcp_prediction_t straight(double s0, double d, double v)
{
    return test_straight_prediction(s0, d, v, 0.0);
}

static void test_plan_errors_and_bounds(void **state)
{
    (void)state;
    lcp_scene_t sc;
    lcp_prediction_t pr[1] = {straight(40.0, 0.0, 20.0)};
    lcp_scene_build(&cfg, pr, 1, &sc);
    lcp_lon_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.v0_mps = 25.0;
    pb.scene = &sc;
    lcp_lon_result_t lon;
    assert_int_equal(lcp_lon_plan(NULL, &pb, 0, &lon), LCP_ERR_NULL);
    assert_int_equal(lcp_lon_plan(&cfg, NULL, 0, &lon), LCP_ERR_NULL);
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 0, NULL), LCP_ERR_NULL);
    pb.scene = NULL;
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 0, &lon), LCP_ERR_NULL);
    pb.scene = &sc;
    /* dv_sign 0: only the current speed; a stopped car 10 m ahead in the own lane is hit
     * at once by every profile that keeps 25 m/s: no plan. */
    lcp_scene_t stop_sc;
    lcp_prediction_t stopped[1] = {straight(10.0, 0.0, 0.0)};
    lcp_scene_build(&cfg, stopped, 1, &stop_sc);
    pb.scene = &stop_sc;
    pb.own_lane_mask = 1u;
    pb.dv_sign = 0;
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 1, &lon), LCP_OK);
    assert_int_equal(lon.found, 0);
    assert_true(lon.evaluated > 0u && lon.feasible == 0u);
    pb.scene = &sc;
    /* faster than v_max is not sampled */
    pb.v0_mps = cfg.v_max_mps - 0.5;
    pb.dv_sign = 1;
    pb.own_lane_mask = 0;
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 1, &lon), LCP_OK);
    assert_int_equal(lon.evaluated, 0u);
    /* an operation time of 0 s is singular: reported, the rest still searched */
    lcp_config_t c0 = cfg;
    c0.lon_t_min_s = 0.0;
    pb.v0_mps = 25.0;
    pb.dv_sign = -1;
    assert_int_equal(lcp_lon_plan(&c0, &pb, 1, &lon), LCP_ERR_SINGULAR);
    assert_true(lon.found);
    /* t_min_s (a behaviour being entered must outlast its dwell): every candidate
     * evaluated has T >= t_min_s, so 7 speeds x 6 of the 8 sampled times (3..8 s) */
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 1, &lon), LCP_OK);
    unsigned all = lon.evaluated;
    assert_true(lon.found && all == 8u * 7u);
    pb.t_min_s = 2.5;
    assert_int_equal(lcp_lon_plan(&cfg, &pb, 1, &lon), LCP_OK);
    assert_true(lon.found && lon.T_s >= 2.5);
    assert_int_equal(lon.evaluated, 6u * 7u);
    pb.t_min_s = 0.0;
    /* segment 2 */
    lcp_lat_problem_t lp;
    memset(&lp, 0, sizeof lp);
    lp.d_target_m = 3.5;
    lp.v0_mps = 25.0;
    lp.vT_mps = 25.0;
    lp.t_min_s = 3.0;
    lp.t_max_s = 7.0;
    lcp_lat_result_t lat;
    assert_int_equal(lcp_lat_plan(NULL, &lp, 0, &lat), LCP_ERR_NULL);
    assert_int_equal(lcp_lat_plan(&cfg, NULL, 0, &lat), LCP_ERR_NULL);
    assert_int_equal(lcp_lat_plan(&cfg, &lp, 0, NULL), LCP_ERR_NULL);
    lp.scene = &sc; /* a scene without predictions */
    assert_int_equal(lcp_lat_plan(&cfg, &lp, 0, &lat), LCP_ERR_NULL);
    lp.scene = NULL;
    assert_int_equal(lcp_lat_plan(&cfg, &lp, 1, &lat), LCP_OK); /* unchecked: the cheapest of all */
    assert_true(lat.found && lat.feasible >= 1u && lat.feasible <= lat.evaluated);
    lp.t_min_s = 0.0; /* T = 0 is singular */
    lp.t_max_s = 1.0;
    assert_int_equal(lcp_lat_plan(&cfg, &lp, 0, &lat), LCP_ERR_SINGULAR);
    /* world */
    static lcp_world_t w;
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    uint32_t fb = 0;
    assert_int_equal(lcp_world_build(NULL, &cfg, 0, 0.02, &in, &fb), LCP_ERR_NULL);
    assert_int_equal(lcp_world_build(&w, &cfg, 0, 0.02, &in, NULL), LCP_ERR_NULL);
    assert_int_equal(lcp_world_has_lane(&w, LCP_SIDE_NONE), 0);
    assert_int_equal(lcp_side_sign(LCP_SIDE_NONE), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_lsq_errors, setup),
        cmocka_unit_test_setup(test_poly_errors, setup),
        cmocka_unit_test_setup(test_config_cross_checks, setup),
        cmocka_unit_test_setup(test_names_out_of_range, setup),
        cmocka_unit_test_setup(test_plan_errors_and_bounds, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
