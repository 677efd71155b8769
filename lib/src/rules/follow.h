/* SPDX-License-Identifier: Apache-2.0 */
/* The following laws over the world's scene (rules LANE_LAW, OWN_LEADER, TARGET_LEADER,
 * YIELD, ADJACENT): what the host may do behind the leaders the world finds
 * (lcp_world_leader) and beside the bodies in the lanes next to its own. The world holds
 * the scene only; these laws are policy. Not installed. */
#ifndef LCP_RULES_FOLLOW_H
#define LCP_RULES_FOLLOW_H

#include "lcp/lcp_real.h"

#include "world/world.h"

/** The following law (control/control.h) at the lane law's time gap (w->lane_time_gap_s)
 *  behind the leaders of lanes a and b (the lowest of them), free-road speed v_desired_mps. A lane's leaders: its nearest body by
 *  prediction (lcp_world_leader) and its nearest now (lcp_world_leader_now) when that is
 *  another one - a faster car predicted to cut in ahead does not hide a slower leader
 *  beyond it - and, for lane 0, every body ahead in the host's corridor (a car passing
 *  one that stands at the lane's edge does not hide it). For lane 0, while a body beside
 *  the host is predicted to move into its lane, at most -cfg.yield_decel_mps2 (it is let
 *  in, lcp_rules_yield_accel). Cost O(n). */
lcp_real_t lcp_rules_follow_accel(const lcp_world_t *w, int lane_a, int lane_b, lcp_real_t v_desired_mps);

/** lcp_rules_follow_accel() keeping time_gap_s instead of cfg->time_gap_s (the host behind
 * its new leader during a change: cfg->leader_time_gap_s). Cost as lcp_rules_follow_accel(). */
lcp_real_t lcp_rules_follow_accel_tg(const lcp_world_t *w, int lane_a, int lane_b, lcp_real_t v_desired_mps,
                                     lcp_real_t time_gap_s);

/** Rule YIELD: the yield to a car beside the host (its centre ahead of the host's, its rear
 *  behind the host's front) predicted to move into the host's lane: -cfg.yield_decel_mps2
 *  while one is there, else LCP_NO_LIMIT_MPS2 (also when YIELD is disabled in
 *  cfg.rules_disabled). Part of every lane-0 following law. Cost O(objects). */
lcp_real_t lcp_rules_yield_accel(const lcp_world_t *w);

/** Rule ADJACENT: the acceleration that keeps the host at most cfg->adjacent_dv_max_mps
 *  faster than each body ahead in a lane beside its own (counted by its centre now; not in
 *  lane skip_lane, relative, 0 = none) when it reaches it: the constant deceleration that
 *  brings the closing speed down to that bound over the bumper gap, and once beside (no
 *  gap left) a proportional pull toward the bound. A car standing or crawling beside the
 *  host's lane may cut in at any moment (a queue at a lane end, a jam in the next lane);
 *  passing it at the bound, the host can stop behind it.
 *  LCP_NO_LIMIT_MPS2 when no body limits (or the bound is 0: off). Cost O(n). */
lcp_real_t lcp_rules_adjacent_accel(const lcp_world_t *w, int skip_lane);

#endif /* LCP_RULES_FOLLOW_H */
