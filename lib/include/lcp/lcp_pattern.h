/**
 * @file lcp_pattern.h
 * @brief The time-based driving-scene pattern P (sec. IV, eq. (9)-(10), Fig. 11).
 *
 * Rows are features normalised to [-1, 1]; columns are times: 11 history columns
 * (-5 s .. 0 s every 0.5 s, the last one is "now") and 3 future columns (+1, +2, +3 s)
 * computed from the neighbour predictions with the host at constant speed.
 *
 * Rows:
 *   0            bias (always 1)
 *   1 + 3k + 0   cell k occupied: +1, free: -1
 *   1 + 3k + 1   distance to its nearest body: -1 touching .. +1 at >= 100 m (free: +1)
 *   1 + 3k + 2   its speed relative to the host, opening +: front cells v_obj - v_host,
 *                back cells v_host - v_obj, target side v_obj - v_host; / 20 m/s (free: 0)
 *                for k = own front, own back, target front, target side, target back
 *   16           road curvature / 0.01 1/m
 *   17           host speed: -1 at 0 .. +1 at v_max
 *   18           host longitudinal acceleration / 3 m/s^2
 *   19           host lateral speed in its lane / 2 m/s
 *   20           host lateral acceleration (yaw rate * speed) / 3 m/s^2
 *   21           distance urgency: -1 no constraint or >= urgency_dist .. +1 at the end
 *   22           time urgency: -1 no constraint or >= urgency_time .. +1 at the end
 * Until 5 s of history exist, missing history columns repeat the oldest one present.
 */
#ifndef LCP_PATTERN_H
#define LCP_PATTERN_H

#include <stdint.h>

#include "lcp/lcp_config.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LCP_PR_BIAS 0
#define LCP_PR_CELL0 1 /* + 3 * cell + {0 occ, 1 dist, 2 speed} */
#define LCP_PR_CURVATURE 16
#define LCP_PR_HOST_SPEED 17
#define LCP_PR_HOST_ACCEL 18
#define LCP_PR_HOST_LAT_SPEED 19
#define LCP_PR_HOST_LAT_ACCEL 20
#define LCP_PR_URGENCY_DIST 21
#define LCP_PR_URGENCY_TIME 22
/** Cells of the pattern, in row order. */
enum { LCP_PC_OWN_FRONT = 0, LCP_PC_OWN_BACK, LCP_PC_TGT_FRONT, LCP_PC_TGT_SIDE, LCP_PC_TGT_BACK, LCP_PC_COUNT };
#define LCP_PR_OCC(cell) (LCP_PR_CELL0 + 3 * (cell))
#define LCP_PR_DIST(cell) (LCP_PR_CELL0 + 3 * (cell) + 1)
#define LCP_PR_SPEED(cell) (LCP_PR_CELL0 + 3 * (cell) + 2)

#if LCP_PR_URGENCY_TIME + 1 != LCP_PATTERN_ROWS
#error "pattern rows and LCP_PATTERN_ROWS disagree"
#endif

/** Pattern history and the assembled matrix. */
typedef struct {
    double hist[LCP_PATTERN_HIST_COLS - 1][LCP_PATTERN_ROWS]; /**< ring of past columns */
    unsigned count;          /**< columns in the ring */
    unsigned head;           /**< newest */
    uint64_t last_push_us;
    double P[LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
} lcp_pattern_t;

/** Empty history. */
void lcp_pattern_reset(lcp_pattern_t *p);

/**
 * One pattern column of a scene, for a change to side (objects relative to the host).
 * Cost O(n). Memory: none.
 */
void lcp_pattern_column(const lcp_config_t *cfg, const lcp_host_t *host, const lcp_request_t *req,
                        const lcp_object_t *objs, unsigned n, lcp_side_t side,
                        double col[LCP_PATTERN_ROWS]);

/**
 * Assemble P from the history, the column now and the future columns, then store
 * `now_col` into the history when 0.5 s have passed since the last stored column.
 * Cost O(ROWS * COLS).
 */
void lcp_pattern_update(lcp_pattern_t *p, uint64_t now_us, const double now_col[LCP_PATTERN_ROWS],
                        const double *fut /* [LCP_PATTERN_FUT_COLS][LCP_PATTERN_ROWS] flat */);

#ifdef __cplusplus
}
#endif
#endif /* LCP_PATTERN_H */
