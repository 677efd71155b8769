/* SPDX-License-Identifier: Apache-2.0 */
/* The math room at its edges, against closed forms: polynomial sums of unequal length,
 * the integral of a square whose product does not fit the buffer, ranges of constants,
 * quadratics and cubics with a root at zero, and the weighted least-squares fit with bad
 * arguments, a rank-deficient system, zero weights and exact data. */
#include "test_util.h"

#include <string.h>

#include "private_api.h"

static lcp_poly_t poly(unsigned n, const double *c)
{
    lcp_poly_t p;
    memset(&p, 0, sizeof p);
    p.n = n;
    for (unsigned i = 0; i < n; ++i) {
        p.c[i] = (lcp_real_t)c[i];
    }
    return p;
}

static void test_axpy_unequal_lengths(void **state)
{
    (void)state;
    const double ca[] = {1, 2, 3, 4};
    const double cb[] = {10, 20};
    lcp_poly_t a = poly(4, ca), b = poly(2, cb), r;
    lcp_poly_axpy(&a, LCP_R(0.5), &b, &r); /* (1 + 5) + (2 + 10) t + 3 t^2 + 4 t^3 */
    assert_int_equal(r.n, 4);
    ASSERT_NEAR(r.c[0], 6, 1e-12);
    ASSERT_NEAR(r.c[1], 12, 1e-12);
    ASSERT_NEAR(r.c[2], 3, 1e-12);
    ASSERT_NEAR(r.c[3], 4, 1e-12);
    lcp_poly_axpy(&b, LCP_R(-2.0), &a, &r); /* b - 2a */
    assert_int_equal(r.n, 4);
    ASSERT_NEAR(r.c[0], 8, 1e-12);
    ASSERT_NEAR(r.c[1], 16, 1e-12);
    ASSERT_NEAR(r.c[2], -6, 1e-12);
    ASSERT_NEAR(r.c[3], -8, 1e-12);
}

static void test_integral_sq_beyond_the_product_buffer(void **state)
{
    (void)state;
    /* p = t^7 (8 coefficients): p^2 = t^14 needs 15 > LCP_POLY_MAX_COEF coefficients;
     * integral over [0, T] of t^14 = T^15 / 15 */
    double c[8] = {0};
    c[7] = 1;
    lcp_poly_t p = poly(8, c), sq;
    assert_int_equal(lcp_poly_mul(&p, &p, &sq), LCP_ERR_RANGE);
    ASSERT_NEAR(lcp_poly_integral_sq(&p, LCP_R(1.2)), pow(1.2, 15) / 15.0, 1e-9);
    /* 1 + t^7: integral of 1 + 2 t^7 + t^14 = T + T^8 / 4 + T^15 / 15 */
    c[0] = 1;
    p = poly(8, c);
    ASSERT_NEAR(lcp_poly_integral_sq(&p, LCP_R(1.1)), 1.1 + pow(1.1, 8) / 4.0 + pow(1.1, 15) / 15.0, 1e-9);
    /* a product that fits exactly: 6 + 6 - 1 = 11 coefficients */
    double c6[6] = {0, 0, 0, 0, 0, 1};
    lcp_poly_t q = poly(6, c6);
    assert_int_equal(lcp_poly_mul(&q, &q, &sq), LCP_OK);
    assert_int_equal(sq.n, 11);
    ASSERT_NEAR(sq.c[10], 1, 0);
}

static void test_range_edges(void **state)
{
    (void)state;
    lcp_real_t mn, mx;
    lcp_poly_t empty;
    memset(&empty, 0, sizeof empty); /* n = 0: the zero polynomial */
    assert_int_equal(lcp_poly_range(&empty, 0, 1, &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, 0, 0);
    ASSERT_NEAR(mx, 0, 0);
    const double k[] = {2.5, 0, 0, 0};
    lcp_poly_t p = poly(4, k); /* trailing zeros: degree 0 */
    assert_int_equal(lcp_poly_range(&p, -1, 3, &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, 2.5, 0);
    ASSERT_NEAR(mx, 2.5, 0);
    /* t^3 - 3 t: stationary at -1 (max 2) and +1 (min -2); b = 0 gives q = -sqrt(disc)/2 */
    const double cub[] = {0, -3, 0, 1};
    p = poly(4, cub);
    assert_int_equal(lcp_poly_range(&p, -1.5, 1.5, &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, -2, 1e-12);
    ASSERT_NEAR(mx, 2, 1e-12);
    /* t^3 + t^2 (c1 = 0): derivative 3 t^2 + 2 t, roots 0 and -2/3; q = 0 for one of them.
     * On [-1, 0.5]: p(-1) = 0, p(-2/3) = 4/27, p(0) = 0, p(0.5) = 0.375 */
    const double c0[] = {0, 0, 1, 1};
    p = poly(4, c0);
    assert_int_equal(lcp_poly_range(&p, -1, 0.5, &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, 0, 1e-12);
    ASSERT_NEAR(mx, 0.375, 1e-12);
    assert_int_equal(lcp_poly_range(&p, -0.9, -0.1, &mn, &mx), LCP_OK); /* p(-0.9) = 0.081, p(-0.1) = 0.009 */
    ASSERT_NEAR(mx, 4.0 / 27.0, 1e-12);
    ASSERT_NEAR(mn, 0.009, 1e-12);
    /* degree 4 is refused */
    const double q4[] = {0, 0, 0, 0, 1};
    p = poly(5, q4);
    assert_int_equal(lcp_poly_range(&p, 0, 1, &mn, &mx), LCP_ERR_RANGE);
}

static void test_lsq_bad_arguments(void **state)
{
    (void)state;
    lcp_real_t x[4] = {0, 1, 2, 3}, y[4] = {1, 3, 5, 7}, w[4] = {1, 1, 1, 1}, c[LCP_PRED_DEGREE + 1];
    assert_int_equal(lcp_lsq_poly_fit(NULL, y, w, 4, 1, c), LCP_ERR_NULL);
    assert_int_equal(lcp_lsq_poly_fit(x, NULL, w, 4, 1, c), LCP_ERR_NULL);
    assert_int_equal(lcp_lsq_poly_fit(x, y, NULL, 4, 1, c), LCP_ERR_NULL);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 1, NULL), LCP_ERR_NULL);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 0, 1, c), LCP_ERR_RANGE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, LCP_PRED_ROWS + 1, 1, c), LCP_ERR_RANGE);
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, LCP_PRED_DEGREE + 1, c), LCP_ERR_RANGE);
    for (int which = 0; which < 4; ++which) {
        lcp_real_t xx[4], yy[4], ww[4];
        memcpy(xx, x, sizeof x);
        memcpy(yy, y, sizeof y);
        memcpy(ww, w, sizeof w);
        switch (which) {
        case 0: xx[2] = (lcp_real_t)NAN; break;
        case 1: yy[3] = (lcp_real_t)INFINITY; break;
        case 2: ww[1] = (lcp_real_t)NAN; break;
        default: ww[0] = LCP_R(-0.1); break;
        }
        assert_int_equal(lcp_lsq_poly_fit(xx, yy, ww, 4, 1, c), LCP_ERR_NOT_FINITE);
    }
    /* a weight of exactly 0 is allowed: that row does not count */
    y[3] = 100;
    w[3] = 0;
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 4, 1, c), LCP_OK);
    ASSERT_NEAR(c[0], 1, 1e-9);
    ASSERT_NEAR(c[1], 2, 1e-9);
    ASSERT_NEAR(c[2], 0, 0);
    ASSERT_NEAR(c[3], 0, 0);
}

static void test_lsq_exact_and_rank_deficient(void **state)
{
    (void)state;
    /* exact cubic through 6 points: y = 1 - 2x + 0.5x^2 + 0.25x^3 */
    lcp_real_t x[6], y[6], w[6], c[LCP_PRED_DEGREE + 1];
    for (int i = 0; i < 6; ++i) {
        double xi = -1.0 + 0.5 * i;
        x[i] = (lcp_real_t)xi;
        y[i] = (lcp_real_t)(1 - 2 * xi + 0.5 * xi * xi + 0.25 * xi * xi * xi);
        w[i] = (lcp_real_t)(1 + i);
    }
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 6, 3, c), LCP_OK);
    ASSERT_NEAR(c[0], 1, 1e-5);
    ASSERT_NEAR(c[1], -2, 1e-5);
    ASSERT_NEAR(c[2], 0.5, 1e-5);
    ASSERT_NEAR(c[3], 0.25, 1e-5);
    /* weighted mean (degree 0): sum w y / sum w */
    double sw = 0, swy = 0;
    for (int i = 0; i < 6; ++i) {
        sw += (double)w[i];
        swy += (double)w[i] * (double)y[i];
    }
    assert_int_equal(lcp_lsq_poly_fit(x, y, w, 6, 0, c), LCP_OK);
    ASSERT_NEAR(c[0], swy / sw, 1e-5);
    ASSERT_NEAR(c[1], 0, 0);
    /* one distinct abscissa: only the constant is determined, the slope column's pivot
     * is zero and its coefficient 0; the constant is the weighted mean of y */
    lcp_real_t xs[3] = {2, 2, 2}, ys[3] = {1, 2, 6}, ws[3] = {1, 1, 2};
    assert_int_equal(lcp_lsq_poly_fit(xs, ys, ws, 3, 1, c), LCP_OK);
    ASSERT_NEAR(c[0] + 2 * c[1], (1 + 2 + 12) / 4.0, 1e-5);
    /* every weight zero: nothing determined, all coefficients 0 */
    lcp_real_t wz[3] = {0, 0, 0};
    assert_int_equal(lcp_lsq_poly_fit(xs, ys, wz, 3, 2, c), LCP_OK);
    for (int k = 0; k <= LCP_PRED_DEGREE; ++k) {
        ASSERT_NEAR(c[k], 0, 0);
    }
    /* an overflowing solution is refused, not returned */
    lcp_real_t xb[2] = {0, (lcp_real_t)1e-30}, yb[2] = {0, (lcp_real_t)1e30}, wb[2] = {1, 1};
    lcp_err_t e = lcp_lsq_poly_fit(xb, yb, wb, 2, 1, c);
    if (e == LCP_OK) {
        for (int k = 0; k <= LCP_PRED_DEGREE; ++k) {
            assert_true(isfinite((double)c[k]));
        }
    } else {
        assert_int_equal(e, LCP_ERR_NOT_FINITE);
    }
}

static void test_names_out_of_range(void **state)
{
    (void)state;
    assert_string_equal(lcp_pattern_row_name(0), "bias");
    assert_string_equal(lcp_pattern_row_name(LCP_PATTERN_ROWS), "?");
    assert_string_equal(lcp_pattern_row_name(LCP_PATTERN_ROWS - 1u + 100u), "?");
    assert_string_equal(lcp_veto_name(LCP_VETO_NONE), "none");
    assert_non_null(lcp_veto_name((lcp_veto_t)(LCP_VETO_COUNT_ - 1)));
    assert_string_equal(lcp_veto_name((lcp_veto_t)LCP_VETO_COUNT_), "?");
}

/* lcp_fmin / lcp_fmax against the C library's fmin / fmax, bit for bit: ordinary values
 * both ways round, equal values and signed zeros (y comes back), a NaN on either side
 * (the other comes back), infinities. */
static void test_fmin_fmax_are_the_c_librarys(void **state)
{
    (void)state;
    const lcp_real_t v[] = {LCP_R(1.5), -LCP_R(2.0), LCP_R(0.0), -LCP_R(0.0), LCP_REAL_INF, -LCP_REAL_INF, LCP_R(1.5)};
    for (unsigned i = 0; i < sizeof v / sizeof v[0]; ++i) {
        for (unsigned j = 0; j < sizeof v / sizeof v[0]; ++j) {
#if LCP_REAL_FLOAT
            lcp_real_t want_min = fminf(v[i], v[j]), want_max = fmaxf(v[i], v[j]);
#else
            lcp_real_t want_min = fmin(v[i], v[j]), want_max = fmax(v[i], v[j]);
#endif
            lcp_real_t got_min = lcp_fmin(v[i], v[j]), got_max = lcp_fmax(v[i], v[j]);
            assert_memory_equal(&got_min, &want_min, sizeof got_min);
            assert_memory_equal(&got_max, &want_max, sizeof got_max);
        }
        lcp_real_t nan = (lcp_real_t)NAN;
        assert_memory_equal(&(lcp_real_t){lcp_fmin(nan, v[i])}, &v[i], sizeof v[i]);
        assert_memory_equal(&(lcp_real_t){lcp_fmin(v[i], nan)}, &v[i], sizeof v[i]);
        assert_memory_equal(&(lcp_real_t){lcp_fmax(nan, v[i])}, &v[i], sizeof v[i]);
        assert_memory_equal(&(lcp_real_t){lcp_fmax(v[i], nan)}, &v[i], sizeof v[i]);
    }
    assert_true(isnan(lcp_fmin((lcp_real_t)NAN, (lcp_real_t)NAN)) && isnan(lcp_fmax((lcp_real_t)NAN, (lcp_real_t)NAN)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axpy_unequal_lengths),
        cmocka_unit_test(test_integral_sq_beyond_the_product_buffer),
        cmocka_unit_test(test_range_edges),
        cmocka_unit_test(test_lsq_bad_arguments),
        cmocka_unit_test(test_lsq_exact_and_rank_deficient),
        cmocka_unit_test(test_names_out_of_range),
        cmocka_unit_test(test_fmin_fmax_are_the_c_librarys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
