/* SPDX-License-Identifier: Apache-2.0 */
/* Planner edges over the public API: a clock fault in a tick whose inputs are also bad
 * reports the input error (the first one) and still counts the clock fault; the
 * adjacent-lane pacing limit switched off (adjacent_dv_max_mps = 0, "no limit") lets
 * the host pass a standing car beside its lane at its set speed, where the default
 * (10 m/s) brakes to pass it at no more than 10 m/s faster; and the world model refuses
 * missing arguments. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"
#include "sim_helper.h"

static lcp_planner_t P;

static void test_clock_fault_with_bad_inputs(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    lcp_inputs_t in;
    lcp_outputs_t out;
    sim_inputs(&w, &in);
    uint64_t now = 1000000u;
    assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
    const lcp_counters_t *c = lcp_planner_counters(&P);
    assert_int_equal(c->time_errors, 0u);
    /* backwards and a NaN speed: the input error is the one returned */
    in.host.speed_mps = (lcp_real_t)NAN;
    assert_int_equal(lcp_planner_tick(&P, now - 1u, &in, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(c->time_errors, 1u);
    assert_int_equal(c->input_errors, 1u);
    /* the same time again (not after the last): a clock fault */
    sim_inputs(&w, &in);
    assert_int_equal(lcp_planner_tick(&P, now - 1u, &in, &out), LCP_ERR_TIME);
    assert_int_equal(c->time_errors, 2u);
    /* a gap longer than LCP_MAX_TICK_GAP_US with a bad lane width */
    in.host.lane_width_m = LCP_R(9.0);
    assert_int_equal(lcp_planner_tick(&P, now + LCP_MAX_TICK_GAP_US + 1u, &in, &out), LCP_ERR_RANGE);
    assert_int_equal(c->time_errors, 3u);
    /* exactly the largest gap: no clock fault */
    sim_inputs(&w, &in);
    assert_int_equal(lcp_planner_tick(&P, now + 2u * LCP_MAX_TICK_GAP_US + 1u, &in, &out), LCP_OK);
    assert_int_equal(c->time_errors, 3u);
    /* a gap: the object list counts as lost for that tick only */
    sim_add(&w, 1, 1, 40.0, 20.0);
    sim_inputs(&w, &in);
    assert_int_equal(lcp_planner_tick(&P, now + 3u * LCP_MAX_TICK_GAP_US + 2u, &in, &out), LCP_ERR_TIME);
    assert_int_equal(lcp_planner_tick(&P, now + 3u * LCP_MAX_TICK_GAP_US + 20002u, &in, &out), LCP_OK);
}

/* 20 s at 50 Hz past a standing car in lane 0, 150 m ahead of the host in lane 1 of 2;
 * the lowest host speed. */
static double pass_standing_car(double adjacent_dv_max_mps)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.adjacent_dv_max_mps = (lcp_real_t)adjacent_dv_max_mps;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 30.0, 1, 2);
    (void)sim_add(&w, 1, 0, 150.0, 0.0);
    lcp_inputs_t in;
    lcp_outputs_t out;
    double min_v = 1e9;
    uint64_t now = 1000000u;
    for (int k = 0; k < 1000; ++k) {
        sim_inputs(&w, &in);
        now += 20000u;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
        sim_step(&w, &out);
        min_v = fmin(min_v, w.v);
    }
    assert_false(w.collided);
    assert_int_equal(sim_lane(&w), 1);
    return min_v;
}

static void test_adjacent_limit_off(void **state)
{
    (void)state;
    double v_default = pass_standing_car(10.0);
    double v_off = pass_standing_car(0.0);
    print_message("lowest speed passing a standing car beside: %.2f m/s (limit 10 m/s), %.2f m/s (no limit)\n",
                  v_default, v_off);
    assert_true(v_default < 12.0); /* passes it at about 10 m/s faster than the car */
    assert_true(v_off > 29.0);     /* keeps its set speed */
}

static lcp_world_t W;

static void test_world_null_arguments(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    uint32_t fb = 0;
    assert_int_equal(lcp_world_build(NULL, &cfg, 0, LCP_R(0.02), &in, &fb), LCP_ERR_NULL);
    assert_int_equal(lcp_world_build(&W, NULL, 0, LCP_R(0.02), &in, &fb), LCP_ERR_NULL);
    assert_int_equal(lcp_world_build(&W, &cfg, 0, LCP_R(0.02), NULL, &fb), LCP_ERR_NULL);
    assert_int_equal(lcp_world_build(&W, &cfg, 0, LCP_R(0.02), &in, NULL), LCP_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock_fault_with_bad_inputs),
        cmocka_unit_test(test_adjacent_limit_off),
        cmocka_unit_test(test_world_null_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
