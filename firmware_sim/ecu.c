/* SPDX-License-Identifier: Apache-2.0 */
/* The ECU core: rx -> planner -> gate -> tx. */
#include <inttypes.h>

#include "ecu.h"

#include <stdio.h>
#include <string.h>

int lcp_ecu_check_config(const lcp_config_t *cfg, uint32_t period_us, char *msg, size_t msg_len)
{
    const double lo = LCP_DBC_LCP_COMMAND_TARGET_ACCEL_MIN;
    const double hi = LCP_DBC_LCP_COMMAND_TARGET_ACCEL_MAX;
    const double step = LCP_DBC_LCP_COMMAND_TARGET_ACCEL_SCALE;
    if (-cfg->decel_max_mps2 < lo || cfg->a_max_mps2 > hi) {
        snprintf(msg, msg_len, "decel_max_mps2 = %g / a_max_mps2 = %g: LCP_COMMAND.TargetAccel carries [%g, %g] m/s^2 only",
                 cfg->decel_max_mps2, cfg->a_max_mps2, lo, hi);
        return -1;
    }
    if (cfg->jerk_max_mps3 > LCP_ECU_JERK_LIMIT_MPS3) {
        snprintf(msg, msg_len, "jerk_max_mps3 = %g: lcp-ecu commands at most %g m/s^3", cfg->jerk_max_mps3,
                 LCP_ECU_JERK_LIMIT_MPS3);
        return -1;
    }
    if (cfg->jerk_max_mps3 * (double)period_us * 1e-6 < step) {
        snprintf(msg, msg_len, "jerk_max_mps3 = %g: less than one TargetAccel step (%g m/s^2) per %u us tick",
                 cfg->jerk_max_mps3, step, (unsigned)period_us);
        return -1;
    }
    return 0;
}

int lcp_ecu_init(lcp_ecu_t *e, const lcp_config_t *cfg, const lcp_ecu_file_opts_t *opts, uint32_t period_us,
                 int bus_clock)
{
    memset(e, 0, sizeof *e);
    lcp_config_t c = *cfg;
    c.tick_s = (lcp_real_t)((double)period_us * 1e-6);
    if (lcp_planner_init(&e->planner, &c) != LCP_OK) {
        return -1;
    }
    e->cfg = c;
    lcp_rx_init(&e->rx);
    lcp_secoc_init_off(&e->secoc);
    lcp_tx_init(&e->tx);
    lcp_gate_init(&e->gate);
    e->gate_cfg.a_min_mps2 = -c.decel_max_mps2;
    e->gate_cfg.a_max_mps2 = c.a_max_mps2;
    e->gate_cfg.jerk_max_mps3 = c.jerk_max_mps3;
    e->gate_cfg.a_lat_max_mps2 = c.a_lat_max_mps2;
    e->gate_cfg.wheelbase_m = c.wheelbase_m;
    e->gate_cfg.steer_rate_max_radps = opts->gate_steer_rate_max_radps;
    e->gate_cfg.accel_step_mps2 = LCP_DBC_LCP_COMMAND_TARGET_ACCEL_SCALE;
    e->period_us = period_us;
    e->bus_clock = bus_clock;
    return 0;
}

int lcp_ecu_set_key(lcp_ecu_t *e, const uint8_t key[LCP_SECOC_KEY_BYTES], uint16_t min_trip)
{
    lcp_secoc_free(&e->secoc);
    return lcp_secoc_init(&e->secoc, key, min_trip);
}

void lcp_ecu_free(lcp_ecu_t *e)
{
    lcp_secoc_free(&e->secoc);
}

lcp_rx_result_t lcp_ecu_on_frame(lcp_ecu_t *e, uint32_t id, uint8_t dlc, const uint8_t *data, uint64_t now_us)
{
    e->frames_in++;
    return lcp_secoc_frame(&e->secoc, &e->rx, id, dlc, data, now_us);
}

static uint16_t sat16(uint64_t x)
{
    return x > 65535u ? 65535u : (uint16_t)x;
}

/* With authentication, LCP_SECOC_DIAG goes out on slow ticks right after LCP_DIAG2 (before
 * the preview and pattern frames, so a peer that waits for the last pattern group has it). */
static unsigned add_secoc_diag(const lcp_ecu_t *e, lcp_tx_frame_t out[LCP_TX_MAX_FRAMES], unsigned n)
{
    unsigned at = 0;
    while (at < n && out[at].id != LCP_DBC_LCP_DIAG2_FRAME_ID) {
        ++at;
    }
    if (at == n || n >= LCP_TX_MAX_FRAMES) {
        return n;
    }
    ++at;
    memmove(&out[at + 1u], &out[at], sizeof out[0] * (n - at));
    const lcp_secoc_t *s = &e->secoc;
    lcp_tx_secoc_diag_t d = {
        .cycles_rejected = sat16(s->cycles_rejected),
        .frames_dropped = sat16(s->frames_dropped),
        .auth_rejected = sat16((uint64_t)s->bad_mac + s->stale + s->unexpected + s->syncs_rejected),
        .syncs = sat16(s->syncs),
    };
    lcp_tx_secoc_diag(&d, &out[at]);
    return n + 1u;
}

unsigned lcp_ecu_tick(lcp_ecu_t *e, uint64_t now_us, uint32_t tick, lcp_tx_frame_t out[LCP_TX_MAX_FRAMES])
{
    const lcp_inputs_t *in = &e->in;
    uint8_t faults = lcp_rx_fill_inputs(&e->rx, now_us, e->bus_clock, &e->in);
    lcp_planner_tick(&e->planner, now_us, in, &e->out);
    /* The gate works in double whatever the core's real type: convert at the edge. */
    double a_mps2 = e->out.accel_mps2, kappa_1pm = e->out.curvature_1pm, steer_rad = e->out.steer_angle_rad;
    lcp_gate_apply(&e->gate, &e->gate_cfg, in->host.speed_mps, (double)e->period_us * 1e-6, &a_mps2, &kappa_1pm,
                   &steer_rad);
    e->out.accel_mps2 = (lcp_real_t)a_mps2;
    e->out.curvature_1pm = (lcp_real_t)kappa_1pm;
    e->out.steer_angle_rad = (lcp_real_t)steer_rad;
    e->last_faults = faults;
    e->ticks++;
    lcp_tx_diag_t d;
    d.tick_time_us = sat16(e->last_tick_us);
    d.worst_tick_us = sat16(e->worst_tick_us);
    d.deadline_misses = sat16(e->deadline_misses);
    d.e2e_errors = sat16((uint64_t)e->rx.crc_errors + e->rx.counter_errors);
    d.clipped = sat16((uint64_t)e->gate.clipped + e->gate.not_finite + e->tx.clamped);
    d.timeouts = sat16(e->rx.timeouts);
    d.tx_dropped = sat16(e->tx_dropped);
    d.rx_errors = sat16((uint64_t)e->rx_errors + e->rx.malformed);
    unsigned n = lcp_tx_build(&e->tx, &e->out, faults, tick, &d, (tick % LCP_ECU_SLOW_EVERY) == 0u, out);
    return e->secoc.required ? add_secoc_diag(e, out, n) : n;
}

void lcp_ecu_summary(FILE *f, const lcp_ecu_t *e)
{
    if (e->secoc.required) {
        const lcp_secoc_t *s = &e->secoc;
        fprintf(f,
                "lcp-ecu: secoc: cycles ok %" PRIu32 ", cycles rejected %" PRIu32 ", frames dropped %" PRIu32
                ", bad mac %" PRIu32 ", stale %" PRIu32 ", unexpected %" PRIu32 ", syncs %" PRIu32
                ", syncs rejected %" PRIu32 ", trip %u\n",
                s->cycles_ok, s->cycles_rejected, s->frames_dropped, s->bad_mac, s->stale, s->unexpected, s->syncs,
                s->syncs_rejected, (unsigned)s->trip);
    }
    fprintf(f,
            "lcp-ecu: %" PRIu32 " ticks, frames in %" PRIu64 " out %" PRIu64 ", faults: crc %" PRIu32 " counter %" PRIu32
            " timeouts %" PRIu32 " objlist %" PRIu32 " malformed %" PRIu32 ", tx dropped %" PRIu32 ", rx errors %" PRIu32
            ", clipped %" PRIu32 ", deadline misses %" PRIu32 ", worst tick %" PRIu32 " us, syncs lost %" PRIu32
            " repeated %" PRIu32 "\n",
            e->ticks, e->frames_in, e->frames_out, e->rx.crc_errors, e->rx.counter_errors, e->rx.timeouts,
            e->rx.objlist_errors, e->rx.malformed, e->tx_dropped, e->rx_errors,
            e->gate.clipped + e->gate.not_finite + e->tx.clamped, e->deadline_misses, e->worst_tick_us, e->rx.sync_lost,
            e->rx.sync_repeats);
}
