/* SPDX-License-Identifier: Apache-2.0 */
/* Determinism probe: a 70 s closed-loop run through lane changes in both directions,
 * printing one hash of every output. Built at -O0 and -O2 from the same sources; the
 * ctest determinism_O0_vs_O2 requires identical prints. */
#include <inttypes.h>
#include <stdio.h>

#include "scenario_run.h"

static lcp_planner_t P;

static void script(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)ctx;
    if (o->segment == LCP_SEG_COMPLETE) w->request.direction = LCP_SIDE_NONE;
    if (w->t > 30.0 && w->t < 30.05) w->request.direction = LCP_SIDE_LEFT;
}

int main(void)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = 25.0;
    if (lcp_planner_init(&P, &cfg) != LCP_OK) return 1;
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 20.0);
    sim_add(&w, 2, 0, -25.0, 20.0);
    sim_add(&w, 3, 1, 80.0, 24.0);
    sim_add(&w, 4, 2, -30.0, 29.0);
    w.request.direction = LCP_SIDE_RIGHT;
    run_result_t r;
    run_scenario(&P, &w, 70.0, script, NULL, &r);
    printf("hash %016" PRIx64 " lane %d changes %u aborts %u\n", r.hash, sim_lane(&w), lcp_planner_counters(&P)->lane_changes,
           lcp_planner_counters(&P)->aborts);
    return 0;
}
