/* SPDX-License-Identifier: Apache-2.0 */
/* Static names of the planner's enums, from the X-macro lists of lcp_types.h. */
#include "lcp/lcp_planner.h"
#include "lcp/lcp_config.h"

#ifndef LCP_EMBEDDED
#define LCP_EMBEDDED 0
#endif

#if LCP_EMBEDDED
/* An embedded build carries no names: "?" for every value (the DBC's VAL_ tables and a
 * host build name them). */
#define LCP_NAME_FN_(fn, type, list, count) \
    const char *fn(type v)                  \
    {                                       \
        (void)v;                            \
        return "?";                         \
    }
LCP_NAME_FN_(lcp_rule_name, lcp_rule_t, LCP_RULE_LIST, LCP_RULE_COUNT_)
LCP_NAME_FN_(lcp_pattern_row_name, unsigned, LCP_PATTERN_ROWS, LCP_PATTERN_ROWS)
#else
#define LCP_NAME_(name, value, text) [value] = text,

#define LCP_NAME_FN_(fn, type, list, count)                        \
    const char *fn(type v)                                         \
    {                                                              \
        static const char *const n[count] = {list(LCP_NAME_)};     \
        return (unsigned)v < (unsigned)(count) ? n[v] : "?";       \
    }

#define LCP_RULE_NAME_(name, value, text, kind) [value] = text,
const char *lcp_rule_name(lcp_rule_t v)
{
    static const char *const n[LCP_RULE_COUNT_] = {LCP_RULE_LIST(LCP_RULE_NAME_)};
    return (unsigned)v < (unsigned)LCP_RULE_COUNT_ ? n[v] : "?";
}

const char *lcp_pattern_row_name(unsigned r)
{
    /* Rows LCP_PR_* of lcp_types.h; the config file's weight keys use these names. */
    static const char *const n[LCP_PATTERN_ROWS] = {
        "bias",
        "own_front.occ", "own_front.dist", "own_front.speed",
        "own_back.occ", "own_back.dist", "own_back.speed",
        "tgt_front.occ", "tgt_front.dist", "tgt_front.speed",
        "tgt_side.occ", "tgt_side.dist", "tgt_side.speed",
        "tgt_back.occ", "tgt_back.dist", "tgt_back.speed",
        "curvature", "host_speed", "host_accel", "host_lat_speed", "host_lat_accel",
        "urgency_dist", "urgency_time",
        "own_front.lat", "own_back.lat", "tgt_front.lat", "tgt_side.lat", "tgt_back.lat",
    };
    return r < LCP_PATTERN_ROWS ? n[r] : "?";
}
#endif

LCP_NAME_FN_(lcp_behaviour_name, lcp_behaviour_t, LCP_BEHAVIOUR_LIST, LCP_BEH_COUNT_)
LCP_NAME_FN_(lcp_segment_name, lcp_segment_t, LCP_SEGMENT_LIST, LCP_SEG_COUNT_)
LCP_NAME_FN_(lcp_reason_name, lcp_reason_t, LCP_REASON_LIST, LCP_REASON_COUNT_)
LCP_NAME_FN_(lcp_veto_name, lcp_veto_t, LCP_VETO_LIST, LCP_VETO_COUNT_)
LCP_NAME_FN_(lcp_category_name, lcp_category_t, LCP_CATEGORY_LIST, LCP_CAT_COUNT_)
LCP_NAME_FN_(lcp_side_name, lcp_side_t, LCP_SIDE_LIST, LCP_SIDE_COUNT_)
LCP_NAME_FN_(lcp_gap_name, lcp_gap_t, LCP_GAP_LIST, LCP_GAP_COUNT_)
LCP_NAME_FN_(lcp_obj_behaviour_name, lcp_obj_behaviour_t, LCP_OBJ_BEHAVIOUR_LIST, LCP_OBJ_COUNT_)

