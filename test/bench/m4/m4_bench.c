/* SPDX-License-Identifier: Apache-2.0 */
/* The tick benchmark as one program for the emulated Cortex-M4F (QEMU mps2-an386,
 * semihosting) and, built from the same source, for the host (to check the counting
 * method against callgrind and the emulated commands against a host build).
 *
 *   lcp_m4_bench [--seq NAME|all] [--objects N[,N...]] [--ticks N] [--trace N]
 *   lcp_m4_bench --replay FILE
 *
 * Each series (sequence x object count) runs bench_seq.c's closed-loop episodes until
 * --ticks ticks of the sequence's segment were seen. Instructions are counted outside
 * the program by the QEMU plugin insn_count_plugin.c, which watches the marker
 * functions below: m4_mark_series() opens a series, m4_mark_begin() and
 * m4_mark_keep()/m4_mark_skip() bracket each planner tick (keep: the tick is in the
 * sequence's segment and counts). The program prints one JSON line per series (ticks,
 * stack high-water mark of the tick) in the same order. --trace N instead prints the
 * first N ticks' commands of one sequence (no markers), for the host/target comparison.
 * --replay FILE runs the planner on recorded inputs (lcp-ecu --record-inputs, read with
 * semihosting file I/O on the target) as one series of every tick, and prints one line
 * per tick: tick segment behaviour reason objects candidates feasible, the bits of the
 * three commands and a hash of every output field (the cross-target comparison).
 * Exit status 0, or 2 on bad arguments. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_seq.h"
#include "input_record.h"

/* Markers: distinct bodies (no identical-code folding), never inlined, never removed. */
volatile uint32_t g_m4_mark;
__attribute__((noinline, noipa, used)) void m4_mark_series(void) { g_m4_mark = 1u; }
__attribute__((noinline, noipa, used)) void m4_mark_begin(void) { g_m4_mark = 2u; }
__attribute__((noinline, noipa, used)) void m4_mark_keep(void) { g_m4_mark = 3u; }
__attribute__((noinline, noipa, used)) void m4_mark_skip(void) { g_m4_mark = 4u; }

static lcp_planner_t g_planner;
static lcp_config_t g_cfg;
static sim_t g_world;
static lcp_inputs_t g_in;
static lcp_outputs_t g_out;

/* Stack painting: the words below the caller's frame are filled with a pattern before a
 * series, and the lowest overwritten word afterwards gives the depth the ticks used. */
#define PAINT_WORDS (48u * 1024u / 4u) /* 48 KiB below the series frame: 6x the target */
#define PAINT_GAP_WORDS 128u           /* left alone: the painter's own frame */
#define PAINT_PATTERN 0xA5C3A5C3u
/* Bare metal only: on a host, memory below the stack pointer may be unmapped (valgrind,
 * guard pages); the host's stack figure comes from bench_tick --stack instead. */
#if defined(__arm__) && !defined(__linux__)
#define PAINT_STACK 1
#else
#define PAINT_STACK 0
#endif

__attribute__((noinline)) static void paint(volatile uint32_t *top)
{
    for (uint32_t k = PAINT_GAP_WORDS; k < PAINT_WORDS; ++k) {
        top[-(int32_t)k] = PAINT_PATTERN;
    }
}

static uint32_t painted_depth_bytes(volatile const uint32_t *top)
{
    uint32_t k = PAINT_WORDS - 1u;
    while (k >= PAINT_GAP_WORDS && top[-(int32_t)k] == PAINT_PATTERN) {
        --k;
    }
    return k * 4u;
}

static void one_tick(uint64_t *t_us)
{
    bench_before_tick(&g_world);
    sim_inputs(&g_world, &g_in);
    lcp_planner_tick(&g_planner, *t_us, &g_in, &g_out);
    *t_us += 20000u;
}

/* One series; prints its JSON line. */
__attribute__((noinline)) static void run_series(const bench_seq_t *seq, int n_obj, unsigned want_ticks)
{
    /* Through an integer: the painter writes below this frame on purpose. */
    volatile uint32_t *top = (volatile uint32_t *)(uintptr_t)__builtin_frame_address(0);
    if (PAINT_STACK) {
        paint(top);
    }
    m4_mark_series();
    unsigned kept = 0, total = 0;
    double cand_sum = 0.0;
    uint64_t t_us = 1000000u;
    while (kept < want_ticks && total < 50u * want_ticks) {
        lcp_planner_init(&g_planner, &g_cfg);
        bench_episode(&g_world, seq->name, n_obj);
        for (unsigned k = 0; k < BENCH_EPISODE_TICKS && kept < want_ticks; ++k) {
            bench_before_tick(&g_world);
            sim_inputs(&g_world, &g_in);
            m4_mark_begin();
            lcp_planner_tick(&g_planner, t_us, &g_in, &g_out);
            if (g_out.segment == seq->want) {
                m4_mark_keep();
                ++kept;
                cand_sum += (double)g_out.candidates;
            } else {
                m4_mark_skip();
            }
            t_us += 20000u;
            ++total;
            bench_after_tick(&g_world, &g_out);
        }
    }
    long depth = PAINT_STACK ? (long)painted_depth_bytes(top) : -1L; /* -1: not measured */
    printf("{\"seq\":\"%s\",\"objects\":%d,\"real\":\"%s\",\"ticks\":%u,\"total_ticks\":%u,"
           "\"candidates_per_tick\":%.1f,\"stack_bytes\":%ld,\"sizeof_planner\":%lu}\n",
           seq->name, n_obj, LCP_REAL_NAME, kept, total, kept ? cand_sum / (double)kept : 0.0,
           depth, (unsigned long)sizeof(lcp_planner_t));
}

/* --trace: the first n ticks of one sequence, commands printed with round-trip digits. */
static void run_trace(const bench_seq_t *seq, int n_obj, unsigned n)
{
    uint64_t t_us = 1000000u;
    lcp_planner_init(&g_planner, &g_cfg);
    bench_episode(&g_world, seq->name, n_obj);
    printf("tick segment behaviour reason accel_mps2 curvature_1pm steer_angle_rad\n");
    for (unsigned k = 0; k < n; ++k) {
        one_tick(&t_us);
        printf("%u %d %d %d %.9g %.9g %.9g\n", k, (int)g_out.segment, (int)g_out.behaviour, (int)g_out.reason,
               (double)g_out.accel_mps2, (double)g_out.curvature_1pm, (double)g_out.steer_angle_rad);
        bench_after_tick(&g_world, &g_out);
    }
}

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) {
        h = (h ^ b[i]) * 1099511628211ull;
    }
    return h;
}

#define HASH_FIELD(h, o, f) fnv1a((h), &(o)->f, sizeof (o)->f)

/* Every field of the outputs, field by field (padding bytes are not part of the result). */
static uint64_t outputs_hash(const lcp_outputs_t *o)
{
    uint64_t h = 1469598103934665603ull;
    h = HASH_FIELD(h, o, accel_mps2);
    h = HASH_FIELD(h, o, curvature_1pm);
    h = HASH_FIELD(h, o, steer_angle_rad);
    h = HASH_FIELD(h, o, active);
    h = HASH_FIELD(h, o, behaviour);
    h = HASH_FIELD(h, o, segment);
    h = HASH_FIELD(h, o, side);
    h = HASH_FIELD(h, o, grid8);
    h = HASH_FIELD(h, o, state5);
    h = HASH_FIELD(h, o, category);
    h = HASH_FIELD(h, o, allowed);
    h = HASH_FIELD(h, o, gap);
    h = HASH_FIELD(h, o, gap_leader_id);
    h = HASH_FIELD(h, o, gap_follower_id);
    h = HASH_FIELD(h, o, t_behaviour_s);
    h = HASH_FIELD(h, o, t_lateral_s);
    h = HASH_FIELD(h, o, follower_brake_mps2);
    h = HASH_FIELD(h, o, scores);
    h = HASH_FIELD(h, o, pattern_now);
    h = HASH_FIELD(h, o, reason);
    h = HASH_FIELD(h, o, limiting_rule);
    h = HASH_FIELD(h, o, check_rule);
    h = HASH_FIELD(h, o, input_error);
    h = HASH_FIELD(h, o, tick);
    h = HASH_FIELD(h, o, candidates);
    h = HASH_FIELD(h, o, feasible);
    h = HASH_FIELD(h, o, preview_count);
    h = HASH_FIELD(h, o, preview);
    return h;
}

static unsigned long long real_bits(lcp_real_t x)
{
    if (sizeof x == 4u) {
        uint32_t u;
        memcpy(&u, &x, sizeof u);
        return u;
    }
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* --replay: one series of every recorded tick. @return 0, or 2 (no such file, not a
 * recording of this build's layout, cut inside a record). */
__attribute__((noinline)) static int run_replay(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "lcp_m4_bench: cannot open %s\n", path);
        return 2;
    }
    lcp_inrec_header_t h;
    char msg[160] = "shorter than the header and the config";
    if (fread(&h, sizeof h, 1u, f) != 1u || lcp_inrec_check(&h, msg, sizeof msg) != 0 ||
        fread(&g_cfg, sizeof g_cfg, 1u, f) != 1u) {
        fprintf(stderr, "lcp_m4_bench: %s: %s\n", path, msg);
        fclose(f);
        return 2;
    }
    if (lcp_planner_init(&g_planner, &g_cfg) != LCP_OK) {
        fprintf(stderr, "lcp_m4_bench: %s: the recorded config is rejected by this build\n", path);
        fclose(f);
        return 2;
    }
    volatile uint32_t *top = (volatile uint32_t *)(uintptr_t)__builtin_frame_address(0);
    if (PAINT_STACK) {
        paint(top);
    }
    m4_mark_series();
    unsigned n = 0;
    uint64_t t_us = 0;
    int rc = 0;
    printf("tick segment behaviour reason objects candidates feasible accel curvature steer hash\n");
    for (;;) {
        size_t got = fread(&t_us, sizeof t_us, 1u, f);
        if (got != 1u) {
            break;
        }
        if (fread(&g_in, sizeof g_in, 1u, f) != 1u) {
            fprintf(stderr, "lcp_m4_bench: %s: cut inside record %u\n", path, n);
            rc = 2;
            break;
        }
        m4_mark_begin();
        lcp_planner_tick(&g_planner, t_us, &g_in, &g_out);
        m4_mark_keep();
        printf("%u %d %d %d %d %u %u %llx %llx %llx %016llx\n", n, (int)g_out.segment, (int)g_out.behaviour,
               (int)g_out.reason, (int)g_in.object_count, (unsigned)g_out.candidates, (unsigned)g_out.feasible,
               real_bits(g_out.accel_mps2), real_bits(g_out.curvature_1pm), real_bits(g_out.steer_angle_rad),
               (unsigned long long)outputs_hash(&g_out));
        ++n;
    }
    fclose(f);
    long depth = PAINT_STACK ? (long)painted_depth_bytes(top) : -1L;
    printf("{\"replay\":\"%s\",\"real\":\"%s\",\"ticks\":%u,\"total_ticks\":%u,\"stack_bytes\":%ld}\n", path,
           LCP_REAL_NAME, n, n, depth);
    m4_mark_series(); /* closes the series */
    return rc;
}

static int usage(void)
{
    fprintf(stderr, "usage: lcp_m4_bench [--seq idle|wait|adjust|motion|abort|all] [--objects N[,N...]] "
                    "[--ticks N] [--trace N]\n       lcp_m4_bench --replay FILE\n");
    return 2;
}

int main(int argc, char **argv)
{
    const char *seq = "all";
    const char *objects = "32";
    unsigned ticks = 200, trace = 0;
    if (argc == 3 && !strcmp(argv[1], "--replay")) {
        return run_replay(argv[2]);
    }
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--seq") && i + 1 < argc) {
            seq = argv[++i];
        } else if (!strcmp(argv[i], "--objects") && i + 1 < argc) {
            objects = argv[++i];
        } else if (!strcmp(argv[i], "--ticks") && i + 1 < argc) {
            ticks = (unsigned)strtoul(argv[++i], NULL, 10);
        } else if (!strcmp(argv[i], "--trace") && i + 1 < argc) {
            trace = (unsigned)strtoul(argv[++i], NULL, 10);
        } else {
            return usage();
        }
    }
    if ((strcmp(seq, "all") != 0 && bench_seq_find(seq) == NULL) || ticks == 0u) {
        return usage();
    }
    lcp_config_default(&g_cfg);
    g_cfg.v_set_mps = 25.0;
    if (trace > 0u) {
        if (bench_seq_find(seq) == NULL) {
            return usage();
        }
        run_trace(bench_seq_find(seq), atoi(objects), trace);
        return 0;
    }
    for (unsigned i = 0; i < BENCH_SEQ_COUNT; ++i) {
        if (strcmp(seq, "all") != 0 && strcmp(seq, k_bench_seqs[i].name) != 0) {
            continue;
        }
        const char *p = objects;
        while (*p != '\0') {
            char *end = NULL;
            long n = strtol(p, &end, 10);
            if (end == p || n < 0 || n > LCP_MAX_OBJECTS) {
                return usage();
            }
            run_series(&k_bench_seqs[i], (int)n, ticks);
            p = *end == ',' ? end + 1 : end;
        }
    }
    m4_mark_series(); /* closes the last series */
    return 0;
}
