/* SPDX-License-Identifier: Apache-2.0 */
/* Closed-loop scenario runner for planner tests (header-only). */
#ifndef LCP_TEST_SCENARIO_RUN_H
#define LCP_TEST_SCENARIO_RUN_H

#include <math.h>
#include <string.h>

#include "sim_helper.h"

typedef struct {
    lcp_behaviour_t first_behaviour;  /* first behaviour of segment 1 */
    unsigned reasons_seen[LCP_REASON_COUNT_];
    unsigned rules_seen[LCP_RULE_COUNT_];     /* ticks each rule bound the command */
    unsigned segments_seen[LCP_SEG_ABORTING + 1];
    unsigned categories_seen[LCP_CAT_D + 1];
    double t_complete, t_motion;
    double max_abs_accel, max_abs_jerk;
    int all_finite;
    uint64_t hash;
} run_result_t;

typedef void (*scenario_hook_t)(sim_t *w, const lcp_outputs_t *out, void *ctx);

/* FNV-1a over the bytes of the outputs. */
static inline uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

static inline void run_scenario(lcp_planner_t *P, sim_t *w, double duration_s, scenario_hook_t hook, void *ctx,
                                run_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->first_behaviour = LCP_BEH_NONE;
    r->t_complete = -1.0;
    r->t_motion = -1.0;
    r->all_finite = 1;
    r->hash = 1469598103934665603ull;
    lcp_inputs_t in;
    lcp_outputs_t out;
    double prev_a = 0.0;
    unsigned n = (unsigned)(duration_s / w->tick_s + 0.5);
    for (unsigned i = 0; i < n; ++i) {
        sim_inputs(w, &in);
        lcp_planner_tick(P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        r->hash = fnv1a(r->hash, &out.accel_mps2, sizeof out.accel_mps2);
        r->hash = fnv1a(r->hash, &out.curvature_1pm, sizeof out.curvature_1pm);
        /* enum values as 4-byte words: the hash of a run does not depend on the field width */
        const uint32_t seg32 = out.segment;
        const uint32_t reason32 = out.reason;
        r->hash = fnv1a(r->hash, &seg32, sizeof seg32);
        r->hash = fnv1a(r->hash, &reason32, sizeof reason32);
        r->hash = fnv1a(r->hash, out.scores, sizeof out.scores);
        r->hash = fnv1a(r->hash, out.preview, sizeof out.preview);
        if (out.segment == LCP_SEG_BEHAVIOUR && r->first_behaviour == LCP_BEH_NONE) {
            r->first_behaviour = out.behaviour;
        }
        r->reasons_seen[out.reason]++;
        r->rules_seen[(unsigned)out.limiting_rule < LCP_RULE_COUNT_ ? out.limiting_rule : LCP_RULE_NONE]++;
        r->segments_seen[out.segment]++;
        r->categories_seen[out.category]++;
        if (out.segment == LCP_SEG_MOTION && r->t_motion < 0) r->t_motion = w->t;
        if (out.segment == LCP_SEG_COMPLETE && r->t_complete < 0) r->t_complete = w->t;
        if (!isfinite(out.accel_mps2) || !isfinite(out.curvature_1pm) || !isfinite(out.steer_angle_rad)) {
            r->all_finite = 0;
        }
        r->max_abs_accel = fmax(r->max_abs_accel, fabs(out.accel_mps2));
        if (i > 0) r->max_abs_jerk = fmax(r->max_abs_jerk, fabs(out.accel_mps2 - prev_a) / w->tick_s);
        prev_a = out.accel_mps2;
        if (hook) hook(w, &out, ctx);
        sim_step(w, &out);
    }
}

#endif
