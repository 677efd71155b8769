/* SPDX-License-Identifier: Apache-2.0 */
/* The message table of lcp_err_t. */
#include "lcp/lcp_error.h"

static const char *const k_messages[LCP_ERR_COUNT_] = {
    [LCP_OK] = "ok",
    [LCP_ERR_NULL] = "a required pointer argument was NULL",
    [LCP_ERR_CONFIG] = "a configuration value is out of range",
    [LCP_ERR_NOT_FINITE] = "an input value is NaN or infinite",
    [LCP_ERR_RANGE] = "an input value is outside its physical range",
    [LCP_ERR_TOO_MANY_OBJECTS] = "more objects than LCP_MAX_OBJECTS",
    [LCP_ERR_DUPLICATE_ID] = "duplicate object id (later duplicates ignored)",
    [LCP_ERR_LANE] = "lane index/count inconsistent",
    [LCP_ERR_TIME] = "time went backwards or jumped too far",
    [LCP_ERR_NOT_INIT] = "planner not initialised",
    [LCP_ERR_SINGULAR] = "boundary value problem has no unique solution",
};

const char *lcp_err_str(lcp_err_t err)
{
    if ((unsigned)err >= (unsigned)LCP_ERR_COUNT_) {
        return "unknown error";
    }
    return k_messages[err];
}
