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
    double w[LCP_BEHAVIOURS]; /* LC, WAIT, ACC, DEC */
} row_weight_t;

static const row_weight_t k_row_weights[] = {
    {LCP_PR_BIAS, {0.40, 0.30, 0.00, -0.30}},
    {LCP_PR_OCC(LCP_PC_TGT_SIDE), {-2.00, 0.40, 0.20, 0.20}},
    {LCP_PR_OCC(LCP_PC_TGT_FRONT), {-0.30, 0.10, -0.30, 0.10}},
    {LCP_PR_OCC(LCP_PC_TGT_BACK), {-0.30, 0.10, 0.10, -0.30}},
    {LCP_PR_DIST(LCP_PC_TGT_FRONT), {0.30, 0.00, 0.00, 0.00}},
    {LCP_PR_DIST(LCP_PC_TGT_BACK), {0.30, 0.00, 0.00, 0.00}},
    {LCP_PR_SPEED(LCP_PC_TGT_FRONT), {0.30, 0.00, -0.30, 0.30}},
    {LCP_PR_SPEED(LCP_PC_TGT_SIDE), {0.00, 1.50, -1.50, 0.50}},
    {LCP_PR_SPEED(LCP_PC_TGT_BACK), {0.40, -1.50, 1.20, -0.50}},
    {LCP_PR_OCC(LCP_PC_OWN_FRONT), {0.10, 0.10, -0.40, 0.10}},
    {LCP_PR_DIST(LCP_PC_OWN_FRONT), {0.00, 0.00, 0.30, 0.00}},
    {LCP_PR_OCC(LCP_PC_OWN_BACK), {0.00, 0.00, 0.10, -0.60}},
    {LCP_PR_HOST_SPEED, {0.00, 0.00, -0.40, 0.20}},
    {LCP_PR_URGENCY_DIST, {0.30, -1.00, -1.00, 2.00}},
    {LCP_PR_URGENCY_TIME, {0.20, -0.50, -0.50, 1.00}},
};

void lcp_behaviour_default_factors(double rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], double cols[LCP_PATTERN_COLS])
{
    /* History ramp 1..11 normalised to 1/2, future columns 1/6 each. */
    double ramp_sum = 0.0;
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) {
        ramp_sum += (double)(c + 1u);
    }
    for (unsigned c = 0; c < LCP_PATTERN_HIST_COLS; ++c) {
        cols[c] = 0.5 * (double)(c + 1u) / ramp_sum;
    }
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
        cols[LCP_PATTERN_HIST_COLS + f] = 0.5 / (double)LCP_PATTERN_FUT_COLS;
    }
    memset(rows, 0, sizeof(double) * LCP_PATTERN_ROWS * LCP_BEHAVIOURS);
    for (unsigned i = 0; i < sizeof k_row_weights / sizeof k_row_weights[0]; ++i) {
        for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
            rows[k_row_weights[i].row][b] = k_row_weights[i].w[b];
        }
    }
}

void lcp_behaviour_default_weights(double W[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS])
{
    double rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS];
    double cols[LCP_PATTERN_COLS];
    lcp_behaviour_default_factors(rows, cols);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
            for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
                W[b][r][c] = rows[r][b] * cols[c];
            }
        }
    }
}

void lcp_behaviour_scores(const double *W, const double *P, double y[LCP_BEHAVIOURS])
{
    const unsigned n = LCP_PATTERN_ROWS * LCP_PATTERN_COLS;
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        double acc = 0.0;
        for (unsigned i = 0; i < n; ++i) {
            acc += W[b * n + i] * P[i];
        }
        y[b] = acc;
    }
}

lcp_behaviour_t lcp_behaviour_select(const double y[LCP_BEHAVIOURS], uint8_t allowed, uint8_t excluded)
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
