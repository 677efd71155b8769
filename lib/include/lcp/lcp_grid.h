/**
 * @file lcp_grid.h
 * @brief The adaptive 9-cell grid (paper sec. II-C, eq. (2)) and the 5-cell lane-change
 *        state with its category table (sec. III-A, Fig. 6-8).
 *
 * The grid is fixed to the host: three lanes (left, own, right) times three cells
 * (front, centre, back). The host sits in the own-lane centre cell; the other 8
 * cells are free or occupied.
 *
 * Cell lengths (eq. 2), per neighbour, from the speed at which it closes in:
 *   centre cell   L_c = beta * length_host, centred on the host;
 *   front cell    G_f = d_min + alpha * max(0, v_host - v_obj), beyond L_c / 2;
 *   back cell     G_b = back_factor * (d_min + alpha * max(0, v_obj - v_host)), behind -L_c / 2.
 * A neighbour occupies a cell when its body [s - len/2, s + len/2] overlaps the cell
 * sized with its own relative speed, in a lane its body overlaps by more than
 * LCP_GRID_LANE_OVERLAP_M.
 */
#ifndef LCP_GRID_H
#define LCP_GRID_H

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Cell bits of the 8-cell occupancy byte (L = left lane, R = right lane). */
#define LCP_CELL_LF 0x01u  /**< left front */
#define LCP_CELL_F  0x02u  /**< own lane front */
#define LCP_CELL_RF 0x04u  /**< right front */
#define LCP_CELL_L  0x08u  /**< left side (centre) */
#define LCP_CELL_R  0x10u  /**< right side (centre) */
#define LCP_CELL_LB 0x20u  /**< left back */
#define LCP_CELL_B  0x40u  /**< own lane back */
#define LCP_CELL_RB 0x80u  /**< right back */

/** Bits of the 5-cell state (Fig. 6): own front, own back, target front/side/back. */
#define LCP_S5_OWN_FRONT 0x10u
#define LCP_S5_OWN_BACK  0x08u
#define LCP_S5_TGT_FRONT 0x04u
#define LCP_S5_TGT_SIDE  0x02u
#define LCP_S5_TGT_BACK  0x01u

/** Lateral overlap (m) of a body with a lane needed to count as in that lane. */
#define LCP_GRID_LANE_OVERLAP_M 0.3

/** Which grid cell a longitudinal position falls in. */
typedef enum { LCP_ROW_NONE = 0, LCP_ROW_FRONT, LCP_ROW_CENTRE, LCP_ROW_BACK } lcp_grid_row_t;

/** Cell boundaries for one neighbour, relative to the host centre (m). */
typedef struct {
    double centre_half_m; /**< centre cell spans [-centre_half_m, +centre_half_m] */
    double front_end_m;   /**< front cell spans (centre_half_m, front_end_m] */
    double back_end_m;    /**< back cell spans [back_end_m, -centre_half_m), back_end_m < 0 */
} lcp_grid_cells_t;

/**
 * Cell sizes for a neighbour whose speed is v_obj - v_host = rel_speed_mps (eq. 2).
 * Cost O(1).
 */
void lcp_grid_cells(const lcp_config_t *cfg, double rel_speed_mps, lcp_grid_cells_t *cells);

/**
 * Lanes (-1 right, 0 own, +1 left) an object body overlaps, as a 3-bit mask
 * (bit 0 = right, bit 1 = own, bit 2 = left). host_offset_m is the host's offset in
 * its lane, lane_width_m the lane width. Cost O(1).
 */
uint8_t lcp_grid_lanes(double host_offset_m, double lane_width_m, double obj_rel_d_m, double obj_width_m);

/**
 * The 8-cell occupancy of the current scene. Objects beyond the outer lanes are ignored.
 * Cost O(n_objects). Memory: none.
 */
uint8_t lcp_grid_occupancy(const lcp_config_t *cfg, const lcp_host_t *host,
                           const lcp_object_t *objects, unsigned n_objects);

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

#ifdef __cplusplus
}
#endif
#endif /* LCP_GRID_H */
