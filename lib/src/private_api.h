/* SPDX-License-Identifier: Apache-2.0 */
/* Every private header of lib/, for intrusive tests and benchmarks (include by path:
 * lib/src on the include path). Not installed; production code includes what it uses. */
#ifndef LCP_PRIVATE_API_H
#define LCP_PRIVATE_API_H

#include "control/control.h"
#include "decide/behaviour.h"
#include "decide/grid.h"
#include "decide/pattern.h"
#include "lcp/lcp.h"
#include "math/lsq.h"
#include "math/poly.h"
#include "plan/lateral.h"
#include "plan/longitudinal.h"
#include "planner_state.h"
#include "util.h"
#include "world/collision.h"
#include "world/predict.h"
#include "world/world.h"

#endif /* LCP_PRIVATE_API_H */
