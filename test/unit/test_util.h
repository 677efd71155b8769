/* SPDX-License-Identifier: Apache-2.0 */
/* Shared helpers for the cmocka tests. */
#ifndef LCP_TEST_UTIL_H
#define LCP_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

/* |a - b| <= tol, with a readable message. */
#define ASSERT_NEAR(a, b, tol)                                                                  \
    do {                                                                                        \
        double a_ = (a), b_ = (b);                                                              \
        if (!(fabs(a_ - b_) <= (tol))) {                                                        \
            fail_msg("%s = %.12g, expected %s = %.12g (tol %g)", #a, a_, #b, b_, (double)(tol)); \
        }                                                                                       \
    } while (0)

/* Deterministic pseudo-random numbers (LCG, Numerical Recipes constants). */
static inline double test_rand(uint32_t *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (double)(*state >> 8) / 16777216.0; /* [0, 1) */
}

#endif
