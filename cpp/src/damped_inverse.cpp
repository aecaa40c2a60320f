#include "natmotion/damped_inverse.hpp"

#include <cmath>

namespace natmotion {

void inverse_from_cholesky(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& inverse) noexcept {
    const Eigen::MatrixXd& l = llt.matrixLLT();  // lower triangle holds L
    const Eigen::Index n = l.rows();
    // Columns of L^-1 into the lower triangle of `inverse` (forward substitution).
    for (Eigen::Index j = 0; j < n; ++j) {
        for (Eigen::Index i = j; i < n; ++i) {
            double sum = i == j ? 1.0 : 0.0;
            for (Eigen::Index k = j; k < i; ++k) sum -= l(i, k) * inverse(k, j);
            inverse(i, j) = sum / l(i, i);
        }
    }
    // M^-1 = L^-T L^-1: (i, j) = sum_{k >= j} L^-1_ki L^-1_kj for j >= i. Row by row, the entries
    // overwritten so far are never read again.
    for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = i; j < n; ++j) {
            double sum = 0.0;
            for (Eigen::Index k = j; k < n; ++k) sum += inverse(k, i) * inverse(k, j);
            inverse(i, j) = sum;
        }
    }
    for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = 0; j < i; ++j) inverse(i, j) = inverse(j, i);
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
