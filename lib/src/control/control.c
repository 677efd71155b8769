/* SPDX-License-Identifier: Apache-2.0 */
/* Control: the following law, trajectory to commands, and the output envelope. */
#include "control/control.h"

#include "math/real.h"

#include "util.h"

#define IDM_DELTA LCP_R(4.0)

/* Constant-acceleration heuristic (CAH) of the ACC model: the deceleration needed if the
 * leader keeps its acceleration and nobody overreacts. A standing leader (v_lead = 0,
 * a_lead = 0) makes the first branch 0/0; its limit (a_lead -> 0-, and its value for any
 * a_lead at v_lead = 0) is -v^2 / (2 gap), the stop at the leader. Taking 0 there would
 * let the host close on a standing car at the blend's comfortable deceleration until an
 * emergency stop just before it. */
static lcp_real_t cah_accel(lcp_real_t v, lcp_real_t gap, lcp_real_t v_lead, lcp_real_t a_lead)
{
    lcp_real_t al = lcp_fmin(a_lead, LCP_R(0.0));
    lcp_real_t g = lcp_fmax(gap, LCP_R(0.1));
    if (v_lead * (v - v_lead) <= -LCP_R(2.0) * g * al) {
        lcp_real_t den = v_lead * v_lead - LCP_R(2.0) * g * al;
        return den > LCP_R(1e-9) ? v * v * al / den : -v * v / (LCP_R(2.0) * g);
    }
    lcp_real_t dv = v - v_lead;
    return al - (dv > LCP_R(0.0) ? dv * dv / (LCP_R(2.0) * g) : LCP_R(0.0));
}

lcp_real_t lcp_idm_accel(const lcp_idm_t *m, lcp_real_t v_mps, lcp_real_t gap_m, lcp_real_t v_lead_mps, lcp_real_t v_desired_mps)
{
    lcp_real_t v0 = lcp_fmax(v_desired_mps, LCP_R(0.1));
    lcp_real_t free_term = LCP_R(1.0) - lcp_pow_real(lcp_fmax(v_mps, LCP_R(0.0)) / v0, m->delta);
    lcp_real_t inter = LCP_R(0.0);
    if (gap_m >= LCP_R(0.0)) {
        lcp_real_t s_star = m->s0_m + v_mps * m->time_gap_s +
                        v_mps * (v_mps - v_lead_mps) / (LCP_R(2.0) * lcp_sqrt(m->a_max_mps2 * m->b_comf_mps2));
        s_star = lcp_fmax(s_star, m->s0_m);
        lcp_real_t g = lcp_fmax(gap_m, LCP_R(0.1));
        inter = (s_star / g) * (s_star / g);
    }
    return m->a_max_mps2 * (free_term - inter);
}

void lcp_idm_of_config(const lcp_config_t *cfg, lcp_idm_t *m)
{
    m->a_max_mps2 = cfg->a_max_mps2;
    m->b_comf_mps2 = cfg->idm_b_comf_mps2;
    m->time_gap_s = cfg->time_gap_s;
    m->s0_m = LCP_R(0.5) * cfg->d_min_m;
    m->delta = IDM_DELTA;
}

lcp_real_t lcp_ctrl_follow_accel(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t gap_m, lcp_real_t v_lead_mps,
                             lcp_real_t a_lead_mps2, lcp_real_t v_desired_mps)
{
    return lcp_ctrl_follow_accel_tg(cfg, cfg->time_gap_s, v_mps, gap_m, v_lead_mps, a_lead_mps2, v_desired_mps);
}

lcp_real_t lcp_ctrl_follow_accel_tg(const lcp_config_t *cfg, lcp_real_t time_gap_s, lcp_real_t v_mps, lcp_real_t gap_m,
                                    lcp_real_t v_lead_mps, lcp_real_t a_lead_mps2, lcp_real_t v_desired_mps)
{
    lcp_idm_t m;
    lcp_idm_of_config(cfg, &m);
    m.time_gap_s = time_gap_s;
    lcp_real_t a_idm = lcp_idm_accel(&m, v_mps, gap_m, v_lead_mps, v_desired_mps);
    if (gap_m < LCP_R(0.0)) {
        return a_idm;
    }
    /* ACC model (Kesting, Treiber, Helbing 2010): where plain IDM overreacts to a short gap
     * behind a leader that is not closing in (typical right after a lane change), blend
     * toward the CAH so the host re-opens the gap comfortably instead of braking hard. */
    lcp_real_t a_cah = cah_accel(v_mps, gap_m, v_lead_mps, a_lead_mps2);
    if (a_idm >= a_cah) {
        return a_idm;
    }
    return (LCP_R(1.0) - cfg->acc_coolness) * a_idm +
           cfg->acc_coolness * (a_cah + cfg->idm_b_comf_mps2 * lcp_tanh((a_idm - a_cah) / cfg->idm_b_comf_mps2));
}

lcp_real_t lcp_ctrl_pursuit(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t d_m, lcp_real_t heading_rad, lcp_real_t d_ref_m, lcp_real_t preview_s,
                         lcp_real_t kappa_road_1pm)
{
    lcp_real_t L = lcp_fmax(v_mps * preview_s, cfg->pursuit_min_lookahead_m);
    /* Lateral offset of the preview point from the host's straight-ahead line. */
    lcp_real_t e = d_ref_m - (d_m + L * lcp_sin(heading_rad));
    return kappa_road_1pm + LCP_R(2.0) * e * lcp_cos(heading_rad) / (L * L);
}

void lcp_ctrl_envelope(const lcp_config_t *cfg, lcp_real_t v_mps, lcp_real_t dt_s, lcp_real_t a_prev, lcp_real_t k_prev,
                        lcp_real_t *a, lcp_real_t *kappa, lcp_envelope_stats_t *stats)
{
    if (!lcp_finite(*a)) {
        *a = lcp_finite(a_prev) ? a_prev : LCP_R(0.0);
        stats->not_finite++;
    }
    if (!lcp_finite(*kappa)) {
        *kappa = lcp_finite(k_prev) ? k_prev : LCP_R(0.0);
        stats->not_finite++;
    }
    lcp_real_t v = lcp_fmax(lcp_finite(v_mps) ? v_mps : LCP_R(0.0), cfg->envelope_v_floor_mps);
    lcp_real_t da = cfg->jerk_max_mps3 * dt_s;
    lcp_real_t x = lcp_clamp(*a, a_prev - da, a_prev + da);
    if (x != *a) {
        stats->jerk_clipped++;
    }
    lcp_real_t y = lcp_clamp(x, -cfg->decel_max_mps2, cfg->a_max_mps2);
    if (y != x) {
        stats->accel_clipped++;
    }
    *a = y;
    lcp_real_t kmax = cfg->a_lat_max_mps2 / (v * v);
    lcp_real_t dk = cfg->j_lat_max_mps3 / (v * v) * dt_s;
    lcp_real_t k1 = lcp_clamp(*kappa, k_prev - dk, k_prev + dk);
    if (k1 != *kappa) {
        stats->curvature_rate_clipped++;
    }
    lcp_real_t k2 = lcp_clamp(k1, -kmax, kmax);
    if (k2 != k1) {
        stats->curvature_clipped++;
    }
    *kappa = k2;
}

lcp_real_t lcp_ctrl_steer(const lcp_config_t *cfg, lcp_real_t kappa_1pm)
{
    return lcp_atan(cfg->wheelbase_m * kappa_1pm);
}
