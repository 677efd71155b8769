/* SPDX-License-Identifier: Apache-2.0 */
/* Odometry kept near its origin: every position the world keeps along the road is
 * relative to a base that moves with the host, so a long drive loses no precision. */
#include "world/world.h"

/* The base moves by this much once the host is this far from it: a power of two, so
 * the shift is exact for every position within a factor of two of it (a stored
 * position lies within the sensor range of the host). */
#define LCP_ODO_REBASE_M LCP_R(4096.0)

void lcp_world_rebase_if_far(lcp_world_t *w)
{
    w->rebased_m = LCP_R(0.0);
    if (!(w->host_s_road_m >= LCP_ODO_REBASE_M)) {
        return;
    }
    const lcp_real_t shift = LCP_ODO_REBASE_M;
    w->host_s_road_m -= shift;
    for (unsigned i = 0; i < LCP_MAX_OBJECTS; ++i) {
        lcp_track_t *t = &w->tracks[i];
        for (unsigned k = 0; k < LCP_HISTORY_LEN; ++k) {
            t->hist[k].s_m -= shift;
        }
        t->fit_s_road_m -= shift;
    }
    w->rebased_m = shift;
}
