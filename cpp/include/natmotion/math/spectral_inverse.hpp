#pragma once
//! Inverse of a symmetric positive semi-definite matrix that stays bounded at singularities.
//!
//! M = V diag(l) V^T is inverted eigenvalue by eigenvalue with f(l) = l / (l^2 + e(l)^2), where
//! e(l) = e0 (1 - (l/e0)^2) for l < e0 and 0 above. Above the threshold e0 the inverse is exact;
//! below it f stays finite (f(0) = 0, largest value 1.0664/e0 at l = 0.876 e0, i.e. at most 6.6 % above
//! 1/e0) and is continuously differentiable, so
//! gradients stay consistent with values. The derivative of f(M) along dM is the Daleckii-Krein
//! formula V (F o (V^T dM V)) V^T with F_ij the divided differences of f.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace natmotion {

//! Largest size of a SpectralInverse<Eigen::Dynamic>: its storage is inline (fixed capacity) so that
//! the eigen-decomposition allocates nothing, which Eigen cannot promise for heap matrices.
constexpr int kMaxSpectralSize = 16;

template <int N>
class SpectralInverse {
    static constexpr int kCapacity = N == Eigen::Dynamic ? kMaxSpectralSize : N;

public:
    using Matrix = Eigen::Matrix<double, N, N, 0, kCapacity, kCapacity>;
    using Vector = Eigen::Matrix<double, N, 1, 0, kCapacity, 1>;

    //! threshold: eigenvalue below which damping starts, in the units of M; size: rows of M
    //! (only for N = Eigen::Dynamic, at most kMaxSpectralSize; throws std::invalid_argument above).
    explicit SpectralInverse(double threshold = 1e-3, int size = N)
        : threshold_(threshold),
          solver_(checked_size(size)),
          eigenvalues_(Vector::Zero(size)),
          f_(Vector::Zero(size)),
          df_(Vector::Zero(size)),
          inverse_(Matrix::Zero(size, size)),
          scaled_(Matrix::Zero(size, size)) {}

    void set_threshold(double threshold) { threshold_ = threshold; }
    double threshold() const { return threshold_; }

    void compute(const Matrix& m) noexcept {
        solver_.compute(m);
        eigenvalues_ = solver_.eigenvalues().cwiseMax(0.0);
        for (Eigen::Index i = 0; i < eigenvalues_.size(); ++i) {
            f_[i] = f(eigenvalues_[i]);
            df_[i] = df(eigenvalues_[i]);
        }
        // Two products through a preallocated buffer: a triple product would allocate a temporary
        // for N = Eigen::Dynamic.
        scaled_.noalias() = solver_.eigenvectors() * f_.asDiagonal();
        inverse_.noalias() = scaled_.lazyProduct(solver_.eigenvectors().transpose());
    }

    //! The (damped) inverse.
    const Matrix& inverse() const { return inverse_; }
    const Vector& eigenvalues() const { return eigenvalues_; }
    const Matrix& eigenvectors() const { return solver_.eigenvectors(); }
    //! True when some eigenvalue is in the damped range.
    bool damped() const { return eigenvalues_.minCoeff() < threshold_; }

    //! d(inverse) for a symmetric perturbation dm of M (allocates when N is Eigen::Dynamic).
    Matrix derivative(const Matrix& dm) const noexcept {
        const Matrix& v = solver_.eigenvectors();
        Matrix d = v.transpose() * dm * v;
        for (Eigen::Index i = 0; i < d.rows(); ++i) {
            for (Eigen::Index j = 0; j < d.cols(); ++j) {
                const double gap = eigenvalues_[i] - eigenvalues_[j];
                const double scale = std::abs(eigenvalues_[i]) + std::abs(eigenvalues_[j]) + threshold_;
                const double divided = std::abs(gap) > 1e-9 * scale ? (f_[i] - f_[j]) / gap : 0.5 * (df_[i] + df_[j]);
                d(i, j) *= divided;
            }
        }
        return v * d * v.transpose();
    }

    //! The damped spectral function applied to one eigenvalue.
    double f(double l) const {
        if (l >= threshold_) return 1.0 / l;
        return l / (l * l + e2(l));
    }

private:
    static int checked_size(int size) {
        if (size < 1 || size > kCapacity) throw std::invalid_argument("SpectralInverse: size out of range");
        return size;
    }
    double e2(double l) const {
        if (l >= threshold_) return 0.0;
        const double r = l / threshold_;
        return threshold_ * threshold_ * (1.0 - r * r) * (1.0 - r * r);
    }
    double df(double l) const {
        if (l >= threshold_) return -1.0 / (l * l);
        const double r = l / threshold_;
        const double de2 = -4.0 * l * (1.0 - r * r);  // d e^2 / dl
        const double den = l * l + e2(l);
        return (den - l * (2.0 * l + de2)) / (den * den);
    }

    double threshold_;
    Eigen::SelfAdjointEigenSolver<Matrix> solver_;
    Vector eigenvalues_;
    Vector f_;
    Vector df_;
    Matrix inverse_;
    Matrix scaled_;
};

}  // namespace natmotion
