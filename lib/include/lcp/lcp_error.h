/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_error.h
 * @brief The one error enum of lcp and its message table.
 *
 * Every lcp function that can fail returns an lcp_err_t; 0 (LCP_OK) is success.
 */
#ifndef LCP_ERROR_H
#define LCP_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

/** Error codes. Values are stable: they go on the bus in the status frame. */
typedef enum {
    LCP_OK = 0,                 /**< success */
    LCP_ERR_NULL = 1,           /**< a required pointer argument was NULL */
    LCP_ERR_CONFIG = 2,         /**< a configuration value is out of its documented range */
    LCP_ERR_NOT_FINITE = 3,     /**< an input value was NaN or infinite */
    LCP_ERR_RANGE = 4,          /**< an input value was outside its physical range */
    LCP_ERR_TOO_MANY_OBJECTS = 5, /**< object_count > LCP_MAX_OBJECTS */
    LCP_ERR_DUPLICATE_ID = 6,   /**< two objects share an id (the later ones are ignored) */
    LCP_ERR_LANE = 7,           /**< lane index/count inconsistent (index >= count, count 0) */
    LCP_ERR_TIME = 8,           /**< now_us went backwards or jumped more than LCP_MAX_TICK_GAP_US */
    LCP_ERR_NOT_INIT = 9,       /**< planner used before lcp_planner_init succeeded */
    LCP_ERR_SINGULAR = 10,      /**< a polynomial boundary problem had no unique solution */
    LCP_ERR_COUNT_              /**< number of codes (not an error) */
} lcp_err_t;

/**
 * @brief Human-readable message for an error code.
 * @return a static, NUL-terminated string; "unknown error" for values out of range.
 * Cost: O(1). Memory: none.
 */
const char *lcp_err_str(lcp_err_t err);

#ifdef __cplusplus
}
#endif
#endif /* LCP_ERROR_H */
