/* SPDX-License-Identifier: Apache-2.0 */
/* Small edges across the rooms: the track table full of recently seen ids (a new id gets
 * no history and is still predicted, through the public API), the pattern without its
 * predicted columns (pattern_future = 0), the CAH with no closing speed, the range of a
 * pure cubic (a double stationary point at 0), the lane hold at the leftmost lane, the
 * ICS test of a standing host with no look-ahead, and the back-passes test without a side. */
#include "test_util.h"

#include <string.h>

#include "input_hold.h"
#include "pred_helper.h"
#include "private_api.h"
#include "sim_helper.h"

static lcp_planner_t P;

static void fill(lcp_inputs_t *in, uint16_t first_id, double s0)
{
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    for (uint16_t k = 0; k < LCP_MAX_OBJECTS; ++k) {
        sim_add(&w, (uint16_t)(first_id + k), (int)(k % 3u), s0 + 12.0 * (double)(k / 3u), 25.0);
    }
    sim_inputs(&w, in);
}

static void test_track_table_full(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    lcp_inputs_t in;
    lcp_outputs_t out;
    uint64_t now = 1000000u;
    fill(&in, 1, 20.0);
    for (int k = 0; k < 10; ++k) {
        now += 20000u;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
    }
    /* 32 new ids while the 32 old tracks are younger than track_timeout_s: no slot for
     * any of them, yet every object is planned against (predicted without a history) */
    fill(&in, 101, 20.0);
    for (int k = 0; k < 5; ++k) {
        now += 20000u;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
        assert_true(isfinite(out.accel_mps2));
        assert_true(out.accel_mps2 >= -3.5 && out.accel_mps2 <= 2.0);
    }
    /* after the timeout the old tracks are freed and the new ids get slots */
    for (int k = 0; k < 40; ++k) {
        now += 20000u;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
    }
    assert_int_equal(lcp_planner_counters(&P)->prediction_fallbacks, 0u);
}

static void test_pattern_without_future(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.pattern_future = 0;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 2, 5.0, 25.0);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    uint64_t now = 1000000u;
    for (int k = 0; k < 50; ++k) {
        sim_inputs(&w, &in);
        now += 20000u;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
        sim_step(&w, &out);
    }
    /* the pattern rows are reported; with eq. (10)'s reading the scores still rank */
    assert_true(out.segment == LCP_SEG_BEHAVIOUR || out.segment == LCP_SEG_MOTION);
    assert_false(w.collided);
}

static void test_cah_without_closing_and_pure_cubic(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    /* reversing leader and host (negative speeds): v_lead (v - v_lead) = (-1)(-1) > 0, no
     * closing speed (dv = -1): the CAH is the leader's acceleration, 0; IDM free term
     * 1 - 0 = 1 (speed floored at 0), interaction (s* / gap)^2 with s* = s0 = 3: a = 2 (1 - 0.01) */
    double a = (double)lcp_ctrl_follow_accel(&cfg, LCP_R(-2.0), LCP_R(30.0), LCP_R(-1.0), LCP_R(0.0), LCP_R(30.0));
    ASSERT_NEAR(a, 2.0 * (1.0 - (3.0 / 30.0) * (3.0 / 30.0)), 1e-9);
    lcp_poly_t p;
    memset(&p, 0, sizeof p);
    p.n = 4;
    p.c[3] = LCP_R(2.0); /* 2 t^3 on [-1, 0.5]: monotone, ends -2 and 0.25 */
    lcp_real_t mn, mx;
    assert_int_equal(lcp_poly_range(&p, LCP_R(-1.0), LCP_R(0.5), &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, -2.0, 1e-12);
    ASSERT_NEAR(mx, 0.25, 1e-12);
}

static void test_hold_at_the_leftmost_lane(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_input_hold_t h;
    memset(&h, 0, sizeof h);
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    in.host.speed_mps = LCP_R(20.0);
    in.host.lat_offset_m = LCP_R(1.7);
    in.host.heading_err_rad = LCP_R(0.2);
    in.host.lane_width_m = LCP_R(3.5);
    in.host.lane_index = 2;
    in.host.lane_count = 3;
    in.valid = LCP_VALID_ALL;
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &in);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE, LCP_R(0.02), &in);
    /* 1.7 + 20 sin(0.2) 0.02 = 1.779 > 1.75, but there is no lane further left */
    assert_int_equal(in.host.lane_index, 2);
    ASSERT_NEAR(in.host.lat_offset_m, 1.7 + 20.0 * sin(0.2) * 0.02, 1e-9);
}

/* The lane estimate stands in as valid while held no longer than lane_hold_s, the end
 * included: binary-exact times (0.5 s in steps of 0.125 s) put a tick exactly on it. */
static void test_hold_time_bound_inclusive(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.lane_hold_s = LCP_R(0.5);
    lcp_input_hold_t h;
    memset(&h, 0, sizeof h);
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    in.host.speed_mps = LCP_R(20.0);
    in.host.lane_width_m = LCP_R(3.5);
    in.host.lane_index = 1;
    in.host.lane_count = 3;
    in.valid = LCP_VALID_ALL;
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.125), &in);
    for (int k = 1; k <= 5; ++k) {
        in.valid = (uint8_t)(LCP_VALID_ALL & ~LCP_VALID_LANE);
        lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE, LCP_R(0.125), &in);
        ASSERT_NEAR(h.lane_held_s, 0.125 * k, 0);
        assert_int_equal((in.valid & LCP_VALID_LANE) != 0, k <= 4); /* 0.5 s: still valid */
    }
}

static void test_ics_standing_no_look_ahead(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.ics_horizon_s = 0; /* below its range: the degenerate single-sample check */
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    h.lon.n = 1;
    h.lat.n = 1;
    lcp_prediction_t p[2] = {test_straight_prediction(3, 0, 0, 0), test_straight_prediction(30, 0, 0, 0)};
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p, 1, 1u), 1);     /* overlapping now */
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p + 1, 1, 1u), 0); /* 30 m ahead, standing */
}

static void test_back_passes_without_side(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_body_t b = {LCP_R(-10.0), LCP_R(3.5), LCP_R(5.0), LCP_R(4.5), LCP_R(1.8)};
    assert_int_equal(lcp_grid_back_passes(&cfg, LCP_R(3.5), &b, 1, LCP_SIDE_LEFT, LCP_R(1.0)), 1);
    assert_int_equal(lcp_grid_back_passes(&cfg, LCP_R(3.5), &b, 1, LCP_SIDE_NONE, LCP_R(1.0)), 0);
    b.d_m = LCP_R(-3.5);
    assert_int_equal(lcp_grid_back_passes(&cfg, LCP_R(3.5), &b, 1, LCP_SIDE_RIGHT, LCP_R(1.0)), 1);
    assert_int_equal(lcp_grid_back_passes(&cfg, LCP_R(3.5), &b, 1, LCP_SIDE_RIGHT, LCP_R(5.0)), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_track_table_full),
        cmocka_unit_test(test_pattern_without_future),
        cmocka_unit_test(test_cah_without_closing_and_pure_cubic),
        cmocka_unit_test(test_hold_at_the_leftmost_lane),
        cmocka_unit_test(test_hold_time_bound_inclusive),
        cmocka_unit_test(test_ics_standing_no_look_ahead),
        cmocka_unit_test(test_back_passes_without_side),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
