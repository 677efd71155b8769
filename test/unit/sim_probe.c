/* SPDX-License-Identifier: Apache-2.0 */
/* Probe of the C test simulator's host model for test/py/test_host_model.py: first line
 * "v0 lane lane_count curvature", then one "accel steer" command per line; prints
 * "s d v psi" after each step with 17 significant digits. */
#include <stdio.h>

#include "sim_helper.h"

int main(void)
{
    double v0;
    unsigned lane;
    unsigned lanes;
    double curvature;
    if (scanf("%lf %u %u %lf", &v0, &lane, &lanes, &curvature) != 4) {
        return 2;
    }
    static sim_t w;
    sim_init(&w, v0, (uint8_t)lane, (uint8_t)lanes);
    w.curvature = curvature;
    double a;
    double st;
    while (scanf("%lf %lf", &a, &st) == 2) {
        sim_host_step(&w, a, st);
        printf("%.17g %.17g %.17g %.17g\n", w.s, w.d, w.v, w.psi);
    }
    return 0;
}
