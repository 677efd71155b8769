/**
 * @file lcp.h
 * @brief Umbrella header of the lcp planner core: include this one.
 */
#ifndef LCP_H
#define LCP_H

#include "lcp/lcp_behaviour.h"
#include "lcp/lcp_collision.h"
#include "lcp/lcp_config.h"
#include "lcp/lcp_error.h"
#include "lcp/lcp_grid.h"
#include "lcp/lcp_lateral.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_longitudinal.h"
#include "lcp/lcp_pattern.h"
#include "lcp/lcp_planner.h"
#include "lcp/lcp_poly.h"
#include "lcp/lcp_predict.h"
#include "lcp/lcp_tracking.h"
#include "lcp/lcp_types.h"

#endif /* LCP_H */
