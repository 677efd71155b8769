/* SPDX-License-Identifier: Apache-2.0 */
/* Behaviour selection: y = W . P (eq. 10) with documented default weights. */
#include "decide/behaviour.h"

#include <string.h>

#include "decide/pattern.h"

/* Per-feature weights for LC, WAIT, ACC, DEC (rows LCP_PR_* of lcp_types.h).
 * Reading guide (T* = target lane cell, speed rows are "opening" speeds):
 *  - LC likes a free target side (occ row -), room to the target front/back and
 *    opening speeds there, and more so with urgency.
 *  - WAIT likes target traffic that is faster than the host (side speed +, back cell
 *    closing fast: back speed -); it dislikes urgency (waiting near the exit fails).
 *  - ACC likes slower target traffic beside and behind (side speed -, back speed +),
 *    a free own front, and dislikes urgency and high own speed.
 *  - DEC is the answer to urgency (exit / lane end near), and to fast traffic beside
 *    that will pass (side speed +), when the own back is free. */
typedef struct {
    int row;
    lcp_real_t w[LCP_BEHAVIOURS]; /* LC, WAIT, ACC, DEC */
} row_weight_t;

static const row_weight_t k_row_weights[] = {
    {LCP_PR_BIAS, {LCP_R(0.40), LCP_R(0.30), LCP_R(0.00), -LCP_R(0.30)}},
    {LCP_PR_OCC(LCP_PC_TGT_SIDE), {-LCP_R(2.00), LCP_R(0.40), LCP_R(0.20), LCP_R(0.20)}},
    {LCP_PR_OCC(LCP_PC_TGT_FRONT), {-LCP_R(0.30), LCP_R(0.10), -LCP_R(0.30), LCP_R(0.10)}},
    {LCP_PR_OCC(LCP_PC_TGT_BACK), {-LCP_R(0.30), LCP_R(0.10), LCP_R(0.10), -LCP_R(0.30)}},
    {LCP_PR_DIST(LCP_PC_TGT_FRONT), {LCP_R(0.30), LCP_R(0.00), LCP_R(0.00), LCP_R(0.00)}},
    {LCP_PR_DIST(LCP_PC_TGT_BACK), {LCP_R(0.30), LCP_R(0.00), LCP_R(0.00), LCP_R(0.00)}},
    {LCP_PR_SPEED(LCP_PC_TGT_FRONT), {LCP_R(0.30), LCP_R(0.00), -LCP_R(0.30), LCP_R(0.30)}},
    {LCP_PR_SPEED(LCP_PC_TGT_SIDE), {LCP_R(0.00), LCP_R(1.50), -LCP_R(1.50), LCP_R(0.50)}},
    {LCP_PR_SPEED(LCP_PC_TGT_BACK), {LCP_R(0.40), -LCP_R(1.50), LCP_R(1.20), -LCP_R(0.50)}},
    {LCP_PR_OCC(LCP_PC_OWN_FRONT), {LCP_R(0.10), LCP_R(0.10), -LCP_R(0.40), LCP_R(0.10)}},
    {LCP_PR_DIST(LCP_PC_OWN_FRONT), {LCP_R(0.00), LCP_R(0.00), LCP_R(0.30), LCP_R(0.00)}},
    {LCP_PR_OCC(LCP_PC_OWN_BACK), {LCP_R(0.00), LCP_R(0.00), LCP_R(0.10), -LCP_R(0.60)}},
    {LCP_PR_HOST_SPEED, {LCP_R(0.00), LCP_R(0.00), -LCP_R(0.40), LCP_R(0.20)}},
    {LCP_PR_URGENCY_DIST, {LCP_R(0.30), -LCP_R(1.00), -LCP_R(1.00), LCP_R(2.00)}},
    {LCP_PR_URGENCY_TIME, {LCP_R(0.20), -LCP_R(0.50), -LCP_R(0.50), LCP_R(1.00)}},
};

void lcp_behaviour_default_factors(lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], lcp_real_t cols[LCP_PATTERN_COLS])
{
    /* History ramp 1..11 normalised to 1/2, future columns 1/6 each. */
    lcp_real_t ramp_sum = LCP_R(0.0);
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) {
        ramp_sum += (lcp_real_t)(c + 1u);
    }
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) {
        cols[c] = LCP_R(0.5) * (lcp_real_t)(c + 1u) / ramp_sum;
    }
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
        cols[LCP_PATTERN_HIST_COLS + f] = LCP_R(0.5) / (lcp_real_t)LCP_PATTERN_FUT_COLS;
    }
    memset(rows, 0, sizeof(lcp_real_t) * LCP_PATTERN_ROWS * LCP_BEHAVIOURS);
    for (unsigned i = 0; i < sizeof k_row_weights / sizeof k_row_weights[0]; ++i) {
        for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
            rows[k_row_weights[i].row][b] = k_row_weights[i].w[b];
        }
    }
}

void lcp_behaviour_default_weights(lcp_real_t W[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS])
{
    lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS];
    lcp_real_t cols[LCP_PATTERN_COLS];
    lcp_behaviour_default_factors(rows, cols);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                W[b][r][c] = rows[r][b] * cols[c];
            }
        }
    }
}

void lcp_behaviour_scores(const lcp_real_t *W, const lcp_real_t *P, lcp_real_t y[LCP_BEHAVIOURS])
{
    const unsigned n = LCP_PATTERN_ROWS * LCP_PATTERN_COLS;
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        lcp_real_t acc = LCP_R(0.0);
        for (unsigned i = 0; i < n; ++i) {
            acc += W[b * n + i] * P[i];
        }
        y[b] = acc;
    }
}

lcp_behaviour_t lcp_behaviour_select(const lcp_real_t y[LCP_BEHAVIOURS], uint8_t allowed, uint8_t excluded)
{
    int best = -1;
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        uint8_t bit = LCP_BEH_BIT(b);
        if (!(allowed & bit) || (excluded & bit)) {
            continue;
        }
        if (best < 0 || y[b] > y[best]) {
            best = (int)b;
        }
    }
    return best < 0 ? LCP_BEH_NONE : (lcp_behaviour_t)best;
}
