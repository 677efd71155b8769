/* SPDX-License-Identifier: Apache-2.0 */
/* Collision checking at its edges (intrusive): an empty scene grid, windows before the
 * first and past the last sample, the follower cut-off before and after the horizon, the
 * ICS test with a long stop (its sample count capped) and objects laterally clear on the
 * left and on the right, and the follower braking bound at its thresholds (closed form:
 * dv^2 / (2 (gap - d_min)) above d_min; infeasible below d_min / 2). */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "pred_helper.h"
#include "private_api.h"

static lcp_host_traj_t cruise(double v, double d)
{
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    h.lon.n = 2;
    h.lon.c[1] = (lcp_real_t)v;
    h.lat.n = 1;
    h.lat.c[0] = (lcp_real_t)d;
    return h;
}

static lcp_scene_t SC;

static void test_scene_windows(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    /* a car 30 m ahead in the host lane at 10 m/s less: contact after ~ (30 - 5.7) / 10 s */
    lcp_prediction_t p[1] = {test_straight_prediction(30, 0, 15, 0)};
    lcp_scene_build(&cfg, p, 1, &SC);
    assert_int_equal(SC.samples, 41u); /* 8 s / 0.2 s + 1 */
    ASSERT_NEAR(SC.dt_s, 0.2, 1e-12);
    lcp_host_traj_t h = cruise(25, 0);
    lcp_check_t chk = {~(uint64_t)0, 0, 100};
    lcp_hit_t hit;
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, &hit), 1);
    /* overlap when 30 - 10 t < 4.7 + 1 (lengths 4.7 + margin 1): t > 2.43 -> first sample 2.6 */
    ASSERT_NEAR(hit.t_s, 2.6, 1e-9);
    assert_int_equal(hit.index, 0);
    /* window entirely before the contact, and one with negative ends */
    assert_int_equal(lcp_scene_collides(&SC, &h, -5, 2.4, &chk, NULL), 0);
    assert_int_equal(lcp_scene_collides(&SC, &h, -5, -1, &chk, &hit), 0);
    assert_int_equal(hit.index, -1);
    /* a window past the horizon is clipped to it (overlap while |30 - 10 t| < 5.7) */
    assert_int_equal(lcp_scene_collides(&SC, &h, 3.1, 100, &chk, &hit), 1);
    ASSERT_NEAR(hit.t_s, 3.2, 1e-9);
    assert_int_equal(lcp_scene_collides(&SC, &h, 3.6, 100, &chk, NULL), 0);
    /* masked out: nothing */
    chk.mask = 0;
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, NULL), 0);
    /* a scene without samples checks nothing */
    lcp_scene_t empty = SC;
    empty.samples = 0;
    chk.mask = ~(uint64_t)0;
    assert_int_equal(lcp_scene_collides(&empty, &h, 0, 8, &chk, NULL), 0);
    empty = SC;
    empty.dt_s = 0;
    assert_int_equal(lcp_scene_collides(&empty, &h, 0, 8, &chk, NULL), 0);
    /* a follower (behind at the cut-off) is not checked after it; a cut-off of -1 s counts
     * from the first sample, one past the horizon checks it all the way */
    lcp_prediction_t f[1] = {test_straight_prediction(-30, 0, 35, 0)}; /* closes at 10 m/s */
    lcp_scene_build(&cfg, f, 1, &SC);
    chk.behind_until_s = 100;
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, &hit), 1);
    ASSERT_NEAR(hit.t_s, 2.6, 1e-9);
    chk.behind_until_s = 1.0;
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, NULL), 0);
    chk.behind_until_s = -1.0;
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, NULL), 0);
    /* horizon 0 is not a valid configuration, but the scene still has one sample, dt 0 */
    lcp_config_t c0 = cfg;
    c0.horizon_s = 0;
    lcp_scene_build(&c0, p, 1, &SC);
    assert_int_equal(SC.samples, 1u);
    ASSERT_NEAR(SC.dt_s, 0, 0);
    assert_int_equal(lcp_scene_collides(&SC, &h, 0, 8, &chk, NULL), 0);
}

static void test_ics(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_host_traj_t h = cruise(30, 0);
    /* a standing car 80 m ahead: braking at 4 m/s^2 from 30 m/s takes 112.5 m: inevitable */
    lcp_prediction_t p[3] = {test_straight_prediction(80, 0, 0, 0), test_straight_prediction(40, 3.5, 30, 0),
                             test_straight_prediction(40, -3.5, 30, 0)};
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p, 1, 1u), 1);
    /* 130 m ahead: 112.5 + 5.7 < 130, the stop fits */
    p[0] = test_straight_prediction(130, 0, 0, 0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p, 1, 1u), 0);
    /* masked out, or laterally clear on either side: never a hit */
    p[0] = test_straight_prediction(80, 0, 0, 0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p, 1, 0u), 0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p + 1, 2, 3u), 0);
    /* a long stop: 60 m/s at 1 m/s^2 takes 60 s, more than 63 samples of 0.2 s; a car far
     * ahead at the stop point is still found (samples spread over the whole stop) */
    lcp_host_traj_t fast = cruise(60, 0);
    p[0] = test_straight_prediction(1790, 0, 0, 0); /* stop after 1800 m */
    assert_int_equal(lcp_collision_ics_at(&cfg, LCP_R(1.0), &fast, 0, p, 1, 1u), 1);
    p[0] = test_straight_prediction(1820, 0, 0, 0);
    assert_int_equal(lcp_collision_ics_at(&cfg, LCP_R(1.0), &fast, 0, p, 1, 1u), 0);
    /* behind the host at t_end: the follower bound's job */
    p[0] = test_straight_prediction(-20, 0, 35, 0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0, p, 1, 1u), 0);
}

static void test_follower_brake_thresholds(void **state)
{
    (void)state;
    const double dmin = 6.0;
    /* below d_min / 2: infeasible whatever the speeds */
    assert_true(lcp_follower_brake(2.9, 20, 30, dmin) > 50);
    /* slower follower: 0 */
    ASSERT_NEAR(lcp_follower_brake(3.0, 20, 20, dmin), 0, 0);
    ASSERT_NEAR(lcp_follower_brake(30, 20, 25, dmin), 0, 0);
    /* dv 5 m/s with 24 m of room: 25 / 48 */
    ASSERT_NEAR(lcp_follower_brake(30, 30, 25, dmin), 25.0 / 48.0, 1e-12);
    ASSERT_NEAR(lcp_follower_brake(16, 30, 20, dmin), 100.0 / 20.0, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_windows),
        cmocka_unit_test(test_ics),
        cmocka_unit_test(test_follower_brake_thresholds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
