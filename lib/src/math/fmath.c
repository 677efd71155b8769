/* SPDX-License-Identifier: Apache-2.0 */
/* The float build's sine and cosine kernels, argument reduction and large-argument sin
 * and cos (math/real.h): out of line, so the library holds one copy however many files
 * use sin and cos. */
#include "math/real.h"

/* sin on [-pi/4, pi/4]. */
float lcp_f_ksin(float x)
{
    const float z = x * x;
    const float v = z * x;
    const float r = 8.3333337680e-03f +
                    z * (-1.9841270114e-04f + z * (2.7557314297e-06f + z * (-2.5050759689e-08f + z * 1.5896910177e-10f)));
    return x + v * (-1.6666667163e-01f + z * r);
}

/* cos on [-pi/4, pi/4]; beyond 0.3, 1 - x^2/2 is split at qx (exact: x/4 or 0.28125) so
 * the large part is subtracted without rounding (fdlibm's __kernel_cosf). */
float lcp_f_kcos(float x)
{
    const float z = x * x;
    const float r = z * (4.1666667908e-02f +
                         z * (-1.3888889225e-03f +
                              z * (2.4801587642e-05f + z * (-2.7557314297e-07f + z * (2.0875723372e-09f + z * -1.1359647598e-11f)))));
    const float ax = fabsf(x);
    if (ax < 0.3f) {
        return 1.0f - (0.5f * z - z * r);
    }
    const float qx = ax > 0.78125f ? 0.28125f : ax * 0.25f;
    return (1.0f - qx) - ((0.5f * z - qx) - z * r);
}

/* x = q pi/2 + r with |r| <= ~pi/4; returns r, q in {0, 1, 2, 3}. */
static float lcp_f_reduce(float x, unsigned *q)
{
    /* pi/2 in three parts (the first two with trailing zero bits: k * part is exact) */
    const float pio2_1 = 1.5707855225e+00f, pio2_2 = 1.0804273188e-05f, pio2_3 = 6.0770943833e-11f;
    const float k = floorf(x * 6.3661974669e-01f + 0.5f);
    /* k as a whole number (|k| < 2^31 for every finite reduced argument used here). */
    const int32_t ki = fabsf(k) < 2147483520.0f ? (int32_t)k : 0;
    *q = (unsigned)ki & 3u;
    return ((x - k * pio2_1) - k * pio2_2) - k * pio2_3;
}

/* sin of x in quadrant q + shift: cos(x) = sin(x + pi/2) is shift 1. */
static float sin_shifted(float x, unsigned shift)
{
    if (!(fabsf(x) <= 3.4028235e38f)) {
        return x - x; /* NaN for inf and NaN */
    }
    unsigned q;
    const float r = lcp_f_reduce(x, &q);
    const unsigned k = (q + shift) & 3u; /* quadrants 1, 3: cos; 2, 3: negated */
    const float y = (k & 1u) != 0u ? lcp_f_kcos(r) : lcp_f_ksin(r);
    return (k & 2u) != 0u ? -y : y;
}

float lcp_f_sin_reduced(float x)
{
    return sin_shifted(x, 0u);
}

float lcp_f_cos_reduced(float x)
{
    return sin_shifted(x, 1u);
}
