// Weighted least-squares polynomial fit with Eigen fixed-size QR behind a C ABI.
// No Eigen type crosses the API; EIGEN_NO_MALLOC is set for the library, so any
// dynamic allocation would fail to compile-time-free code paths (and assert in the
// EIGEN_RUNTIME_NO_MALLOC test build).
#include "lcp/lcp_predict.h"

#include <Eigen/Dense>
#include <cmath>

extern "C" lcp_err_t lcp_lsq_poly_fit(const double *x, const double *y, const double *w, unsigned n,
                                      unsigned degree, double *coef)
{
    if (x == nullptr || y == nullptr || w == nullptr || coef == nullptr) {
        return LCP_ERR_NULL;
    }
    if (n == 0 || n > LCP_PRED_ROWS || degree > LCP_PRED_DEGREE) {
        return LCP_ERR_RANGE;
    }
    constexpr int kRows = LCP_PRED_ROWS;
    constexpr int kCols = LCP_PRED_DEGREE + 1;
    // Unused rows and columns stay zero: zero rows do not change the solution, and
    // column pivoting gives zero for the columns beyond `degree`.
    Eigen::Matrix<double, kRows, kCols> A = Eigen::Matrix<double, kRows, kCols>::Zero();
    Eigen::Matrix<double, kRows, 1> b = Eigen::Matrix<double, kRows, 1>::Zero();
    for (unsigned i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(w[i]) || w[i] < 0.0) {
            return LCP_ERR_NOT_FINITE;
        }
        const double sw = std::sqrt(w[i]);
        double xp = 1.0;
        for (unsigned k = 0; k <= degree; ++k) {
            A(static_cast<int>(i), static_cast<int>(k)) = sw * xp;
            xp *= x[i];
        }
        b(static_cast<int>(i)) = sw * y[i];
    }
    Eigen::ColPivHouseholderQR<Eigen::Matrix<double, kRows, kCols>> qr(A);
    const Eigen::Matrix<double, kCols, 1> sol = qr.solve(b);
    for (unsigned k = 0; k <= LCP_PRED_DEGREE; ++k) {
        const double v = k <= degree ? sol(static_cast<int>(k)) : 0.0;
        if (!std::isfinite(v)) {
            return LCP_ERR_NOT_FINITE;
        }
        coef[k] = v;
    }
    return LCP_OK;
}
