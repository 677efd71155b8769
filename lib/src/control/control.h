/* SPDX-License-Identifier: Apache-2.0 */
/**
 * The control layer (trajectory tracking): planned trajectory -> target acceleration,
 * curvature and steering angle; the output envelope every command passes through; and
 * the one car-following law (IDM / ACC model) that the planner, its feasibility checks
 * and the test simulators share.
 */
#ifndef LCP_CONTROL_H
#define LCP_CONTROL_H

#include "lcp/lcp_real.h"

#include "lcp/lcp_config.h"
#include "lcp/lcp_planner.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Parameters of the Intelligent Driver Model (Treiber, Hennecke, Helbing 2000). */
typedef struct {
    lcp_real_t a_max_mps2;  /**< maximum acceleration a */
    lcp_real_t b_comf_mps2; /**< comfortable deceleration b */
    lcp_real_t time_gap_s;  /**< desired time gap T */
    lcp_real_t s0_m;        /**< jam distance s0 (also the floor of the desired gap) */
    lcp_real_t delta;       /**< free-road exponent */
} lcp_idm_t;

/**
 * IDM acceleration at speed v_mps behind a leader gap_m ahead (bumper to bumper) at
 * v_lead_mps, free-road speed v_desired_mps; gap_m < 0 means no leader:
 *   s* = max(s0, s0 + v T + v (v - v_lead) / (2 sqrt(a b)))
 *   a  = a_max (1 - (v / v_desired)^delta - (s* / max(gap, 0.1))^2).
 * Unclamped. Cost O(1).
 */
lcp_real_t lcp_idm_accel(const lcp_idm_t *m, lcp_real_t v_mps, lcp_real_t gap_m, lcp_real_t v_lead_mps, lcp_real_t v_desired_mps);

/** The planner's IDM: a = a_max_mps2, b = 1.5 m/s^2, T = time_gap_s, s0 = d_min_m / 2, delta 4. */
void lcp_idm_of_config(const lcp_config_t *cfg, lcp_idm_t *m);

/**
 * Following law for lane keeping: the ACC model of Kesting, Treiber & Helbing (2010),
 * i.e. the planner's IDM (lcp_idm_of_config) blended with the constant-acceleration
 * heuristic (coolness 0.99) so a short gap behind a leader that is not closing in is
 * re-opened gently. Free-road term toward v_desired_mps (cfg->v_set_mps in lane
 * keeping; v_max while a segment-1 plan deliberately changes speed, so only the leader
 * limits it). gap_m < 0 means no leader. a_lead_mps2 is the leader's acceleration (its
 * object frame's Accel; 0 for a standing point or an assumed steady leader): the CAH
 * assumes the leader keeps braking that hard (min(a_lead, 0)), so the blend does not cap
 * the host's braking near the CAH's "leader keeps its speed" value while the leader brakes
 * into a queue. Returns an unclamped acceleration. Cost O(1).
 */
lcp_real_t lcp_ctrl_follow_accel(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t gap_m, lcp_real_t v_lead_mps,
                                 lcp_real_t a_lead_mps2, lcp_real_t v_desired_mps);

/** lcp_ctrl_follow_accel() with the time gap time_gap_s instead of cfg->time_gap_s (a
 * follower's or a leaving host's gap) without copying the configuration. Cost O(1). */
lcp_real_t lcp_ctrl_follow_accel_tg(const lcp_config_t *cfg, lcp_real_t time_gap_s, lcp_real_t v_mps, lcp_real_t gap_m,
                                    lcp_real_t v_lead_mps, lcp_real_t a_lead_mps2, lcp_real_t v_desired_mps);

/**
 * Pure-pursuit curvature toward the reference lateral position d_ref_m at preview time
 * preview_s ahead (tick frame), from the host at lateral d_m with heading error
 * heading_rad, plus the road curvature; the look-ahead is at least
 * cfg->pursuit_min_lookahead_m. Cost O(1).
 */
lcp_real_t lcp_ctrl_pursuit(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t d_m, lcp_real_t heading_rad, lcp_real_t d_ref_m, lcp_real_t preview_s,
                        lcp_real_t kappa_road_1pm);

/**
 * Put (a, kappa) inside the envelope: a in [a_min, a_max], |a - a_prev| <= jerk_max dt,
 * |kappa| <= a_lat_max / v^2, |kappa - kappa_prev| <= j_lat_max / v^2 * dt (v at least
 * cfg.envelope_v_floor_mps for these bounds), non-finite values replaced by the previous
 * ones; every intervention is counted in *stats. Cost O(1).
 */
void lcp_ctrl_envelope(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t dt_s, lcp_real_t a_prev, lcp_real_t k_prev, lcp_real_t *a,
                       lcp_real_t *kappa, lcp_envelope_stats_t *stats);

/** Road-wheel angle atan(wheelbase * kappa). Cost O(1). */
lcp_real_t lcp_ctrl_steer(const lcp_config_t *cfg, lcp_real_t kappa_1pm);

#ifdef __cplusplus
}
#endif
#endif /* LCP_CONTROL_H */
