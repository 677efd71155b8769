/* SPDX-License-Identifier: Apache-2.0 */
/* Adaptive 9-cell grid (eq. 2), the one cell-membership rule, the 5-cell state (Fig. 6). */
#include "decide/grid.h"

#include "math/real.h"

void lcp_grid_cells(const lcp_config_t *cfg, lcp_real_t rel_speed_mps, lcp_grid_cells_t *cells)
{
    lcp_real_t half = LCP_R(0.5) * cfg->beta * cfg->host_length_m;
    /* A front neighbour closes in when the host is faster (rel_speed < 0), a back one
     * when it is faster (rel_speed > 0): only the closing part enlarges the cell. */
    lcp_real_t closing_front = rel_speed_mps < LCP_R(0.0) ? -rel_speed_mps : LCP_R(0.0);
    lcp_real_t closing_back = rel_speed_mps > LCP_R(0.0) ? rel_speed_mps : LCP_R(0.0);
    cells->centre_half_m = half;
    cells->front_end_m = half + cfg->d_min_m + cfg->alpha_s * closing_front;
    cells->back_end_m = -half - cfg->back_factor * (cfg->d_min_m + cfg->alpha_s * closing_back);
}

/* bit when [lo, hi] overlaps the lane [lane_lo, lane_hi] by more than overlap_m, else 0. */
static inline unsigned lane_bit(lcp_real_t lo, lcp_real_t hi, lcp_real_t lane_lo, lcp_real_t lane_hi,
                                lcp_real_t overlap_m, unsigned bit)
{
    lcp_real_t overlap = (hi < lane_hi ? hi : lane_hi) - (lo > lane_lo ? lo : lane_lo);
    return overlap > overlap_m ? bit : 0u;
}

uint8_t lcp_grid_lanes(lcp_real_t lane_width_m, lcp_real_t d_m, lcp_real_t width_m, lcp_real_t overlap_m)
{
    lcp_real_t lo = d_m - LCP_R(0.5) * width_m;
    lcp_real_t hi = d_m + LCP_R(0.5) * width_m;
    /* Lanes k = -1, 0, 1 between the lines (k -+ 0.5) lane widths, each line computed
     * once (a lane's left line is its neighbour's right one), written out: the pattern's
     * columns place every neighbour many times a tick. */
    const lcp_real_t l0 = LCP_R(-1.5) * lane_width_m;
    const lcp_real_t l1 = LCP_R(-0.5) * lane_width_m;
    const lcp_real_t l2 = LCP_R(0.5) * lane_width_m;
    const lcp_real_t l3 = LCP_R(1.5) * lane_width_m;
    unsigned mask = lane_bit(lo, hi, l0, l1, overlap_m, 1u);
    mask |= lane_bit(lo, hi, l1, l2, overlap_m, 2u);
    mask |= lane_bit(lo, hi, l2, l3, overlap_m, 4u);
    return (uint8_t)mask;
}

lcp_grid_place_t lcp_grid_place(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *body)
{
    lcp_grid_cells_t c;
    lcp_grid_cells(cfg, body->vs_rel_mps, &c);
    lcp_real_t lo = body->s_m - LCP_R(0.5) * body->length_m;
    lcp_real_t hi = body->s_m + LCP_R(0.5) * body->length_m;
    unsigned rows = 0;
    if (hi > c.centre_half_m && lo <= c.front_end_m) {
        rows |= LCP_ROW_FRONT;
    }
    if (hi >= -c.centre_half_m && lo <= c.centre_half_m) {
        rows |= LCP_ROW_CENTRE;
    }
    if (lo < -c.centre_half_m && hi >= c.back_end_m) {
        rows |= LCP_ROW_BACK;
    }
    lcp_grid_place_t p;
    p.lanes = lcp_grid_lanes(lane_width_m, body->d_m, body->width_m, cfg->grid_lane_overlap_m);
    p.rows = (uint8_t)rows;
    return p;
}

uint8_t lcp_grid_occupancy(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *bodies, unsigned n)
{
    /* cell bit for [lane right, own, left][row front, centre, back]; the host's cell is 0. */
    static const uint8_t bit[3][3] = {
        {LCP_CELL_RF, LCP_CELL_R, LCP_CELL_RB},
        {LCP_CELL_F, 0u, LCP_CELL_B},
        {LCP_CELL_LF, LCP_CELL_L, LCP_CELL_LB},
    };
    uint8_t g = 0;
    for (unsigned i = 0; i < n; ++i) {
        lcp_grid_place_t p = lcp_grid_place(cfg, lane_width_m, &bodies[i]);
        for (unsigned k = 0; k < 3; ++k) {
            if (!(p.lanes & (1u << k))) {
                continue;
            }
            for (unsigned r = 0; r < 3; ++r) {
                if (p.rows & (1u << r)) {
                    g = (uint8_t)(g | bit[k][r]);
                }
            }
        }
    }
    return g;
}

uint8_t lcp_grid_state5(uint8_t grid8, lcp_side_t side)
{
    unsigned tf = side == LCP_SIDE_LEFT ? LCP_CELL_LF : LCP_CELL_RF;
    unsigned ts = side == LCP_SIDE_LEFT ? LCP_CELL_L : LCP_CELL_R;
    unsigned tb = side == LCP_SIDE_LEFT ? LCP_CELL_LB : LCP_CELL_RB;
    if (side == LCP_SIDE_NONE) {
        return 0;
    }
    unsigned s = 0;
    s |= (grid8 & LCP_CELL_F) ? LCP_S5_OWN_FRONT : 0u;
    s |= (grid8 & LCP_CELL_B) ? LCP_S5_OWN_BACK : 0u;
    s |= (grid8 & tf) ? LCP_S5_TGT_FRONT : 0u;
    s |= (grid8 & ts) ? LCP_S5_TGT_SIDE : 0u;
    s |= (grid8 & tb) ? LCP_S5_TGT_BACK : 0u;
    return (uint8_t)s;
}

int lcp_grid_back_passes(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *bodies, unsigned n,
                         lcp_side_t side, lcp_real_t min_dv_mps)
{
    uint8_t lane = side == LCP_SIDE_LEFT ? LCP_LANE_LEFT : (side == LCP_SIDE_RIGHT ? LCP_LANE_RIGHT : 0u);
    int found = 0;
    for (unsigned i = 0; i < n && lane != 0u; ++i) {
        lcp_grid_place_t pl = lcp_grid_place(cfg, lane_width_m, &bodies[i]);
        if (!(pl.lanes & lane) || !(pl.rows & LCP_ROW_BACK) || (pl.rows & LCP_ROW_CENTRE)) {
            continue;
        }
        if (bodies[i].vs_rel_mps <= min_dv_mps) {
            return 0; /* one that does not pass is enough to forbid dropping back */
        }
        found = 1;
    }
    return found;
}
