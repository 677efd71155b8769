/**
 * @file lcp_tracking.h
 * @brief The tracking layer: planned trajectory -> target acceleration, curvature and
 *        steering angle, and the output envelope every command passes through.
 */
#ifndef LCP_TRACKING_H
#define LCP_TRACKING_H

#include "lcp/lcp_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Following law for lane keeping: the ACC model of Kesting, Treiber & Helbing (2010),
 * i.e. IDM blended with the constant-acceleration heuristic (coolness 0.99) so a short
 * gap behind a leader that is not closing in is re-opened gently. IDM desired gap
 * s* = d_min/2 + v * time_gap + v * (v - v_lead) / (2 sqrt(a_max * 1.5)), free-road term
 * toward v_desired_mps (cfg->v_set_mps in lane keeping; v_max while a segment-1 plan
 * deliberately changes speed, so only the leader limits it). gap_m < 0 means no
 * leader. Returns an unclamped acceleration. Cost O(1).
 */
double lcp_track_follow_accel(const lcp_config_t *cfg, double v_mps, double gap_m, double v_lead_mps,
                              double v_desired_mps);

/**
 * Pure-pursuit curvature toward the reference lateral position d_ref_m at preview time
 * preview_s ahead (tick frame), from the host at lateral d_m with heading error
 * heading_rad, plus the road curvature. Cost O(1).
 */
double lcp_track_pursuit(double v_mps, double d_m, double heading_rad, double d_ref_m, double preview_s,
                         double kappa_road_1pm);

/** Counters of envelope interventions. */
typedef struct {
    unsigned accel_clipped, jerk_clipped, curvature_clipped, curvature_rate_clipped, not_finite;
} lcp_envelope_stats_t;

/**
 * Put (a, kappa) inside the envelope: a in [a_min, a_max], |a - a_prev| <= jerk_max dt,
 * |kappa| <= a_lat_max / v^2, |kappa - kappa_prev| <= j_lat_max / v^2 * dt (v >= 5 m/s
 * for these bounds), non-finite values replaced by the previous ones. Cost O(1).
 */
void lcp_track_envelope(const lcp_config_t *cfg, double v_mps, double dt_s, double a_prev, double k_prev,
                        double *a, double *kappa, lcp_envelope_stats_t *stats);

/** Road-wheel angle atan(wheelbase * kappa). */
double lcp_track_steer(const lcp_config_t *cfg, double kappa_1pm);

#ifdef __cplusplus
}
#endif
#endif /* LCP_TRACKING_H */
