/* SPDX-License-Identifier: Apache-2.0 */
/* The longitudinal command as the minimum over the bounds of the active rules, and the
 * rule of the smallest one (lcp_rules.h). Not installed. */
#ifndef LCP_RULES_BOUND_H
#define LCP_RULES_BOUND_H

#include "lcp/lcp_config.h"
#include "lcp/lcp_rules.h"
#include "math/real.h"
#include "util.h"

/** The command so far: the minimum of the bounds applied, and the rule that set it. */
typedef struct {
    lcp_real_t a_mps2;         /* LCP_NO_LIMIT_MPS2 while no bound is active */
    lcp_rule_t rule;           /* LCP_RULE_NONE while no bound is active */
    uint32_t disabled;         /* cfg.rules_disabled: rules that do not bind */
} lcp_bound_t;

/** No bound yet; rules_disabled of cfg. Cost O(1). */
static inline void lcp_bound_init(lcp_bound_t *b, const lcp_config_t *cfg)
{
    b->a_mps2 = LCP_NO_LIMIT_MPS2;
    b->rule = LCP_RULE_NONE;
    b->disabled = cfg->rules_disabled;
}

/** Rule r bounds the command at a_mps2 (LCP_NO_LIMIT_MPS2: r is not active). The value is
 *  lcp_fmin() of the command and a_mps2 - the same operation, in the same order, as a
 *  chain of lcp_fmin() over the bounds; r becomes the limiting rule when it lowers the
 *  command (the first of equal bounds keeps it). A disabled rule does not bind. */
static inline void lcp_bound_min(lcp_bound_t *b, lcp_rule_t r, lcp_real_t a_mps2)
{
    if ((b->disabled & LCP_RULE_BIT(r)) != 0u) {
        return;
    }
    lcp_real_t m = lcp_fmin(b->a_mps2, a_mps2);
    if (m < b->a_mps2) {
        b->rule = r;
    }
    b->a_mps2 = m;
}

/** Rule r decides the command alone (the other rules' predicates exclude this case: the
 *  host's own motion is lost). Cost O(1). */
static inline void lcp_bound_only(lcp_bound_t *b, lcp_rule_t r, lcp_real_t a_mps2)
{
    b->a_mps2 = a_mps2;
    b->rule = r;
}

#endif /* LCP_RULES_BOUND_H */
