/* SPDX-License-Identifier: Apache-2.0 */
/* A neighbour prediction on a straight line at constant d (tests of the scene, the
 * collision checks and the segment plans). */
#ifndef LCP_TEST_PRED_HELPER_H
#define LCP_TEST_PRED_HELPER_H

#include <string.h>

#include "private_api.h"

/* A 4.5 x 1.8 m car at s0 (tick frame), lateral d, speed v, acceleration a. */
static inline lcp_prediction_t test_straight_prediction(double s0, double d, double v, double a)
{
    lcp_prediction_t p;
    memset(&p, 0, sizeof p);
    p.s0_m = s0;
    p.v0_mps = v;
    p.v_pace_mps = v;
    p.a_mps2 = a;
    p.d_of_s.n = 1;
    p.d_of_s.c[0] = d;
    p.s_span_m = 1e9;
    p.d_end_m = d;
    p.length_m = 4.5;
    p.width_m = 1.8;
    return p;
}

#endif
