/* SPDX-License-Identifier: Apache-2.0 */
/* Least-squares fit and Frenet prediction of neighbours. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"

/* The prediction fit's weights: the configuration's defaults. */
static const lcp_config_t *pred_cfg(void)
{
    static lcp_config_t c;
    lcp_config_default(&c);
    return &c;
}

static void test_fit_recovers_cubic_from_noise(void **state)
{
    (void)state;
    const double c[4] = {0.5, -0.8, 0.3, 0.05};
    double x[LCP_PRED_ROWS], y[LCP_PRED_ROWS], w[LCP_PRED_ROWS], coef[4];
    uint32_t seed = 3;
    for (unsigned i = 0; i < LCP_PRED_ROWS; ++i) {
        x[i] = -1.0 + 3.0 * i / (LCP_PRED_ROWS - 1.0);
        double noise = (test_rand(&seed) - 0.5) * 2e-3;
        y[i] = c[0] + c[1] * x[i] + c[2] * x[i] * x[i] + c[3] * x[i] * x[i] * x[i] + noise;
        w[i] = 1.0;
    }
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS, 3, coef), LCP_OK);
    for (unsigned k = 0; k < 4; ++k) ASSERT_NEAR(coef[k], c[k], 2e-3);
    /* Exact data: exact recovery. */
    for (unsigned i = 0; i < LCP_PRED_ROWS; ++i) y[i] = c[0] + c[1] * x[i] + c[2] * x[i] * x[i] + c[3] * pow(x[i], 3);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS, 3, coef), LCP_OK);
    for (unsigned k = 0; k < 4; ++k) ASSERT_NEAR(coef[k], c[k], 1e-10);
    /* A line through 2 points with degree 3 asked: determined part exact, rest zero. */
    double x2[2] = {0, 1}, y2[2] = {1, 3}, w2[2] = {1, 1};
    assert_int_equal(lcp_lsq_poly_fit(x2, y2, w2, 2, 3, coef), LCP_OK);
    ASSERT_NEAR(coef[0] + coef[1] + coef[2] + coef[3], 3.0, 1e-9);
    ASSERT_NEAR(coef[0], 1.0, 1e-9);
    /* Bad arguments. */
    y[2] = NAN;
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS, 3, coef), LCP_ERR_NOT_FINITE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS + 1, 3, coef), LCP_ERR_RANGE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 4, coef), LCP_ERR_RANGE);
}

static void test_keeping_vehicle_converges_to_its_lane(void **state)
{
    (void)state;
    lcp_object_t o = {0};
    o.id = 5;
    o.rel_s_m = 20.0;
    o.rel_d_m = -3.5 + 0.4; /* right lane, 0.4 m off its centre */
    o.rel_vs_mps = 2.0;
    o.length_m = 4.5;
    o.width_m = 1.8;
    lcp_prediction_t p;
    assert_int_equal(lcp_predict_fit(pred_cfg(), &o, NULL, 25.0, 0.0, 0.0, 0.0, 3.5, &p), LCP_OK);
    double s, d, v;
    lcp_predict_at(&p, 0.0, &s, &d, &v);
    ASSERT_NEAR(s, 20.0, 1e-12);
    ASSERT_NEAR(d, -3.1, 0.05);     /* starts where it is */
    ASSERT_NEAR(v, 27.0, 1e-12);
    lcp_predict_at(&p, 6.0, &s, &d, &v);
    ASSERT_NEAR(s, 20.0 + 27.0 * 6.0, 1e-9);
    ASSERT_NEAR(d, -3.5, 1e-9);      /* and ends on the lane centre */
    assert_int_equal(p.lane_rel, -1);
    assert_int_equal(p.lane_rel_end, -1);
}

static void test_changing_vehicle_goes_to_target_lane(void **state)
{
    (void)state;
    lcp_object_t o = {0};
    o.rel_s_m = 30.0;
    o.rel_d_m = -2.5;
    o.length_m = 4.5;
    o.width_m = 1.8;
    o.behaviour = LCP_OBJ_CHANGE_LEFT; /* cutting into the host lane */
    lcp_track_t t;
    memset(&t, 0, sizeof t);
    /* History: it moved from -3.5 to -2.5 over the last 1.0 s while travelling 25 m. */
    for (unsigned k = 0; k < 11; ++k) {
        t.hist[k].s_m = 30.0 - 25.0 + 2.5 * k;
        t.hist[k].d_m = -3.5 + 0.1 * k;
    }
    t.count = 11;
    t.head = 10;
    t.used = 1;
    lcp_prediction_t p;
    assert_int_equal(lcp_predict_fit(pred_cfg(), &o, &t, 25.0, 0.0, 0.0, 0.0, 3.5, &p), LCP_OK);
    assert_int_equal(p.lane_rel, -1);
    assert_int_equal(p.lane_rel_end, 0);
    double s, d, v;
    lcp_predict_at(&p, 5.0, &s, &d, &v);
    ASSERT_NEAR(d, 0.0, 1e-9);
    lcp_predict_at(&p, 0.5, &s, &d, &v);
    assert_true(d > -2.5 && d < 0.0); /* moving toward the host lane */
    /* A braking vehicle stops and never reverses. */
    o.behaviour = LCP_OBJ_KEEP;
    o.rel_vs_mps = -20.0; /* 5 m/s */
    o.accel_mps2 = -5.0;
    lcp_predict_fit(pred_cfg(), &o, NULL, 25.0, 0.0, 0.0, 0.0, 3.5, &p);
    lcp_predict_at(&p, 8.0, &s, &d, &v);
    ASSERT_NEAR(v, 0.0, 1e-12);
    ASSERT_NEAR(s, 30.0 + 2.5, 1e-9); /* v^2 / 2a = 25 / 10 */
}

/* The lane-aligned extent of a turned box, against hand-computed values (4.5 x 1.8 m):
 * 0 rad the box itself, +-pi/6 L cos + W sin = 3.8971 + 0.9 and W cos + L sin =
 * 1.5588 + 2.25, pi/2 the two swapped; and the prediction carries the extent. */
static void test_object_extent(void **state)
{
    (void)state;
    lcp_object_t o;
    memset(&o, 0, sizeof o);
    o.length_m = 4.5;
    o.width_m = 1.8;
    static const struct {
        double heading, length, width;
    } k[] = {
        {0.0, 4.5, 1.8},
        {0.5235987755982988, 4.797114317029974, 3.808845726811990},
        {-0.5235987755982988, 4.797114317029974, 3.808845726811990},
        {1.5707963267948966, 1.8, 4.5},
    };
    for (unsigned i = 0; i < sizeof k / sizeof k[0]; ++i) {
        o.heading_rad = (lcp_real_t)k[i].heading;
        lcp_real_t len;
        lcp_real_t wid;
        lcp_object_extent(&o, &len, &wid);
        ASSERT_NEAR(len, k[i].length, 1e-5);
        ASSERT_NEAR(wid, k[i].width, 1e-5);
        lcp_prediction_t p;
        o.rel_s_m = 20.0;
        lcp_predict_fit(pred_cfg(), &o, NULL, 25.0, 0.0, 0.0, 0.0, 3.5, &p);
        ASSERT_NEAR(p.length_m, k[i].length, 1e-5);
        ASSERT_NEAR(p.width_m, k[i].width, 1e-5);
    }
}

/* The fit's weights are the configuration's: a heavier "now" pulls the fitted curve at
 * the object onto its measured position, a heavier history onto the past samples. */
static void test_fit_weights_from_config(void **state)
{
    (void)state;
    lcp_object_t o = {0};
    o.rel_s_m = 30.0;
    o.rel_d_m = 0.6; /* off its lane's centre now, the history says it was at 0 */
    o.length_m = 4.5;
    o.width_m = 1.8;
    lcp_track_t t;
    memset(&t, 0, sizeof t);
    for (unsigned k = 0; k < 11; ++k) {
        t.hist[k].s_m = 5.0 + 2.5 * k;
        t.hist[k].d_m = 0.0;
    }
    t.count = 11;
    t.head = 10;
    t.used = 1;
    lcp_config_t c;
    lcp_config_default(&c);
    lcp_prediction_t p;
    assert_int_equal(lcp_predict_fit(&c, &o, &t, 25.0, 0.0, 0.0, 0.0, 3.5, &p), LCP_OK);
    double d_default = lcp_poly_eval(&p.d_of_s, 0.0);
    c.pred_w_now = 1000.0;
    assert_int_equal(lcp_predict_fit(&c, &o, &t, 25.0, 0.0, 0.0, 0.0, 3.5, &p), LCP_OK);
    double d_now = lcp_poly_eval(&p.d_of_s, 0.0);
    c.pred_w_now = 0.01;
    c.pred_w_history = 1000.0;
    assert_int_equal(lcp_predict_fit(&c, &o, &t, 25.0, 0.0, 0.0, 0.0, 3.5, &p), LCP_OK);
    double d_hist = lcp_poly_eval(&p.d_of_s, 0.0);
    assert_true(d_hist < d_default && d_default < d_now);
    ASSERT_NEAR(d_now, 0.6, 0.01);
    ASSERT_NEAR(d_hist, 0.0, 0.05);
}

/* lcp_predict_lon_at, lcp_predict_d_of_s, lcp_predict_samples and lcp_host_traj_d_at are the planner's shortcuts for checks that
 * need only part of lcp_predict_at / lcp_host_traj_at: the same bits of what they give,
 * for a vehicle that speeds up, keeps its speed and brakes to a stop, before, at and after
 * the end of its acceleration and of the host's manoeuvre. */
static void test_partial_evaluations_give_the_same_bits(void **state)
{
    (void)state;
    const double accel[] = {1.5, 0.0, -4.0, -0.5};
    const double times[] = {0.0, 0.7, 2.0, 3.3, 9.0};
    unsigned stopped = 0;
    unsigned beyond = 0;
    for (unsigned i = 0; i < sizeof accel / sizeof accel[0]; ++i) {
        lcp_prediction_t p;
        memset(&p, 0, sizeof p);
        p.s0_m = -12.5;
        p.s_poly0_m = -12.5;
        p.v0_mps = 7.3;
        p.a_mps2 = accel[i];
        p.d_of_s.n = 2;
        p.d_of_s.c[0] = 3.4;
        p.d_of_s.c[1] = 0.01;
        p.s_span_m = 40.0;
        p.d_end_m = 3.5;
        for (unsigned k = 0; k < sizeof times / sizeof times[0]; ++k) {
            double s, d, v, s2 = -1.0, v2 = -1.0;
            lcp_predict_at(&p, times[k], &s, &d, &v);
            lcp_predict_lon_at(&p, times[k], &s2, &v2);
            assert_memory_equal(&s, &s2, sizeof s);
            assert_memory_equal(&v, &v2, sizeof v);
            double d2 = lcp_predict_d_of_s(&p, s2);
            assert_memory_equal(&d, &d2, sizeof d);
            beyond += s2 - p.s_poly0_m > p.s_span_m;
            stopped += v == 0.0;
        }
    }
    assert_true(stopped >= 2u); /* the braking one stopped: that branch was compared too */
    for (unsigned i = 0; i < sizeof accel / sizeof accel[0]; ++i) {
        lcp_prediction_t p;
        memset(&p, 0, sizeof p);
        p.s0_m = 30.0;
        p.s_poly0_m = 29.0;
        p.v0_mps = 6.1;
        p.a_mps2 = accel[i];
        p.d_of_s.n = 4;
        p.d_of_s.c[0] = -3.3;
        p.d_of_s.c[1] = -0.02;
        p.d_of_s.c[2] = 1e-3;
        p.d_of_s.c[3] = -2e-5;
        p.s_span_m = 25.0;
        p.d_end_m = -3.5;
        float ss[40], dd[40];
        lcp_predict_samples(&p, 0.25, 40u, ss, dd);
        for (unsigned k = 0; k < 40u; ++k) {
            double s, d, v;
            lcp_predict_at(&p, 0.25 * (double)k, &s, &d, &v);
            float fs = (float)s, fd = (float)d;
            assert_memory_equal(&fs, &ss[k], sizeof fs);
            assert_memory_equal(&fd, &dd[k], sizeof fd);
        }
    }
    assert_true(beyond >= 2u);  /* and d beyond the fit's span (the lane centre) */
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    assert_int_equal(lcp_quintic(0.0, 0.1, 0.0, 3.5, 0.0, 0.0, 4.0, &h.lat), LCP_OK);
    assert_int_equal(lcp_quartic_lon(25.0, 0.3, 26.0, 0.0, 4.0, &h.lon), LCP_OK);
    h.lat_T_s = 4.0;
    h.lon_T_s = 4.0;
    for (unsigned k = 0; k <= 12; ++k) {
        double t = 0.5 * k, hs, hd, hv, hvd;
        lcp_host_traj_at(&h, t, &hs, &hd, &hv, &hvd);
        double d = lcp_host_traj_d_at(&h, t);
        assert_memory_equal(&d, &hd, sizeof d);
    }
    /* lcp_host_traj_pos_at: s and d, before and after each part's end, for the planners'
     * quartic and quintic (written out) and for other degrees (a line, a constant). */
    for (unsigned shape = 0; shape < 2u; ++shape) {
        lcp_host_traj_t g = h;
        if (shape == 1u) {
            memset(&g.lon, 0, sizeof g.lon);
            g.lon.n = 2;
            g.lon.c[1] = 24.5;
            memset(&g.lat, 0, sizeof g.lat);
            g.lat.n = 1;
            g.lat.c[0] = -0.7;
            g.lon_T_s = 2.5;
            g.lat_T_s = 0.0;
        }
        lcp_host_end_t e;
        lcp_host_traj_end(&g, &e);
        for (unsigned k = 0; k <= 25; ++k) {
            double t = 0.3 * k, hs, hd, hv, hvd, s2 = -1.0, d2 = -1.0;
            lcp_host_traj_at(&g, t, &hs, &hd, &hv, &hvd);
            lcp_host_traj_pos_at(&g, &e, t, &s2, &d2);
            assert_memory_equal(&s2, &hs, sizeof hs);
            assert_memory_equal(&d2, &hd, sizeof hd);
        }
    }
    ASSERT_NEAR(lcp_host_traj_d_at(&h, 6.0), 3.5, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_recovers_cubic_from_noise),
        cmocka_unit_test(test_keeping_vehicle_converges_to_its_lane),
        cmocka_unit_test(test_changing_vehicle_goes_to_target_lane),
        cmocka_unit_test(test_object_extent),
        cmocka_unit_test(test_fit_weights_from_config),
        cmocka_unit_test(test_partial_evaluations_give_the_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
