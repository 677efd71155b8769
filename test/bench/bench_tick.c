/* SPDX-License-Identifier: Apache-2.0 */
/* Tick-time benchmark of lcp_planner_tick on representative closed-loop sequences.
 *
 *   bench_tick [--objects N] [--ticks N] [--baseline] [--seq idle|wait|adjust|motion|abort|all] [--stack]
 *              [--repeat R]
 *
 * Sequences: idle, wait, adjust, motion, abort (bench_seq.c, shared with the M4 bench). Each is a closed-loop episode (test/unit/sim_helper.c world) repeated until
 * --ticks ticks of the wanted segment were measured; N background objects (other lanes,
 * 60..190 m away) are added so prediction and collision checks see them. Prints one
 * JSON object per sequence: median/p99/max wall time per tick (CLOCK_MONOTONIC), mean
 * candidates per tick. --baseline sets full_enumeration (no gating, no pruning).
 * --stack runs the ticks on a painted 256 KiB thread stack and reports the high-water
 * mark. --repeat R runs each sequence R times with identical inputs and also reports
 * "filtered_max_us": the largest over ticks of each tick's smallest time over the R
 * runs: the planner's own worst tick without this shared host's scheduling noise (noise
 * rarely hits the same tick in every run; the planner's work is the same in each).
 * Timing is a measurement, not a test: nothing here asserts a time. */
#define _GNU_SOURCE
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_seq.h"

static lcp_planner_t g_planner;

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

typedef struct {
    const char *which;
    int n_obj, baseline;
    unsigned want_ticks;
    uint64_t *samples;
    unsigned n_samples;
    double cand_sum;
    unsigned total_ticks;
} job_t;

static const unsigned char *g_job_frame; /* stack position when run_job starts */

static void run_job(job_t *j)
{
    g_job_frame = (const unsigned char *)__builtin_frame_address(0);
    /* Static, so that the painted stack measures the planner, not the bench. */
    static lcp_config_t cfg;
    static sim_t w;
    static lcp_inputs_t in;
    static lcp_outputs_t out;
    lcp_config_default(&cfg);
    cfg.v_set_mps = 25.0;
    cfg.full_enumeration = j->baseline ? 1u : 0u;
    const lcp_segment_t want = bench_seq_find(j->which)->want;
    uint64_t t_us = 1000000u;
    j->n_samples = 0;
    j->cand_sum = 0.0;
    j->total_ticks = 0;
    while (j->n_samples < j->want_ticks && j->total_ticks < 50u * j->want_ticks) {
        lcp_planner_init(&g_planner, &cfg);
        bench_episode(&w, j->which, j->n_obj);
        for (unsigned k = 0; k < BENCH_EPISODE_TICKS && j->n_samples < j->want_ticks; ++k) {
            bench_before_tick(&w);
            sim_inputs(&w, &in);
            uint64_t t0 = now_ns();
            lcp_planner_tick(&g_planner, t_us, &in, &out);
            uint64_t dt = now_ns() - t0;
            t_us += 20000u;
            j->total_ticks++;
            if (out.segment == want) {
                j->samples[j->n_samples++] = dt;
                j->cand_sum += out.candidates;
            }
            bench_after_tick(&w, &out);
        }
    }
}

#define STACK_BYTES (256u * 1024u)
static unsigned char g_stack[STACK_BYTES] __attribute__((aligned(64)));

static void *thread_main(void *arg)
{
    run_job((job_t *)arg);
    return NULL;
}

int main(int argc, char **argv)
{
    int n_obj = 32, baseline = 0, stack = 0, repeat = 1;
    unsigned ticks = 10000;
    const char *seq = "all";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--objects") && i + 1 < argc) n_obj = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--ticks") && i + 1 < argc) ticks = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--seq") && i + 1 < argc) seq = argv[++i];
        else if (!strcmp(argv[i], "--baseline")) baseline = 1;
        else if (!strcmp(argv[i], "--stack")) stack = 1;
        else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: bench_tick [--objects N] [--ticks N] [--seq idle|wait|adjust|motion|abort|all] [--baseline] [--stack]\n");
            return 64;
        }
    }
    if (n_obj < 0 || n_obj > LCP_MAX_OBJECTS) {
        fprintf(stderr, "bench_tick: --objects must be in 0..%d\n", LCP_MAX_OBJECTS);
        return 64;
    }
    if (repeat < 1 || repeat > 9) {
        fprintf(stderr, "bench_tick: --repeat must be in 1..9\n");
        return 64;
    }
    uint64_t *samples = malloc(sizeof(uint64_t) * ticks); /* the bench allocates, lib/ never does */
    uint64_t *mins = malloc(sizeof(uint64_t) * ticks);
    if (samples == NULL || mins == NULL) return 1;
    for (unsigned i = 0; i < BENCH_SEQ_COUNT; ++i) {
        if (strcmp(seq, "all") != 0 && strcmp(seq, k_bench_seqs[i].name) != 0) continue;
        job_t j = {k_bench_seqs[i].name, n_obj, baseline, ticks, samples, 0, 0.0, 0};
        size_t hw = 0;
        if (stack) {
            memset(g_stack, 0xA5, sizeof g_stack);
            pthread_attr_t a;
            pthread_attr_init(&a);
            pthread_attr_setstack(&a, g_stack, sizeof g_stack);
            pthread_t th;
            pthread_create(&th, &a, thread_main, &j);
            pthread_join(th, NULL);
            size_t k = 0;
            while (k < sizeof g_stack && g_stack[k] == 0xA5) ++k;
            /* Depth below run_job's frame: the planner tick and the bench's own calls
             * (sim_inputs/sim_step are shallow), not the thread start-up above it. */
            hw = (size_t)(g_job_frame - (g_stack + k));
        } else {
            run_job(&j);
        }
        /* Per-tick minimum over the repeats (identical inputs, identical work); the
         * other statistics are those of the last run. */
        unsigned n_min = j.n_samples;
        memcpy(mins, samples, sizeof(uint64_t) * n_min);
        for (int r = 1; r < repeat; ++r) {
            run_job(&j);
            if (j.n_samples < n_min) n_min = j.n_samples;
            for (unsigned q = 0; q < n_min; ++q) {
                if (samples[q] < mins[q]) mins[q] = samples[q];
            }
        }
        uint64_t fmax_ns = 0;
        for (unsigned q = 0; q < n_min; ++q) {
            if (mins[q] > fmax_ns) fmax_ns = mins[q];
        }
        if (j.n_samples == 0) {
            printf("{\"seq\":\"%s\",\"objects\":%d,\"baseline\":%d,\"ticks\":0}\n", j.which, n_obj, baseline);
            continue;
        }
        qsort(samples, j.n_samples, sizeof samples[0], cmp_u64);
        printf("{\"seq\":\"%s\",\"objects\":%d,\"baseline\":%d,\"ticks\":%u,\"median_us\":%.2f,\"p99_us\":%.2f,"
               "\"max_us\":%.2f,\"candidates_per_tick\":%.1f,\"stack_bytes\":%zu,\"sizeof_planner\":%zu,"
               "\"total_ticks\":%u,\"filtered_max_us\":%.2f,\"repeat\":%d}\n",
               j.which, n_obj, baseline, j.n_samples, (double)samples[j.n_samples / 2] / 1e3,
               (double)samples[(j.n_samples * 99u) / 100u] / 1e3, (double)samples[j.n_samples - 1] / 1e3,
               j.cand_sum / (double)j.n_samples,
               hw, sizeof(lcp_planner_t), j.total_ticks, (double)fmax_ns / 1e3, repeat);
    }
    free(samples);
    free(mins);
    return 0;
}
