/* SPDX-License-Identifier: Apache-2.0 */
/* Probe of the shared car-following law for test/py/test_idm.py: each stdin line
 * "a_max b_comf time_gap s0 delta v gap v_lead v_desired" (gap < 0: no leader) prints
 * lcp_idm_accel() with 17 significant digits, so the Python twin can be compared bit
 * for bit. */
#include <stdio.h>

#include "control/control.h"

int main(void)
{
    lcp_idm_t m;
    double v;
    double gap;
    double vl;
    double v0;
    while (scanf("%lf %lf %lf %lf %lf %lf %lf %lf %lf", &m.a_max_mps2, &m.b_comf_mps2, &m.time_gap_s, &m.s0_m,
                 &m.delta, &v, &gap, &vl, &v0) == 9) {
        printf("%.17g\n", lcp_idm_accel(&m, v, gap, vl, v0));
    }
    return 0;
}
