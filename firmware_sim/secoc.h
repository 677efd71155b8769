/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file secoc.h
 * @brief SecOC-style authentication of the input frames (see docs/secoc.md).
 *
 * The inputs come in three groups, each with its own authenticator frame per cycle:
 * host (HOST_MOTION, HOST_LANE; SECOC_AUTH_HOST), request (LC_REQUEST; SECOC_AUTH_REQ)
 * and object list (OBJ_HEADER, OBJ_A_nn, OBJ_B_nn; SECOC_AUTH_OBJ). With a key, frames of
 * a group are held back until their cycle's authenticator verifies; then they go to the
 * receive side (rx.c) in the order they came. A cycle that ends without a good
 * authenticator (its SIM_SYNC, or the next frame of an id it already holds, or too many
 * wrong authenticators) is dropped whole and its group marked invalid in rx, as an input
 * that failed E2E.
 *
 * Freshness value (64 bits, only the low 40 used): trip (16 bits) << 24 | cycle counter
 * (24 bits). An authenticator carries the counter's low 16 bits; the receiver rebuilds
 * the full value from the last one it accepted for that group and takes it only when it
 * is newer and at most LCP_SECOC_WINDOW ahead. SECOC_SYNC carries the trip and counter
 * bits 8..23 (MAC-protected): it starts a new trip (a higher trip resets the counters)
 * and lets a receiver that restarted resynchronise; it never moves a freshness back.
 *
 * MAC = AES-128-CMAC (mbedTLS) over: data id of the authenticator (2 bytes, big-endian),
 * then per held frame its id (2 bytes, big-endian) and its 8 bytes, then the full
 * freshness (8 bytes, big-endian); truncated to its first 6 bytes (4 for SECOC_SYNC).
 *
 * Memory: one static lcp_secoc_t (the held frames of the largest cycle); the CMAC
 * context is set up once (mbedTLS allocates it then) and freed by lcp_secoc_free().
 */
#ifndef LCP_SECOC_H
#define LCP_SECOC_H

#include <stddef.h>
#include <stdint.h>

#include <mbedtls/cipher.h>

#include "lcp_dbc_meta.h"
#include "rx.h"

#define LCP_SECOC_KEY_BYTES 16u
/** Truncated MAC bytes in an authenticator frame and in SECOC_SYNC. */
#define LCP_SECOC_MAC_BYTES 6u
#define LCP_SECOC_SYNC_MAC_BYTES 4u
/** Accepted freshness: newer than the last accepted one by at most this many cycles. */
#define LCP_SECOC_WINDOW 512u
/** Wrong authenticators a cycle may see before it is dropped (bounds the CMAC work). */
#define LCP_SECOC_MAX_TRIES 4u
/** Held frames of the largest cycle: the object list (header + 2 per slot). */
#define LCP_SECOC_MAX_HELD (1u + 2u * LCP_DBC_OBJ_SLOTS)
/** Counter bits of the freshness value (the trip sits above them). */
#define LCP_SECOC_COUNTER_BITS 24u

typedef enum { LCP_SECOC_HOST = 0, LCP_SECOC_REQ, LCP_SECOC_OBJ, LCP_SECOC_GROUPS } lcp_secoc_group_t;

typedef struct {
    uint16_t id;
    uint8_t data[8];
} lcp_secoc_held_t;

typedef struct {
    lcp_secoc_held_t held[LCP_SECOC_MAX_HELD];
    unsigned n_held;
    uint8_t tries;
    uint8_t overflow;     /* more frames than a cycle has: the cycle fails */
    uint8_t have_fv;
    uint64_t last_fv;     /* last accepted freshness (or the sync's floor - 1) */
} lcp_secoc_group_state_t;

typedef struct {
    uint8_t required;     /* a key is set: every input group must authenticate */
    uint8_t have_trip;
    uint16_t trip;        /* current trip */
    uint16_t min_trip;    /* trips below are rejected (from the receiver's stored state) */
    mbedtls_cipher_context_t cmac;
    lcp_secoc_group_state_t g[LCP_SECOC_GROUPS];
    /* counters */
    uint32_t cycles_ok, cycles_rejected, frames_dropped;
    uint32_t bad_mac, stale, unexpected, syncs, syncs_rejected;
} lcp_secoc_t;

/** Off: every frame goes to rx unchanged. Cost O(1). */
void lcp_secoc_init_off(lcp_secoc_t *s);

/**
 * Authentication required with key (16 bytes; the caller wipes its copy). min_trip:
 * lowest trip accepted (0 = any). @return 0, or -1 when mbedTLS cannot set up
 * AES-128-CMAC (then s is off).
 */
int lcp_secoc_init(lcp_secoc_t *s, const uint8_t key[LCP_SECOC_KEY_BYTES], uint16_t min_trip);

/** Release the CMAC context and wipe the key schedule. Safe on an off or freed s. */
void lcp_secoc_free(lcp_secoc_t *s);

/**
 * One received frame: held, verified, released to rx, or (off, or not an input of a
 * group) given to rx directly. Cost: one CMAC over at most LCP_SECOC_MAX_HELD frames
 * per authenticator frame. @return what rx made of the frame given to it, else
 * LCP_RX_ACCEPTED (held or authenticator handled) or LCP_RX_AUTH_REJECTED.
 */
lcp_rx_result_t lcp_secoc_frame(lcp_secoc_t *s, lcp_rx_t *rx, uint32_t id, uint8_t dlc, const uint8_t *data,
                                uint64_t now_us);

/**
 * AES-128-CMAC of msg (full 16 bytes) with s's key, for self-tests. @return 0 or -1.
 */
int lcp_secoc_cmac(lcp_secoc_t *s, const uint8_t *msg, size_t len, uint8_t mac[16]);

/**
 * Read a key file: exactly 32 hex digits on one line (a final newline allowed); the file
 * must be a regular file without group or other permissions. The key is never printed:
 * msg names the file and the fault only. @return 0, or -1 with msg set.
 */
int lcp_secoc_load_key(const char *path, uint8_t key[LCP_SECOC_KEY_BYTES], char *msg, size_t msg_len);

#endif
