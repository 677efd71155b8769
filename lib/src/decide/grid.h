/* SPDX-License-Identifier: Apache-2.0 */
/**
 * The adaptive 9-cell grid (paper sec. II-C, eq. (2)) and the 5-cell lane-change state
 * with its category table (sec. III-A, Fig. 6-8).
 *
 * The grid is fixed to the host: three lanes (left, own, right) times three cells
 * (front, centre, back). The host sits in the own-lane centre cell; the other 8 cells
 * (bits LCP_CELL_* of lcp_types.h) are free or occupied.
 *
 * Cell lengths (eq. 2), per neighbour, from the speed at which it closes in:
 *   centre cell   L_c = beta * length_host, centred on the host;
 *   front cell    G_f = d_min + alpha * max(0, v_host - v_obj), beyond L_c / 2;
 *   back cell     G_b = back_factor * (d_min + alpha * max(0, v_obj - v_host)), behind -L_c / 2.
 *
 * The one cell-membership rule (lcp_grid_place): a body occupies every row whose cell
 * (sized with its own relative speed) its extent [s - len/2, s + len/2] overlaps, in
 * every lane its width overlaps by more than cfg.grid_lane_overlap_m. The grid and the
 * driving-scene pattern both use it.
 */
#ifndef LCP_DECIDE_GRID_H
#define LCP_DECIDE_GRID_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Row bits of lcp_grid_place_t.rows. */
#define LCP_ROW_FRONT 0x1u
#define LCP_ROW_CENTRE 0x2u
#define LCP_ROW_BACK 0x4u
/** Lane bits of lcp_grid_place_t.lanes: right, own, left lane. */
#define LCP_LANE_RIGHT 0x1u
#define LCP_LANE_OWN 0x2u
#define LCP_LANE_LEFT 0x4u

/** A neighbour's body at one instant, relative to the host (see world/world.h). */
typedef struct {
    lcp_real_t s_m;        /**< centre, from the host centre, forward + */
    lcp_real_t d_m;        /**< centre, from the centre of the host's lane, left + */
    lcp_real_t vs_rel_mps; /**< its speed along the lane minus the host's */
    lcp_real_t length_m, width_m;
} lcp_body_t;

/** Cell boundaries for one neighbour, relative to the host centre (m). */
typedef struct {
    lcp_real_t centre_half_m; /**< centre cell spans [-centre_half_m, +centre_half_m] */
    lcp_real_t front_end_m;   /**< front cell spans (centre_half_m, front_end_m] */
    lcp_real_t back_end_m;    /**< back cell spans [back_end_m, -centre_half_m), back_end_m < 0 */
} lcp_grid_cells_t;

/** Where a body is: the lanes and rows it occupies (bits above). */
typedef struct {
    uint8_t lanes;
    uint8_t rows;
} lcp_grid_place_t;

/**
 * Cell sizes for a neighbour whose speed is v_obj - v_host = rel_speed_mps (eq. 2).
 * Cost O(1).
 */
void lcp_grid_cells(const lcp_config_t *cfg, lcp_real_t rel_speed_mps, lcp_grid_cells_t *cells);

/**
 * Lanes (-1 right, 0 own, +1 left) a body centred at d_m (from the host lane centre)
 * overlaps, as LCP_LANE_* bits. Cost O(1).
 */
uint8_t lcp_grid_lanes(lcp_real_t lane_width_m, lcp_real_t d_m, lcp_real_t width_m, lcp_real_t overlap_m);

/** The cell-membership rule above for one body. Cost O(1). */
lcp_grid_place_t lcp_grid_place(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *body);

/**
 * The 8-cell occupancy (LCP_CELL_* bits) of n bodies. Bodies beyond the outer lanes are
 * ignored. Cost O(n). Memory: none.
 */
uint8_t lcp_grid_occupancy(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *bodies, unsigned n);

/** Project the 8-cell grid onto the 5-cell state for a change to `side` (Fig. 6). */
uint8_t lcp_grid_state5(uint8_t grid8, lcp_side_t side);

/**
 * Category and allowed behaviours of a 5-cell state (derived rule, documented in
 * state_table.c and README):
 *   lane change   allowed <=> target side free;
 *   wait          always allowed;
 *   accelerate    allowed <=> own front free and target front free;
 *   decelerate    allowed <=> own back free and target back free;
 *   category A: side free, no space-making move  -> {change, wait}
 *   category B: side free, some space-making move -> {change, wait, acc?, dec?}
 *   category C: side occupied, some space-making move -> {wait, acc?, dec?}
 *   category D: side occupied, no space-making move -> {wait}
 * @param[out] allowed LCP_BEH_BIT mask (may be NULL).
 * Cost O(1) (table look-up).
 */
lcp_category_t lcp_state_category(uint8_t state5, uint8_t *allowed);

/**
 * The category and behaviours with the paper's Fig. 7 case B: when the target back cell
 * holds only vehicles that will pass (back_passes, lcp_grid_back_passes), decelerate-
 * then-change is allowed although that cell is occupied (slow down, let it pass, enter
 * behind it), provided the own back cell is free; the category follows from the set
 * with the table's rules. back_passes = 0 gives lcp_state_category(). Cost O(1).
 */
lcp_category_t lcp_state_category_passing(uint8_t state5, int back_passes, uint8_t *allowed);

/**
 * Whether the target back cell (side lane, back row only) holds at least one body and
 * every body there is faster than the host by more than min_dv_mps. Cost O(n).
 */
int lcp_grid_back_passes(const lcp_config_t *cfg, lcp_real_t lane_width_m, const lcp_body_t *bodies, unsigned n,
                         lcp_side_t side, lcp_real_t min_dv_mps);

#ifdef __cplusplus
}
#endif
#endif /* LCP_DECIDE_GRID_H */
