/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file rx.h
 * @brief Receive side: decode input frames, E2E and timeout checks (one static table in
 *        the style of opendbc's RX checks), object-list assembly, planner inputs.
 *
 * Every protected input message has: a timeout (timeout_cycles x its DBC cycle time),
 * the E2E check (bad CRC, repeated or skipped counter: the frame is dropped, the last
 * good values are kept), and a leaky bucket of counter errors (+2 per error, -1 per good
 * frame, saturating at LCP_RX_BUCKET_MAX; the message counts as invalid while the bucket
 * exceeds LCP_RX_BUCKET_LIMIT, so it recovers within two good frames of a fault's end).
 * SIM_SYNC, the clock, takes a skipped counter (a lost sync costs only its tick) and
 * answers a byte-identical repeat (LCP_RX_SYNC_REPEAT).
 *
 * The object list is a header plus an A and a B frame per slot, and degrades per object
 * (as opendbc's RX checks do per message): each slot has its own E2E state and bucket; a
 * slot whose frames fail (CRC, counter, A/B ids differ, missing) keeps its object of the
 * last list for up to LCP_RX_HOLD_CYCLES cycles (counted as held), and only a slot that
 * stays bad longer makes the list inconsistent (fault bit). A lost header: the cycle's
 * slot frames are taken with the last header's count. A cycle is committed when all its
 * slots are complete, or at its end (the last slot's B frame, or the next header).
 */
#ifndef LCP_RX_H
#define LCP_RX_H

#include <stdint.h>

#include "e2e.h"
#include "lcp/lcp.h"
#include "lcp_dbc_meta.h"

/* The object slots come from the DBC; each decoded list goes into lcp_inputs_t.objects. */
#if LCP_DBC_OBJ_SLOTS > LCP_MAX_OBJECTS
#error "dbc/lcp.dbc has more object slots than LCP_MAX_OBJECTS: build lcp-ecu with LCP_MAX_OBJECTS >= the slots"
#endif

/** Inputs watched by the validity table. */
typedef enum {
    LCP_RX_SYNC = 0,
    LCP_RX_HOST_MOTION,
    LCP_RX_HOST_LANE,
    LCP_RX_REQUEST,
    LCP_RX_OBJ_HEADER,
    LCP_RX_COUNT
} lcp_rx_msg_t;

/** Status fault bits (LCP_STATUS.Faults). */
#define LCP_FAULT_HOST 0x01u
#define LCP_FAULT_LANE 0x02u
#define LCP_FAULT_OBJECTS 0x04u
#define LCP_FAULT_REQUEST 0x08u
#define LCP_FAULT_SYNC 0x10u
#define LCP_FAULT_CRC 0x20u
#define LCP_FAULT_COUNTER 0x40u
#define LCP_FAULT_OBJLIST 0x80u

#define LCP_RX_BUCKET_LIMIT 6u
#define LCP_RX_BUCKET_MAX (LCP_RX_BUCKET_LIMIT + 2u)
/** Cycles a slot may keep its last good object while its frames are bad or missing. */
#define LCP_RX_HOLD_CYCLES 2u

/** What happened to one received frame. */
typedef enum {
    LCP_RX_IGNORED = 0,   /**< not an input of the ECU */
    LCP_RX_ACCEPTED,
    LCP_RX_SYNC_TICK,     /**< a good SIM_SYNC: tick now (bus clock) */
    LCP_RX_BAD_CRC,
    LCP_RX_BAD_COUNTER,
    LCP_RX_MALFORMED,     /**< wrong length or undecodable */
    LCP_RX_SYNC_REPEAT,   /**< the last SIM_SYNC again, byte for byte: a peer that missed our
                               answer asks again (lockstep recovery); answer the same tick */
    LCP_RX_AUTH_REJECTED  /**< a SecOC authenticator or sync frame rejected (secoc.h) */
} lcp_rx_result_t;

typedef struct {
    uint64_t last_ok_us;
    uint8_t seen;
    uint8_t bucket;
    uint8_t timed_out;       /* edge detector for the timeout counter */
    uint8_t auth_bad;        /* its last cycle failed authentication (secoc.h): invalid until a good one */
    lcp_e2e_rx_t e2e;
} lcp_rx_state_t;

typedef struct {
    uint8_t have_a, have_b;
    lcp_object_t obj;
    uint8_t id_a, id_b;
} lcp_rx_slot_t;

/** Receive state of one object slot (its A and B frames). */
typedef struct {
    lcp_e2e_rx_t a, b;
    uint8_t bucket;          /* counter errors of this slot, as for messages */
    uint8_t held;            /* consecutive cycles this slot kept its last good object */
} lcp_rx_slot_state_t;

typedef struct {
    lcp_rx_state_t st[LCP_RX_COUNT];
    lcp_rx_slot_state_t slot[LCP_DBC_OBJ_SLOTS];
    /* last good decoded values */
    lcp_host_t host;
    lcp_request_t request;
    uint32_t sync_tick;
    /* object list: pending cycle and current list */
    uint8_t pending_active, pending_count, last_count;
    lcp_rx_slot_t pending[LCP_DBC_OBJ_SLOTS];
    uint8_t list_count;
    lcp_object_t list[LCP_DBC_OBJ_SLOTS];
    uint64_t list_ok_us;
    uint8_t have_list;
    uint8_t objlist_fault;   /* set on inconsistency, cleared by the next good list */
    uint8_t tick_crc_err, tick_counter_err; /* since the last fill */
    /* counters */
    uint32_t crc_errors, counter_errors, timeouts, objlist_errors, malformed, ignored;
    uint32_t sync_lost;      /* SIM_SYNC counter jumps: syncs lost on the bus (the tick is still run) */
    uint32_t objects_held;   /* slot-cycles that kept the last good object (degraded, still valid) */
    uint32_t headers_lost;   /* cycles whose header was bad or missing (taken with the last count) */
    uint32_t sync_repeats;   /* SIM_SYNC repeated byte for byte (answered again) */
    uint8_t last_sync[8];    /* payload of the last good SIM_SYNC */
} lcp_rx_t;

void lcp_rx_init(lcp_rx_t *rx);

/** Input frame ids of the ECU (the validity table and every object slot), for receive
 *  filters. @return how many were written (at most max). */
unsigned lcp_rx_input_ids(uint32_t *ids, unsigned max);

/** Most input frame ids: the validity table plus two frames per object slot. */
#define LCP_RX_MAX_IDS (LCP_RX_COUNT + 2u * LCP_DBC_OBJ_SLOTS)

/** Handle one received classic frame at bus time now_us. */
lcp_rx_result_t lcp_rx_frame(lcp_rx_t *rx, uint32_t id, uint8_t dlc, const uint8_t *data, uint64_t now_us);

/**
 * An input cycle failed authentication (secoc.h): the messages in msg_mask (bits
 * 1 << lcp_rx_msg_t) count as invalid until a frame of theirs is accepted again, as
 * after a failed E2E check. Cost O(LCP_RX_COUNT).
 */
void lcp_rx_auth_fail(lcp_rx_t *rx, unsigned msg_mask);

/**
 * Treat everything received so far as received at now_us. Used once by the bus clock:
 * frames before the first SIM_SYNC have no bus time of their own.
 */
void lcp_rx_rebase(lcp_rx_t *rx, uint64_t now_us);

/**
 * Planner inputs from the last good values and their validity at now_us.
 * @return fault bits (LCP_FAULT_*). sync_required: SIM_SYNC is part of validity.
 */
uint8_t lcp_rx_fill_inputs(lcp_rx_t *rx, uint64_t now_us, int sync_required, lcp_inputs_t *in);

#endif
