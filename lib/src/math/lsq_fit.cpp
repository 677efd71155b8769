/* SPDX-License-Identifier: Apache-2.0 */
// Weighted least-squares polynomial fit with Eigen fixed-size QR behind a C ABI.
//
// The QR factorisation is done with Givens rotations (Eigen::JacobiRotation applied
// to fixed-size matrices): for a 16 x 4 system it is as cheap as Householder, and,
// unlike Eigen's Householder/blocked paths, it instantiates no dynamic-size kernels,
// so the object file references no allocator at all (test lib_no_forbidden_symbols).
// No Eigen type crosses the API; EIGEN_NO_MALLOC is set for the library.
#include "math/lsq.h"

#include <Eigen/Dense>

#include "math/real.h"

// Relative pivot below which a column counts as rank-deficient: ~1e4 ulps of the
// real type (double keeps its historical 1e-12).
#if LCP_REAL_FLOAT
static constexpr lcp_real_t kRankTol = 1e-5f;
#else
static constexpr lcp_real_t kRankTol = 1e-12;
#endif

// The Givens rotation of rows i - 1 and i that zeroes A(i, j), on A and b: Eigen's
// A.applyOnTheLeft(i - 1, i, G.adjoint()) written out with its operations
// (apply_rotation_in_the_plane, skipped when it is the identity), on the columns from j
// on only: those before j hold entries below the diagonal, which nothing reads again (a
// rotation mixes the two rows within each column; the columns do not interact).
template <typename MatA, typename VecB>
static inline void rotate_rows(MatA &A, VecB &b, int i, int j)
{
    Eigen::JacobiRotation<lcp_real_t> G;
    G.makeGivens(A(i - 1, j), A(i, j));
    const lcp_real_t c = G.c();
    const lcp_real_t s = -G.s(); // the adjoint's
    if (c == LCP_R(1.0) && s == LCP_R(0.0)) {
        return;
    }
    for (int k = j; k < static_cast<int>(MatA::ColsAtCompileTime); ++k) {
        const lcp_real_t xi = A(i - 1, k);
        const lcp_real_t yi = A(i, k);
        A(i - 1, k) = c * xi + s * yi;
        A(i, k) = -s * xi + c * yi;
    }
    const lcp_real_t xi = b(i - 1);
    const lcp_real_t yi = b(i);
    b(i - 1) = c * xi + s * yi;
    b(i) = -s * xi + c * yi;
}

extern "C" lcp_err_t lcp_lsq_poly_fit(const lcp_real_t *x, const lcp_real_t *y, const lcp_real_t *w, unsigned n,
                                      unsigned degree, lcp_real_t *coef)
{
    if (x == nullptr || y == nullptr || w == nullptr || coef == nullptr) {
        return LCP_ERR_NULL;
    }
    if (n == 0 || n > LCP_PRED_ROWS || degree > LCP_PRED_DEGREE) {
        return LCP_ERR_RANGE;
    }
#ifdef EIGEN_RUNTIME_NO_MALLOC
    // Test builds: any heap allocation by Eigen inside the fit trips an assertion.
    struct NoMalloc {
        NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
        ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
    } const no_malloc_guard;
#endif
    constexpr int kRows = LCP_PRED_ROWS;
    constexpr int kCols = LCP_PRED_DEGREE + 1;
    // Unused rows and columns stay zero: zero rows do not change the solution, and
    // columns beyond `degree` get a zero pivot, hence a zero coefficient.
    Eigen::Matrix<lcp_real_t, kRows, kCols> A = Eigen::Matrix<lcp_real_t, kRows, kCols>::Zero();
    Eigen::Matrix<lcp_real_t, kRows, 1> b = Eigen::Matrix<lcp_real_t, kRows, 1>::Zero();
    for (unsigned i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(w[i]) || w[i] < LCP_R(0.0)) {
            return LCP_ERR_NOT_FINITE;
        }
        const lcp_real_t sw = lcp_sqrt(w[i]);
        lcp_real_t xp = LCP_R(1.0);
        for (unsigned k = 0; k <= degree; ++k) {
            A(static_cast<int>(i), static_cast<int>(k)) = sw * xp;
            xp *= x[i];
        }
        b(static_cast<int>(i)) = sw * y[i];
    }
    // Q^T A = R by Givens rotations, bottom-up in each column; the same rotations on b.
    for (int j = 0; j < kCols; ++j) {
        for (int i = kRows - 1; i > j; --i) {
            if (A(i, j) != LCP_R(0.0)) {
                rotate_rows(A, b, i, j);
            }
        }
    }
    // Back substitution on R; a (numerically) zero pivot means the column is not
    // determined by the data (too few distinct abscissae): its coefficient is 0.
    lcp_real_t rmax = LCP_R(0.0);
    for (int k = 0; k < kCols; ++k) {
        rmax = lcp_fmax(rmax, lcp_fabs(A(k, k)));
    }
    const lcp_real_t tol = kRankTol * (rmax > LCP_R(0.0) ? rmax : LCP_R(1.0));
    Eigen::Matrix<lcp_real_t, kCols, 1> sol = Eigen::Matrix<lcp_real_t, kCols, 1>::Zero();
    for (int k = kCols - 1; k >= 0; --k) {
        lcp_real_t acc = b(k);
        for (int m = k + 1; m < kCols; ++m) {
            acc -= A(k, m) * sol(m);
        }
        sol(k) = lcp_fabs(A(k, k)) > tol ? acc / A(k, k) : LCP_R(0.0);
    }
    for (unsigned k = 0; k <= LCP_PRED_DEGREE; ++k) {
        const lcp_real_t v = k <= degree ? sol(static_cast<int>(k)) : LCP_R(0.0);
        if (!std::isfinite(v)) {
            return LCP_ERR_NOT_FINITE;
        }
        coef[k] = v;
    }
    return LCP_OK;
}
