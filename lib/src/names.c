/* Static names of the planner's enums, from the X-macro lists of lcp_types.h. */
#include "lcp/lcp_planner.h"

#define LCP_NAME_(name, value, text) [value] = text,

#define LCP_NAME_FN_(fn, type, list, count)                        \
    const char *fn(type v)                                         \
    {                                                              \
        static const char *const n[count] = {list(LCP_NAME_)};     \
        return (unsigned)v < (unsigned)(count) ? n[v] : "?";       \
    }

LCP_NAME_FN_(lcp_behaviour_name, lcp_behaviour_t, LCP_BEHAVIOUR_LIST, LCP_BEH_COUNT_)
LCP_NAME_FN_(lcp_segment_name, lcp_segment_t, LCP_SEGMENT_LIST, LCP_SEG_COUNT_)
LCP_NAME_FN_(lcp_reason_name, lcp_reason_t, LCP_REASON_LIST, LCP_REASON_COUNT_)
LCP_NAME_FN_(lcp_category_name, lcp_category_t, LCP_CATEGORY_LIST, LCP_CAT_COUNT_)
LCP_NAME_FN_(lcp_side_name, lcp_side_t, LCP_SIDE_LIST, LCP_SIDE_COUNT_)
LCP_NAME_FN_(lcp_gap_name, lcp_gap_t, LCP_GAP_LIST, LCP_GAP_COUNT_)
LCP_NAME_FN_(lcp_obj_behaviour_name, lcp_obj_behaviour_t, LCP_OBJ_BEHAVIOUR_LIST, LCP_OBJ_COUNT_)
