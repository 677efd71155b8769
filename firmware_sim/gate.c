/* SPDX-License-Identifier: Apache-2.0 */
/* The output gate. */
#include "gate.h"

#include <math.h>

void lcp_gate_init(lcp_gate_t *g)
{
    g->a_prev = 0.0;
    g->steer_prev = 0.0;
    g->primed = 0;
    g->clipped = 0;
    g->not_finite = 0;
}

static double clip(lcp_gate_t *g, double x, double lo, double hi)
{
    if (x < lo) {
        g->clipped++;
        return lo;
    }
    if (x > hi) {
        g->clipped++;
        return hi;
    }
    return x;
}

void lcp_gate_apply(lcp_gate_t *g, const lcp_gate_cfg_t *cfg, double v_mps, double dt_s, double *a_mps2,
                    double *kappa_1pm, double *steer_rad)
{
    if (!isfinite(*a_mps2)) {
        *a_mps2 = g->primed ? g->a_prev : 0.0;
        g->not_finite++;
    }
    if (!isfinite(*kappa_1pm)) {
        *kappa_1pm = 0.0;
        g->not_finite++;
    }
    double v = isfinite(v_mps) && v_mps > LCP_GATE_V_FLOOR_MPS ? v_mps : LCP_GATE_V_FLOOR_MPS;
    double a = *a_mps2;
    const double q = cfg->accel_step_mps2;
    if (q > 0.0) {
        /* On the bus grid, in whole LSBs: the step allowed per tick is rounded down and the
         * value is one the encoder sends unchanged, so the jerk seen on the bus never
         * exceeds the bound (rounding a free value could add half an LSB). */
        double ai = round(a / q);
        double step = floor(cfg->jerk_max_mps3 * dt_s / q + 1e-9);
        if (g->primed) {
            double pi = round(g->a_prev / q);
            ai = clip(g, ai, pi - step, pi + step);
        }
        ai = clip(g, ai, ceil(cfg->a_min_mps2 / q - 1e-9), floor(cfg->a_max_mps2 / q + 1e-9));
        a = ai * q;
    } else {
        if (g->primed) {
            a = clip(g, a, g->a_prev - cfg->jerk_max_mps3 * dt_s, g->a_prev + cfg->jerk_max_mps3 * dt_s);
        }
        a = clip(g, a, cfg->a_min_mps2, cfg->a_max_mps2);
    }
    double kmax = cfg->a_lat_max_mps2 / (v * v);
    double k = clip(g, *kappa_1pm, -kmax, kmax);
    double steer = atan(cfg->wheelbase_m * k);
    if (g->primed) {
        double ds = cfg->steer_rate_max_radps * dt_s;
        double s2 = clip(g, steer, g->steer_prev - ds, g->steer_prev + ds);
        if (s2 != steer) {
            steer = s2;
            k = tan(steer) / cfg->wheelbase_m;
        }
    }
    g->a_prev = a;
    g->steer_prev = steer;
    g->primed = 1;
    *a_mps2 = a;
    *kappa_1pm = k;
    *steer_rad = steer;
}
