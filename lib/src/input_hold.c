/* SPDX-License-Identifier: Apache-2.0 */
/* Held host state through bad input fields: no substitute that reads as a real value. */
#include "input_hold.h"

#include "math/real.h"

static lcp_real_t clamp(lcp_real_t x, lcp_real_t lo, lcp_real_t hi)
{
    return lcp_fmin(lcp_fmax(x, lo), hi);
}

static void hold_motion(lcp_input_hold_t *h, uint8_t bad, lcp_host_t *w)
{
    if (!(bad & LCP_VALID_HOST)) {
        h->good.speed_mps = w->speed_mps;
        h->good.accel_mps2 = w->accel_mps2;
        h->good.yaw_rate_radps = w->yaw_rate_radps;
        h->good.steer_angle_rad = w->steer_angle_rad;
        h->have_motion = 1;
    } else if (h->have_motion) {
        w->speed_mps = h->good.speed_mps;
        w->accel_mps2 = h->good.accel_mps2;
        w->yaw_rate_radps = h->good.yaw_rate_radps;
        w->steer_angle_rad = h->good.steer_angle_rad;
    }
}

/* Dead reckoning of the lane state over dt_s with the host's (valid or held) motion. */
static void propagate_lane(lcp_host_t *g, const lcp_host_t *motion, lcp_real_t dt_s)
{
    lcp_real_t v = motion->speed_mps;
    g->lat_offset_m += v * lcp_sin(g->heading_err_rad) * dt_s;
    g->heading_err_rad =
        clamp(g->heading_err_rad + (motion->yaw_rate_radps - v * g->curvature_1pm) * dt_s, -LCP_R(0.5), LCP_R(0.5));
    lcp_real_t half = LCP_R(0.5) * g->lane_width_m;
    if (g->lat_offset_m > half && g->lane_index + 1u < g->lane_count) {
        g->lane_index++;
        g->lat_offset_m -= g->lane_width_m;
    } else if (g->lat_offset_m < -half && g->lane_index > 0u) {
        g->lane_index--;
        g->lat_offset_m += g->lane_width_m;
    }
    g->lat_offset_m = clamp(g->lat_offset_m, -g->lane_width_m, g->lane_width_m);
}

static void copy_lane(lcp_host_t *to, const lcp_host_t *from)
{
    to->lat_offset_m = from->lat_offset_m;
    to->heading_err_rad = from->heading_err_rad;
    to->lane_width_m = from->lane_width_m;
    to->curvature_1pm = from->curvature_1pm;
    to->lane_index = from->lane_index;
    to->lane_count = from->lane_count;
}

void lcp_input_hold_apply(lcp_input_hold_t *h, const lcp_config_t *cfg, uint8_t raw_valid, uint8_t bad, lcp_real_t dt_s,
                          lcp_inputs_t *work)
{
    hold_motion(h, bad, &work->host);
    if (!(bad & LCP_VALID_LANE)) {
        copy_lane(&h->good, &work->host);
        h->have_lane = 1;
        h->lane_held_s = LCP_R(0.0);
        return;
    }
    if (!h->have_lane) {
        return; /* nothing good seen yet: the group stays invalid */
    }
    propagate_lane(&h->good, &work->host, dt_s);
    h->lane_held_s += dt_s;
    copy_lane(&work->host, &h->good);
    if ((raw_valid & LCP_VALID_LANE) && h->lane_held_s <= cfg->lane_hold_s) {
        work->valid = (uint8_t)(work->valid | LCP_VALID_LANE);
    }
}
