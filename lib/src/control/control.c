/* Control: the following law, trajectory to commands, and the output envelope. */
#include "control/control.h"

#include <math.h>

#include "util.h"

#define IDM_DELTA 4.0
#define IDM_B_COMF_MPS2 1.5
/* Pure pursuit looks at least this far ahead (m): a short look-ahead at low speed
 * would turn small lateral errors into large curvatures. */
#define PURSUIT_MIN_LOOKAHEAD_M 5.0
#define ACC_COOLNESS 0.99

/* Constant-acceleration heuristic (CAH) of the ACC model: the deceleration needed if the
 * leader keeps its acceleration and nobody overreacts. */
static double cah_accel(double v, double gap, double v_lead, double a_lead)
{
    double al = fmin(a_lead, 0.0);
    double g = fmax(gap, 0.1);
    if (v_lead * (v - v_lead) <= -2.0 * g * al) {
        double den = v_lead * v_lead - 2.0 * g * al;
        return den > 1e-9 ? v * v * al / den : al;
    }
    double dv = v - v_lead;
    return al - (dv > 0.0 ? dv * dv / (2.0 * g) : 0.0);
}

double lcp_idm_accel(const lcp_idm_t *m, double v_mps, double gap_m, double v_lead_mps, double v_desired_mps)
{
    double v0 = fmax(v_desired_mps, 0.1);
    double free_term = 1.0 - pow(fmax(v_mps, 0.0) / v0, m->delta);
    double inter = 0.0;
    if (gap_m >= 0.0) {
        double s_star = m->s0_m + v_mps * m->time_gap_s +
                        v_mps * (v_mps - v_lead_mps) / (2.0 * sqrt(m->a_max_mps2 * m->b_comf_mps2));
        s_star = fmax(s_star, m->s0_m);
        double g = fmax(gap_m, 0.1);
        inter = (s_star / g) * (s_star / g);
    }
    return m->a_max_mps2 * (free_term - inter);
}

void lcp_idm_of_config(const lcp_config_t *cfg, lcp_idm_t *m)
{
    m->a_max_mps2 = cfg->a_max_mps2;
    m->b_comf_mps2 = IDM_B_COMF_MPS2;
    m->time_gap_s = cfg->time_gap_s;
    m->s0_m = 0.5 * cfg->d_min_m;
    m->delta = IDM_DELTA;
}

double lcp_ctrl_follow_accel(const lcp_config_t *cfg, double v_mps, double gap_m, double v_lead_mps,
                             double v_desired_mps)
{
    lcp_idm_t m;
    lcp_idm_of_config(cfg, &m);
    double a_idm = lcp_idm_accel(&m, v_mps, gap_m, v_lead_mps, v_desired_mps);
    if (gap_m < 0.0) {
        return a_idm;
    }
    /* ACC model (Kesting, Treiber, Helbing 2010): where plain IDM overreacts to a short gap
     * behind a leader that is not closing in (typical right after a lane change), blend
     * toward the CAH so the host re-opens the gap comfortably instead of braking hard. */
    double a_cah = cah_accel(v_mps, gap_m, v_lead_mps, 0.0);
    if (a_idm >= a_cah) {
        return a_idm;
    }
    return (1.0 - ACC_COOLNESS) * a_idm +
           ACC_COOLNESS * (a_cah + IDM_B_COMF_MPS2 * tanh((a_idm - a_cah) / IDM_B_COMF_MPS2));
}

double lcp_ctrl_pursuit(double v_mps, double d_m, double heading_rad, double d_ref_m, double preview_s,
                         double kappa_road_1pm)
{
    double L = fmax(v_mps * preview_s, PURSUIT_MIN_LOOKAHEAD_M);
    /* Lateral offset of the preview point from the host's straight-ahead line. */
    double e = d_ref_m - (d_m + L * sin(heading_rad));
    return kappa_road_1pm + 2.0 * e * cos(heading_rad) / (L * L);
}

void lcp_ctrl_envelope(const lcp_config_t *cfg, double v_mps, double dt_s, double a_prev, double k_prev,
                        double *a, double *kappa, lcp_envelope_stats_t *stats)
{
    if (!lcp_finite(*a)) {
        *a = lcp_finite(a_prev) ? a_prev : 0.0;
        stats->not_finite++;
    }
    if (!lcp_finite(*kappa)) {
        *kappa = lcp_finite(k_prev) ? k_prev : 0.0;
        stats->not_finite++;
    }
    double v = fmax(lcp_finite(v_mps) ? v_mps : 0.0, LCP_ENVELOPE_V_FLOOR_MPS);
    double da = cfg->jerk_max_mps3 * dt_s;
    double x = lcp_clamp(*a, a_prev - da, a_prev + da);
    if (x != *a) {
        stats->jerk_clipped++;
    }
    double y = lcp_clamp(x, cfg->a_min_mps2, cfg->a_max_mps2);
    if (y != x) {
        stats->accel_clipped++;
    }
    *a = y;
    double kmax = cfg->a_lat_max_mps2 / (v * v);
    double dk = cfg->j_lat_max_mps3 / (v * v) * dt_s;
    double k1 = lcp_clamp(*kappa, k_prev - dk, k_prev + dk);
    if (k1 != *kappa) {
        stats->curvature_rate_clipped++;
    }
    double k2 = lcp_clamp(k1, -kmax, kmax);
    if (k2 != k1) {
        stats->curvature_clipped++;
    }
    *kappa = k2;
}

double lcp_ctrl_steer(const lcp_config_t *cfg, double kappa_1pm)
{
    return atan(cfg->wheelbase_m * kappa_1pm);
}
