/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file tx.h
 * @brief Transmit side: planner outputs and diagnostics -> E2E-protected frames.
 *        Every value is clamped to its DBC range before the (non-saturating) generated
 *        encoder sees it.
 */
#ifndef LCP_TX_H
#define LCP_TX_H

#include <stdint.h>

#include "lcp/lcp.h"
#include "lcp_dbc_meta.h"

/** Most frames one tick sends: command, status, status2, diag, diag2, the SecOC diag
 *  (with authentication), one preview frame per point, scores, and the pattern groups. */
#define LCP_TX_MAX_FRAMES (6u + LCP_PREVIEW_POINTS + 1u + LCP_DBC_LCP_PATTERN_GROUPS)

typedef struct {
    uint32_t id;
    uint8_t data[8];
} lcp_tx_frame_t;

typedef struct {
    uint16_t tick_time_us, worst_tick_us, deadline_misses, e2e_errors;
    uint16_t clipped, timeouts, tx_dropped, rx_errors;
} lcp_tx_diag_t;

typedef struct {
    uint8_t cmd_counter, status_counter, status2_counter, alive_counter;
    uint32_t clamped; /* values clamped to their DBC range before encoding */
} lcp_tx_t;

void lcp_tx_init(lcp_tx_t *tx);

/** Clamp x to [lo, hi]; NaN -> lo (the generated encoders must never see NaN). Counts in tx. */
double lcp_tx_clamp(lcp_tx_t *tx, double x, double lo, double hi);

/**
 * Frames of one tick. slow = 1 on every 5th tick adds diag, preview, scores, pattern.
 * @return number of frames written to out (<= LCP_TX_MAX_FRAMES).
 */
unsigned lcp_tx_build(lcp_tx_t *tx, const lcp_outputs_t *o, uint8_t faults, uint32_t tick, const lcp_tx_diag_t *diag,
                      int slow, lcp_tx_frame_t out[LCP_TX_MAX_FRAMES]);

/** SecOC counters (LCP_SECOC_DIAG), each saturated to 16 bits by the caller. */
typedef struct {
    uint16_t cycles_rejected, frames_dropped, auth_rejected, syncs;
} lcp_tx_secoc_diag_t;

/** The LCP_SECOC_DIAG frame. */
void lcp_tx_secoc_diag(const lcp_tx_secoc_diag_t *d, lcp_tx_frame_t *out);

/** LCP_ALIVE state values (the DBC's VAL_ table). */
#define LCP_ALIVE_READY 0u
#define LCP_ALIVE_RUNNING 1u

/** The readiness / heartbeat frame: state LCP_ALIVE_*, ticks run so far. */
void lcp_tx_alive(lcp_tx_t *tx, unsigned state, uint32_t ticks, lcp_tx_frame_t *out);

#endif
