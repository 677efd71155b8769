/* SPDX-License-Identifier: Apache-2.0 */
/* Collision checking: constructed hit / miss / inevitable cases, follower braking. */
#include "test_util.h"

#include <math.h>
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

static lcp_prediction_t pred(double s0, double d, double v, double a)
{
    return test_straight_prediction(s0, d, v, a);
}

/* Host at constant speed v, constant d. */
static lcp_host_traj_t cruise(double v, double d)
{
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    h.lon.n = 2;
    h.lon.c[1] = v;
    h.lon_T_s = 0.0;
    h.lat.n = 1;
    h.lat.c[0] = d;
    return h;
}

/* Independent reference of the scene check: every prediction evaluated in double at the
 * scene's sample times, footprints with lcp_collision_overlap (no float table, no mask,
 * no follower rule). Returns the first hit time, or -1. */
static double ref_first_hit(const lcp_host_traj_t *h, const lcp_prediction_t *p, unsigned n, double t1)
{
    unsigned ns = (unsigned)ceil(cfg.horizon_s / cfg.collision_dt_s) + 1u;
    double dt = cfg.horizon_s / (double)(ns - 1u);
    for (unsigned k = 0; k < ns && dt * (double)k <= t1 + 1e-12; ++k) {
        double t = dt * (double)k;
        double s;
        double d;
        double v;
        double vd;
        lcp_host_traj_at(h, t, &s, &d, &v, &vd);
        for (unsigned i = 0; i < n; ++i) {
            if (lcp_collision_overlap(&cfg, s, d, &p[i], t)) {
                return t;
            }
        }
    }
    return -1.0;
}

/* Randomised differential test: the float scene table and the double reference agree on
 * hit / no hit and on the first hit time, except where a footprint edge lies within the
 * float rounding of a sample (counted, must stay rare). */
static void test_scene_matches_double_reference(void **state)
{
    (void)state;
    uint32_t rng = 12345u;
    unsigned agree = 0;
    unsigned cases = 2000;
    for (unsigned c = 0; c < cases; ++c) {
        lcp_prediction_t p[4];
        unsigned n = 1u + (unsigned)(test_rand(&rng) * 4.0) % 4u;
        for (unsigned i = 0; i < n; ++i) {
            p[i] = pred(-60.0 + 160.0 * test_rand(&rng), -4.0 + 8.0 * test_rand(&rng),
                        15.0 + 15.0 * test_rand(&rng), -2.0 + 3.0 * test_rand(&rng));
        }
        lcp_host_traj_t h = cruise(15.0 + 15.0 * test_rand(&rng), -2.0 + 4.0 * test_rand(&rng));
        lcp_scene_t sc;
        lcp_scene_build(&cfg, p, n, &sc);
        const lcp_check_t all = {~0ull, 0.0, cfg.horizon_s};
        lcp_hit_t hit;
        int got = lcp_scene_collides(&sc, &h, 0.0, cfg.horizon_s, &all, &hit);
        double want = ref_first_hit(&h, p, n, cfg.horizon_s);
        if (got == (want >= 0.0) && (!got || fabs(hit.t_s - want) < 1e-9)) {
            ++agree;
        }
    }
    /* Random footprints rarely land within float rounding of an edge. */
    assert_true(agree >= cases - 2u);
}

static void test_hit_and_miss(void **state)
{
    (void)state;
    lcp_scene_t sc;
    lcp_hit_t hit;
    /* Slower car 30 m ahead in the same lane, closing at 5 m/s. Contact when the gap
     * 30 - (4.7+4.5)/2 - margin 1.0 = 24.4 m is used up: t = 4.88 s -> first sample 5.0 s. */
    lcp_prediction_t p[2] = {pred(30.0, 0.0, 20.0, 0.0), pred(30.0, 3.5, 20.0, 0.0)};
    lcp_scene_build(&cfg, p, 1, &sc);
    lcp_host_traj_t h = cruise(25.0, 0.0);
    const lcp_check_t all = {~0ull, 0.0, 8.0};
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &all, &hit), 1);
    ASSERT_NEAR(hit.t_s, 5.0, 1e-9);
    assert_int_equal(hit.index, 0);
    ASSERT_NEAR(ref_first_hit(&h, p, 1, 8.0), 5.0, 1e-9); /* the double reference agrees */
    /* Same car in the next lane (3.5 m > (1.85+1.8)/2 + 0.3): no hit. */
    lcp_scene_build(&cfg, p + 1, 1, &sc);
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &all, &hit), 0);
    assert_int_equal(hit.index, -1);
    /* Masked-out objects are not checked; windows outside the contact are clean. */
    lcp_scene_build(&cfg, p, 2, &sc);
    const lcp_check_t second = {0x2u, 0.0, 8.0};
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &second, NULL), 0);
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 4.6, &all, NULL), 0);
    /* A start margin of 3 m brings the contact forward by 3 m / 5 m/s = 0.6 s -> 4.4 s. */
    lcp_scene_build(&cfg, p, 1, &sc);
    const lcp_check_t start = {~0ull, 3.0, 8.0};
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &start, &hit), 1);
    ASSERT_NEAR(hit.t_s, 4.4, 1e-9);
    /* A faster car behind: a hit at 5 s counts only while objects behind are checked. */
    lcp_prediction_t back = pred(-30.0, 0.0, 30.0, 0.0);
    lcp_scene_build(&cfg, &back, 1, &sc);
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &all, &hit), 1);
    ASSERT_NEAR(hit.t_s, 5.0, 1e-9);
    const lcp_check_t front_only_after_2s = {~0ull, 0.0, 2.0};
    assert_int_equal(lcp_scene_collides(&sc, &h, 0.0, 8.0, &front_only_after_2s, NULL), 0);
}

static void test_inevitable_collision_state(void **state)
{
    (void)state;
    /* At the end of a candidate the host is at 25 m/s, 15 m behind a car standing
     * still: braking at 4 m/s^2 needs 78 m -> ICS. 120 m behind it: not ICS. */
    lcp_prediction_t p = pred(15.0, 0.0, 0.0, 0.0);
    lcp_host_traj_t h = cruise(25.0, 0.0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, ~(uint64_t)0), 1);
    p = pred(120.0, 0.0, 0.0, 0.0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, ~(uint64_t)0), 0);
    /* Boundary: stopping distance 78.125 m + half lengths 4.6 + margin 1.0 = 83.7 m. */
    p = pred(84.5, 0.0, 0.0, 0.0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, ~(uint64_t)0), 0);
    p = pred(82.5, 0.0, 0.0, 0.0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, ~(uint64_t)0), 1);
    /* A car behind the host is not an ICS reason (bound by the follower braking). */
    p = pred(-6.0, 0.0, 30.0, 0.0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, ~(uint64_t)0), 0);
    assert_int_equal(lcp_collision_ics(&cfg, &h, 0.0, &p, 1, 0u), 0); /* masked out: not judged */
}

static void test_follower_brake(void **state)
{
    (void)state;
    /* dv = 5 m/s, room 20 - 6 = 14 m: 25 / 28 m/s^2. */
    ASSERT_NEAR(lcp_follower_brake(20.0, 30.0, 25.0, 6.0), 25.0 / 28.0, 1e-12);
    ASSERT_NEAR(lcp_follower_brake(20.0, 20.0, 25.0, 6.0), 0.0, 1e-12);
    assert_true(lcp_follower_brake(5.0, 30.0, 25.0, 6.0) >= 1e3);
    assert_true(lcp_follower_brake(2.0, 20.0, 25.0, 6.0) >= 1e3); /* too close at any speed */
    /* The need also covers the following law: 27 m/s behind a 20 m/s host at 20 m. The
     * kinematic bound says 49 / 28 = 1.75; a driver keeping a time gap brakes harder. */
    ASSERT_NEAR(lcp_follower_brake(20.0, 27.0, 20.0, 6.0), 1.75, 1e-12);
    double need = lcp_follower_brake_need(&cfg, 20.0, 27.0, 20.0);
    assert_true(need > 2.0);
    /* ... the law with the follower's time gap (follower_time_gap_s), not the host's. */
    lcp_config_t fcfg = cfg;
    fcfg.time_gap_s = cfg.follower_time_gap_s;
    ASSERT_NEAR(need, -lcp_ctrl_follow_accel(&fcfg, 27.0, 20.0, 20.0, 0.0, cfg.v_max_mps), 1e-12);
    fcfg.time_gap_s = cfg.time_gap_s;
    assert_true(-lcp_ctrl_follow_accel(&fcfg, 27.0, 20.0, 20.0, 0.0, cfg.v_max_mps) > need); /* a 1.5 s gap asks more */
    /* Far behind and slower: nothing needed. */
    ASSERT_NEAR(lcp_follower_brake_need(&cfg, 80.0, 20.0, 25.0), 0.0, 1e-12);
}

/* The ACC law (Kesting, Treiber, Helbing 2010, eqs. for IDM, CAH and the blend) written
 * out here from the paper with the planner's parameters (a = a_max, b = 1.5, T, s0 =
 * d_min / 2, delta 4, coolness 0.99): the law must use the leader's braking. The case is
 * the one a SUMO lane-drop queue produced: host 20.7 m/s, 37.8 m behind a leader at
 * 15.1 m/s braking at 3 m/s^2. */
static double ref_acc_vd(double v, double s, double vl, double al, double v_desired)
{
    const double a = cfg.a_max_mps2, b = 1.5, T = cfg.time_gap_s, s0 = 0.5 * cfg.d_min_m, c = 0.99;
    double s_star = s0 + v * T + v * (v - vl) / (2.0 * sqrt(a * b));
    double a_idm = a * (1.0 - pow(v / v_desired, 4.0) - (s_star / s) * (s_star / s));
    double at = fmin(al, 0.0); /* the leader's acceleration, never assumed to speed up */
    double a_cah = vl * (v - vl) <= -2.0 * s * at ? v * v * at / (vl * vl - 2.0 * s * at)
                                                  : at - (v > vl ? (v - vl) * (v - vl) / (2.0 * s) : 0.0);
    if (vl == 0.0 && at == 0.0) {
        a_cah = -v * v / (2.0 * s); /* the first branch is 0/0: its limit as at -> 0- (a stop at the leader) */
    }
    return a_idm >= a_cah ? a_idm : (1.0 - c) * a_idm + c * (a_cah + b * tanh((a_idm - a_cah) / b));
}

static double ref_acc(double v, double s, double vl, double al)
{
    return ref_acc_vd(v, s, vl, al, cfg.v_max_mps);
}

static void test_acc_law_uses_leader_braking(void **state)
{
    (void)state;
    double braking = lcp_ctrl_follow_accel(&cfg, 20.7, 37.8, 15.1, -3.0, cfg.v_max_mps);
    double steady = lcp_ctrl_follow_accel(&cfg, 20.7, 37.8, 15.1, 0.0, cfg.v_max_mps);
    ASSERT_NEAR(braking, ref_acc(20.7, 37.8, 15.1, -3.0), 1e-9);
    ASSERT_NEAR(steady, ref_acc(20.7, 37.8, 15.1, 0.0), 1e-9);
    /* The CAH alone with the leader braking: 20.7^2 * -3 / (15.1^2 + 2 * 37.8 * 3) = -2.823. */
    assert_true(braking < -2.823 && braking > -4.5); /* beyond the braking leader's CAH, below plain IDM's -4.3 */
    assert_true(steady > -2.0);                      /* a leader assumed steady: the blend eases to ~-1.9 */
    /* A leader that speeds up is not counted on: same as a steady one. */
    ASSERT_NEAR(lcp_ctrl_follow_accel(&cfg, 20.7, 37.8, 15.1, 1.0, cfg.v_max_mps), steady, 1e-12);
    /* A standing leader (measured acceleration 0): the CAH is the stop at it, -v^2 / 2s =
     * -225 / 110 = -2.045 m/s^2 at 15 m/s and 55 m; the blend with IDM's harder -4.3
     * brakes beyond it, and enough to stop before it (v^2 / 2 (s - s0) = 2.2). */
    double standing = lcp_ctrl_follow_accel(&cfg, 15.0, 55.0, 0.0, 0.0, 15.0);
    ASSERT_NEAR(standing, ref_acc_vd(15.0, 55.0, 0.0, 0.0, 15.0), 1e-9);
    assert_true(standing < -225.0 / (2.0 * (55.0 - 0.5 * cfg.d_min_m)));
    /* No leader: the free-road term only. */
    ASSERT_NEAR(lcp_ctrl_follow_accel(&cfg, 20.0, -1.0, 0.0, -3.0, cfg.v_max_mps),
                cfg.a_max_mps2 * (1.0 - pow(20.0 / cfg.v_max_mps, 4.0)), 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_hit_and_miss, setup),
        cmocka_unit_test_setup(test_scene_matches_double_reference, setup),
        cmocka_unit_test_setup(test_inevitable_collision_state, setup),
        cmocka_unit_test_setup(test_follower_brake, setup),
        cmocka_unit_test_setup(test_acc_law_uses_leader_braking, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
