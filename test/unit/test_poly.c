/* SPDX-License-Identifier: Apache-2.0 */
/* Polynomials: boundary conditions, exact ranges and closed-form integrals. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"

/* Composite Simpson on [0, T] of p(t)^2, n even: an independent reference. */
static double simpson_sq(const lcp_poly_t *p, double T, unsigned n)
{
    double h = T / n, acc = 0.0;
    for (unsigned k = 0; k <= n; ++k) {
        double y = lcp_poly_eval(p, h * k);
        acc += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * y * y;
    }
    return acc * h / 3.0;
}

static void test_quartic_boundaries(void **state)
{
    (void)state;
    const double v0s[] = {0.0, 12.5, 30.0}, a0s[] = {-2.0, 0.0, 1.5}, vTs[] = {5.0, 25.0}, Ts[] = {0.5, 3.0, 8.0};
    for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j)
            for (unsigned k = 0; k < 2; ++k)
                for (unsigned m = 0; m < 3; ++m) {
                    lcp_poly_t s, v, a;
                    assert_int_equal(lcp_quartic_lon(v0s[i], a0s[j], vTs[k], 0.3, Ts[m], &s), LCP_OK);
                    lcp_poly_deriv(&s, &v);
                    lcp_poly_deriv(&v, &a);
                    ASSERT_NEAR(lcp_poly_eval(&s, 0.0), 0.0, 1e-12);
                    ASSERT_NEAR(lcp_poly_eval(&v, 0.0), v0s[i], 1e-9);
                    ASSERT_NEAR(lcp_poly_eval(&a, 0.0), a0s[j], 1e-9);
                    ASSERT_NEAR(lcp_poly_eval(&v, Ts[m]), vTs[k], 1e-9);
                    ASSERT_NEAR(lcp_poly_eval(&a, Ts[m]), 0.3, 1e-9);
                }
    lcp_poly_t s;
    assert_int_equal(lcp_quartic_lon(1, 0, 2, 0, 0.0, &s), LCP_ERR_SINGULAR);
}

static void test_quintic_boundaries(void **state)
{
    (void)state;
    const double Ts[] = {1.0, 4.0, 7.5};
    for (unsigned m = 0; m < 3; ++m) {
        lcp_poly_t d, v, a;
        double T = Ts[m];
        assert_int_equal(lcp_quintic(0.3, -0.2, 0.1, 3.5, 0.05, -0.02, T, &d), LCP_OK);
        lcp_poly_deriv(&d, &v);
        lcp_poly_deriv(&v, &a);
        ASSERT_NEAR(lcp_poly_eval(&d, 0), 0.3, 1e-12);
        ASSERT_NEAR(lcp_poly_eval(&v, 0), -0.2, 1e-12);
        ASSERT_NEAR(lcp_poly_eval(&a, 0), 0.1, 1e-12);
        ASSERT_NEAR(lcp_poly_eval(&d, T), 3.5, 1e-9);
        ASSERT_NEAR(lcp_poly_eval(&v, T), 0.05, 1e-9);
        ASSERT_NEAR(lcp_poly_eval(&a, T), -0.02, 1e-9);
    }
    /* Rest-to-rest quintic: the textbook 10u^3 - 15u^4 + 6u^5 shape, peak speed 15/8 h/T. */
    lcp_poly_t d, v;
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 5.0, &d);
    lcp_poly_deriv(&d, &v);
    ASSERT_NEAR(lcp_poly_eval(&d, 2.5), 1.75, 1e-12);
    ASSERT_NEAR(lcp_poly_eval(&v, 2.5), 15.0 / 8.0 * 3.5 / 5.0, 1e-12);
}

static void test_integral_sq_matches_quadrature(void **state)
{
    (void)state;
    uint32_t seed = 7;
    for (unsigned trial = 0; trial < 50; ++trial) {
        lcp_poly_t p = {{0}, 5};
        for (unsigned k = 0; k < 5; ++k) {
            p.c[k] = (test_rand(&seed) - 0.5) * 4.0 / (k + 1.0);
        }
        double T = 0.5 + 7.5 * test_rand(&seed);
        double exact = lcp_poly_integral_sq(&p, T);
        double ref = simpson_sq(&p, T, 4000);
        ASSERT_NEAR(exact, ref, 1e-7 * fmax(1.0, fabs(ref)));
    }
    /* Closed form by hand: integral of (1 + t)^2 on [0, 2] = ((3)^3 - 1) / 3 = 26/3. */
    lcp_poly_t q = {{1, 1}, 2};
    ASSERT_NEAR(lcp_poly_integral_sq(&q, 2.0), 26.0 / 3.0, 1e-12);
}

/* The fused integral of the square gives the bits of its definition: the product
 * (lcp_poly_mul) integrated (lcp_poly_integral over [0, T]), for every degree whose
 * square fits the product buffer, with zero, negative-zero and large coefficients. */
static void test_integral_sq_bits_of_product_and_integral(void **state)
{
    (void)state;
    uint32_t seed = 29;
    for (unsigned trial = 0; trial < 600; ++trial) {
        lcp_poly_t p = {{0}, 1u + trial % 6u};
        for (unsigned k = 0; k < p.n; ++k) {
            double u = test_rand(&seed);
            p.c[k] = u < 0.1 ? 0.0 : (u < 0.2 ? -0.0 : (test_rand(&seed) - 0.5) * pow(10.0, 6.0 * test_rand(&seed) - 3.0));
        }
        double T = trial % 50u == 0u ? 0.0 : 0.1 + 9.9 * test_rand(&seed);
        lcp_poly_t sq;
        assert_int_equal(lcp_poly_mul(&p, &p, &sq), LCP_OK);
        lcp_real_t want = lcp_poly_integral(&sq, 0.0, T);
        lcp_real_t got = lcp_poly_integral_sq(&p, T);
        assert_memory_equal(&got, &want, sizeof got);
    }
}

static void test_range_exact(void **state)
{
    (void)state;
    /* p = t^3 - 3t: min -2 at t=1, max 2 at t=-1 (on [-2, 2], also -2/2 at the ends). */
    lcp_poly_t p = {{0, -3, 0, 1}, 4};
    double mn, mx;
    assert_int_equal(lcp_poly_range(&p, -1.5, 1.5, &mn, &mx), LCP_OK);
    ASSERT_NEAR(mn, -2.0, 1e-12);
    ASSERT_NEAR(mx, 2.0, 1e-12);
    /* Against dense sampling on random cubics. */
    uint32_t seed = 11;
    for (unsigned trial = 0; trial < 100; ++trial) {
        lcp_poly_t c = {{0}, 4};
        for (unsigned k = 0; k < 4; ++k) c.c[k] = test_rand(&seed) * 2.0 - 1.0;
        double smn = 1e9, smx = -1e9;
        for (unsigned k = 0; k <= 20000; ++k) {
            double y = lcp_poly_eval(&c, 3.0 * k / 20000.0);
            smn = fmin(smn, y);
            smx = fmax(smx, y);
        }
        assert_int_equal(lcp_poly_range(&c, 0.0, 3.0, &mn, &mx), LCP_OK);
        ASSERT_NEAR(mn, smn, 1e-6);
        ASSERT_NEAR(mx, smx, 1e-6);
    }
    lcp_poly_t quartic = {{0, 0, 0, 0, 1}, 5};
    assert_int_equal(lcp_poly_range(&quartic, 0, 1, &mn, &mx), LCP_ERR_RANGE);
}

static void test_shift_and_mul(void **state)
{
    (void)state;
    lcp_poly_t p = {{1, -2, 0.5, 0.25, -0.1, 0.01}, 6}, q;
    lcp_poly_shift(&p, 1.7, &q);
    for (double tau = 0; tau < 3; tau += 0.37) {
        ASSERT_NEAR(lcp_poly_eval(&q, tau), lcp_poly_eval(&p, 1.7 + tau), 1e-10);
    }
    lcp_poly_t r;
    assert_int_equal(lcp_poly_mul(&p, &p, &r), LCP_OK);
    ASSERT_NEAR(lcp_poly_eval(&r, 0.9), pow(lcp_poly_eval(&p, 0.9), 2), 1e-12);
    assert_int_equal(lcp_poly_mul(&r, &p, &q), LCP_ERR_RANGE); /* degree 15 > capacity */
}

/* The derivative's coefficients beyond its degree are 0 whatever the input holds there:
 * p'(t) reads p's coefficients 1..n-1 only. */
static void test_deriv_reads_only_its_coefficients(void **state)
{
    (void)state;
    lcp_poly_t p;
    memset(&p, 0, sizeof p);
    p.n = 2;
    p.c[0] = 1.0;
    p.c[1] = 3.0;
    p.c[2] = 7.0; /* not part of p (n = 2) */
    lcp_poly_t d;
    lcp_poly_deriv(&p, &d);
    assert_int_equal(d.n, 1);
    ASSERT_NEAR(d.c[0], 3.0, 0);
    ASSERT_NEAR(d.c[1], 0.0, 0);
}

/* lcp_poly_deriv gives the bytes of its definition (i c_i at i - 1, every other
 * coefficient zero, n - 1 of them, at least 1) for every size, into another polynomial
 * and in place, whatever the unused coefficients of the input hold. */
static void test_deriv_bytes_of_definition(void **state)
{
    (void)state;
    uint32_t seed = 41;
    for (unsigned n = 0; n <= LCP_POLY_MAX_COEF; ++n) {
        for (unsigned trial = 0; trial < 20u; ++trial) {
            lcp_poly_t p;
            for (unsigned k = 0; k < LCP_POLY_MAX_COEF; ++k) {
                p.c[k] = (test_rand(&seed) - 0.5) * 100.0;
            }
            p.n = n;
            lcp_poly_t want;
            memset(&want, 0, sizeof want);
            want.n = n <= 1u ? 1u : n - 1u;
            for (unsigned i = 1; i < n; ++i) {
                want.c[i - 1u] = (lcp_real_t)i * p.c[i];
            }
            lcp_poly_t got;
            memset(&got, 0xA5, sizeof got);
            lcp_poly_deriv(&p, &got);
            assert_int_equal(got.n, want.n);
            assert_memory_equal(got.c, want.c, sizeof want.c);
            lcp_poly_deriv(&p, &p);
            assert_int_equal(p.n, want.n);
            assert_memory_equal(p.c, want.c, sizeof want.c);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quartic_boundaries),
        cmocka_unit_test(test_quintic_boundaries),
        cmocka_unit_test(test_integral_sq_matches_quadrature),
        cmocka_unit_test(test_integral_sq_bits_of_product_and_integral),
        cmocka_unit_test(test_range_exact),
        cmocka_unit_test(test_shift_and_mul),
        cmocka_unit_test(test_deriv_reads_only_its_coefficients),
        cmocka_unit_test(test_deriv_bytes_of_definition),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
