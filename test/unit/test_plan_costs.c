/* SPDX-License-Identifier: Apache-2.0 */
/* The plan room's costs and bounds against hand computations: the reserve of eq. (4), the
 * cost of eq. (5) for profiles whose integrals are closed forms (constant acceleration,
 * a leader and a follower reference), the segment-1 bounds at their ends, the curvature
 * of a path with constant lateral acceleration, the cost of eq. (7) term by term (the
 * smoothness integral against a fine Simpson rule of the analytic curvature rate) and
 * the lateral bounds (|d''| and the slip bound of eq. (8), with road curvature). */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_poly_t poly3(double c0, double c1, double c2)
{
    lcp_poly_t p;
    memset(&p, 0, sizeof p);
    p.n = 3;
    p.c[0] = (lcp_real_t)c0;
    p.c[1] = (lcp_real_t)c1;
    p.c[2] = (lcp_real_t)c2;
    return p;
}

static void test_reserve_and_lon_cost(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    ASSERT_NEAR(lcp_lon_reserve(&cfg, 20), 6.0 + 0.8 * 20.0, 1e-12);
    ASSERT_NEAR(lcp_lon_reserve(&cfg, -3), 6.0, 1e-12);
    ASSERT_NEAR(lcp_lon_reserve(&cfg, 0), 6.0, 1e-12);
    lcp_lon_ref_t none = {0, 0, 0, 0, 0};
    lcp_poly_t s = poly3(0, 20, 0.75); /* a = 1.5 */
    ASSERT_NEAR(lcp_lon_cost(&cfg, &s, 3, &none), 4.0 * 1.5 * 1.5 * 3.0, 1e-9);
    /* leader 40 m ahead at 20 m/s; host at 20 m/s: target s = 40 - (22 + 4.7) + 20 t,
     * the difference a constant 13.3 m */
    lcp_lon_ref_t lead = {1, 40, 20, 0, 4.7};
    s = poly3(0, 20, 0);
    ASSERT_NEAR(lcp_lon_cost(&cfg, &s, 3, &lead), 1.0 * 13.3 * 13.3 * 3.0, 1e-9);
    /* follower 40 m behind at 20 m/s accelerating 1 m/s^2: r = 6 + 0.8 (20 + 3) = 24.4,
     * target s = -40 + 29.1 + 20 t + t^2 / 2; host the same motion: a difference -10.9 */
    lcp_lon_ref_t fol = {-1, -40, 20, 1, 4.7};
    s = poly3(0, 20, 0.5);
    ASSERT_NEAR(lcp_lon_cost(&cfg, &s, 3, &fol), 4.0 * 1.0 * 3.0 + 10.9 * 10.9 * 3.0, 1e-9);
    /* weights scale their terms */
    cfg.w_acc = 0;
    cfg.w_dist = 2;
    ASSERT_NEAR(lcp_lon_cost(&cfg, &s, 3, &fol), 2.0 * 10.9 * 10.9 * 3.0, 1e-9);
}

static void test_lon_bounds(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_poly_t s = poly3(0, 20, 1.0); /* a = 2 = a_max */
    assert_true(lcp_lon_within_bounds(&cfg, &s, 3));
    s = poly3(0, 20, 1.0005); /* a = 2.001 */
    assert_false(lcp_lon_within_bounds(&cfg, &s, 3));
    s = poly3(0, 30, -1.75); /* a = -3.5 = a_min */
    assert_true(lcp_lon_within_bounds(&cfg, &s, 2));
    s = poly3(0, 30, -1.7505);
    assert_false(lcp_lon_within_bounds(&cfg, &s, 2));
    s = poly3(0, 36, 0); /* v = v_max */
    assert_true(lcp_lon_within_bounds(&cfg, &s, 5));
    s = poly3(0, 36.01, 0);
    assert_false(lcp_lon_within_bounds(&cfg, &s, 5));
    s = poly3(0, 34, 0.5); /* reaches v_max 36 at t = 2 */
    assert_true(lcp_lon_within_bounds(&cfg, &s, 2));
    assert_false(lcp_lon_within_bounds(&cfg, &s, 2.05));
    s = poly3(0, 1, -0.5); /* v = 1 - t: 0 at t = 1 */
    assert_true(lcp_lon_within_bounds(&cfg, &s, 1));
    assert_false(lcp_lon_within_bounds(&cfg, &s, 1.05));
}

/* Path s = v t, d = c t^2 / 2: kappa = v c / (v^2 + c^2 t^2)^1.5. */
static double kappa_ref(double v, double c, double t) { return v * c / pow(v * v + c * c * t * t, 1.5); }
static double kappa_rate_ref(double v, double c, double t)
{
    return v * c * -1.5 * pow(v * v + c * c * t * t, -2.5) * 2.0 * c * c * t;
}

static void test_lat_curvature_and_cost(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    const double v = 20, c = 0.4, T = 2;
    lcp_poly_t s = poly3(0, v, 0), d = poly3(0, 0, 0.5 * c);
    ASSERT_NEAR(lcp_lat_curvature(&s, &d, 0), c / (v * v), 1e-12);
    ASSERT_NEAR(lcp_lat_curvature(&s, &d, 2), kappa_ref(v, c, 2), 1e-12);
    /* below 0.5 m/s the speed is floored at 0.5 for the curvature */
    lcp_poly_t slow = poly3(0, 0.1, 0);
    ASSERT_NEAR(lcp_lat_curvature(&slow, &d, 0), 0.1 * c / pow(0.25, 1.5), 1e-9);
    /* eq. (7) term by term: jerk 0 (d''' = 0), time w_time T, end error w_error e^2,
     * heading w_heading kappa(T)^2, smoothness w_smooth int kappa'(t)^2 / v(t) dt */
    double smooth = 0;
    const int N = 2000;
    for (int k = 0; k <= N; ++k) {
        double t = T * k / N;
        double f = pow(kappa_rate_ref(v, c, t), 2) / sqrt(v * v + c * c * t * t);
        smooth += (k == 0 || k == N ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
    }
    smooth *= T / N / 3.0;
    const double target = 0.5, dT = 0.5 * c * T * T;
    double want = 5.0 * T + 10.0 * (dT - target) * (dT - target) + 100.0 * pow(kappa_ref(v, c, T), 2) + 10.0 * smooth;
    ASSERT_NEAR(lcp_lat_cost(&cfg, &s, &d, T, target, 0), want, 1e-6 * want);
    /* a straight path: only the time term */
    lcp_poly_t zero = poly3(0, 0, 0);
    ASSERT_NEAR(lcp_lat_cost(&cfg, &s, &zero, 4, 0, 0), 5.0 * 4.0, 1e-9);
    ASSERT_NEAR(lcp_lat_cost(&cfg, &s, &zero, 4, 0.5, 0), 5.0 * 4.0 + 10.0 * 0.25, 1e-9);
    /* a quintic's jerk term: d = t^3 on [0, 1]: d''' = 6, int 36 = 36 */
    lcp_poly_t cub;
    memset(&cub, 0, sizeof cub);
    cub.n = 4;
    cub.c[3] = 1;
    cfg.w_time = cfg.w_error = cfg.w_heading = cfg.w_smooth = 0;
    ASSERT_NEAR(lcp_lat_cost(&cfg, &s, &cub, 1, 0, 0), 36.0, 1e-9);
}

static void test_lat_bounds(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_poly_t s = poly3(0, 20, 0);
    lcp_poly_t d = poly3(0, 0, 0.5 * 1.9); /* d'' = 1.9 < a_lat_max 2 */
    assert_true(lcp_lat_within_bounds(&cfg, &s, &d, 2, 0));
    d = poly3(0, 0, 0.5 * 2.1);
    assert_false(lcp_lat_within_bounds(&cfg, &s, &d, 2, 0));
    d = poly3(0, 0, -0.5 * 2.1);
    assert_false(lcp_lat_within_bounds(&cfg, &s, &d, 2, 0));
    /* d'' = 1 within, but the road curvature adds: (0.004 + 1/400) 400 = 2.6 > 2 */
    d = poly3(0, 0, 0.5);
    assert_false(lcp_lat_within_bounds(&cfg, &s, &d, 2, LCP_R(0.004)));
    /* (0.0024 + 1/v^2) v^2 <= 0.0024 * 404 + 1 < 2 */
    assert_true(lcp_lat_within_bounds(&cfg, &s, &d, 2, LCP_R(0.0024)));
    /* a left curve against a right-hand lateral acceleration: they cancel */
    d = poly3(0, 0, -0.5);
    assert_true(lcp_lat_within_bounds(&cfg, &s, &d, 2, LCP_R(0.004)));
    /* standing (v below the floor): the slip bound does not apply */
    lcp_poly_t standing = poly3(0, 0.2, 0);
    d = poly3(0, 0, 0.5);
    assert_true(lcp_lat_within_bounds(&cfg, &standing, &d, 0.1, LCP_R(0.02)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reserve_and_lon_cost),
        cmocka_unit_test(test_lon_bounds),
        cmocka_unit_test(test_lat_curvature_and_cost),
        cmocka_unit_test(test_lat_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
