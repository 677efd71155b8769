/* SPDX-License-Identifier: Apache-2.0 */
/* The float build's own sin, cos, atan, tanh and exp (lib/src/math/real.h) against the
 * C library's double functions rounded to float: within 3 ulp over the ranges the
 * planner uses and beyond, exact at the special points, NaN for NaN. (That they give
 * the same bits on the Cortex-M4F is test/py/test_m4_recorded.py's replay.) */
#include "test_util.h"

#include <float.h>

#include "math/real.h"

typedef float (*own_fn)(float);
typedef double (*ref_fn)(double);

/* Error of own(x) in units of the last place of the correctly rounded result. */
static double ulps(float got, double ref)
{
    float r = (float)ref;
    float up = nextafterf(fabsf(r), INFINITY);
    double ulp = (double)up - (double)fabsf(r);
    if (r == 0.0f) {
        ulp = (double)FLT_MIN;
    }
    return fabs((double)got - ref) / ulp;
}

static void check(own_fn own, ref_fn ref, double lo, double hi, const char *name)
{
    uint32_t seed = 12345u;
    double worst = 0.0, at = 0.0;
    for (int i = 0; i < 200000; ++i) {
        double u = test_rand(&seed);
        float x = (float)(lo + (hi - lo) * u);
        if (i % 5 == 0) {
            x *= 1e-3f; /* small arguments too */
        }
        double e = ulps(own(x), ref((double)x));
        if (e > worst) {
            worst = e;
            at = (double)x;
        }
    }
    if (worst > 3.0) {
        fail_msg("%s: %.2f ulp at x = %.9g", name, worst, at);
    }
}

static void test_within_three_ulp(void **state)
{
    (void)state;
    check(lcp_f_sin, sin, -200.0, 200.0, "sin");
    check(lcp_f_cos, cos, -200.0, 200.0, "cos");
    check(lcp_f_atan, atan, -1e4, 1e4, "atan");
    check(lcp_f_atan, atan, -3.0, 3.0, "atan near 0");
    check(lcp_f_tanh, tanh, -12.0, 12.0, "tanh");
    check(lcp_f_tanh, tanh, -0.7, 0.7, "tanh near 0");
    check(lcp_f_exp, exp, -80.0, 80.0, "exp");
}

static void test_special_points(void **state)
{
    (void)state;
    assert_true(lcp_f_sin(0.0f) == 0.0f && lcp_f_cos(0.0f) == 1.0f && lcp_f_atan(0.0f) == 0.0f);
    assert_true(lcp_f_tanh(0.0f) == 0.0f && lcp_f_exp(0.0f) == 1.0f);
    assert_true(lcp_f_atan(INFINITY) == (float)1.57079632679489661923 && lcp_f_atan(-INFINITY) == -(float)1.57079632679489661923);
    assert_true(lcp_f_tanh(30.0f) == 1.0f && lcp_f_tanh(-INFINITY) == -1.0f);
    assert_true(lcp_f_exp(-INFINITY) == 0.0f && isinf(lcp_f_exp(100.0f)));
    assert_true(isnan(lcp_f_sin(INFINITY)) && isnan(lcp_f_cos(-INFINITY)) && isnan(lcp_f_sin(NAN)));
    assert_true(isnan(lcp_f_atan(NAN)) && isnan(lcp_f_tanh(NAN)) && isnan(lcp_f_exp(NAN)));
    /* odd functions are odd to the bit */
    for (float x = 0.001f; x < 20.0f; x *= 1.37f) {
        assert_true(lcp_f_sin(-x) == -lcp_f_sin(x) && lcp_f_atan(-x) == -lcp_f_atan(x) &&
                    lcp_f_tanh(-x) == -lcp_f_tanh(x) && lcp_f_cos(-x) == lcp_f_cos(x));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_within_three_ulp),
        cmocka_unit_test(test_special_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
