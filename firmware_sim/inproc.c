/* SPDX-License-Identifier: Apache-2.0 */
/* The ECU core in the caller's process, for lockstep co-simulation over a function call
 * instead of pipes (tools/lcptools/inproc.py loads it with ctypes). It runs what
 * `lcp-ecu --stream - --out - --format binary --clock bus` runs: the same config
 * checks, the same frame handling, the same tick on each SIM_SYNC and the same answer
 * to a repeated one; frames in and out are the binary records of transport.h. One
 * instance per process (the ECU state is static, as in lcp-ecu). */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mbedtls/platform_util.h>

#include "config_file.h"
#include "ecu.h"
#include "transport.h"

static lcp_ecu_t g_ecu;
static int g_open;
static uint64_t g_period_us;
static uint32_t g_last_sync;
static int g_have_sync;
static lcp_tx_frame_t g_last[LCP_TX_MAX_FRAMES];
static unsigned g_last_n;
static uint64_t g_last_t_us;
/* What lcp-ecu prints at start (the key in use), given back with the summary. */
static char g_start_note[LCP_CONFIG_PATH_MAX + 96];

/* The ABI version of this file's functions (checked by the loader). */
int lcp_inproc_version(void)
{
    return 1;
}

/**
 * Start the ECU with an optional config file (NULL: defaults), as lcp-ecu does at start.
 * @return 0, or -1 with a one-line reason in msg (config rejected, key unreadable, already open).
 */
int lcp_inproc_open(const char *config, char *msg, size_t msg_len)
{
    if (g_open) {
        snprintf(msg, msg_len, "the in-process ECU is already open in this process");
        return -1;
    }
    unsigned period_ms = 20;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t fopts = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    const char *name = config != NULL ? config : "config";
    if (config != NULL && lcp_config_load(config, &cfg, &fopts, msg, msg_len) != 0) {
        return -1;
    }
    if (fopts.tick_s_set) {
        unsigned from_file = (unsigned)lround(cfg.tick_s * 1000.0);
        if (fabs(cfg.tick_s * 1000.0 - (double)from_file) > 1e-9 || from_file < 5u || from_file > 100u) {
            snprintf(msg, msg_len, "%s: tick_s = %g is not a whole number of ms in 5..100", name, cfg.tick_s);
            return -1;
        }
        period_ms = from_file;
    }
    char why[256];
    if (lcp_ecu_check_config(&cfg, period_ms * 1000u, why, sizeof why) != 0) {
        snprintf(msg, msg_len, "%s: %s", name, why);
        return -1;
    }
    if (fopts.secoc_state_file[0] != '\0') {
        snprintf(msg, msg_len, "%s: secoc.state_file needs lcp-ecu as a process (use the pipe transport)", name);
        return -1;
    }
    memset(&g_ecu, 0, sizeof g_ecu);
    if (lcp_ecu_init(&g_ecu, &cfg, &fopts, period_ms * 1000u, 1) != 0) {
        snprintf(msg, msg_len, "planner config rejected (period %u ms)", period_ms);
        return -1;
    }
    if (fopts.secoc_key_file[0] != '\0') {
        uint8_t key[LCP_SECOC_KEY_BYTES];
        char kmsg[LCP_CONFIG_PATH_MAX + 128];
        if (lcp_secoc_load_key(fopts.secoc_key_file, key, kmsg, sizeof kmsg) != 0) {
            snprintf(msg, msg_len, "%s: %s", name, kmsg);
            return -1;
        }
        int r = lcp_ecu_set_key(&g_ecu, key, 0);
        mbedtls_platform_zeroize(key, sizeof key);
        if (r != 0) {
            snprintf(msg, msg_len, "mbedTLS cannot set up AES-128-CMAC");
            return -1;
        }
    }
    g_start_note[0] = '\0';
    if (fopts.secoc_key_file[0] != '\0') {
        snprintf(g_start_note, sizeof g_start_note, "lcp-ecu: input authentication required (key from %s, trips from 0)\n",
                 fopts.secoc_key_file);
    }
    g_period_us = (uint64_t)period_ms * 1000u;
    g_last_sync = 0;
    g_have_sync = 0;
    g_last_n = 0;
    g_last_t_us = 0;
    g_open = 1;
    return 0;
}

/* Append frames as records to out[cap records]; counts them as lcp-ecu does. @return records written. */
static size_t emit(const lcp_tx_frame_t *f, unsigned n, uint64_t t_us, uint8_t *out, size_t at, size_t cap)
{
    for (unsigned i = 0; i < n && at < cap; ++i, ++at) {
        lcp_frame_t fr;
        memset(&fr, 0, sizeof fr);
        fr.id = f[i].id;
        fr.dlc = 8;
        memcpy(fr.data, f[i].data, 8);
        lcp_bin_encode(out + at * LCP_BIN_RECORD_BYTES, t_us, &fr);
        g_ecu.frames_out++;
    }
    return at;
}

/**
 * Feed n input records (in[n * LCP_BIN_RECORD_BYTES]); the frames the ECU sends meanwhile
 * (a tick per SIM_SYNC) go to out as records, at most cap (LCP_TX_MAX_FRAMES per SIM_SYNC
 * fed always fit). @return the number of output records, or -1 when not open.
 */
long lcp_inproc_feed(const uint8_t *in, size_t n, uint8_t *out, size_t cap)
{
    if (!g_open) {
        return -1;
    }
    size_t at = 0;
    for (size_t k = 0; k < n; ++k) {
        lcp_frame_t f;
        uint64_t t_us;
        if (lcp_bin_decode(in + k * LCP_BIN_RECORD_BYTES, &f, &t_us) != 0) {
            g_ecu.rx_errors++;
            continue;
        }
        if (f.flags & (LCP_FRAME_ERR | LCP_FRAME_FD | LCP_FRAME_RTR | LCP_FRAME_EFF)) {
            if (f.flags & LCP_FRAME_ERR) {
                g_ecu.rx_errors++;
            }
            continue;
        }
        /* Bus clock: frames belong to the tick of the next sync; time = tick * period. */
        uint64_t now = g_have_sync ? (uint64_t)(g_last_sync + 1u) * g_period_us : 0u;
        lcp_rx_result_t r = lcp_ecu_on_frame(&g_ecu, f.id, f.dlc, f.data, now);
        if (r == LCP_RX_SYNC_REPEAT) {
            at = emit(g_last, g_last_n, g_last_t_us, out, at, cap);
        }
        if (r == LCP_RX_SYNC_TICK) {
            uint32_t st = g_ecu.rx.sync_tick;
            if (!g_have_sync) {
                lcp_rx_rebase(&g_ecu.rx, (uint64_t)st * g_period_us);
                g_have_sync = 1;
            }
            g_last_sync = st;
            uint64_t t = (uint64_t)st * g_period_us;
            g_last_n = lcp_ecu_tick(&g_ecu, t, st, g_last);
            g_last_t_us = t;
            at = emit(g_last, g_last_n, t, out, at, cap);
        }
    }
    return (long)at;
}

/** Stop: the summary lcp-ecu prints at exit goes to buf (NUL-terminated, cut at len). */
void lcp_inproc_close(char *buf, size_t len)
{
    if (!g_open) {
        if (len > 0u) {
            buf[0] = '\0';
        }
        return;
    }
    FILE *f = fmemopen(buf, len, "w");
    if (f != NULL) {
        fputs(g_start_note, f);
        lcp_ecu_summary(f, &g_ecu);
        fclose(f);
    }
    lcp_ecu_free(&g_ecu);
    g_open = 0;
}
