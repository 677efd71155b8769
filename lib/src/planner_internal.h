/* Private interfaces between the planner's source files (not installed). */
#ifndef LCP_PLANNER_INTERNAL_H
#define LCP_PLANNER_INTERNAL_H

#include "lcp/lcp_planner.h"

#define LCP_PLANNER_MAGIC 0x4C435031u /* "LCP1" */
#define LCP_NO_ID 0xFFFFu

/* Validate and copy inputs (inputs.c). Returns the first error found. */
lcp_err_t lcp_inputs_sanitize(const lcp_inputs_t *in, lcp_inputs_t *out, uint32_t *dropped);

/* Update tracks with this tick's objects and fit predictions (tracks.c). */
void lcp_tracks_update(lcp_planner_t *p, uint64_t now_us, const lcp_inputs_t *in);

/* Lateral position of the host lane centre in the road frame. */
static inline double lcp_lane_centre_road(const lcp_host_t *h)
{
    return (double)h->lane_index * h->lane_width_m;
}

#endif
