/* SPDX-License-Identifier: Apache-2.0 */
/* The check profiles (plan/check.h): one table, so a start implies its continuation by
 * construction and not because call sites pass matching arguments. */
#include "plan/check.h"

#include <stddef.h>

#include "math/real.h"

/*                                              scene committed hard margin min_gap look hard_ics response */
const lcp_check_profile_t lcp_check_profiles[LCP_CHECKS] = {
    [LCP_CHECK_START] = {1, 0, 0, 1, 1, 0, 0, 1},
    [LCP_CHECK_CONTINUE] = {1, 1, 1, 0, 0, 1, 1, 0},
    [LCP_CHECK_FINISH] = {1, 1, 1, 0, 0, 0, 0, 0},
    [LCP_CHECK_RETURN] = {1, 0, 0, 0, 0, 0, 0, 0},
    [LCP_CHECK_HOLD] = {0, 0, 0, 0, 0, 0, 0, 0},
};

lcp_real_t lcp_check_margin_m(const lcp_config_t *cfg, const lcp_check_profile_t *c, lcp_real_t urgency)
{
    return c->margin ? cfg->start_margin_m * (LCP_R(1.0) - urgency) : LCP_R(0.0);
}

lcp_real_t lcp_check_min_gap_s(const lcp_config_t *cfg, const lcp_check_profile_t *c)
{
    return c->min_gap ? cfg->follower_min_gap_s : LCP_R(0.0);
}

lcp_real_t lcp_check_follower_bound_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c,
                                         lcp_real_t start_bound_mps2)
{
    /* never above the hard bound, so a start's follower passes the continuation's bound */
    return c->hard_bound ? cfg->follower_brake_mandatory_mps2 : lcp_fmin(start_bound_mps2, cfg->follower_brake_mandatory_mps2);
}

lcp_real_t lcp_check_response_bound_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c,
                                         lcp_real_t start_bound_mps2)
{
    (void)cfg;
    return c->response ? start_bound_mps2 : LCP_R(0.0);
}

lcp_real_t lcp_check_horizon_s(const lcp_config_t *cfg, const lcp_check_profile_t *c, lcp_real_t T_s)
{
    return c != NULL && c->look ? lcp_fmin(cfg->horizon_s, T_s + cfg->continue_look_s) : cfg->horizon_s;
}

lcp_real_t lcp_check_ics_decel_mps2(const lcp_config_t *cfg, const lcp_check_profile_t *c)
{
    return c != NULL && c->hard_ics ? lcp_fmin(cfg->continue_ics_factor * cfg->ics_decel_mps2, cfg->ics_brake_hardest_mps2)
                                    : cfg->ics_decel_mps2;
}
