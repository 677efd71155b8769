/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: candump text -> stream parser -> rx (validity, E2E, object list) ->
 * planner tick on every SIM_SYNC -> tx. Outputs are checked frame by frame. An input that
 * starts with the line "#secoc" runs with authentication required (docs/secoc.md) under
 * the fixed key below (corpus/stream/secoc_*.log are signed with it), so the
 * authenticator, sync and hold/release paths are fuzzed too. */
#include <stdint.h>
#include <string.h>

#include "ecu.h"
#include "fuzz_check.h"
#include "transport.h"

static lcp_ecu_t g_ecu;

/* The fuzzing key: 00 01 .. 0f (tools/lcptools/secoc.py signs the seeds with it). */
static const uint8_t k_fuzz_key[LCP_SECOC_KEY_BYTES] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t opts = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    if (lcp_ecu_init(&g_ecu, &cfg, &opts, 20000u, 1) != 0) {
        abort();
    }
    int secoc = size >= 7u && memcmp(data, "#secoc\n", 7) == 0;
    if (secoc && lcp_ecu_set_key(&g_ecu, k_fuzz_key, 0) != 0) {
        abort();
    }
    char line[LCP_STREAM_LINE_MAX * 2];
    size_t pos = 0;
    double a_prev = NAN;
    while (pos < size) {
        size_t n = 0;
        while (pos < size && data[pos] != '\n' && n + 1 < sizeof line) {
            line[n++] = (char)data[pos++];
        }
        while (pos < size && data[pos] != '\n') {
            ++pos; /* overlong: the rest of the line goes with it */
        }
        ++pos;
        line[n] = '\0';
        lcp_frame_t f;
        uint64_t t_us;
        char iface[32];
        if (lcp_stream_parse(line, &f, &t_us, iface, sizeof iface) != 0) {
            continue;
        }
        FUZZ_REQUIRE(f.dlc <= 64u, "dlc");
        if (f.flags & (LCP_FRAME_ERR | LCP_FRAME_FD | LCP_FRAME_RTR | LCP_FRAME_EFF)) {
            continue;
        }
        lcp_rx_result_t r = lcp_ecu_on_frame(&g_ecu, f.id, f.dlc, f.data, (uint64_t)g_ecu.rx.sync_tick * 20000u);
        if (r == LCP_RX_SYNC_TICK) {
            lcp_tx_frame_t out[LCP_TX_MAX_FRAMES];
            unsigned k = lcp_ecu_tick(&g_ecu, (uint64_t)g_ecu.rx.sync_tick * 20000u + 20000u, g_ecu.rx.sync_tick, out);
            fuzz_check_frames(out, k, &cfg, 0.02, &a_prev);
        }
    }
    /* What was held back is never more than the largest cycle. */
    for (unsigned g = 0; g < LCP_SECOC_GROUPS; ++g) {
        FUZZ_REQUIRE(g_ecu.secoc.g[g].n_held <= LCP_SECOC_MAX_HELD, "held frames");
    }
    FUZZ_REQUIRE(secoc == (int)g_ecu.secoc.required, "authentication state");
    lcp_ecu_free(&g_ecu);
    return 0;
}
