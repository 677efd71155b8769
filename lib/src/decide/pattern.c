/* SPDX-License-Identifier: Apache-2.0 */
/* The driving-scene pattern (sec. IV, Fig. 11). */
#include "decide/pattern.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"
#include "decide/grid.h"

#define PAT_HIST_STEP_US 500000u

void lcp_pattern_reset(lcp_pattern_t *p)
{
    memset(p, 0, sizeof *p);
}

/* Pattern cell of a body in lane bit `lane` (own or target), -1 for none: see pattern.h. */
static int pattern_cell(lcp_grid_place_t p, unsigned lane_bit, int target)
{
    if (!(p.lanes & lane_bit)) {
        return -1;
    }
    if (p.rows & LCP_ROW_CENTRE) {
        return target ? LCP_PC_TGT_SIDE : -1;
    }
    if (p.rows & LCP_ROW_FRONT) {
        return target ? LCP_PC_TGT_FRONT : LCP_PC_OWN_FRONT;
    }
    if (p.rows & LCP_ROW_BACK) {
        return target ? LCP_PC_TGT_BACK : LCP_PC_OWN_BACK;
    }
    return -1;
}

void lcp_pattern_column(const lcp_config_t *cfg, const lcp_host_t *host, const lcp_request_t *req,
                        const lcp_body_t *bodies, unsigned n, lcp_side_t side, lcp_real_t col[LCP_PATTERN_ROWS])
{
    /* Nearest body distance per pattern cell; +inf = free. */
    lcp_real_t best[LCP_PC_COUNT];
    lcp_real_t speed[LCP_PC_COUNT];
    lcp_real_t lat[LCP_PC_COUNT];
    for (unsigned k = 0; k < LCP_PC_COUNT; ++k) {
        best[k] = LCP_REAL_INF;
        speed[k] = LCP_R(0.0);
        lat[k] = LCP_R(0.0);
    }
    int tgt = side == LCP_SIDE_LEFT ? 1 : (side == LCP_SIDE_RIGHT ? -1 : 0);
    /* Lateral rows: towards the target side +, left + without a side. */
    lcp_real_t lat_sign = tgt < 0 ? -LCP_R(1.0) : LCP_R(1.0);
    lcp_real_t lat_scale = LCP_R(2.0) * host->lane_width_m;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_body_t *o = &bodies[i];
        lcp_grid_place_t pl = lcp_grid_place(cfg, host->lane_width_m, o);
        lcp_real_t half = LCP_R(0.5) * (o->length_m + cfg->host_length_m);
        lcp_real_t gap = lcp_fmax(LCP_R(0.0), lcp_fabs(o->s_m) - half);
        int cells[2];
        cells[0] = pattern_cell(pl, LCP_LANE_OWN, 0);
        cells[1] = tgt != 0 ? pattern_cell(pl, 1u << (unsigned)(tgt + 1), 1) : -1;
        for (unsigned m = 0; m < 2; ++m) {
            int k = cells[m];
            if (k < 0 || gap >= best[k]) {
                continue;
            }
            best[k] = gap;
            lcp_real_t rel = o->vs_rel_mps;
            speed[k] = (k == LCP_PC_OWN_BACK || k == LCP_PC_TGT_BACK) ? -rel : rel;
            lat[k] = lat_sign * o->d_m;
        }
    }
    col[LCP_PR_BIAS] = LCP_R(1.0);
    for (unsigned k = 0; k < LCP_PC_COUNT; ++k) {
        int occ = best[k] < LCP_REAL_INF;
        col[LCP_PR_OCC(k)] = occ ? LCP_R(1.0) : -LCP_R(1.0);
        col[LCP_PR_DIST(k)] = occ ? lcp_norm01(best[k], cfg->pattern_dist_scale_m) : LCP_R(1.0);
        col[LCP_PR_SPEED(k)] = occ ? lcp_norm_sym(speed[k], cfg->pattern_speed_scale_mps) : LCP_R(0.0);
        int target_cell = k == LCP_PC_TGT_FRONT || k == LCP_PC_TGT_SIDE || k == LCP_PC_TGT_BACK;
        col[LCP_PR_LAT(k)] = occ ? lcp_norm_sym(lat[k], lat_scale) : (target_cell ? LCP_R(0.5) : LCP_R(0.0));
    }
    col[LCP_PR_CURVATURE] = lcp_norm_sym(host->curvature_1pm, cfg->pattern_curv_scale_1pm);
    col[LCP_PR_HOST_SPEED] = lcp_norm01(host->speed_mps, cfg->v_max_mps);
    col[LCP_PR_HOST_ACCEL] = lcp_norm_sym(host->accel_mps2, cfg->pattern_accel_scale_mps2);
    col[LCP_PR_HOST_LAT_SPEED] = lcp_norm_sym(host->speed_mps * lcp_sin(host->heading_err_rad), cfg->pattern_lat_speed_scale_mps);
    col[LCP_PR_HOST_LAT_ACCEL] = lcp_norm_sym(host->yaw_rate_radps * host->speed_mps, cfg->pattern_accel_scale_mps2);
    /* Urgency rises from -1 (no constraint / far) to +1 (at the end). */
    lcp_real_t ud = -LCP_R(1.0);
    lcp_real_t ut = -LCP_R(1.0);
    if (req != NULL && req->has_end) {
        ud = -lcp_norm01(req->dist_to_end_m, cfg->urgency_dist_m);
        if (req->time_to_end_s > LCP_R(0.0)) {
            ut = -lcp_norm01(req->time_to_end_s, cfg->urgency_time_s);
        } else if (host->speed_mps > LCP_R(0.5)) {
            ut = -lcp_norm01(req->dist_to_end_m / host->speed_mps, cfg->urgency_time_s);
        }
    }
    col[LCP_PR_URGENCY_DIST] = ud;
    col[LCP_PR_URGENCY_TIME] = ut;
}

void lcp_pattern_update(lcp_pattern_t *p, uint64_t now_us, const lcp_real_t now_col[LCP_PATTERN_ROWS],
                        const lcp_real_t *fut)
{
    const unsigned nh = LCP_PATTERN_HIST_COLS - 1u; /* past columns */
    for (unsigned c = 0; c < nh; ++c) {
        /* Column c is (nh - c) * 0.5 s ago; ring index back from head. */
        unsigned age = nh - c; /* 1 = newest stored */
        const lcp_real_t *src;
        if (p->count == 0u) {
            src = now_col;
        } else {
            unsigned a = age <= p->count ? age : p->count;
            src = p->hist[(p->head + nh - (a - 1u)) % nh];
        }
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            p->P[r][c] = src[r];
        }
    }
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        p->P[r][nh] = now_col[r];
        for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
            p->P[r][LCP_PATTERN_HIST_COLS + f] = fut[f * LCP_PATTERN_ROWS + r];
        }
    }
    if (p->count == 0u || now_us - p->last_push_us >= PAT_HIST_STEP_US) {
        unsigned slot = p->count == 0u ? 0u : (p->head + 1u) % nh;
        memcpy(p->hist[slot], now_col, sizeof p->hist[slot]);
        p->head = slot;
        if (p->count < nh) {
            p->count++;
        }
        p->last_push_us = now_us;
    }
}

void lcp_pattern_step(lcp_pattern_t *p, const lcp_config_t *cfg, const lcp_world_t *w, lcp_side_t side,
                      lcp_real_t now_col[LCP_PATTERN_ROWS])
{
    lcp_real_t fut[LCP_PATTERN_FUT_COLS][LCP_PATTERN_ROWS];
    const lcp_host_t *h = &w->in->host;
    lcp_pattern_column(cfg, h, &w->in->request, w->now, w->n, side, now_col);
    if (cfg->pattern_future == 0u) {
        /* Eq. (10)'s reading, P over [-t_p, 0]: the future columns stay 0. */
        memset(fut, 0, sizeof fut);
        lcp_pattern_update(p, w->now_us, now_col, &fut[0][0]);
        return;
    }
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
        lcp_real_t tau = (lcp_real_t)(f + 1u);
        lcp_request_t rq = w->in->request;
        rq.dist_to_end_m = lcp_fmax(LCP_R(0.0), rq.dist_to_end_m - w->v_mps * tau);
        rq.time_to_end_s = rq.time_to_end_s > LCP_R(0.0) ? lcp_fmax(LCP_R(1e-3), rq.time_to_end_s - tau) : LCP_R(0.0);
        lcp_pattern_column(cfg, h, &rq, lcp_world_bodies_at(w, tau, p->at), w->n, side, fut[f]);
    }
    lcp_pattern_update(p, w->now_us, now_col, &fut[0][0]);
}
