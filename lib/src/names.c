/* Static names of the planner's enums (for logs, status decoding and tools). */
#include "lcp/lcp_planner.h"

const char *lcp_behaviour_name(lcp_behaviour_t b)
{
    static const char *const n[] = {"lane_change", "wait", "accelerate", "decelerate", "none"};
    return (unsigned)b <= (unsigned)LCP_BEH_NONE ? n[b] : "?";
}

const char *lcp_segment_name(lcp_segment_t s)
{
    static const char *const n[] = {"idle", "behaviour", "motion", "complete", "cancelled", "aborting"};
    return (unsigned)s <= (unsigned)LCP_SEG_ABORTING ? n[s] : "?";
}

const char *lcp_category_name(lcp_category_t c)
{
    static const char *const n[] = {"-", "A", "B", "C", "D"};
    return (unsigned)c <= (unsigned)LCP_CAT_D ? n[c] : "?";
}

const char *lcp_reason_name(lcp_reason_t r)
{
    static const char *const n[LCP_REASON_COUNT_] = {
        "idle", "no_target_lane", "input_invalid", "bad_input", "selected", "fallback", "no_feasible",
        "gap_confirming", "motion_started", "motion", "unsafe_confirming", "finish_safer",
        "abort_gap_closed", "abort_input", "aborting", "abort_done", "complete", "cancel_withdrawn",
        "cancel_no_gap", "cancel_input", "follower_brake", "no_safe_option",
    };
    return (unsigned)r < (unsigned)LCP_REASON_COUNT_ ? n[r] : "?";
}
