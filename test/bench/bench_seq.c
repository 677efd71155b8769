/* SPDX-License-Identifier: Apache-2.0 */
#include "bench_seq.h"

#include <string.h>

const bench_seq_t k_bench_seqs[BENCH_SEQ_COUNT] = {
    {"idle", LCP_SEG_IDLE},        /* lane keeping, no request */
    {"wait", LCP_SEG_BEHAVIOUR},   /* segment 1, fast target traffic: wait */
    {"adjust", LCP_SEG_BEHAVIOUR}, /* segment 1 with full sampling: decelerate for an exit */
    {"motion", LCP_SEG_MOTION},    /* segment 2 */
    {"abort", LCP_SEG_ABORTING},   /* return after a cut-in */
};

const bench_seq_t *bench_seq_find(const char *name)
{
    for (unsigned i = 0; i < BENCH_SEQ_COUNT; ++i) {
        if (strcmp(k_bench_seqs[i].name, name) == 0) {
            return &k_bench_seqs[i];
        }
    }
    return NULL;
}

static void add_background(sim_t *w, int n)
{
    for (int i = 0; i < n; ++i) {
        int lane = i % 3;
        double s = (i % 2 ? 1.0 : -1.0) * (60.0 + 10.0 * (double)(i / 2));
        (void)sim_add(w, (uint16_t)(100 + i), lane, s, 25.0 + (double)(i % 5) - 2.0);
    }
}

void bench_episode(sim_t *w, const char *which, int n_bg)
{
    sim_init(w, 25.0, 1, 3);
    if (strcmp(which, "adjust") == 0) {
        sim_add(w, 1, 0, 0.0, 25.0);
        sim_add(w, 2, 0, 20.0, 25.0);
        w->request = (lcp_request_t){LCP_SIDE_RIGHT, 1, 300.0, 0.0, 0, 0};
    } else if (strcmp(which, "wait") == 0) {
        /* A long stream of fast cars in the target lane: segment 1 (wait) throughout. */
        for (int k = 0; k < 4; ++k) {
            sim_add(w, (uint16_t)(1 + k), 0, -10.0 - 25.0 * k, 32.0);
        }
        w->request.direction = LCP_SIDE_RIGHT;
    } else if (strcmp(which, "motion") == 0) {
        w->request.direction = LCP_SIDE_RIGHT;
    } else if (strcmp(which, "abort") == 0) {
        sim_init(w, 25.0, 2, 3);
        sim_obj_t *o = sim_add(w, 7, 0, 2.0, 25.0);
        o->change_at_s = 1.0;
        o->change_T = 2.5;
        o->d_start = 0.0;
        o->change_to_d = 3.5;
        w->request.direction = LCP_SIDE_RIGHT;
    }
    add_background(w, n_bg - w->n > 0 ? n_bg - w->n : 0);
    while (w->n > n_bg && n_bg >= 0 && strcmp(which, "idle") == 0) {
        w->n--; /* idle: exactly n_bg objects */
    }
}

void bench_before_tick(sim_t *w)
{
    if (w->request.has_end) {
        w->request.dist_to_end_m = (lcp_real_t)(w->s < 300.0 ? 300.0 - w->s : 0.0);
    }
}

void bench_after_tick(sim_t *w, const lcp_outputs_t *out)
{
    if (out->segment == LCP_SEG_COMPLETE) {
        w->request.direction = LCP_SIDE_NONE;
    }
    sim_step(w, out);
}
