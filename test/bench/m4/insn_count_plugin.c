/* SPDX-License-Identifier: Apache-2.0 */
/* QEMU TCG plugin: exact guest instruction counts per planner tick of lcp_m4_bench.
 *
 *   qemu-system-arm ... -plugin ./libinsn_count_plugin.so,series=ADDR,begin=ADDR,keep=ADDR,skip=ADDR,out=FILE[,mode=insn]
 *
 * ADDR are the marker functions' addresses (hex, from nm). Every executed instruction
 * adds one to a counter: per translation block (default; an inline add of the block's
 * length at its start: exact as long as no block is left half-way, which in this
 * interrupt-free bare-metal loop only a fault would do) or per instruction (mode=insn,
 * slower; the two are compared by the tests). A block that starts at a marker gets a
 * callback: begin notes the counter, keep appends counter - begin to the series, skip
 * adds it only to the series total, series closes the series (a line in FILE:
 * "series <kept ticks> <all-tick instructions> <kept counts...>"). The counts include
 * the marker calls (~4 instructions a tick). One vCPU: the counter is not atomic. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_abi.h"

__attribute__((visibility("default"))) int qemu_plugin_version = LCP_QEMU_PLUGIN_API_VERSION;
__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                                               int argc, char **argv);

enum { M_SERIES, M_BEGIN, M_KEEP, M_SKIP, M_COUNT };
static const char *const k_names[M_COUNT] = {"series", "begin", "keep", "skip"};

static uint64_t g_addr[M_COUNT];
static uint64_t g_count;  /* guest instructions executed so far */
static uint64_t g_begin;  /* g_count at the last begin marker */
static int g_per_insn;
static FILE *g_out;
static uint64_t *g_kept;  /* this series' kept tick counts */
static size_t g_n_kept, g_cap_kept;
static uint64_t g_series_total;
static int g_open;        /* a series is open */

static void close_series(void)
{
    if (g_open) {
        fprintf(g_out, "series %zu %" PRIu64, g_n_kept, g_series_total);
        for (size_t i = 0; i < g_n_kept; ++i) {
            fprintf(g_out, " %" PRIu64, g_kept[i]);
        }
        fputc('\n', g_out);
        fflush(g_out);
    }
    g_n_kept = 0;
    g_series_total = 0;
}

static void on_marker(unsigned int vcpu, void *userdata)
{
    (void)vcpu;
    switch ((int)(intptr_t)userdata) {
    case M_SERIES:
        close_series();
        g_open = 1;
        break;
    case M_BEGIN:
        g_begin = g_count;
        break;
    case M_KEEP:
        if (g_n_kept == g_cap_kept) {
            g_cap_kept = g_cap_kept ? 2 * g_cap_kept : 1024;
            g_kept = realloc(g_kept, g_cap_kept * sizeof *g_kept);
            if (g_kept == NULL) {
                fprintf(stderr, "insn_count_plugin: out of memory\n");
                exit(1);
            }
        }
        g_kept[g_n_kept++] = g_count - g_begin;
        g_series_total += g_count - g_begin;
        break;
    default: /* M_SKIP */
        g_series_total += g_count - g_begin;
        break;
    }
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    uint64_t pc = qemu_plugin_tb_vaddr(tb);
    /* The marker callback first, so it sees the counter before this block's own adds. */
    for (int m = 0; m < M_COUNT; ++m) {
        if (pc == g_addr[m]) {
            qemu_plugin_register_vcpu_tb_exec_cb(tb, on_marker, QEMU_PLUGIN_CB_NO_REGS, (void *)(intptr_t)m);
        }
    }
    if (g_per_insn) {
        for (size_t i = 0; i < n; ++i) {
            qemu_plugin_register_vcpu_insn_exec_inline(qemu_plugin_tb_get_insn(tb, i), QEMU_PLUGIN_INLINE_ADD_U64,
                                                       &g_count, 1);
        }
    } else {
        qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, (uint64_t)n);
    }
}

static void on_exit(qemu_plugin_id_t id, void *userdata)
{
    (void)id;
    (void)userdata;
    close_series();
    fclose(g_out);
}

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    const char *out = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *eq = strchr(argv[i], '=');
        if (eq == NULL) {
            fprintf(stderr, "insn_count_plugin: argument '%s' is not key=value\n", argv[i]);
            return 1;
        }
        size_t klen = (size_t)(eq - argv[i]);
        int known = 0;
        for (int m = 0; m < M_COUNT; ++m) {
            if (strlen(k_names[m]) == klen && strncmp(argv[i], k_names[m], klen) == 0) {
                g_addr[m] = strtoull(eq + 1, NULL, 16) & ~(uint64_t)1; /* Thumb bit off */
                known = 1;
            }
        }
        if (klen == 3 && strncmp(argv[i], "out", 3) == 0) {
            out = eq + 1;
            known = 1;
        }
        if (klen == 4 && strncmp(argv[i], "mode", 4) == 0) {
            g_per_insn = strcmp(eq + 1, "insn") == 0;
            known = 1;
        }
        if (!known) {
            fprintf(stderr, "insn_count_plugin: unknown argument '%s'\n", argv[i]);
            return 1;
        }
    }
    for (int m = 0; m < M_COUNT; ++m) {
        if (g_addr[m] == 0) {
            fprintf(stderr, "insn_count_plugin: missing %s=ADDR\n", k_names[m]);
            return 1;
        }
    }
    if (out == NULL || (g_out = fopen(out, "w")) == NULL) {
        fprintf(stderr, "insn_count_plugin: cannot write out=%s\n", out != NULL ? out : "(missing)");
        return 1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, on_exit, NULL);
    return 0;
}
