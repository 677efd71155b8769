/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file e2e.h
 * @brief End-to-end protection of safety-relevant frames (AUTOSAR profile 1 style).
 *
 * Layout (every E2E frame of dbc/lcp.dbc): byte 0 = CRC, byte 1 bits 0..3 = alive
 * counter (+1 mod 16 per frame). CRC = CRC-8 SAE J1850 (poly 0x1D, init 0xFF,
 * xorout 0xFF) over the message's 16-bit data id (low byte, high byte) followed by
 * bytes 1..7, so a frame copied to another id fails its check.
 */
#ifndef LCP_E2E_H
#define LCP_E2E_H

#include <stddef.h>
#include <stdint.h>

/** Plain CRC-8 SAE J1850 of n bytes (init 0xFF, xorout 0xFF). Cost O(n), table-free. */
uint8_t lcp_e2e_crc8_j1850(const uint8_t *data, size_t n);

/** CRC of an 8-byte E2E frame for data_id (over id lo, id hi, bytes 1..7). */
uint8_t lcp_e2e_frame_crc(uint16_t data_id, const uint8_t frame[8]);

/** Write counter (low nibble of byte 1, other bits kept) and CRC into frame. */
void lcp_e2e_protect(uint16_t data_id, uint8_t counter, uint8_t frame[8]);

/** Outcome of checking one received frame. */
typedef enum {
    LCP_E2E_OK = 0,       /**< CRC good, counter = previous + 1 (or first frame) */
    LCP_E2E_BAD_CRC,      /**< CRC mismatch: drop */
    LCP_E2E_REPEATED,     /**< same counter as before: stale copy, drop */
    LCP_E2E_SKIPPED       /**< counter jumped: frames lost, drop this one and resync */
} lcp_e2e_status_t;

/** Receiver state of one E2E message. */
typedef struct {
    uint8_t have_counter;
    uint8_t last_counter;
} lcp_e2e_rx_t;

/**
 * Check frame against data_id and the receiver state; on a good CRC the state takes
 * the received counter (so one lost frame costs one more, then it resynchronises).
 */
lcp_e2e_status_t lcp_e2e_check(lcp_e2e_rx_t *st, uint16_t data_id, const uint8_t frame[8]);

#endif
