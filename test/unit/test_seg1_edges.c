/* SPDX-License-Identifier: Apache-2.0 */
/* Where segment 1 ends (intrusive): each cancel condition at its boundary - withdrawn or
 * changed request, lost inputs, no lane on that side, the operation time-out
 * max_behaviour_s (none for a mandatory change), too late for the shortest lateral
 * motion by distance (v lat_t_min + d_min) or by time (lat_t_min), an own lane that ends -
 * and the reason of a tick that goes on. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_state_t S;
static lcp_inputs_t IN;

static void scene(void)
{
    memset(&S, 0, sizeof S);
    memset(&IN, 0, sizeof IN);
    lcp_config_default(&S.cfg);
    IN.host.lane_index = 1;
    IN.host.lane_count = 3;
    IN.host.lane_width_m = LCP_R(3.5);
    IN.request.direction = LCP_SIDE_LEFT;
    S.world.in = &IN;
    S.world.v_mps = LCP_R(20.0);
    S.world.host_ok = S.world.lane_ok = S.world.objects_ok = S.world.request_ok = 1;
    S.fsm.segment = LCP_SEG_BEHAVIOUR;
    S.fsm.side = LCP_SIDE_LEFT;
    S.fsm.seg_start_us = 1000000u;
    S.world.now_us = 1000000u + 10000000u; /* 10 s in */
}

static void test_cancel_conditions(void **state)
{
    (void)state;
    scene();
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    S.world.request_ok = 0;
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_WITHDRAWN);
    scene();
    IN.request.direction = LCP_SIDE_RIGHT;
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_WITHDRAWN);
    for (int k = 0; k < 3; ++k) {
        scene();
        if (k == 0) S.world.host_ok = 0;
        if (k == 1) S.world.lane_ok = 0;
        if (k == 2) S.world.objects_ok = 0;
        assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_INPUT);
    }
    scene();
    IN.host.lane_index = 2; /* leftmost: no lane to the left */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_NO_GAP);
}

static void test_time_out(void **state)
{
    (void)state;
    scene();
    S.world.now_us = S.fsm.seg_start_us + 25000000u; /* exactly max_behaviour_s */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    S.world.now_us += 20000u;
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_NO_GAP);
    IN.request.mandatory = 1; /* no time-out */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
}

static void test_too_late(void **state)
{
    (void)state;
    /* the shortest lateral motion needs v lat_t_min + d_min = 20 * 3 + 6 = 66 m */
    scene();
    IN.request.has_end = 1;
    IN.request.dist_to_end_m = LCP_R(66.0);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    IN.request.dist_to_end_m = LCP_R(65.9);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_NO_GAP);
    IN.request.mandatory = 1; /* a mandatory exit too late is still too late */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_NO_GAP);
    IN.request.lane_ends = 1; /* an own lane that ends: never too late (the host stops) */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    /* by time: below lat_t_min (3 s) */
    scene();
    IN.request.has_end = 1;
    IN.request.dist_to_end_m = LCP_R(500.0);
    IN.request.time_to_end_s = LCP_R(3.0);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    IN.request.time_to_end_s = LCP_R(2.9);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_CANCEL_NO_GAP);
    IN.request.time_to_end_s = LCP_R(0.0); /* no time given: distance only */
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    IN.request.has_end = 0; /* no end: the distances are not read */
    IN.request.dist_to_end_m = LCP_R(1.0);
    IN.request.time_to_end_s = LCP_R(1.0);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
    /* a slower host needs less: 5 m/s -> 21 m */
    scene();
    S.world.v_mps = LCP_R(5.0);
    IN.request.has_end = 1;
    IN.request.dist_to_end_m = LCP_R(21.5);
    assert_int_equal(lcp_seg1_cancel_reason(&S), LCP_REASON_IDLE);
}

static void test_choice_reason(void **state)
{
    (void)state;
    lcp_lat_result_t lat;
    memset(&lat, 0, sizeof lat);
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_WAIT, LCP_BEH_WAIT, NULL), LCP_REASON_SELECTED);
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_ACCELERATE, LCP_BEH_WAIT, NULL), LCP_REASON_NO_FEASIBLE);
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_ACCELERATE, LCP_BEH_DECELERATE, NULL), LCP_REASON_FALLBACK);
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_LANE_CHANGE, LCP_BEH_WAIT, &lat), LCP_REASON_NO_FEASIBLE);
    lat.rejected_follower = 1;
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_LANE_CHANGE, LCP_BEH_WAIT, &lat), LCP_REASON_FOLLOWER_BRAKE);
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_LANE_CHANGE, LCP_BEH_WAIT, NULL), LCP_REASON_NO_FEASIBLE);
    lat.found = 1;
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_LANE_CHANGE, LCP_BEH_LANE_CHANGE, &lat), LCP_REASON_SELECTED);
    lat.found = 0;
    assert_int_equal(lcp_seg1_choice_reason(LCP_BEH_WAIT, LCP_BEH_WAIT, &lat), LCP_REASON_SELECTED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cancel_conditions),
        cmocka_unit_test(test_time_out),
        cmocka_unit_test(test_too_late),
        cmocka_unit_test(test_choice_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
