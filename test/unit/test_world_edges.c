/* SPDX-License-Identifier: Apache-2.0 */
/* The world room against closed forms: the lane-aligned extent of a turned box
 * (L |cos| + W |sin|, W |cos| + L |sin|), the prediction's longitudinal motion (its
 * acceleration for 2 s, then constant speed, never reversing: a stop at v0 / -a) and its
 * lateral curve (the fit up to its span, the lane centre beyond), and the odometry rebase
 * (by 4096 m once the host is that far from the base, everything the world keeps moved
 * by the same amount). */
#include "test_util.h"

#include <string.h>

#include "private_api.h"
#include "rules/follow.h"

static void test_extent(void **state)
{
    (void)state;
    lcp_object_t o;
    memset(&o, 0, sizeof o);
    o.length_m = LCP_R(4.5);
    o.width_m = LCP_R(1.8);
    lcp_real_t L, W;
    lcp_object_extent(&o, &L, &W);
    ASSERT_NEAR(L, 4.5, 1e-12);
    ASSERT_NEAR(W, 1.8, 1e-12);
    o.heading_rad = LCP_R(0.3);
    lcp_object_extent(&o, &L, &W);
    ASSERT_NEAR(L, 4.5 * cos(0.3) + 1.8 * sin(0.3), 1e-12);
    ASSERT_NEAR(W, 1.8 * cos(0.3) + 4.5 * sin(0.3), 1e-12);
    o.heading_rad = LCP_R(-1.2); /* turned the other way: the same footprint as +1.2 */
    lcp_object_extent(&o, &L, &W);
    ASSERT_NEAR(L, 4.5 * cos(1.2) + 1.8 * sin(1.2), 1e-12);
    ASSERT_NEAR(W, 1.8 * cos(1.2) + 4.5 * sin(1.2), 1e-12);
}

static lcp_prediction_t pred(double s0, double v0, double a)
{
    lcp_prediction_t p;
    memset(&p, 0, sizeof p);
    p.s0_m = (lcp_real_t)s0;
    p.s_poly0_m = (lcp_real_t)s0;
    p.v0_mps = (lcp_real_t)v0;
    p.a_mps2 = (lcp_real_t)a;
    p.d_of_s.n = 2;
    p.d_of_s.c[0] = LCP_R(1.0);
    p.d_of_s.c[1] = LCP_R(0.01); /* d = 1 + 0.01 x */
    p.s_span_m = LCP_R(50.0);
    p.d_end_m = LCP_R(3.5);
    return p;
}

static void test_predict_at(void **state)
{
    (void)state;
    lcp_real_t s, d, v;
    lcp_prediction_t p = pred(10, 20, 1.0);
    lcp_predict_at(&p, 1.0, &s, &d, &v); /* s = 10 + 20 + 0.5 */
    ASSERT_NEAR(s, 30.5, 1e-12);
    ASSERT_NEAR(v, 21, 1e-12);
    ASSERT_NEAR(d, 1 + 0.01 * 20.5, 1e-12);
    lcp_predict_at(&p, 2.0, &s, &d, &v); /* the 2 s of acceleration end: 10 + 40 + 2 */
    ASSERT_NEAR(s, 52, 1e-12);
    ASSERT_NEAR(v, 22, 1e-12);
    ASSERT_NEAR(d, 1 + 0.01 * 42, 1e-12); /* x = 42 <= 50: the curve */
    lcp_predict_at(&p, 5.0, &s, &d, &v); /* then constant 22 m/s: 52 + 66 */
    ASSERT_NEAR(s, 118, 1e-12);
    ASSERT_NEAR(v, 22, 1e-12);
    ASSERT_NEAR(d, 3.5, 1e-12); /* beyond the span: the lane centre */
    /* braking 4 m/s^2 from 6 m/s: stops after 1.5 s and 4.5 m, and stays */
    p = pred(0, 6, -4);
    lcp_predict_at(&p, 1.0, &s, &d, &v);
    ASSERT_NEAR(s, 6 - 2, 1e-12);
    ASSERT_NEAR(v, 2, 1e-12);
    lcp_predict_at(&p, 1.5, &s, &d, &v);
    ASSERT_NEAR(s, 4.5, 1e-12);
    ASSERT_NEAR(v, 0, 1e-12);
    lcp_predict_at(&p, 3.0, &s, &d, &v);
    ASSERT_NEAR(s, 4.5, 1e-12);
    ASSERT_NEAR(v, 0, 0);
    ASSERT_NEAR(d, 1 + 0.01 * 4.5, 1e-12);
    /* braking that does not stop within the 2 s: 20 m/s, -2 m/s^2 -> 16 m/s after 2 s */
    p = pred(0, 20, -2);
    lcp_predict_at(&p, 3.0, &s, &d, &v);
    ASSERT_NEAR(s, 40 - 4 + 16, 1e-12);
    ASSERT_NEAR(v, 16, 1e-12);
    /* exactly at the span: still the curve */
    p = pred(0, 10, 0);
    lcp_predict_at(&p, 5.0, &s, &d, &v);
    ASSERT_NEAR(d, 1 + 0.01 * 50, 1e-12);
}

static lcp_world_t W;

static void test_rebase(void **state)
{
    (void)state;
    memset(&W, 0, sizeof W);
    W.host_s_road_m = LCP_R(4095.5);
    W.tracks[3].hist[2].s_m = LCP_R(4100.0);
    W.tracks[3].fit_s_road_m = LCP_R(4090.0);
    lcp_world_rebase_if_far(&W);
    ASSERT_NEAR(W.rebased_m, 0, 0);
    ASSERT_NEAR(W.host_s_road_m, 4095.5, 0);
    W.host_s_road_m = LCP_R(4096.0); /* at the distance: moved */
    lcp_world_rebase_if_far(&W);
    ASSERT_NEAR(W.rebased_m, 4096, 0);
    ASSERT_NEAR(W.host_s_road_m, 0, 0);
    ASSERT_NEAR(W.tracks[3].hist[2].s_m, 4, 0);
    ASSERT_NEAR(W.tracks[3].fit_s_road_m, -6, 0);
    ASSERT_NEAR(W.tracks[0].hist[0].s_m, -4096, 0);
    lcp_world_rebase_if_far(&W); /* the next tick: no move, rebased_m back to 0 */
    ASSERT_NEAR(W.rebased_m, 0, 0);
    ASSERT_NEAR(W.host_s_road_m, 0, 0);
    W.host_s_road_m = (lcp_real_t)NAN; /* not a distance: left alone */
    lcp_world_rebase_if_far(&W);
    ASSERT_NEAR(W.rebased_m, 0, 0);
}

/* Rule YIELD at its boundary: a car beside predicted to move into the host's lane whose
 * rear is exactly level with the host's front is still beside (the host lets it in), one
 * a millimetre further ahead is a leader and no longer yielded to. */
static void test_yield_at_the_front_bumper(void **state)
{
    (void)state;
    static lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.host_length_m = LCP_R(4.0);
    memset(&W, 0, sizeof W);
    W.cfg = &cfg;
    W.n = 1;
    W.preds[0].s0_m = LCP_R(4.0); /* centre 4 m ahead: rear at 4 - 2 = 2 m = the host's front */
    W.preds[0].length_m = LCP_R(4.0);
    W.preds[0].lane_rel = 1;
    W.preds[0].lane_rel_end = 0;
    W.now[0].d_m = LCP_R(3.5);
    W.now[0].width_m = LCP_R(1.8);
    ASSERT_NEAR(lcp_rules_yield_accel(&W), -cfg.yield_decel_mps2, 0);
    W.preds[0].s0_m = LCP_R(4.001);
    assert_true(lcp_rules_yield_accel(&W) >= LCP_R(1e8)); /* no limit */
    W.preds[0].s0_m = LCP_R(4.0);
    W.preds[0].lane_rel_end = 1; /* staying in its lane: nothing to let in */
    assert_true(lcp_rules_yield_accel(&W) >= LCP_R(1e8));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_extent),
        cmocka_unit_test(test_predict_at),
        cmocka_unit_test(test_rebase),
        cmocka_unit_test(test_yield_at_the_front_bumper),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
