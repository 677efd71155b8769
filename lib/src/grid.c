/* Adaptive 9-cell grid (eq. 2) and projection to the 5-cell state (Fig. 6). */
#include "lcp/lcp_grid.h"

#include <math.h>

void lcp_grid_cells(const lcp_config_t *cfg, double rel_speed_mps, lcp_grid_cells_t *cells)
{
    double half = 0.5 * cfg->beta * cfg->host_length_m;
    /* A front neighbour closes in when the host is faster (rel_speed < 0), a back one
     * when it is faster (rel_speed > 0): only the closing part enlarges the cell. */
    double closing_front = rel_speed_mps < 0.0 ? -rel_speed_mps : 0.0;
    double closing_back = rel_speed_mps > 0.0 ? rel_speed_mps : 0.0;
    cells->centre_half_m = half;
    cells->front_end_m = half + cfg->d_min_m + cfg->alpha_s * closing_front;
    cells->back_end_m = -half - cfg->back_factor * (cfg->d_min_m + cfg->alpha_s * closing_back);
}

uint8_t lcp_grid_lanes(double host_offset_m, double lane_width_m, double obj_rel_d_m, double obj_width_m)
{
    /* Object centre relative to the centre of the host's lane. */
    double d = obj_rel_d_m + host_offset_m;
    double lo = d - 0.5 * obj_width_m;
    double hi = d + 0.5 * obj_width_m;
    uint8_t mask = 0;
    for (int k = -1; k <= 1; ++k) {
        double lane_lo = ((double)k - 0.5) * lane_width_m;
        double lane_hi = ((double)k + 0.5) * lane_width_m;
        double overlap = (hi < lane_hi ? hi : lane_hi) - (lo > lane_lo ? lo : lane_lo);
        if (overlap > LCP_GRID_LANE_OVERLAP_M) {
            mask = (uint8_t)(mask | (1u << (unsigned)(k + 1)));
        }
    }
    return mask;
}

static unsigned rows_overlapped(const lcp_grid_cells_t *c, double s, double len)
{
    double lo = s - 0.5 * len;
    double hi = s + 0.5 * len;
    unsigned rows = 0; /* bit 0 front, bit 1 centre, bit 2 back */
    if (hi > c->centre_half_m && lo <= c->front_end_m) {
        rows |= 1u;
    }
    if (hi >= -c->centre_half_m && lo <= c->centre_half_m) {
        rows |= 2u;
    }
    if (lo < -c->centre_half_m && hi >= c->back_end_m) {
        rows |= 4u;
    }
    return rows;
}

uint8_t lcp_grid_occupancy(const lcp_config_t *cfg, const lcp_host_t *host,
                           const lcp_object_t *objects, unsigned n_objects)
{
    /* cell bit for [lane -1,0,+1][row front, centre, back]; the host's own cell is 0. */
    static const uint8_t bit[3][3] = {
        {LCP_CELL_RF, LCP_CELL_R, LCP_CELL_RB},
        {LCP_CELL_F, 0u, LCP_CELL_B},
        {LCP_CELL_LF, LCP_CELL_L, LCP_CELL_LB},
    };
    uint8_t g = 0;
    for (unsigned i = 0; i < n_objects; ++i) {
        const lcp_object_t *o = &objects[i];
        lcp_grid_cells_t c;
        lcp_grid_cells(cfg, o->rel_vs_mps, &c);
        unsigned rows = rows_overlapped(&c, o->rel_s_m, o->length_m);
        uint8_t lanes = lcp_grid_lanes(host->lat_offset_m, host->lane_width_m, o->rel_d_m, o->width_m);
        for (unsigned k = 0; k < 3; ++k) {
            if (!(lanes & (1u << k))) {
                continue;
            }
            for (unsigned r = 0; r < 3; ++r) {
                if (rows & (1u << r)) {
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
