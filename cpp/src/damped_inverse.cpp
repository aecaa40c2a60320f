#include "natmotion/damped_inverse.hpp"

#include <cmath>

namespace natmotion {

namespace {

//! M^-1 from the Cholesky factor L (column-major, lower triangle) of an n x n M, into x. N > 0 fixes n at
//! compile time, so that the compiler unrolls the short loops (at n = 7 about 5x fewer instructions);
//! N = 0 takes n at run time. The same operations in the same order either way: the same result.
template <int N>
void invert_from_factor(int n_runtime, const double* __restrict l, double* __restrict x) noexcept {
    const int n = N > 0 ? N : n_runtime;
    // Columns of L^-1 into the lower triangle of x (forward substitution).
    for (int j = 0; j < n; ++j) {
        double* column = x + j * n;
        for (int i = j; i < n; ++i) {
            double sum = i == j ? 1.0 : 0.0;
            for (int k = j; k < i; ++k) sum -= l[i + k * n] * column[k];
            column[i] = sum / l[i + i * n];
        }
    }
    // M^-1 = L^-T L^-1: (i, j) = sum_{k >= j} L^-1_ki L^-1_kj for j >= i, the dot product of columns
    // i and j of L^-1 from row j on. Row by row, the entries overwritten so far are never read again.
    for (int i = 0; i < n; ++i) {
        const double* column_i = x + i * n;
        for (int j = i; j < n; ++j) {
            const double* column_j = x + j * n;
            double sum = 0.0;
            for (int k = j; k < n; ++k) sum += column_i[k] * column_j[k];
            x[i + j * n] = sum;
        }
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < i; ++j) x[i + j * n] = x[j + i * n];
    }
}

}  // namespace

void inverse_from_cholesky(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& inverse) noexcept {
    const Eigen::MatrixXd& factor = llt.matrixLLT();  // lower triangle holds L
    const int n = static_cast<int>(factor.rows());
    // The 6 x 6 Lambda^-1 of a tool and the mass matrix of a 7-joint arm: every integrator stage.
    switch (n) {
        case 6: invert_from_factor<6>(n, factor.data(), inverse.data()); break;
        case 7: invert_from_factor<7>(n, factor.data(), inverse.data()); break;
        default: invert_from_factor<0>(n, factor.data(), inverse.data()); break;
    }
}

void DampedInverse::compute(const Eigen::Ref<const Eigen::MatrixXd>& m) noexcept {
    llt_.compute(m);
    if (llt_.info() == Eigen::Success) {
        inverse_from_cholesky(llt_, inverse_);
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
