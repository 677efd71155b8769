/* SPDX-License-Identifier: Apache-2.0 */
/**
 * decide/behaviour.h
 * @brief Behaviour selection: the linear classifier y = W . P of eq. (10), restricted
 *        to the behaviours the 5-cell category allows.
 *
 * Default weights W[b][r][c] = w_row[b][r] * k_col[c]: k_col weighs the history columns
 * with a ramp toward "now" (together 1/2) and the future columns equally (together
 * 1/2), so y_b is the mean of a per-feature linear score over past and future. The
 * per-feature weights (lcp_behaviour.c, table k_row_weights) encode what the paper
 * describes: fast target-lane traffic -> wait (Fig. 12a), slow target-lane traffic ->
 * accelerate (Fig. 12b), a near exit or lane end -> decelerate-then-change wins,
 * a free target lane -> change now. They are ordinary config values so a trained W
 * can replace them.
 */
#ifndef LCP_BEHAVIOUR_H
#define LCP_BEHAVIOUR_H

#include "lcp/lcp_real.h"

#include <stdint.h>

#include "lcp/lcp_limits.h"
#include "lcp/lcp_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The default W in factored form, W[b][r][c] = rows[r][b] * cols[c] (see above).
 *  Cost O(4 * ROWS + COLS). */
void lcp_behaviour_default_factors(lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], lcp_real_t cols[LCP_PATTERN_COLS]);

/** Write the documented default weights into W. Cost O(4 * ROWS * COLS). */
void lcp_behaviour_default_weights(lcp_real_t W[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS]);

/**
 * y_b = sum_rc W[b][r][c] * P[r][c] for every behaviour. W and P are passed flat
 * (row-major, W as [LCP_BEHAVIOURS][ROWS][COLS], P as [ROWS][COLS]) so that const
 * arrays can be passed in ISO C. Cost O(4 * ROWS * COLS).
 */
void lcp_behaviour_scores(const lcp_real_t *W, const lcp_real_t *P, lcp_real_t y[LCP_BEHAVIOURS]);

/**
 * The highest-scoring behaviour in `allowed` and not in `excluded` (LCP_BEH_BIT masks);
 * ties go to the lower number. LCP_BEH_NONE when the set is empty.
 */
lcp_behaviour_t lcp_behaviour_select(const lcp_real_t y[LCP_BEHAVIOURS], uint8_t allowed, uint8_t excluded);

#ifdef __cplusplus
}
#endif
#endif /* LCP_BEHAVIOUR_H */
