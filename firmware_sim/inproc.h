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

/** @return the ABI version of these functions (3); the loader checks it. */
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

/** Message layouts lcp_inproc_pack_feed can pack (indices 0..LCP_INPROC_PACK_LAYOUTS-1). */
#define LCP_INPROC_PACK_LAYOUTS 128
/** Most signals a packed layout carries. */
#define LCP_INPROC_PACK_SIGNALS 16

/** The CRC-8 table of the E2E protection (the caller's, lcptools.dbc), for packed frames. */
void lcp_inproc_pack_crc(const uint8_t table[256]);

/**
 * Define packed layout idx: a little-endian 8-byte frame frame_id of nsig integer-coded
 * signals (the caller's order: start bit, length, linear (raw * scale + offset) or
 * identity, the physical range [lo, hi]); data_id >= 0 adds the E2E alive counter
 * (byte 1 bits 0..3, restarting at 0) and CRC-8 (byte 0) of lcptools.dbc.protect.
 * @return 0, or -1 when idx, nsig or a signal's bits are out of range.
 */
int lcp_inproc_pack_layout(unsigned idx, uint32_t frame_id, int data_id, unsigned nsig, const uint8_t *start,
                           const uint8_t *length, const uint8_t *linear, const double *scale, const double *offset,
                           const double *lo, const double *hi);

/**
 * Pack and feed nmsg frames, layouts msgs[0..nmsg), from the physical values vals (each
 * layout's signals in its order, nvals in all) as lcptools.fastcodec.Packer packs them
 * (a value outside its range saturated, its index in sat[0..sat_cap) and counted in
 * *n_sat; raw = round half to even of (value - offset) / scale), then handled as
 * lcp_inproc_feed handles their records; the answer goes to out as records, at most cap.
 * The frames' payloads go to payloads[8 * nmsg] unless it is NULL (a byte-for-byte resend).
 * @return the records written, -1 when not open, -2 when a layout index or the value
 * count is wrong, -3 - i when vals[i] is not finite (nothing fed then).
 * Cost: as lcp_inproc_feed, plus O(nvals); no allocation.
 */
long lcp_inproc_pack_feed(const uint16_t *msgs, size_t nmsg, const double *vals, size_t nvals, uint8_t *payloads,
                          uint8_t *out, size_t cap, uint32_t *sat, size_t sat_cap, size_t *n_sat);

/** Message layouts of the decoded answer (indices 0..LCP_INPROC_ANSWER_LAYOUTS-1). */
#define LCP_INPROC_ANSWER_LAYOUTS 16
/** Most signals an answer layout carries. */
#define LCP_INPROC_ANSWER_SIGNALS 16

/**
 * Define answer layout idx: every frame frame_id the ECU sends from now on is decoded into
 * nsig physical values (the caller's order: start bit, length <= 53, signed (two's
 * complement), linear (raw * scale + offset) or the raw value), as lcptools.fastcodec's
 * unpackers decode it; data_id >= 0 checks its E2E CRC-8 first (the table of
 * lcp_inproc_pack_crc), a frame that fails is marked bad and not decoded. nsig = 0 with a
 * data_id only checks. One layout per frame id.
 * @return 0, or -1 when idx, nsig, a signal's bits or a repeated frame id are out of range.
 */
int lcp_inproc_answer_layout(unsigned idx, uint32_t frame_id, int data_id, unsigned nsig, const uint8_t *start,
                             const uint8_t *length, const uint8_t *is_signed, const uint8_t *linear,
                             const double *scale, const double *offset);

/** Forget every answer layout, value and mark (lcp_inproc_open does it too). */
void lcp_inproc_answer_reset(void);

/**
 * The answer decoded since the last call (a frame sent twice: its last values): the
 * values of layouts 0, 1, ... in order, each layout's nsig of them (the first nvals into
 * vals); *bad gets bit i set when a frame of layout i failed its CRC check. Both marks
 * are cleared.
 * @return the mask of the layouts whose frame was sent (bit i: layout i).
 * Cost: O(values); no allocation.
 */
long lcp_inproc_answer(double *vals, size_t nvals, uint32_t *bad);

/** Stop: lcp-ecu's exit summary (and its start note on SecOC) into buf[len], NUL-terminated. */
void lcp_inproc_close(char *buf, size_t len);

#endif
