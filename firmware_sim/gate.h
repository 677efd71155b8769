/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file gate.h
 * @brief Output gate: whatever the planner says, what goes on the bus stays inside the
 *        acceleration / jerk / curvature / steering-rate envelope and is never NaN.
 *        Defence in depth behind the planner's own envelope; every clip is counted.
 */
#ifndef LCP_GATE_H
#define LCP_GATE_H

#include <stdint.h>

/** Speed (m/s) below which the curvature bound is taken at this speed: the value of
 *  lib's envelope default (envelope_v_floor_mps, checked equal by test_fw_edges). */
#define LCP_GATE_V_FLOOR_MPS 5.0

typedef struct {
    double a_min_mps2, a_max_mps2, jerk_max_mps3;
    double a_lat_max_mps2;       /* curvature bound a_lat / v^2 (v >= 5 m/s) */
    double steer_rate_max_radps;
    double wheelbase_m;
    double accel_step_mps2;      /* bus resolution of the acceleration (0: none): the gate
                                    works on that grid, so the jerk bound holds on the bus */
} lcp_gate_cfg_t;

typedef struct {
    double a_prev, steer_prev;
    uint8_t primed;
    uint32_t clipped;            /* values changed by the gate */
    uint32_t not_finite;         /* NaN/Inf replaced */
} lcp_gate_t;

void lcp_gate_init(lcp_gate_t *g);

/** Gate (a, kappa) for host speed v and tick dt; steer is recomputed from kappa. */
void lcp_gate_apply(lcp_gate_t *g, const lcp_gate_cfg_t *cfg, double v_mps, double dt_s, double *a_mps2,
                    double *kappa_1pm, double *steer_rad);

#endif
