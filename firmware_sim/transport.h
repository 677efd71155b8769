/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file transport.h
 * @brief The two transports of lcp-ecu behind one frame type: SocketCAN CAN_RAW
 *        (socketcan.c) and streams on files or pipes (stream.c): candump -l lines, or
 *        fixed-size binary records for lockstep peers that want no text formatting.
 */
#ifndef LCP_TRANSPORT_H
#define LCP_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>

#define LCP_FRAME_EFF 0x1u  /**< 29-bit id */
#define LCP_FRAME_RTR 0x2u  /**< remote request */
#define LCP_FRAME_ERR 0x4u  /**< error frame (SocketCAN CAN_ERR_FLAG) */
#define LCP_FRAME_FD 0x8u   /**< CAN FD frame (not an input of ours) */

typedef struct {
    uint32_t id;
    uint8_t dlc;
    uint8_t flags;
    uint8_t data[64];
} lcp_frame_t;

/* ---- SocketCAN (socketcan.c) ---- */

/**
 * Open CAN_RAW on iface, non-blocking, with one exact receive filter per input id
 * (ids[0..n_ids), standard frames only) and error frames enabled. @return fd, or -1 with
 * a one-line reason in msg (no such interface, interface down, kernel without CAN,
 * permission, too many ids).
 */
int lcp_sc_open(const char *iface, const uint32_t *ids, unsigned n_ids, char *msg, size_t msg_len);

/** Most receive filters lcp_sc_open installs (the kernel's default limit is 512). */
#define LCP_SC_MAX_FILTERS 128u
/** @return 1 frame read, 0 nothing to read, -1 socket error (errno set). */
int lcp_sc_recv(int fd, lcp_frame_t *f);
/** @return 0 sent, 1 dropped because the transmit queue is full (ENOBUFS/EAGAIN), -1 error. */
int lcp_sc_send(int fd, const lcp_frame_t *f);

/* ---- candump -l lines (stream.c) ---- */

/** Longest line we read or write (CAN FD with 64 bytes fits). A longer input line is
 *  one malformed line (reported once, skipped whole). */
#define LCP_STREAM_LINE_MAX 256
/** Largest timestamp accepted, in seconds (year 2286; microseconds stay in 64 bits). */
#define LCP_STREAM_MAX_SEC 9999999999ull

/**
 * Parse "(sec.usec) iface ID#DATA" (also ID#R, ID##F<data> for FD, 8-digit ids for EFF).
 * @return 0, or -1 for a malformed line.
 */
int lcp_stream_parse(const char *line, lcp_frame_t *f, uint64_t *t_us, char *iface, size_t iface_len);
/** Format a frame as a candump -l line (with '\n'). @return length written. */
int lcp_stream_format(char *buf, size_t n, uint64_t t_us, const char *iface, const lcp_frame_t *f);

/* ---- binary records (stream.c; docs/bus.md, "Binary stream") ---- */

/** A binary stream starts with this header in each direction: "LCPB", version, record size. */
#define LCP_BIN_MAGIC "LCPB"
#define LCP_BIN_VERSION 1u
#define LCP_BIN_HEADER_BYTES 8u
/** One frame: u64 time [us], u32 id, u8 dlc, u8 flags (LCP_FRAME_EFF/RTR/ERR), u16 0, 8 data
 *  bytes; little-endian, 24 bytes. Classic CAN only (dlc <= 8, no LCP_FRAME_FD). */
#define LCP_BIN_RECORD_BYTES 24u

/** Write the stream header (magic, version, record size) to h[LCP_BIN_HEADER_BYTES]. */
void lcp_bin_header(uint8_t *h);
/** @return 0 when h[LCP_BIN_HEADER_BYTES] is a header of this version and record size, else -1. */
int lcp_bin_check_header(const uint8_t *h);
/** Decode one record. @return 0, or -1 (dlc > 8, unknown flag bits, reserved bytes not 0,
 *  or an id beyond its 11/29 bits). Cost: constant, no allocation. */
int lcp_bin_decode(const uint8_t *rec, lcp_frame_t *f, uint64_t *t_us);
/** Encode a classic frame (dlc <= 8, clipped otherwise) into rec[LCP_BIN_RECORD_BYTES]. */
void lcp_bin_encode(uint8_t *rec, uint64_t t_us, const lcp_frame_t *f);

#endif
