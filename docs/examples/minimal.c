/* SPDX-License-Identifier: Apache-2.0 */
/* The library API in one file: a free 3-lane road, a request to change left, 20 ms ticks. */
#include <stdio.h>
#include <string.h>

#include "lcp/lcp.h"

int main(void)
{
    static lcp_planner_t planner; /* fixed size, no heap: static, on a stack or in a struct */
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    if (lcp_planner_init(&planner, &cfg) != LCP_OK) {
        return 1;
    }
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    in.host.speed_mps = 25.0;
    in.host.lane_width_m = 3.5;
    in.host.lane_index = 1; /* the middle of 3 lanes (0 = rightmost) */
    in.host.lane_count = 3;
    in.request.direction = LCP_SIDE_LEFT;
    in.valid = LCP_VALID_ALL;

    lcp_outputs_t out;
    for (uint64_t now_us = 20000u; now_us <= 5000000u; now_us += 20000u) {
        if (lcp_planner_tick(&planner, now_us, &in, &out) != LCP_OK) {
            return 1;
        }
        in.host.speed_mps += out.accel_mps2 * 0.02; /* the vehicle follows the command */
        if (out.segment == LCP_SEG_MOTION) {
            printf("t=%.2f s: %s, lateral motion of %.2f s to the %s, accel %.2f m/s^2\n", (double)now_us / 1e6,
                   lcp_reason_name(out.reason), (double)out.t_lateral_s, lcp_side_name(out.side),
                   (double)out.accel_mps2);
            return 0;
        }
    }
    return 1; /* the change never started */
}
