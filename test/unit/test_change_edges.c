/* SPDX-License-Identifier: Apache-2.0 */
/* The change's helpers (intrusive) against hand values: the plan's initial acceleration
 * (the last command inside the envelope, not negative at a standstill), the urgency of a
 * mandatory change (1 - dist / mandatory_urgent_m, in [0, 1]), the new-leader braking bound
 * raised with it toward follower_brake_mandatory_mps2, the end speed toward the target
 * flow (v_set without a leader, at most 3 m/s from the present speed, within [0, v_max]),
 * and the committed plan read back: the remaining trajectory from a time t (shifted
 * polynomials before their ends, constant speed and offset after) and the lateral state. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_state_t S;
static lcp_inputs_t IN;

static void scene(double v)
{
    memset(&S, 0, sizeof S);
    memset(&IN, 0, sizeof IN);
    lcp_config_default(&S.cfg);
    IN.host.lane_width_m = LCP_R(3.5);
    IN.host.lane_index = 1;
    IN.host.lane_count = 3;
    S.world.in = &IN;
    S.world.cfg = &S.cfg;
    S.world.v_mps = (lcp_real_t)v;
    S.world.request_ok = 1;
}

static void test_a0_urgency_and_leader_bound(void **state)
{
    (void)state;
    scene(20);
    S.prev_accel_mps2 = LCP_R(1.2);
    ASSERT_NEAR(lcp_change_plan_a0(&S), 1.2, 0);
    S.prev_accel_mps2 = LCP_R(5.0);
    ASSERT_NEAR(lcp_change_plan_a0(&S), 2.0, 0);
    S.prev_accel_mps2 = LCP_R(-9.0);
    ASSERT_NEAR(lcp_change_plan_a0(&S), -3.5, 0);
    scene(0);
    S.prev_accel_mps2 = LCP_R(-1.0); /* standing: no braking start */
    ASSERT_NEAR(lcp_change_plan_a0(&S), 0, 0);
    S.prev_accel_mps2 = LCP_R(0.8);
    ASSERT_NEAR(lcp_change_plan_a0(&S), 0.8, 0);

    scene(20);
    ASSERT_NEAR(lcp_change_urgency(&S), 0, 0); /* no end */
    IN.request.has_end = 1;
    IN.request.dist_to_end_m = LCP_R(100.0);
    ASSERT_NEAR(lcp_change_urgency(&S), 0, 0); /* not mandatory */
    ASSERT_NEAR(lcp_change_leader_brake_max(&S), 1.0, 1e-12);
    IN.request.mandatory = 1;
    ASSERT_NEAR(lcp_change_urgency(&S), 1.0 - 100.0 / 500.0, 1e-12);
    /* 1.0 + 0.8 (3.0 - 1.0) */
    ASSERT_NEAR(lcp_change_leader_brake_max(&S), 1.0 + 0.8 * 2.0, 1e-12);
    IN.request.dist_to_end_m = LCP_R(800.0);
    ASSERT_NEAR(lcp_change_urgency(&S), 0, 0);
    ASSERT_NEAR(lcp_change_leader_brake_max(&S), 1.0, 1e-12);
    IN.request.dist_to_end_m = LCP_R(0.0);
    ASSERT_NEAR(lcp_change_urgency(&S), 1, 0);
    ASSERT_NEAR(lcp_change_leader_brake_max(&S), 3.0, 1e-12);
    S.world.request_ok = 0;
    ASSERT_NEAR(lcp_change_urgency(&S), 0, 0);
    /* a leader bound above the mandatory one is never lowered */
    S.world.request_ok = 1;
    S.cfg.leader_brake_max_mps2 = LCP_R(3.5);
    ASSERT_NEAR(lcp_change_leader_brake_max(&S), 3.5, 1e-12);
}

static void test_end_speed(void **state)
{
    (void)state;
    scene(28);
    ASSERT_NEAR(lcp_change_end_speed(&S, 1), 30, 1e-12); /* v_set 30, 2 m/s away */
    scene(20);
    ASSERT_NEAR(lcp_change_end_speed(&S, 1), 23, 1e-12); /* at most 3 m/s faster */
    scene(35);
    ASSERT_NEAR(lcp_change_end_speed(&S, 1), 32, 1e-12); /* at most 3 m/s slower */
    scene(35);
    S.cfg.v_set_mps = LCP_R(36.0);
    S.cfg.v_max_mps = LCP_R(36.0);
    ASSERT_NEAR(lcp_change_end_speed(&S, 1), 36, 1e-12);
    scene(1);
    S.cfg.v_set_mps = LCP_R(0.0);
    ASSERT_NEAR(lcp_change_end_speed(&S, 1), 0, 1e-12); /* never negative */
}

static void test_plan_read_back(void **state)
{
    (void)state;
    scene(20);
    S.world.lane_d_road_m = LCP_R(7.0);
    S.world.now_us = 5000000u;
    lcp_host_traj_t tr;
    memset(&tr, 0, sizeof tr);
    tr.lon.n = 3; /* s = 20 t + 0.25 t^2 on [0, 4] */
    tr.lon.c[1] = LCP_R(20.0);
    tr.lon.c[2] = LCP_R(0.25);
    tr.lon_T_s = LCP_R(4.0);
    tr.lat.n = 3; /* d = 0.1 t^2 on [0, 3] (tick frame) */
    tr.lat.c[2] = LCP_R(0.1);
    tr.lat_T_s = LCP_R(3.0);
    lcp_change_commit(&S, &tr, LCP_R(4.0));
    ASSERT_NEAR(S.seg2.plan.traj.lat.c[0], 7.0, 0); /* kept in the road frame */
    ASSERT_NEAR(S.seg2.plan.T_s, 4.0, 0);
    S.world.now_us = 6500000u;
    ASSERT_NEAR(lcp_change_t(&S), 1.5, 1e-12);
    lcp_host_traj_t h;
    lcp_change_from(&S, LCP_R(1.0), &h); /* from t = 1: s' = 20.5 + 0.5 u + 0.25 u^2 ... */
    ASSERT_NEAR(h.lon.c[0], 0, 0);
    ASSERT_NEAR(h.lon.c[1], 20.5, 1e-12);
    ASSERT_NEAR(h.lon_T_s, 3.0, 1e-12);
    ASSERT_NEAR(lcp_poly_eval(&h.lat, 0), 0.1, 1e-12); /* d(1), back in the tick frame */
    ASSERT_NEAR(h.lat_T_s, 2.0, 1e-12);
    lcp_change_from(&S, LCP_R(3.5), &h); /* lateral done, longitudinal still on */
    ASSERT_NEAR(h.lat_T_s, 0, 0);
    assert_int_equal(h.lat.n, 1);
    ASSERT_NEAR(h.lat.c[0], 0.9, 1e-12);
    ASSERT_NEAR(h.lon_T_s, 0.5, 1e-12);
    lcp_change_from(&S, LCP_R(5.0), &h); /* both done: constant speed 22 m/s */
    assert_int_equal(h.lon.n, 2);
    ASSERT_NEAR(h.lon.c[1], 22, 1e-12);
    ASSERT_NEAR(h.lon_T_s, 0, 0);
    lcp_real_t d, vd, ad;
    lcp_change_lat_state(&S, LCP_R(2.0), &d, &vd, &ad);
    ASSERT_NEAR(d, 7.4, 1e-12);
    ASSERT_NEAR(vd, 0.4, 1e-12);
    ASSERT_NEAR(ad, 0.2, 1e-12);
    lcp_change_lat_state(&S, LCP_R(3.0), &d, &vd, &ad); /* at the end: held */
    ASSERT_NEAR(d, 7.9, 1e-12);
    ASSERT_NEAR(vd, 0, 0);
    ASSERT_NEAR(ad, 0, 0);
    lcp_change_lat_state(&S, LCP_R(9.0), &d, &vd, &ad);
    ASSERT_NEAR(d, 7.9, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a0_urgency_and_leader_bound),
        cmocka_unit_test(test_end_speed),
        cmocka_unit_test(test_plan_read_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
