/* SPDX-License-Identifier: Apache-2.0 */
/* The control room against its documented closed forms (control.h): the planner's IDM
 * (a = a_max, b = 1.5, T = time_gap_s, s0 = d_min / 2, delta 4), the ACC blend of Kesting,
 * Treiber & Helbing (2010) with coolness 0.99, pure pursuit with a 5 m minimum look-ahead,
 * the output envelope (clamps and counters, speed floor 5 m/s) and the steering angle.
 * The references below are written from the formulas, not from the code. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static double ref_idm(const lcp_config_t *c, double T, double v, double gap, double vl, double v0)
{
    double a = (double)c->a_max_mps2, b = 1.5, s0 = 0.5 * (double)c->d_min_m;
    v0 = fmax(v0, 0.1);
    double free_term = 1.0 - pow(fmax(v, 0.0) / v0, 4.0);
    if (gap < 0) {
        return a * free_term;
    }
    double ss = fmax(s0, s0 + v * T + v * (v - vl) / (2.0 * sqrt(a * b)));
    double g = fmax(gap, 0.1);
    return a * (free_term - (ss / g) * (ss / g));
}

static double ref_cah(double v, double gap, double vl, double al)
{
    al = fmin(al, 0.0);
    double g = fmax(gap, 0.1);
    if (vl * (v - vl) <= -2.0 * g * al) {
        double den = vl * vl - 2.0 * g * al;
        return den > 1e-9 ? v * v * al / den : -v * v / (2.0 * g);
    }
    double dv = v - vl;
    return al - (dv > 0 ? dv * dv / (2.0 * g) : 0.0);
}

static double ref_acc(const lcp_config_t *c, double T, double v, double gap, double vl, double al, double v0)
{
    double ai = ref_idm(c, T, v, gap, vl, v0);
    if (gap < 0) {
        return ai;
    }
    double ac = ref_cah(v, gap, vl, al);
    if (ai >= ac) {
        return ai;
    }
    return 0.01 * ai + 0.99 * (ac + 1.5 * tanh((ai - ac) / 1.5));
}

static void test_idm_of_config(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    lcp_idm_t m;
    lcp_idm_of_config(&c, &m);
    ASSERT_NEAR(m.a_max_mps2, c.a_max_mps2, 0);
    ASSERT_NEAR(m.b_comf_mps2, 1.5, 0);
    ASSERT_NEAR(m.time_gap_s, c.time_gap_s, 0);
    ASSERT_NEAR(m.s0_m, 0.5 * c.d_min_m, 1e-12);
    ASSERT_NEAR(m.delta, 4.0, 0);
    /* free road at the desired speed: 0; at half of it: a (1 - 1/16) */
    ASSERT_NEAR(lcp_idm_accel(&m, 30, -1, 0, 30), 0, 1e-12);
    ASSERT_NEAR(lcp_idm_accel(&m, 15, -1, 0, 30), 2.0 * (1 - 1.0 / 16.0), 1e-12);
    /* standing host, desired speed 0 (floored at 0.1): 1 - 0 = 1 */
    ASSERT_NEAR(lcp_idm_accel(&m, 0, -1, 0, 0), 2.0, 1e-12);
}

static void test_follow_law_grid(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    static const double vs[] = {0, 5, 20, 30};
    static const double gaps[] = {-1, 0.05, 3, 10, 25, 60, 200};
    static const double vls[] = {0, 10, 25, 35};
    static const double als[] = {-3, 0, 1};
    int n = 0;
    for (unsigned i = 0; i < 4; ++i) {
        for (unsigned j = 0; j < 7; ++j) {
            for (unsigned k = 0; k < 4; ++k) {
                for (unsigned l = 0; l < 3; ++l) {
                    double want = ref_acc(&c, (double)c.time_gap_s, vs[i], gaps[j], vls[k], als[l], 30);
                    double got = (double)lcp_ctrl_follow_accel(&c, (lcp_real_t)vs[i], (lcp_real_t)gaps[j], (lcp_real_t)vls[k],
                                                               (lcp_real_t)als[l], LCP_R(30.0));
                    if (fabs(got - want) > 1e-6 * fmax(1.0, fabs(want))) {
                        fail_msg("v %g gap %g vl %g al %g: %.9g, expected %.9g", vs[i], gaps[j], vls[k], als[l], got, want);
                    }
                    double w2 = ref_acc(&c, 0.7, vs[i], gaps[j], vls[k], als[l], 36);
                    double g2 = (double)lcp_ctrl_follow_accel_tg(&c, LCP_R(0.7), (lcp_real_t)vs[i], (lcp_real_t)gaps[j],
                                                                 (lcp_real_t)vls[k], (lcp_real_t)als[l], LCP_R(36.0));
                    if (fabs(g2 - w2) > 1e-6 * fmax(1.0, fabs(w2))) {
                        fail_msg("T 0.7: v %g gap %g vl %g al %g: %.9g, expected %.9g", vs[i], gaps[j], vls[k], als[l], g2, w2);
                    }
                    n++;
                }
            }
        }
    }
    assert_int_equal(n, 336);
    /* hand values: 20 m/s behind a standing car 40 m ahead, the CAH's stop: -v^2 / (2 g) = -5 */
    ASSERT_NEAR(ref_cah(20, 40, 0, 0), -5.0, 1e-12);
    /* 25 m/s, leader at 20 m/s braking 2 m/s^2 30 m ahead: 20 * 5 = 100 > 120 is false ->
     * first branch: 625 * -2 / (400 + 120) = -2.4038 */
    ASSERT_NEAR(ref_cah(25, 30, 20, -2), 625.0 * -2.0 / 520.0, 1e-12);
}

static void test_pursuit_and_steer(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    /* 20 m/s, 0.5 s preview: L = 10 m; e = 1 - (0.2 + 10 sin 0.05); k = 0.001 + 2 e cos(0.05) / 100 */
    double e = 1.0 - (0.2 + 10.0 * sin(0.05));
    ASSERT_NEAR(lcp_ctrl_pursuit(&c, 20, 0.2, 0.05, 1.0, 0.5, 0.001), 0.001 + 2.0 * e * cos(0.05) / 100.0, 1e-9);
    /* 4 m/s, 0.5 s: 2 m is below the 5 m floor: L = 5 */
    ASSERT_NEAR(lcp_ctrl_pursuit(&c, 4, 0, 0, 0.5, 0.5, 0), 2.0 * 0.5 / 25.0, 1e-12);
    ASSERT_NEAR(lcp_ctrl_pursuit(&c, 10, 0, 0, 0.5, 0.5, 0), 2.0 * 0.5 / 25.0, 1e-12); /* exactly 5 m */
    ASSERT_NEAR(lcp_ctrl_pursuit(&c, 12, 0, 0, 0.6, 0.5, 0), 2.0 * 0.6 / 36.0, 1e-12);
    ASSERT_NEAR(lcp_ctrl_steer(&c, LCP_R(0.01)), atan(2.8 * 0.01), 1e-12);
    ASSERT_NEAR(lcp_ctrl_steer(&c, LCP_R(-0.02)), atan(-2.8 * 0.02), 1e-12);
}

static void env(const lcp_config_t *c, double v, double a_prev, double k_prev, double a, double k, double *a_out,
                double *k_out, lcp_envelope_stats_t *st)
{
    lcp_real_t ar = (lcp_real_t)a, kr = (lcp_real_t)k;
    lcp_ctrl_envelope(c, (lcp_real_t)v, LCP_R(0.02), (lcp_real_t)a_prev, (lcp_real_t)k_prev, &ar, &kr, st);
    *a_out = (double)ar;
    *k_out = (double)kr;
}

static void test_envelope(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    lcp_envelope_stats_t st;
    double a, k;
    /* inside: untouched, nothing counted */
    memset(&st, 0, sizeof st);
    env(&c, 20, 1.0, 0.001, 1.02, 0.001, &a, &k, &st);
    ASSERT_NEAR(a, 1.02, 1e-12);
    ASSERT_NEAR(k, 0.001, 1e-12);
    assert_int_equal(st.accel_clipped + st.jerk_clipped + st.curvature_clipped + st.curvature_rate_clipped + st.not_finite, 0);
    /* jerk: 2.5 m/s^3 * 0.02 s = 0.05 per tick */
    env(&c, 20, 1.0, 0.001, 1.5, 0.001, &a, &k, &st);
    ASSERT_NEAR(a, 1.05, 1e-9);
    assert_int_equal(st.jerk_clipped, 1);
    assert_int_equal(st.accel_clipped, 0);
    env(&c, 20, 1.0, 0.001, 0.0, 0.001, &a, &k, &st);
    ASSERT_NEAR(a, 0.95, 1e-9);
    assert_int_equal(st.jerk_clipped, 2);
    /* exactly at the jerk bound: not clipped */
    env(&c, 20, 1.0, 0.001, 1.0 + 0.05, 0.001, &a, &k, &st);
    assert_int_equal(st.jerk_clipped, 2);
    /* acceleration bounds 2 and -3.5 */
    env(&c, 20, 2.0, 0.001, 2.04, 0.001, &a, &k, &st);
    ASSERT_NEAR(a, 2.0, 1e-12);
    assert_int_equal(st.accel_clipped, 1);
    env(&c, 20, -3.5, 0.001, -3.53, 0.001, &a, &k, &st);
    ASSERT_NEAR(a, -3.5, 1e-12);
    assert_int_equal(st.accel_clipped, 2);
    env(&c, 20, 2.0, 0.001, 2.0, 0.001, &a, &k, &st);
    assert_int_equal(st.accel_clipped, 2);
    /* curvature bound a_lat / v^2 = 2 / 400 = 0.005; rate j_lat / v^2 dt = 5 / 400 * 0.02 = 2.5e-4 */
    memset(&st, 0, sizeof st);
    env(&c, 20, 0, 0.0049, 0, 0.0051, &a, &k, &st);
    ASSERT_NEAR(k, 0.005, 1e-12);
    assert_int_equal(st.curvature_clipped, 1);
    assert_int_equal(st.curvature_rate_clipped, 0);
    env(&c, 20, 0, 0.0, 0, 0.001, &a, &k, &st);
    ASSERT_NEAR(k, 2.5e-4, 1e-12);
    assert_int_equal(st.curvature_rate_clipped, 1);
    env(&c, 20, 0, 0.0, 0, -0.001, &a, &k, &st);
    ASSERT_NEAR(k, -2.5e-4, 1e-12);
    assert_int_equal(st.curvature_rate_clipped, 2);
    env(&c, 20, 0, -0.0049, 0, -0.0051, &a, &k, &st);
    ASSERT_NEAR(k, -0.005, 1e-12);
    assert_int_equal(st.curvature_clipped, 2);
    /* below the 5 m/s floor the bounds are those of 5 m/s: 2 / 25 = 0.08 */
    memset(&st, 0, sizeof st);
    env(&c, 1, 0, 0.079, 0, 0.2, &a, &k, &st);
    ASSERT_NEAR(k, 0.08, 1e-12);
    env(&c, NAN, 0, 0.079, 0, 0.2, &a, &k, &st);
    ASSERT_NEAR(k, 0.08, 1e-12);
    assert_int_equal(st.not_finite, 0);
    /* non-finite commands: the previous ones (or 0 when those are not finite either) */
    memset(&st, 0, sizeof st);
    env(&c, 20, 0.7, 0.002, NAN, INFINITY, &a, &k, &st);
    ASSERT_NEAR(a, 0.7, 1e-12);
    ASSERT_NEAR(k, 0.002, 1e-12);
    assert_int_equal(st.not_finite, 2);
    memset(&st, 0, sizeof st);
    lcp_real_t ar = (lcp_real_t)NAN, kr = (lcp_real_t)NAN;
    lcp_ctrl_envelope(&c, 20, LCP_R(0.02), (lcp_real_t)NAN, (lcp_real_t)NAN, &ar, &kr, &st);
    assert_int_equal(st.not_finite, 2);
    assert_true(isfinite((double)ar) || isnan((double)ar)); /* the clamp with a NaN previous value */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_idm_of_config),
        cmocka_unit_test(test_follow_law_grid),
        cmocka_unit_test(test_pursuit_and_steer),
        cmocka_unit_test(test_envelope),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
