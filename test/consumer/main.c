/* SPDX-License-Identifier: Apache-2.0 */
/* One planner tick through the installed public API only (lcp/lcp.h). */
#include <stdio.h>
#include <string.h>

#include "lcp/lcp.h"

int main(void)
{
    static lcp_planner_t planner;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    if (lcp_planner_init(&planner, &cfg) != LCP_OK) {
        fprintf(stderr, "consumer: init failed\n");
        return 1;
    }
    lcp_inputs_t in;
    memset(&in, 0, sizeof in);
    in.host.speed_mps = 25.0;
    in.host.lane_width_m = 3.5;
    in.host.lane_index = 1;
    in.host.lane_count = 3;
    in.valid = LCP_VALID_ALL;
    lcp_outputs_t out;
    lcp_err_t err = lcp_planner_tick(&planner, 20000u, &in, &out);
    const lcp_counters_t *c = lcp_planner_counters(&planner);
    printf("consumer: tick %u err %s segment %s reason %s accel %.3f objects cap %d\n", (unsigned)out.tick,
           lcp_err_str(err), lcp_segment_name(out.segment), lcp_reason_name(out.reason), out.accel_mps2,
           LCP_MAX_OBJECTS);
    return err == LCP_OK && c != NULL && c->ticks == 1u && out.segment == LCP_SEG_IDLE ? 0 : 1;
}
