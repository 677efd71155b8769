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
#include "inproc.h"
#include "inproc_answer.h"
#include "transport.h"

static lcp_ecu_t s_ecu;
static int s_open;
static uint64_t s_period_us;
static uint32_t s_last_sync;
static int s_have_sync;
static unsigned s_last_n;
/* The E2E CRC-8 table (lcp_inproc_pack_crc): packed frames and the answer's checks. */
static uint8_t s_crc8[256];
static uint64_t s_last_t_us;
/* What lcp-ecu prints at start (the key in use), given back with the summary. */
static char s_start_note[LCP_CONFIG_PATH_MAX + 96];

int lcp_inproc_version(void)
{
    return 3;
}

int lcp_inproc_open(const char *config, char *msg, size_t msg_len)
{
    if (s_open) {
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
    memset(&s_ecu, 0, sizeof s_ecu);
    if (lcp_ecu_init(&s_ecu, &cfg, &fopts, period_ms * 1000u, 1) != 0) {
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
        int r = lcp_ecu_set_key(&s_ecu, key, 0);
        mbedtls_platform_zeroize(key, sizeof key);
        if (r != 0) {
            snprintf(msg, msg_len, "mbedTLS cannot set up AES-128-CMAC");
            return -1;
        }
    }
    s_start_note[0] = '\0';
    if (fopts.secoc_key_file[0] != '\0') {
        snprintf(s_start_note, sizeof s_start_note, "lcp-ecu: input authentication required (key from %s, trips from 0)\n",
                 fopts.secoc_key_file);
    }
    s_period_us = (uint64_t)period_ms * 1000u;
    s_last_sync = 0;
    s_have_sync = 0;
    s_last_n = 0;
    s_last_t_us = 0;
    lcp_inproc_answer_reset();
    s_open = 1;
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
        lcp_inproc_answer_frame(fr.id, fr.data, s_crc8);
        s_ecu.frames_out++;
    }
    return at;
}

/* One input frame as lcp-ecu handles it on the bus clock; its answer (a tick on a new
 * SIM_SYNC, the last answer again on a repeated one) goes to out. @return records in out. */
static size_t on_frame(const lcp_frame_t *f, uint8_t *out, size_t at, size_t cap)
{
    static lcp_tx_frame_t last[LCP_TX_MAX_FRAMES]; /* the last tick's answer, for a repeated sync */
    if (f->flags & (LCP_FRAME_ERR | LCP_FRAME_FD | LCP_FRAME_RTR | LCP_FRAME_EFF)) {
        if (f->flags & LCP_FRAME_ERR) {
            s_ecu.rx_errors++;
        }
        return at;
    }
    /* Bus clock: frames belong to the tick of the next sync; time = tick * period. */
    uint64_t now = s_have_sync ? (uint64_t)(s_last_sync + 1u) * s_period_us : 0u;
    lcp_rx_result_t r = lcp_ecu_on_frame(&s_ecu, f->id, f->dlc, f->data, now);
    if (r == LCP_RX_SYNC_REPEAT) {
        at = emit(last, s_last_n, s_last_t_us, out, at, cap);
    }
    if (r == LCP_RX_SYNC_TICK) {
        uint32_t st = s_ecu.rx.sync_tick;
        if (!s_have_sync) {
            lcp_rx_rebase(&s_ecu.rx, (uint64_t)st * s_period_us);
            s_have_sync = 1;
        }
        s_last_sync = st;
        uint64_t t = (uint64_t)st * s_period_us;
        s_last_n = lcp_ecu_tick(&s_ecu, t, st, last);
        s_last_t_us = t;
        at = emit(last, s_last_n, t, out, at, cap);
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
    if (!s_open) {
        return -1;
    }
    size_t at = 0;
    for (size_t k = 0; k < n; ++k) {
        lcp_frame_t f;
        uint64_t t_us;
        if (lcp_bin_decode(in + k * LCP_BIN_RECORD_BYTES, &f, &t_us) != 0) {
            s_ecu.rx_errors++;
            continue;
        }
        at = on_frame(&f, out, at, cap);
    }
    return (long)at;
}

/* ---- frames packed here from physical values (lcp_inproc_pack_*) ---- */

typedef struct {
    uint32_t frame_id;
    int data_id; /* E2E data id, -1: unprotected */
    unsigned counter; /* the last alive counter sent (15 before the first frame) */
    unsigned nsig;
    uint8_t start[LCP_INPROC_PACK_SIGNALS];
    uint8_t length[LCP_INPROC_PACK_SIGNALS];
    uint8_t linear[LCP_INPROC_PACK_SIGNALS];
    double scale[LCP_INPROC_PACK_SIGNALS];
    double offset[LCP_INPROC_PACK_SIGNALS];
    double lo[LCP_INPROC_PACK_SIGNALS];
    double hi[LCP_INPROC_PACK_SIGNALS];
} pack_layout_t;

static pack_layout_t s_lay[LCP_INPROC_PACK_LAYOUTS];
static unsigned s_nlay;

void lcp_inproc_pack_crc(const uint8_t table[256])
{
    memcpy(s_crc8, table, sizeof s_crc8);
}

int lcp_inproc_pack_layout(unsigned idx, uint32_t frame_id, int data_id, unsigned nsig, const uint8_t *start,
                           const uint8_t *length, const uint8_t *linear, const double *scale, const double *offset,
                           const double *lo, const double *hi)
{
    if (idx >= LCP_INPROC_PACK_LAYOUTS || nsig > LCP_INPROC_PACK_SIGNALS || data_id > 0xFFFF) {
        return -1;
    }
    pack_layout_t *l = &s_lay[idx];
    memset(l, 0, sizeof *l);
    l->frame_id = frame_id;
    l->data_id = data_id;
    l->counter = 15u;
    l->nsig = nsig;
    for (unsigned i = 0; i < nsig; ++i) {
        if (length[i] == 0u || start[i] + length[i] > 64u) {
            return -1;
        }
        l->start[i] = start[i];
        l->length[i] = length[i];
        l->linear[i] = linear[i];
        l->scale[i] = scale[i];
        l->offset[i] = offset[i];
        l->lo[i] = lo[i];
        l->hi[i] = hi[i];
    }
    if (idx >= s_nlay) {
        s_nlay = idx + 1u;
    }
    return 0;
}

long lcp_inproc_pack_feed(const uint16_t *msgs, size_t nmsg, const double *vals, size_t nvals, uint8_t *payloads,
                          uint8_t *out, size_t cap, uint32_t *sat, size_t sat_cap, size_t *n_sat)
{
    if (!s_open) {
        return -1;
    }
    /* Checked first, so a bad call feeds nothing. */
    size_t need = 0;
    for (size_t m = 0; m < nmsg; ++m) {
        if (msgs[m] >= s_nlay) {
            return -2;
        }
        need += s_lay[msgs[m]].nsig;
    }
    if (need != nvals) {
        return -2;
    }
    for (size_t i = 0; i < nvals; ++i) {
        if (!isfinite(vals[i])) {
            return -3 - (long)i;
        }
    }
    *n_sat = 0;
    size_t at = 0;
    size_t v = 0;
    for (size_t m = 0; m < nmsg; ++m) {
        pack_layout_t *l = &s_lay[msgs[m]];
        uint64_t w = 0;
        for (unsigned i = 0; i < l->nsig; ++i, ++v) {
            double x = vals[v];
            if (!(l->lo[i] <= x && x <= l->hi[i])) {
                x = x < l->lo[i] ? l->lo[i] : l->hi[i];
                if (*n_sat < sat_cap) {
                    sat[*n_sat] = (uint32_t)v;
                }
                ++*n_sat;
            }
            /* cantools' raw value, round half to even as Python's round() */
            double raw = l->linear[i] ? nearbyint((x - l->offset[i]) / l->scale[i]) : nearbyint(x);
            uint64_t mask = l->length[i] == 64u ? ~(uint64_t)0 : (((uint64_t)1 << l->length[i]) - 1u);
            w |= ((uint64_t)(int64_t)raw & mask) << l->start[i];
        }
        if (l->data_id >= 0) {
            /* the alive counter in byte 1 bits 0..3, then CRC-8 over the data id and bytes 1..7 into byte 0 */
            l->counter = (l->counter + 1u) & 15u;
            w |= (uint64_t)l->counter << 8;
            unsigned did = (unsigned)l->data_id;
            uint8_t x = s_crc8[s_crc8[0xFFu ^ (did & 0xFFu)] ^ (did >> 8)];
            uint64_t rest = w >> 8;
            for (unsigned k = 1; k < 8u; ++k) {
                x = s_crc8[x ^ (uint8_t)rest];
                rest >>= 8;
            }
            w |= (uint64_t)(x ^ 0xFFu);
        }
        lcp_frame_t f;
        memset(&f, 0, sizeof f);
        f.id = l->frame_id;
        f.dlc = 8;
        uint64_t bytes = w;
        for (unsigned k = 0; k < 8u; ++k) {
            f.data[k] = (uint8_t)bytes;
            bytes >>= 8;
        }
        if (payloads != NULL) {
            memcpy(payloads + 8u * m, f.data, 8u);
        }
        at = on_frame(&f, out, at, cap);
    }
    return (long)at;
}

void lcp_inproc_close(char *buf, size_t len)
{
    if (!s_open) {
        if (len > 0u) {
            buf[0] = '\0';
        }
        return;
    }
    FILE *f = fmemopen(buf, len, "w");
    if (f != NULL) {
        fputs(s_start_note, f);
        lcp_ecu_summary(f, &s_ecu);
        fclose(f);
    }
    lcp_ecu_free(&s_ecu);
    s_open = 0;
}
