/* SPDX-License-Identifier: Apache-2.0 */
/**
 * The time-based driving-scene pattern P (sec. IV, eq. (9)-(10), Fig. 11).
 *
 * Rows are the features LCP_PR_* of lcp_types.h, normalised to [-1, 1]; columns are
 * times: 11 history columns (-5 s .. 0 s every 0.5 s, the last one is "now") and 3
 * future columns (+1, +2, +3 s) from the neighbour predictions with the host at
 * constant speed (eq. (9), P over [-t_p, +t_f]; cfg->pattern_future = 0 leaves them 0:
 * eq. (10), P over [-t_p, 0]). Until 5 s of history exist, missing history columns repeat the
 * oldest one present.
 *
 * A body's pattern cell comes from the grid's membership rule (decide/grid.h): in the
 * target lane the side cell when it overlaps the centre row, else the front or back
 * cell it overlaps; in the own lane the front or back cell (a body beside the host in
 * its own lane overlaps the host and has no pattern cell). Each cell describes its
 * nearest body.
 */
#ifndef LCP_DECIDE_PATTERN_H
#define LCP_DECIDE_PATTERN_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "decide/grid.h"
#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"
#include "world/world.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Pattern history and the assembled matrix. */
typedef struct {
    lcp_real_t hist[LCP_PATTERN_HIST_COLS - 1][LCP_PATTERN_ROWS]; /**< ring of past columns */
    unsigned count;          /**< columns in the ring */
    unsigned head;           /**< newest */
    uint64_t last_push_us;
    lcp_real_t P[LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
    lcp_body_t at[LCP_MAX_OBJECTS]; /**< scratch: the bodies at a future column's time */
} lcp_pattern_t;

/** Empty history. */
void lcp_pattern_reset(lcp_pattern_t *p);

/**
 * One pattern column of a scene (n bodies relative to the host), for a change to side;
 * req may be NULL (no end constraint). Cost O(n). Memory: none.
 */
void lcp_pattern_column(const lcp_config_t *cfg, const lcp_host_t *host, const lcp_request_t *req,
                        const lcp_body_t *bodies, unsigned n, lcp_side_t side, lcp_real_t col[LCP_PATTERN_ROWS]);

/**
 * Assemble P from the history, the column now and the future columns, then store
 * `now_col` into the history when 0.5 s have passed since the last stored column.
 * Cost O(ROWS * COLS).
 */
void lcp_pattern_update(lcp_pattern_t *p, uint64_t now_us, const lcp_real_t now_col[LCP_PATTERN_ROWS],
                        const lcp_real_t *fut /* [LCP_PATTERN_FUT_COLS][LCP_PATTERN_ROWS] flat */);

/**
 * This tick's pattern from the world: the column now (measured bodies), the future
 * columns (predicted bodies, the end constraint moved closer at the host's speed), then
 * lcp_pattern_update(). Writes the column now to now_col. Cost O((1 + FUT_COLS) * n).
 */
void lcp_pattern_step(lcp_pattern_t *p, const lcp_config_t *cfg, const lcp_world_t *w, lcp_side_t side,
                      lcp_real_t now_col[LCP_PATTERN_ROWS]);

#ifdef __cplusplus
}
#endif
#endif /* LCP_DECIDE_PATTERN_H */
