/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file inproc.h
 * @brief lcp-ecu's stream mode as function calls (inproc.c, built as liblcp_ecu_inproc.so
 *        and loaded by tools/lcptools/inproc.py): `lcp-ecu --stream - --out - --format binary
 *        --clock bus` in the caller's process. One instance per process (static state).
 */
#ifndef LCP_INPROC_H
#define LCP_INPROC_H

#include <stddef.h>
#include <stdint.h>

/** @return the ABI version of these functions (1); the loader checks it. */
int lcp_inproc_version(void);

/**
 * Start the ECU with the config file `config` (NULL: the defaults), with lcp-ecu's checks
 * (tick_s, the bus ranges, the SecOC key file; secoc.state_file is refused).
 * @return 0, or -1 with a one-line reason in msg[msg_len] (also when already open).
 * Cost: reads the config and key files; no allocation.
 */
int lcp_inproc_open(const char *config, char *msg, size_t msg_len);

/**
 * Feed n input records (in[n * LCP_BIN_RECORD_BYTES], transport.h): each frame is handled
 * as lcp-ecu handles it on the bus clock (a tick on each new SIM_SYNC, the last answer
 * again on a repeated one). The frames sent meanwhile are written to out as records, at
 * most cap (a malformed record is counted as an rx error and skipped).
 * @return the number of records written to out, or -1 when not open.
 * Cost: one planner tick per SIM_SYNC fed; no allocation.
 */
long lcp_inproc_feed(const uint8_t *in, size_t n, uint8_t *out, size_t cap);

/** Stop: lcp-ecu's exit summary (and its start note on SecOC) into buf[len], NUL-terminated. */
void lcp_inproc_close(char *buf, size_t len);

#endif
