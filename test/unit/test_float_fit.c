/* SPDX-License-Identifier: Apache-2.0 */
/* The prediction fit's conditioning in single precision (built with LCP_REAL_FLOAT=1
 * from the core's sources, test/CMakeLists.txt): the float fit of the rows the
 * prediction builds (abscissae centred on the object and scaled by 50 m) against a
 * long-double reference by the normal equations (another method, another precision),
 * the same rows uncentred (why the centring is there), and whole predictions of far,
 * fast and lane-changing neighbours. */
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

#if !LCP_REAL_FLOAT
#error "test_float_fit is the float build's test"
#endif

/* Weighted least squares by the normal equations in long double (Gauss-Jordan on a
 * 4 x 4 system): the reference. */
static void ref_fit(const long double *x, const long double *y, const long double *w, unsigned n, long double c[4])
{
    long double a[4][5];
    memset(a, 0, sizeof a);
    for (unsigned i = 0; i < n; ++i) {
        long double p[4] = {1.0L, x[i], x[i] * x[i], x[i] * x[i] * x[i]};
        for (unsigned r = 0; r < 4; ++r) {
            for (unsigned k = 0; k < 4; ++k) a[r][k] += w[i] * p[r] * p[k];
            a[r][4] += w[i] * p[r] * y[i];
        }
    }
    for (unsigned r = 0; r < 4; ++r) {
        for (unsigned q = 0; q < 4; ++q) {
            if (q == r) continue;
            long double f = a[q][r] / a[r][r];
            for (unsigned k = r; k < 5; ++k) a[q][k] -= f * a[r][k];
        }
    }
    for (unsigned r = 0; r < 4; ++r) c[r] = a[r][4] / a[r][r];
}

static long double eval3(const long double c[4], long double x)
{
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

/* Rows as lcp_predict_fit builds them for an object at s0 (m ahead of the host) moving
 * at v (m/s), drifting laterally by drift_mps from d0 toward d_end: the current point
 * (weight 10), LCP_HISTORY_LEN history points 0.1 s apart (weight 1), three lane-centre anchors at
 * max(10 + 5k, v (2 + k)) m (weight 3). offset_m = s0 and scale_m = 50 are the fit's
 * own abscissa transform; offset 0 and scale 1 is the raw metre abscissa. */
static unsigned rows(double s0, double v, double d0, double drift_mps, double d_end, double offset_m, double scale_m,
                     long double *x, long double *y, long double *w)
{
    unsigned n = 0;
    x[n] = (long double)((s0 - offset_m) / scale_m);
    y[n] = d0;
    w[n++] = 10.0L;
    for (unsigned k = 1; k <= LCP_HISTORY_LEN; ++k) {
        double t = -0.1 * k;
        x[n] = (long double)((s0 + v * t - offset_m) / scale_m);
        y[n] = d0 + drift_mps * t;
        w[n++] = 1.0L;
    }
    for (unsigned k = 0; k < LCP_PRED_ANCHORS; ++k) {
        double ds = fmax(10.0 + 5.0 * k, v * (2.0 + k));
        x[n] = (long double)((s0 + ds - offset_m) / scale_m);
        y[n] = d_end;
        w[n++] = 3.0L;
    }
    return n;
}

/* Largest |float fit - reference| of d over the fitted span, in metres. */
static double float_fit_error(double s0, double v, double d0, double drift, double d_end, double offset_m,
                              double scale_m)
{
    long double x[LCP_PRED_ROWS], y[LCP_PRED_ROWS], w[LCP_PRED_ROWS], c_ref[4];
    unsigned n = rows(s0, v, d0, drift, d_end, offset_m, scale_m, x, y, w);
    assert_true(n <= LCP_PRED_ROWS);
    ref_fit(x, y, w, n, c_ref);
    lcp_real_t xf[LCP_PRED_ROWS], yf[LCP_PRED_ROWS], wf[LCP_PRED_ROWS], c[4];
    for (unsigned i = 0; i < n; ++i) {
        xf[i] = (lcp_real_t)x[i];
        yf[i] = (lcp_real_t)y[i];
        wf[i] = (lcp_real_t)w[i];
    }
    assert_int_equal(lcp_lsq_poly_fit(xf, yf, wf, n, 3, c), LCP_OK);
    const long double cf[4] = {c[0], c[1], c[2], c[3]};
    double worst = 0.0;
    for (unsigned i = 0; i < n; ++i) {
        double e = fabs((double)(eval3(cf, x[i]) - eval3(c_ref, x[i])));
        worst = e > worst ? e : worst;
    }
    return worst;
}

static void test_centred_scaled_fit_is_accurate_in_float(void **state)
{
    (void)state;
    /* Near and far, slow and fast, keeping and changing lanes, either side. */
    const double cases[][5] = {
        {20.0, 25.0, -3.1, 0.0, -3.5}, {150.0, 36.0, -3.5, 0.0, -3.5}, {-80.0, 30.0, 0.0, 0.4, 3.5},
        {190.0, 40.0, 2.0, -0.8, 0.0}, {5.0, 5.0, 1.0, 1.0, 3.5},      {-190.0, 20.0, -1.5, 0.6, 0.0},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const double *k = cases[i];
        double e = float_fit_error(k[0], k[1], k[2], k[3], k[4], k[0], 50.0);
        if (!(e <= 2e-3)) fail_msg("case %u: float fit %.3g m from the reference", i, e);
    }
}

static void test_uncentred_metres_lose_float_precision(void **state)
{
    (void)state;
    /* The same far object with the raw abscissa (metres from the host, 150..260 m):
     * the cubic's columns span 10^7 and float's 24 bits no longer hold the fit. This is
     * why lcp_predict_fit centres on the object and scales by 50 m. */
    double centred = float_fit_error(150.0, 36.0, -3.5, 0.3, 0.0, 150.0, 50.0);
    double raw = float_fit_error(150.0, 36.0, -3.5, 0.3, 0.0, 0.0, 1.0);
    assert_true(centred <= 2e-3);
    if (!(raw > 10.0 * centred && raw > 1e-2)) fail_msg("raw %.3g m vs centred %.3g m", raw, centred);
}

static void test_far_lane_changer_predicted_in_float(void **state)
{
    (void)state;
    /* 170 m ahead, 8 m/s faster, halfway into the host lane from the left. */
    lcp_object_t o;
    memset(&o, 0, sizeof o);
    o.rel_s_m = 170.0f;
    o.rel_d_m = 1.75f;
    o.rel_vs_mps = 8.0f;
    o.length_m = 4.5f;
    o.width_m = 1.8f;
    o.behaviour = LCP_OBJ_CHANGE_RIGHT;
    lcp_track_t t;
    memset(&t, 0, sizeof t);
    const uint8_t last = LCP_HISTORY_LEN - 1u; /* the last 1.1 s: 3.0 -> 1.75 m at 33 m/s */
    for (unsigned k = 0; k <= last; ++k) {
        t.hist[k].s_m = 170.0f - 33.0f * 0.1f * (float)(last - k);
        t.hist[k].d_m = 3.0f - 1.25f * (float)k / (float)last;
    }
    t.count = LCP_HISTORY_LEN;
    t.head = last;
    t.used = 1;
    lcp_prediction_t p;
    assert_int_equal(lcp_predict_fit(pred_cfg(), &o, &t, 25.0f, 0.0f, 0.0f, 0.0f, 3.5f, &p), LCP_OK);
    lcp_real_t s, d, v;
    lcp_predict_at(&p, 0.0f, &s, &d, &v);
    ASSERT_NEAR(d, 1.75, 0.05); /* starts where it is (weight 10 on the current point) */
    lcp_predict_at(&p, 6.0f, &s, &d, &v);
    ASSERT_NEAR(s, 170.0 + 33.0 * 6.0, 1e-3);
    ASSERT_NEAR(d, 0.0, 1e-5); /* ends on the host lane's centre */
    /* Along the fitted span, the float prediction is the long-double fit of the rows
     * the prediction documents: now (weight 10), the history (1), the anchors (3). */
    long double x[LCP_PRED_ROWS], y[LCP_PRED_ROWS], w[LCP_PRED_ROWS], c_ref[4];
    unsigned n = 0;
    x[n] = 0.0L;
    y[n] = 1.75L;
    w[n++] = 10.0L;
    for (unsigned k = 0; k <= last; ++k) {
        x[n] = ((long double)t.hist[k].s_m - 170.0L) / 50.0L;
        y[n] = (long double)t.hist[k].d_m;
        w[n++] = 1.0L;
    }
    for (unsigned k = 0; k < LCP_PRED_ANCHORS; ++k) {
        x[n] = 33.0L * (2.0L + (long double)k) / 50.0L;
        y[n] = 0.0L;
        w[n++] = 3.0L;
    }
    ref_fit(x, y, w, n, c_ref);
    for (unsigned k = 0; k <= 40; ++k) {
        lcp_predict_at(&p, 0.1f * (lcp_real_t)k, &s, &d, &v);
        long double xs = ((long double)s - 170.0L) / 50.0L;
        ASSERT_NEAR(d, (double)eval3(c_ref, xs), 2e-3);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centred_scaled_fit_is_accurate_in_float),
        cmocka_unit_test(test_uncentred_metres_lose_float_precision),
        cmocka_unit_test(test_far_lane_changer_predicted_in_float),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
