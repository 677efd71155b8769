/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file input_record.h
 * @brief Recorded planner inputs (lcp-ecu --record-inputs FILE): the config in effect
 *        and, per tick, the tick time and the lcp_inputs_t the planner was given, in the
 *        versioned layout of docs/recorded-inputs.md. A recording replays the planner
 *        off-line on any target of the same lcp_real_t (test/bench/m4: the emulated
 *        Cortex-M4F and its host twin).
 *
 * File = header, config, records; every integer little-endian (both targets are):
 *   header (32 bytes): magic "LCPINREC" | u32 version | u32 header_bytes | u32 real_bytes |
 *                      u32 max_objects | u32 config_bytes | u32 inputs_bytes
 *   config: the lcp_config_t in effect, config_bytes bytes
 *   record: u64 now_us | lcp_inputs_t, 8 + inputs_bytes bytes, one per planner tick
 * The structs are stored as they are in memory: their layout is fixed for a given
 * lcp_real_t and LCP_MAX_OBJECTS (the _Static_asserts of lcp_types.h; padding is zero).
 */
#ifndef LCP_INPUT_RECORD_H
#define LCP_INPUT_RECORD_H

#include <stdint.h>
#include <stdio.h>

#include "lcp/lcp.h"

#define LCP_INREC_MAGIC "LCPINREC"
#define LCP_INREC_VERSION 1u
#define LCP_INREC_HEADER_BYTES 32u

typedef struct {
    uint8_t magic[8];
    uint32_t version;
    uint32_t header_bytes;
    uint32_t real_bytes;
    uint32_t max_objects;
    uint32_t config_bytes;
    uint32_t inputs_bytes;
} lcp_inrec_header_t;
_Static_assert(sizeof(lcp_inrec_header_t) == LCP_INREC_HEADER_BYTES, "lcp_inrec_header_t layout");

/** The header of this build (real type, capacity, struct sizes). */
void lcp_inrec_header(lcp_inrec_header_t *h);

/**
 * Check a header read from a file against this build. @return 0, or -1 with a one-line
 * reason in msg (not a recording, another version, another real type or capacity).
 */
int lcp_inrec_check(const lcp_inrec_header_t *h, char *msg, size_t msg_len);

/** Write the header and the config to f. @return 0, or -1 (I/O error, errno set). */
int lcp_inrec_begin(FILE *f, const lcp_config_t *cfg);

/** Append one tick's record. @return 0, or -1 (I/O error, errno set). */
int lcp_inrec_write(FILE *f, uint64_t now_us, const lcp_inputs_t *in);

#endif
