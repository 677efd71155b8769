/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2's judgement of the new follower's response to the host entering its lane
 * (lcp_lat_follower_response) and which vehicles a committed change judges by braking
 * (lcp_lat_reacting_mask). */
#include "plan/lateral.h"

#include "math/real.h"
#include <stddef.h>

#include "control/control.h"
#include "util.h"

lcp_real_t lcp_follower_response_need(const lcp_config_t *cfg, lcp_real_t gap_m, lcp_real_t v_follower_mps,
                                      lcp_real_t v_host_mps)
{
    if (!(gap_m > LCP_R(0.0))) {
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    const lcp_real_t a = cfg->follower_model_accel_mps2;
    lcp_real_t r = lcp_follower_desired_gap_m(cfg, v_follower_mps, v_host_mps) / gap_m;
    /* IDM's interaction term at the follower's desired speed (its free-road term then
     * asks for nothing): the most a follower that cruises braking-free asks for. */
    return lcp_fmin(a * r * r, LCP_BRAKE_INFEASIBLE_MPS2);
}

/* The follower's bumper gap behind the host and both speeds at t: the host on its plan,
 * braking at least host_brake_mps2 up to t (to a stop at most); the follower at the
 * closer of its prediction and its pace. */
static lcp_real_t response_gap(const lcp_config_t *cfg, const lcp_host_traj_t *traj, const lcp_prediction_t *f,
                               lcp_real_t t, lcp_real_t host_brake_mps2, lcp_real_t *v_f, lcp_real_t *v_h)
{
    lcp_real_t hs;
    lcp_real_t hd;
    lcp_real_t hvd;
    lcp_host_traj_at(traj, t, &hs, &hd, v_h, &hvd);
    if (host_brake_mps2 > LCP_R(0.0)) {
        lcp_real_t s0;
        lcp_real_t v0;
        lcp_host_traj_at(traj, LCP_R(0.0), &s0, &hd, &v0, &hvd);
        lcp_real_t th = lcp_fmin(t, v0 / host_brake_mps2);
        hs = lcp_fmin(hs, s0 + v0 * th - LCP_R(0.5) * host_brake_mps2 * th * th);
        *v_h = lcp_fmin(*v_h, v0 - host_brake_mps2 * th);
    }
    lcp_real_t fs;
    lcp_predict_lon_at(f, t, &fs, v_f);
    lcp_real_t v_cv = lcp_fmax(f->v0_mps, f->v_pace_mps);
    if (f->s0_m + v_cv * t > fs) {
        fs = f->s0_m + v_cv * t;
        *v_f = v_cv;
    }
    return hs - fs - LCP_R(0.5) * (cfg->host_length_m + f->length_m);
}

lcp_real_t lcp_lat_follower_response(const lcp_config_t *cfg, const lcp_host_traj_t *traj, lcp_real_t T,
                                     const lcp_prediction_t *f, int8_t target_lane_rel, lcp_real_t lane_line_d_m,
                                     lcp_real_t host_brake_mps2)
{
    const lcp_real_t side = target_lane_rel > 0 ? LCP_R(1.0) : -LCP_R(1.0);
    /* the host's side reaches the line when its centre is half its width before it */
    lcp_real_t t_p = lcp_lat_crossing_time(traj, T, target_lane_rel, lane_line_d_m - side * LCP_R(0.5) * cfg->host_width_m);
    lcp_real_t need = LCP_R(0.0);
    for (unsigned k = 0; k < 2u; ++k) {
        lcp_real_t v_f;
        lcp_real_t v_h;
        lcp_real_t t = t_p + (k == 0u ? LCP_R(0.0) : cfg->follower_reaction_s);
        lcp_real_t gap = response_gap(cfg, traj, f, t, host_brake_mps2, &v_f, &v_h);
        need = lcp_fmax(need, lcp_follower_response_need(cfg, gap, v_f, lcp_fmax(v_h, LCP_R(0.0))));
    }
    return need;
}

uint64_t lcp_lat_reacting_mask(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, int8_t goal_rel,
                               unsigned which)
{
    uint64_t m = 0;
    /* the host lane's followers stay in the scene check */
    const unsigned kinds = goal_rel == 0 ? (which & LCP_REACT_LEADERS) : which;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_prediction_t *q = &preds[i];
        if (q->lane_rel != goal_rel && q->lane_rel_end != goal_rel) {
            continue;
        }
        int behind = q->s0_m < LCP_R(0.0);
        int ahead = q->s0_m - LCP_R(0.5) * (q->length_m + cfg->host_length_m) > LCP_R(0.0);
        if ((behind && (kinds & LCP_REACT_FOLLOWERS)) || (ahead && (kinds & LCP_REACT_LEADERS))) {
            m |= (uint64_t)1 << i;
        }
    }
    return m;
}
