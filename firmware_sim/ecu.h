/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file ecu.h
 * @brief The ECU core, independent of transport and clock: frames in, one planner tick,
 *        gated and encoded frames out. main.c wires it to a transport and a clock;
 *        tests drive it directly.
 */
#ifndef LCP_ECU_H
#define LCP_ECU_H

#include <stdint.h>
#include <stdio.h>

#include "config_file.h"
#include "gate.h"
#include "lcp/lcp.h"
#include "rx.h"
#include "secoc.h"
#include "tx.h"
#include "lcp_dbc.h"
#include "lcp_dbc_meta.h"

/** Slow frames (diag, preview, scores, pattern) go out every this many ticks: their DBC
 *  cycle time over the command's (the tick). */
#define LCP_ECU_SLOW_EVERY (LCP_DBC_LCP_DIAG_CYCLE_TIME_MS / LCP_DBC_LCP_COMMAND_CYCLE_TIME_MS)
_Static_assert(LCP_DBC_LCP_DIAG_CYCLE_TIME_MS % LCP_DBC_LCP_COMMAND_CYCLE_TIME_MS == 0, "slow cycle is not a tick multiple");
_Static_assert(LCP_DBC_LCP_DIAG2_CYCLE_TIME_MS == LCP_DBC_LCP_DIAG_CYCLE_TIME_MS &&
                   LCP_DBC_LCP_PREVIEW_CYCLE_TIME_MS == LCP_DBC_LCP_DIAG_CYCLE_TIME_MS &&
                   LCP_DBC_LCP_SCORES_CYCLE_TIME_MS == LCP_DBC_LCP_DIAG_CYCLE_TIME_MS &&
                   LCP_DBC_LCP_PATTERN_CYCLE_TIME_MS == LCP_DBC_LCP_DIAG_CYCLE_TIME_MS,
               "the slow frames do not share one cycle time");

typedef struct {
    lcp_planner_t planner;
    lcp_rx_t rx;
    lcp_secoc_t secoc;       /* off unless lcp_ecu_set_key() */
    lcp_tx_t tx;
    lcp_gate_t gate;
    lcp_gate_cfg_t gate_cfg;
    uint32_t period_us;
    int bus_clock;           /* 1: one tick per SIM_SYNC, time = tick * period */
    uint32_t ticks;
    uint32_t last_tick_us, worst_tick_us;
    uint32_t deadline_misses;
    uint32_t tx_dropped, rx_errors;
    uint64_t frames_in, frames_out;
    uint8_t last_faults;
    lcp_config_t cfg;        /* the planner's config in effect (tick_s = the period) */
    lcp_inputs_t in;         /* the inputs of the last tick (--record-inputs) */
    lcp_outputs_t out;
} lcp_ecu_t;

/** Steepest longitudinal jerk lcp-ecu commands (m/s^3): the vehicle interface's limit
 *  (ISO 15622 keeps ACC below 2.5 m/s^3 on average; this bound leaves room for braking). */
#define LCP_ECU_JERK_LIMIT_MPS3 5.0

/**
 * The config against what the bus can carry: a_min/a_max inside LCP_COMMAND.TargetAccel's
 * DBC range, jerk_max at most LCP_ECU_JERK_LIMIT_MPS3 and at least one TargetAccel step
 * per tick. @return 0, or -1 with a one-line message naming the key.
 */
int lcp_ecu_check_config(const lcp_config_t *cfg, uint32_t period_us, char *msg, size_t msg_len);

/** Initialise with a validated planner config. @return 0, or -1 (config invalid). */
int lcp_ecu_init(lcp_ecu_t *e, const lcp_config_t *cfg, const lcp_ecu_file_opts_t *opts, uint32_t period_us,
                 int bus_clock);

/**
 * Require authentication of every input group with key (secoc.h); frames older than
 * trip min_trip are rejected. Call after lcp_ecu_init(). @return 0, or -1 (mbedTLS).
 */
int lcp_ecu_set_key(lcp_ecu_t *e, const uint8_t key[LCP_SECOC_KEY_BYTES], uint16_t min_trip);

/** Release what lcp_ecu_set_key() set up (before another lcp_ecu_init() of e). */
void lcp_ecu_free(lcp_ecu_t *e);

/** One received frame at bus time now_us. */
lcp_rx_result_t lcp_ecu_on_frame(lcp_ecu_t *e, uint32_t id, uint8_t dlc, const uint8_t *data, uint64_t now_us);

/**
 * One tick at now_us, stamped `tick`: inputs from rx, planner, gate, encode.
 * @return number of frames in out.
 */
unsigned lcp_ecu_tick(lcp_ecu_t *e, uint64_t now_us, uint32_t tick, lcp_tx_frame_t out[LCP_TX_MAX_FRAMES]);

/** The run's counters as lcp-ecu prints them at exit (one line, and one for SecOC when
 *  authentication is required), to f. */
void lcp_ecu_summary(FILE *f, const lcp_ecu_t *e);

#endif
