#include "natmotion/math/damped_inverse.hpp"

#include <cmath>

#include "internal/unroll.hpp"

namespace natmotion {

namespace {

//! L (lower triangle of l, column-major) with M = L L^T, then x = M^-1, for an n x n M read from m with
//! column stride `stride`. N > 0 fixes n at compile time, so that the compiler unrolls the short loops;
//! N = 0 takes n at run time. The same operations in the same order either way: the same result.
template <int N>
bool factor_and_invert(int n_runtime, const double* m, Eigen::Index stride, double* __restrict l,
                       double* __restrict x) noexcept {
    const int n = N > 0 ? N : n_runtime;
    // Divisions only on the diagonal (2n of them, not n^2): the rest multiplies by the reciprocals.
    NATMOTION_UNROLL
    for (int j = 0; j < n; ++j) {
        double pivot = m[j + j * stride];
        NATMOTION_UNROLL
        for (int k = 0; k < j; ++k) pivot -= l[j + k * n] * l[j + k * n];
        if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
        const double diagonal = std::sqrt(pivot), reciprocal = 1.0 / diagonal;
        l[j + j * n] = diagonal;
        NATMOTION_UNROLL
        for (int i = j + 1; i < n; ++i) {
            double sum = m[i + j * stride];
            NATMOTION_UNROLL
            for (int k = 0; k < j; ++k) sum -= l[i + k * n] * l[j + k * n];
            l[i + j * n] = sum * reciprocal;
        }
    }
    // Columns of L^-1 into the lower triangle of x (forward substitution); its diagonal is 1 / L_ii.
    NATMOTION_UNROLL
    for (int i = 0; i < n; ++i) x[i + i * n] = 1.0 / l[i + i * n];
    NATMOTION_UNROLL
    for (int j = 0; j < n; ++j) {
        double* column = x + j * n;
        NATMOTION_UNROLL
        for (int i = j + 1; i < n; ++i) {
            double sum = 0.0;
            NATMOTION_UNROLL
            for (int k = j; k < i; ++k) sum -= l[i + k * n] * column[k];
            column[i] = sum * x[i + i * n];
        }
    }
    // M^-1 = L^-T L^-1: (i, j) = sum_{k >= j} L^-1_ki L^-1_kj for j >= i, the dot product of columns
    // i and j of L^-1 from row j on. Row by row, the entries overwritten so far are never read again.
    NATMOTION_UNROLL
    for (int i = 0; i < n; ++i) {
        const double* column_i = x + i * n;
        NATMOTION_UNROLL
        for (int j = i; j < n; ++j) {
            const double* column_j = x + j * n;
            double sum = 0.0;
            NATMOTION_UNROLL
            for (int k = j; k < n; ++k) sum += column_i[k] * column_j[k];
            x[i + j * n] = sum;
        }
    }
    NATMOTION_UNROLL
    for (int i = 0; i < n; ++i) {
        NATMOTION_UNROLL
        for (int j = 0; j < i; ++j) x[i + j * n] = x[j + i * n];
    }
    return true;
}

}  // namespace

bool cholesky_inverse(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::MatrixXd& factor,
                      Eigen::MatrixXd& inverse) noexcept {
    const int n = static_cast<int>(m.rows());
    // The 6 x 6 Lambda^-1 of a tool and the mass matrix of a 7-joint arm: every integrator stage. The
    // factorisation fails, if it does, before `inverse` is written.
    return internal::with_fixed_size<6, 7>(n, [&](auto size) {
        return factor_and_invert<decltype(size)::value>(n, m.data(), m.outerStride(), factor.data(), inverse.data());
    });
}

void DampedInverse::compute(const Eigen::Ref<const Eigen::MatrixXd>& m) noexcept {
    if (cholesky_inverse(m, factor_, inverse_)) {
        const double norm = inverse_.norm();  // lambda_min >= 1 / ||M^-1||_F
        if (std::isfinite(norm) && norm * threshold_ < 1.0) {
            damped_ = false;
            return;
        }
    }
    spectral_.compute(m);
    inverse_ = spectral_.inverse();
    damped_ = true;
}

}  // namespace natmotion
