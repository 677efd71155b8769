/* SPDX-License-Identifier: Apache-2.0 */
/* A small closed-loop world for planner tests: a kinematic host driven by the planner's
 * commands and neighbours with constant speed (optionally a lane change of their own, or
 * the shared IDM). Positions are absolute road coordinates, lane 0 centre at d = 0; the
 * helper converts them to the planner's relative inputs.
 *
 * The host model is the one of tools/lcptools/world.py (first-order lags on acceleration
 * and steering angle, kinematic bicycle in the Frenet frame of a constant-curvature
 * road), so the C tests and the Python tools drive the same car: test/py/test_host_model.py
 * runs one command sequence through both (sim_probe) and compares. Two copies exist
 * because the cmocka tests and the determinism probe must run without Python. */
#ifndef LCP_TEST_SIM_HELPER_H
#define LCP_TEST_SIM_HELPER_H

#include <stdint.h>

#include "lcp/lcp.h"

#define SIM_MAX_OBJ 32

typedef struct {
    uint16_t id;
    double s, d, v, a, length, width;
    double change_at_s;   /* start of its own lane change (time), < 0 none */
    double change_to_d;   /* target lateral position */
    double change_T;      /* duration */
    double d_start;
    int idm;              /* 1: reacts to its leader (incl. the host) by IDM, desired speed = v0 */
    double v_desired;
    double heading;       /* its body's heading relative to the lane (rad, left +), fixed; 0 = along it */
    int signal;           /* reported behaviour (an lcp_obj_behaviour_t, a turn signal) at all times; 0 = from its change */
} sim_obj_t;

typedef struct {
    double t, s, d, v, a, psi, kappa, steer;
    double lane_width;
    uint8_t lane_count;
    double curvature;
    int n;
    sim_obj_t obj[SIM_MAX_OBJ];
    lcp_request_t request;
    double tick_s;
    int collided;            /* 1 once any overlap of bodies happened (turned boxes: separating axes) */
    int hide_heading;        /* 1: the inputs report every heading as 0 (a sensor without yaw) */
    double min_gap;          /* smallest bumper gap to any object sharing the lane */
} sim_t;

void sim_init(sim_t *w, double v0, uint8_t lane, uint8_t lane_count);
sim_obj_t *sim_add(sim_t *w, uint16_t id, int lane, double s, double v);
/* Fill planner inputs from the world. */
void sim_inputs(const sim_t *w, lcp_inputs_t *in);
/* Advance the world by one tick with the planner outputs. */
void sim_step(sim_t *w, const lcp_outputs_t *out);
/* Host model constants (world.py's scenario defaults). */
#define SIM_WHEELBASE_M 2.8
#define SIM_ACCEL_LAG_S 0.2
#define SIM_STEER_LAG_S 0.1
/* Advance only the host by one tick with these commands (the host model above). */
void sim_host_step(sim_t *w, double accel_cmd_mps2, double steer_cmd_rad);
/* Host lane index from its d. */
int sim_lane(const sim_t *w);

#endif
