/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp.h
 * @brief Umbrella header of the lcp planner core: include this one.
 *
 * The public API is five headers: lcp_limits.h (capacities), lcp_error.h (the error
 * enum), lcp_types.h (inputs, outputs, enums), lcp_config.h (parameters) and
 * lcp_planner.h (init, tick, counters, names). Everything else is private to lib/.
 */
#ifndef LCP_H
#define LCP_H

#include "lcp/lcp_config.h"
#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_planner.h"
#include "lcp/lcp_types.h"

#endif /* LCP_H */
