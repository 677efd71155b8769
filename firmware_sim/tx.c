/* SPDX-License-Identifier: Apache-2.0 */
/* Transmit side: clamp, encode (generated codec), protect. */
#include "tx.h"

#include <math.h>
#include <string.h>

#include "e2e.h"
#include "lcp_dbc.h"
#include "lcp_dbc_meta.h"

/* The planner and the bus agree on every enum value and the pattern layout. */
LCP_DBC_CHECK_PLANNER();

void lcp_tx_init(lcp_tx_t *tx)
{
    memset(tx, 0, sizeof *tx);
}

double lcp_tx_clamp(lcp_tx_t *tx, double x, double lo, double hi)
{
    if (!(x >= lo)) { /* also NaN */
        if (x != lo) {
            tx->clamped++;
        }
        return lo;
    }
    if (x > hi) {
        tx->clamped++;
        return hi;
    }
    return x;
}

_Static_assert(LCP_ALIVE_READY == LCP_DBC_LCP_ALIVE_STATE_READY_CHOICE &&
                   LCP_ALIVE_RUNNING == LCP_DBC_LCP_ALIVE_STATE_RUNNING_CHOICE,
               "LCP_ALIVE.State values differ from the DBC");

void lcp_tx_alive(lcp_tx_t *tx, unsigned state, uint32_t ticks, lcp_tx_frame_t *out)
{
    struct lcp_dbc_lcp_alive_t m;
    lcp_dbc_lcp_alive_init(&m);
    m.state = (uint8_t)state;
    m.ticks = ticks;
    out->id = LCP_DBC_LCP_ALIVE_FRAME_ID;
    lcp_dbc_lcp_alive_pack(out->data, &m, 8);
    lcp_e2e_protect(LCP_DBC_LCP_ALIVE_E2E_DATA_ID, tx->alive_counter++, out->data);
}

void lcp_tx_secoc_diag(const lcp_tx_secoc_diag_t *d, lcp_tx_frame_t *out)
{
    struct lcp_dbc_lcp_secoc_diag_t m;
    m.cycles_rejected = d->cycles_rejected;
    m.frames_dropped = d->frames_dropped;
    m.auth_rejected = d->auth_rejected;
    m.syncs = d->syncs;
    out->id = LCP_DBC_LCP_SECOC_DIAG_FRAME_ID;
    lcp_dbc_lcp_secoc_diag_pack(out->data, &m, 8);
}

/* Clamp a signal to its DBC range: C(MSG, SIG, value). */
#define C(M, S, x) lcp_tx_clamp(tx, (x), LCP_DBC_##M##_##S##_MIN, LCP_DBC_##M##_##S##_MAX)

unsigned lcp_tx_build(lcp_tx_t *tx, const lcp_outputs_t *o, uint8_t faults, uint32_t tick, const lcp_tx_diag_t *diag,
                      int slow, lcp_tx_frame_t out[LCP_TX_MAX_FRAMES])
{
    unsigned n = 0;
    {
        struct lcp_dbc_lcp_command_t m;
        lcp_dbc_lcp_command_init(&m);
        m.target_accel = lcp_dbc_lcp_command_target_accel_encode(C(LCP_COMMAND, TARGET_ACCEL, o->accel_mps2));
        m.target_curvature =
            lcp_dbc_lcp_command_target_curvature_encode(C(LCP_COMMAND, TARGET_CURVATURE, o->curvature_1pm));
        m.target_steer = lcp_dbc_lcp_command_target_steer_encode(C(LCP_COMMAND, TARGET_STEER, o->steer_angle_rad));
        m.active = o->active ? 1u : 0u;
        m.tick = (uint16_t)(tick & 1023u);
        out[n].id = LCP_DBC_LCP_COMMAND_FRAME_ID;
        lcp_dbc_lcp_command_pack(out[n].data, &m, 8);
        lcp_e2e_protect(LCP_DBC_LCP_COMMAND_E2E_DATA_ID, tx->cmd_counter++, out[n].data);
        ++n;
    }
    {
        struct lcp_dbc_lcp_status_t m;
        lcp_dbc_lcp_status_init(&m);
        m.behaviour = (uint8_t)o->behaviour;
        m.segment = (uint8_t)o->segment;
        m.side = (uint8_t)o->side;
        m.grid8 = o->grid8;
        m.state5 = o->state5;
        m.category = (uint8_t)o->category;
        m.gap = (uint8_t)o->gap;
        m.reason = (uint8_t)o->reason;
        m.faults = faults;
        m.input_error = (uint8_t)((unsigned)o->input_error & 15u);
        m.limiting_rule = (uint8_t)((unsigned)o->limiting_rule & 31u);
        m.check_rule = (uint8_t)((unsigned)o->check_rule & 15u);
        out[n].id = LCP_DBC_LCP_STATUS_FRAME_ID;
        lcp_dbc_lcp_status_pack(out[n].data, &m, 8);
        lcp_e2e_protect(LCP_DBC_LCP_STATUS_E2E_DATA_ID, tx->status_counter++, out[n].data);
        ++n;
    }
    {
        struct lcp_dbc_lcp_status2_t m;
        lcp_dbc_lcp_status2_init(&m);
        m.tick = tick;
        m.t_behaviour = lcp_dbc_lcp_status2_t_behaviour_encode(C(LCP_STATUS2, T_BEHAVIOUR, o->t_behaviour_s));
        m.t_lateral = lcp_dbc_lcp_status2_t_lateral_encode(C(LCP_STATUS2, T_LATERAL, o->t_lateral_s));
        m.follower_brake =
            lcp_dbc_lcp_status2_follower_brake_encode(C(LCP_STATUS2, FOLLOWER_BRAKE, o->follower_brake_mps2));
        out[n].id = LCP_DBC_LCP_STATUS2_FRAME_ID;
        lcp_dbc_lcp_status2_pack(out[n].data, &m, 8);
        lcp_e2e_protect(LCP_DBC_LCP_STATUS2_E2E_DATA_ID, tx->status2_counter++, out[n].data);
        ++n;
    }
    if (!slow) {
        return n;
    }
    {
        struct lcp_dbc_lcp_diag_t m;
        m.tick_time_us = diag->tick_time_us;
        m.worst_tick_us = diag->worst_tick_us;
        m.deadline_misses = diag->deadline_misses;
        m.e2_e_errors = diag->e2e_errors;
        out[n].id = LCP_DBC_LCP_DIAG_FRAME_ID;
        lcp_dbc_lcp_diag_pack(out[n].data, &m, 8);
        ++n;
        struct lcp_dbc_lcp_diag2_t m2;
        m2.clipped = diag->clipped;
        m2.timeouts = diag->timeouts;
        m2.tx_dropped = diag->tx_dropped;
        m2.rx_errors = diag->rx_errors;
        out[n].id = LCP_DBC_LCP_DIAG2_FRAME_ID;
        lcp_dbc_lcp_diag2_pack(out[n].data, &m2, 8);
        ++n;
    }
    for (unsigned i = 0; i < o->preview_count && i < 8u; ++i) {
        struct lcp_dbc_lcp_preview_t m;
        const lcp_preview_point_t *p = &o->preview[i];
        m.point = (uint8_t)i;
        m.t = lcp_dbc_lcp_preview_t_encode(C(LCP_PREVIEW, T, p->t_s));
        m.s = lcp_dbc_lcp_preview_s_encode(C(LCP_PREVIEW, S, p->s_m));
        m.d = lcp_dbc_lcp_preview_d_encode(C(LCP_PREVIEW, D, p->d_m));
        m.v = lcp_dbc_lcp_preview_v_encode(C(LCP_PREVIEW, V, p->v_mps));
        out[n].id = LCP_DBC_LCP_PREVIEW_FRAME_ID;
        lcp_dbc_lcp_preview_pack(out[n].data, &m, 8);
        ++n;
    }
    {
        struct lcp_dbc_lcp_scores_t m;
        m.score_lc = lcp_dbc_lcp_scores_score_lc_encode(C(LCP_SCORES, SCORE_LC, o->scores[0]));
        m.score_wait = lcp_dbc_lcp_scores_score_wait_encode(C(LCP_SCORES, SCORE_WAIT, o->scores[1]));
        m.score_acc = lcp_dbc_lcp_scores_score_acc_encode(C(LCP_SCORES, SCORE_ACC, o->scores[2]));
        m.score_dec = lcp_dbc_lcp_scores_score_dec_encode(C(LCP_SCORES, SCORE_DEC, o->scores[3]));
        out[n].id = LCP_DBC_LCP_SCORES_FRAME_ID;
        lcp_dbc_lcp_scores_pack(out[n].data, &m, 8);
        ++n;
    }
    for (unsigned g = 0; g < LCP_DBC_LCP_PATTERN_GROUPS; ++g) {
        struct lcp_dbc_lcp_pattern_t m;
        double r[LCP_DBC_LCP_PATTERN_ROWS_PER_FRAME];
        for (unsigned k = 0; k < LCP_DBC_LCP_PATTERN_ROWS_PER_FRAME; ++k) {
            unsigned row = LCP_DBC_LCP_PATTERN_ROWS_PER_FRAME * g + k;
            r[k] = row < LCP_PATTERN_ROWS ? o->pattern_now[row] : 0.0;
        }
        m.group = (uint8_t)g;
        m.row0 = lcp_dbc_lcp_pattern_row0_encode(C(LCP_PATTERN, ROW0, r[0]));
        m.row1 = lcp_dbc_lcp_pattern_row1_encode(C(LCP_PATTERN, ROW1, r[1]));
        m.row2 = lcp_dbc_lcp_pattern_row2_encode(C(LCP_PATTERN, ROW2, r[2]));
        m.row3 = lcp_dbc_lcp_pattern_row3_encode(C(LCP_PATTERN, ROW3, r[3]));
        m.row4 = lcp_dbc_lcp_pattern_row4_encode(C(LCP_PATTERN, ROW4, r[4]));
        m.row5 = lcp_dbc_lcp_pattern_row5_encode(C(LCP_PATTERN, ROW5, r[5]));
        m.row6 = lcp_dbc_lcp_pattern_row6_encode(C(LCP_PATTERN, ROW6, r[6]));
        out[n].id = LCP_DBC_LCP_PATTERN_FRAME_ID;
        lcp_dbc_lcp_pattern_pack(out[n].data, &m, 8);
        ++n;
    }
    return n;
}
#undef C
