#pragma once
//! Internal (not installed): the dynamically consistent inverse of one task (docs/method.md eq. 2-5) and the
//! null space it leaves, shared by the null-space controller's levels and the real-time step's tool task.
//! For an m-row task Jacobian J on n joints: X = A^-1 J^T (n x m), Lambda^-1 = J X (m x m), Lambda its damped
//! inverse (DampedInverse), J_bar = X Lambda (n x m), and N -= J_bar J. The sizes are fixed at compile time for
//! the 6-row tool on 7 joints (Eigen then unrolls the products: about 3x fewer instructions than its run-time
//! sized kernels), the 6 rows alone on any other n; other tasks take the run-time path.

#include <Eigen/Core>

#include "natmotion/math/damped_inverse.hpp"

namespace natmotion::internal {

//! Column-major storage of a given size (the caller's matrices hold exactly their size: no padding).
template <int Rows, int Cols>
using Fixed = Eigen::Map<Eigen::Matrix<double, Rows, Cols>>;
template <int Rows, int Cols>
using FixedConst = Eigen::Map<const Eigen::Matrix<double, Rows, Cols>>;

template <int M, int N>
void task_inverse_sized(const Eigen::MatrixXd& mass_inverse, const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                        Eigen::Ref<Eigen::MatrixXd> minv_jt, Eigen::Ref<Eigen::MatrixXd> lambda_inv,
                        DampedInverse& lambda, Eigen::Ref<Eigen::MatrixXd> jacobian_bar) noexcept {
    const Eigen::Index m = jacobian.rows(), n = jacobian.cols();
    eigen_assert(jacobian.outerStride() == m && minv_jt.outerStride() == n && lambda_inv.outerStride() == m &&
                 jacobian_bar.outerStride() == n && mass_inverse.rows() == n);
    const FixedConst<N, N> a_inverse(mass_inverse.data(), n, n);
    const FixedConst<M, N> j(jacobian.data(), m, n);
    Fixed<N, M> x(minv_jt.data(), n, m);
    Fixed<M, M> l_inverse(lambda_inv.data(), m, m);
    x.noalias() = a_inverse.lazyProduct(j.transpose());
    l_inverse.noalias() = j.lazyProduct(x);
    lambda.compute(lambda_inv);
    const FixedConst<M, M> l(lambda.inverse().data(), m, m);
    Fixed<N, M>(jacobian_bar.data(), n, m).noalias() = x.lazyProduct(l);
}

template <int M, int N>
void remove_from_nullspace_sized(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                                 const Eigen::Ref<const Eigen::MatrixXd>& jacobian_bar,
                                 Eigen::Ref<Eigen::MatrixXd> nullspace) noexcept {
    const Eigen::Index m = jacobian.rows(), n = jacobian.cols();
    eigen_assert(jacobian.outerStride() == m && jacobian_bar.outerStride() == n && nullspace.outerStride() == n);
    Fixed<N, N>(nullspace.data(), n, n).noalias() -=
        FixedConst<N, M>(jacobian_bar.data(), n, m).lazyProduct(FixedConst<M, N>(jacobian.data(), m, n));
}

//! 2: the 6-row tool on 7 joints, 1: 6 rows on any n, 0: any task.
inline int task_shape(Eigen::Index rows, Eigen::Index joints) { return rows != 6 ? 0 : joints == 7 ? 2 : 1; }

//! minv_jt = A^-1 J^T, lambda_inv = J A^-1 J^T, lambda.compute(lambda_inv), jacobian_bar = A^-1 J^T Lambda. Every
//! output must be contiguous and of its exact size (n x m, m x m, n x m); lambda of size m.
inline void task_inverse(const Eigen::MatrixXd& mass_inverse, const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                         Eigen::Ref<Eigen::MatrixXd> minv_jt, Eigen::Ref<Eigen::MatrixXd> lambda_inv,
                         DampedInverse& lambda, Eigen::Ref<Eigen::MatrixXd> jacobian_bar) noexcept {
    switch (task_shape(jacobian.rows(), jacobian.cols())) {
        case 2: return task_inverse_sized<6, 7>(mass_inverse, jacobian, minv_jt, lambda_inv, lambda, jacobian_bar);
        case 1:
            return task_inverse_sized<6, Eigen::Dynamic>(mass_inverse, jacobian, minv_jt, lambda_inv, lambda,
                                                         jacobian_bar);
        default:
            return task_inverse_sized<Eigen::Dynamic, Eigen::Dynamic>(mass_inverse, jacobian, minv_jt, lambda_inv,
                                                                      lambda, jacobian_bar);
    }
}

//! nullspace -= J_bar J (n x n; J m x n, J_bar n x m).
inline void remove_from_nullspace(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                                  const Eigen::Ref<const Eigen::MatrixXd>& jacobian_bar,
                                  Eigen::Ref<Eigen::MatrixXd> nullspace) noexcept {
    switch (task_shape(jacobian.rows(), jacobian.cols())) {
        case 2: return remove_from_nullspace_sized<6, 7>(jacobian, jacobian_bar, nullspace);
        case 1: return remove_from_nullspace_sized<6, Eigen::Dynamic>(jacobian, jacobian_bar, nullspace);
        default: return remove_from_nullspace_sized<Eigen::Dynamic, Eigen::Dynamic>(jacobian, jacobian_bar, nullspace);
    }
}

}  // namespace natmotion::internal
