#pragma once
//! Inverse of a symmetric positive semi-definite matrix of run-time size for the real-time path:
//! a Cholesky solve when the matrix is safely away from singular (every eigenvalue certainly above
//! the threshold, since lambda_min >= 1 / ||M^-1||_F), else the SpectralInverse with the same
//! threshold. Both agree above the threshold, so the switch is continuous. No allocation after
//! construction.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "natmotion/spectral_inverse.hpp"

namespace natmotion {

//! inverse = M^-1 from the Cholesky factor of M (lower triangle of llt.matrixLLT()), by plain loops:
//! at n <= 12 Eigen's blocked triangular solves cost about ten times more. No allocation.
void inverse_from_cholesky(const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd& inverse) noexcept;

class DampedInverse {
public:
    DampedInverse(int size, double threshold)
        : llt_(size), inverse_(Eigen::MatrixXd::Zero(size, size)), spectral_(threshold, size), threshold_(threshold) {}

    void compute(const Eigen::Ref<const Eigen::MatrixXd>& m) noexcept;

    const Eigen::MatrixXd& inverse() const { return inverse_; }
    //! True when the last compute() took the spectral (possibly damped) path.
    bool damped() const { return damped_; }
    double threshold() const { return threshold_; }

private:
    Eigen::LLT<Eigen::MatrixXd> llt_;
    Eigen::MatrixXd inverse_;
    SpectralInverse<Eigen::Dynamic> spectral_;
    double threshold_;
    bool damped_ = false;
};

}  // namespace natmotion
