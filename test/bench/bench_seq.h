/* SPDX-License-Identifier: Apache-2.0 */
/* The benchmark's closed-loop tick sequences, shared by the host bench (bench_tick.c)
 * and the emulated Cortex-M4 bench (m4/m4_bench.c), so both measure the same ticks.
 * The world is test/unit/sim_helper.c (double); the planner sees it through its inputs. */
#ifndef LCP_BENCH_SEQ_H
#define LCP_BENCH_SEQ_H

#include "sim_helper.h"

/** One sequence: its name and the segment whose ticks are measured. */
typedef struct {
    const char *name;
    lcp_segment_t want; /* LCP_SEG_IDLE for idle */
} bench_seq_t;

/** idle, wait, adjust, motion, abort. */
#define BENCH_SEQ_COUNT 5u
extern const bench_seq_t k_bench_seqs[BENCH_SEQ_COUNT];

/** The sequence called `name`, or NULL. */
const bench_seq_t *bench_seq_find(const char *name);

/** Set up one episode of sequence `which` with n_bg objects in all (background objects
 * in the other lanes, 60..190 m away, fill up to n_bg). */
void bench_episode(sim_t *w, const char *which, int n_bg);

/** Ticks per episode before it starts again. */
#define BENCH_EPISODE_TICKS 800u

/** Per-tick world updates before the inputs are read (the exit distance of adjust). */
void bench_before_tick(sim_t *w);

/** Per-tick updates after the planner's outputs (the request ends on completion). */
void bench_after_tick(sim_t *w, const lcp_outputs_t *out);

#endif
