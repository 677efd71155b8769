/* SPDX-License-Identifier: Apache-2.0 */
/* Bad inputs: a clear error code, a safe finite output, and the planner keeps going. */
#include "test_util.h"

#include <string.h>

#include "sim_helper.h"

static lcp_planner_t P;
static uint64_t now;

static int setup(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    now = 1000000u;
    return lcp_planner_init(&P, &cfg) == LCP_OK ? 0 : -1;
}

static void base(lcp_inputs_t *in)
{
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 7.0, 25.0); /* right front cell */
    sim_add(&w, 2, 1, 50.0, 25.0);
    sim_inputs(&w, in);
}

static lcp_err_t tick(lcp_inputs_t *in, lcp_outputs_t *out)
{
    now += 20000u;
    lcp_err_t e = lcp_planner_tick(&P, now, in, out);
    assert_true(isfinite(out->accel_mps2) && isfinite(out->curvature_1pm) && isfinite(out->steer_angle_rad));
    assert_true(out->accel_mps2 >= -3.5 && out->accel_mps2 <= 2.0);
    return e;
}

static void test_nan_and_range(void **state)
{
    (void)state;
    lcp_inputs_t in;
    lcp_outputs_t out;
    base(&in);
    assert_int_equal(tick(&in, &out), LCP_OK);
    in.host.speed_mps = NAN;
    assert_int_equal(tick(&in, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(out.input_error, LCP_ERR_NOT_FINITE);
    assert_int_equal(out.reason, LCP_REASON_BAD_INPUT);
    assert_true(out.accel_mps2 < 0.0); /* host state unknown: ease off */
    base(&in);
    in.host.lane_width_m = 12.0;
    assert_int_equal(tick(&in, &out), LCP_ERR_RANGE);
    base(&in);
    in.host.curvature_1pm = INFINITY;
    assert_int_equal(tick(&in, &out), LCP_ERR_NOT_FINITE);
    base(&in);
    in.objects[1].rel_vs_mps = NAN; /* one bad object is dropped, the rest is used */
    uint32_t dropped = lcp_planner_counters(&P)->objects_dropped;
    assert_int_equal(tick(&in, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(lcp_planner_counters(&P)->objects_dropped, dropped + 1);
    assert_true(out.grid8 != 0); /* the good object still occupies its cell */
    base(&in);
    in.request.direction = (lcp_side_t)7;
    assert_int_equal(tick(&in, &out), LCP_ERR_RANGE);
    assert_int_equal(out.segment, LCP_SEG_IDLE);
    base(&in);
    assert_int_equal(tick(&in, &out), LCP_OK); /* and it recovers */
}

static void test_objects_and_lanes(void **state)
{
    (void)state;
    lcp_inputs_t in;
    lcp_outputs_t out;
    base(&in);
    in.objects[1].id = in.objects[0].id;
    assert_int_equal(tick(&in, &out), LCP_ERR_DUPLICATE_ID);
    base(&in);
    in.object_count = 200; /* more than LCP_MAX_OBJECTS: cut, reported */
    assert_int_equal(tick(&in, &out), LCP_ERR_TOO_MANY_OBJECTS);
    base(&in);
    in.host.lane_index = 3; /* index >= count */
    assert_int_equal(tick(&in, &out), LCP_ERR_LANE);
    base(&in);
    in.host.lane_count = 0;
    assert_int_equal(tick(&in, &out), LCP_ERR_LANE);
    in.request.direction = LCP_SIDE_LEFT;
    tick(&in, &out);
    assert_int_equal(out.segment, LCP_SEG_IDLE); /* no lane information: no change */
}

static void test_time_and_pointers(void **state)
{
    (void)state;
    lcp_inputs_t in;
    lcp_outputs_t out;
    base(&in);
    tick(&in, &out);
    now -= 40000u; /* backwards */
    assert_int_equal(tick(&in, &out), LCP_ERR_TIME);
    now += 2000000u; /* a 2 s hole */
    assert_int_equal(tick(&in, &out), LCP_ERR_TIME);
    assert_int_equal(tick(&in, &out), LCP_OK);
    assert_int_equal(lcp_planner_tick(NULL, 1, &in, &out), LCP_ERR_NULL);
    assert_int_equal(lcp_planner_tick(&P, 1, NULL, &out), LCP_ERR_NULL);
    assert_int_equal(lcp_planner_tick(&P, 1, &in, NULL), LCP_ERR_NULL);
}

static void test_stale_objects(void **state)
{
    (void)state;
    lcp_inputs_t in;
    lcp_outputs_t out;
    base(&in);
    in.valid = LCP_VALID_ALL & ~LCP_VALID_OBJECTS;
    in.request.direction = LCP_SIDE_RIGHT;
    tick(&in, &out);
    assert_int_equal(out.segment, LCP_SEG_IDLE); /* no new lane change */
    assert_int_equal(out.reason, LCP_REASON_INPUT_INVALID);
    assert_true(out.accel_mps2 <= 1e-12);     /* and never speeding up blind */
    /* In segment 1, losing the objects cancels. Fast traffic keeps it waiting first. */
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, -10.0, 32.0);
    w.request.direction = LCP_SIDE_RIGHT;
    sim_inputs(&w, &in);
    tick(&in, &out);
    assert_int_equal(out.segment, LCP_SEG_BEHAVIOUR);
    in.valid = LCP_VALID_ALL & ~LCP_VALID_OBJECTS;
    tick(&in, &out);
    assert_int_equal(out.segment, LCP_SEG_CANCELLED);
    assert_int_equal(out.reason, LCP_REASON_CANCEL_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_nan_and_range, setup),
        cmocka_unit_test_setup(test_objects_and_lanes, setup),
        cmocka_unit_test_setup(test_time_and_pointers, setup),
        cmocka_unit_test_setup(test_stale_objects, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
