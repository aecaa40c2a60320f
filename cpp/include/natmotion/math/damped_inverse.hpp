#pragma once
//! Inverse of a symmetric positive semi-definite matrix of run-time size for the real-time path:
//! a Cholesky solve when the matrix is safely away from singular (every eigenvalue certainly above
//! the threshold, since lambda_min >= 1 / ||M^-1||_F), else the SpectralInverse with the same
//! threshold. Both agree above the threshold, so the switch is continuous. No allocation after
//! construction.

#include <Eigen/Core>

#include "natmotion/math/spectral_inverse.hpp"

namespace natmotion {

//! The Cholesky factor L of a symmetric n x n matrix M = L L^T into the lower triangle of `factor`, and
//! inverse = M^-1, by plain loops (unrolled at n = 6 and 7: about 3x fewer instructions than Eigen's LLT
//! and triangular solves at these sizes). Only M's lower triangle is read. False, with `inverse` left
//! as it was, when M is not positive definite (a pivot <= 0 or not finite). No allocation; `factor`
//! and `inverse` must be n x n.
bool cholesky_inverse(const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::MatrixXd& factor,
                      Eigen::MatrixXd& inverse) noexcept;

class DampedInverse {
public:
    DampedInverse(int size, double threshold)
        : factor_(Eigen::MatrixXd::Zero(size, size)),
          inverse_(Eigen::MatrixXd::Zero(size, size)),
          spectral_(threshold, size),
          threshold_(threshold) {}

    void compute(const Eigen::Ref<const Eigen::MatrixXd>& m) noexcept;

    const Eigen::MatrixXd& inverse() const { return inverse_; }
    //! True when the last compute() took the spectral (possibly damped) path.
    bool damped() const { return damped_; }
    double threshold() const { return threshold_; }

private:
    Eigen::MatrixXd factor_;
    Eigen::MatrixXd inverse_;
    SpectralInverse<Eigen::Dynamic> spectral_;
    double threshold_;
    bool damped_ = false;
};

}  // namespace natmotion
