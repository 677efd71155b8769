/* SPDX-License-Identifier: Apache-2.0 */
/* Weighted least squares on a fixed-size system (Eigen behind a C ABI, lsq_fit.cpp). */
#ifndef LCP_MATH_LSQ_H
#define LCP_MATH_LSQ_H

#include "lcp/lcp_real.h"

#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Weighted least-squares polynomial fit y ~ sum coef[k] x^k, k <= degree, by Givens QR
 * (no pivoting) of a fixed LCP_PRED_ROWS x (LCP_PRED_DEGREE + 1) system (Eigen, no heap).
 * A numerically zero pivot (a column the data does not determine) gets coefficient 0.
 * @param n rows used, 1..LCP_PRED_ROWS; degree <= LCP_PRED_DEGREE; w >= 0.
 * @return LCP_OK, LCP_ERR_NULL, LCP_ERR_RANGE (n/degree out of capacity), LCP_ERR_NOT_FINITE.
 * Cost: O(LCP_PRED_ROWS * (degree+1)^2) rotations. Memory: ~ (LCP_PRED_ROWS * 5 + 16)
 * doubles of stack.
 */
lcp_err_t lcp_lsq_poly_fit(const lcp_real_t *x, const lcp_real_t *y, const lcp_real_t *w, unsigned n, unsigned degree,
                           lcp_real_t *coef);

#ifdef __cplusplus
}
#endif
#endif /* LCP_MATH_LSQ_H */
