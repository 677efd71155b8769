/* SPDX-License-Identifier: Apache-2.0 */
/* The last good host record, held through input faults (input_hold.c). */
#ifndef LCP_INPUT_HOLD_H
#define LCP_INPUT_HOLD_H

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"

/** What the planner keeps of the host between ticks to bridge bad input fields. */
typedef struct {
    lcp_host_t good;        /* last host record whose groups passed their checks (lane: propagated) */
    lcp_real_t lane_held_s; /* how long the lane group has been estimated, 0 while it is good */
    uint8_t have_motion;    /* good.{speed..steer} were seen */
    uint8_t have_lane;      /* good.{lat_offset..lane_count} were seen */
} lcp_input_hold_t;

/**
 * Replace the substitutes of a group rejected by lcp_inputs_sanitize (bits LCP_VALID_HOST /
 * LCP_VALID_LANE in `bad`) by held values, in *work (the sanitised inputs):
 * - motion: the last good speed, acceleration, yaw rate and steering angle; the group stays
 *   invalid (the planner's loss-of-motion degradation applies at once);
 * - lane: the last good lane state propagated by odometry (the offset integrates the host's
 *   lateral speed, the heading error integrates yaw rate minus speed x curvature, width and
 *   curvature held, the lane index follows a crossed line). Of a lane group marked valid by
 *   the sender the estimate stands in as valid for cfg->lane_hold_s, then the group is
 *   invalid (the loss-of-lane degradation); of a group the sender marked invalid it only
 *   replaces the substitutes.
 * Good groups refresh the hold. Cost O(1). Memory: *h.
 */
void lcp_input_hold_apply(lcp_input_hold_t *h, const lcp_config_t *cfg, uint8_t raw_valid, uint8_t bad, lcp_real_t dt_s,
                          lcp_inputs_t *work);

#endif
