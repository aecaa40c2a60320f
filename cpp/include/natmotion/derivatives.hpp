#pragma once
//! Analytic partial derivatives of the mass matrix and of the tool Jacobian with respect to q.
//!
//! With S_i the unit twist of joint i and C_m the composite inertia of bodies m..n, both in the base
//! frame at the base origin, A_ij = S_i . (C_max(i,j) S_j). Moving joint k rigidly moves every body
//! after it, which gives (i, j, k zero-based)
//!     dA_ij/dq_k = T_ij + T_ji,   T_ij = [i < k] (S_i x S_k) . (C_max(j,k) S_j)
//! and, for the tool point p with J_i = [v_i + w_i x p; w_i],
//!     dS_i/dq_k = [k < i] S_k x S_i,   dp/dq_k = v_k + w_k x p.
//! add_contracted_derivatives contracts these with adjoints directly, without forming them (see there).

#include <Eigen/Core>

#include "natmotion/data.hpp"

namespace natmotion {

//! dA/dq_k and dJ/dq_k for every k at q -> data.dmass_dq, data.djacobian_dq. Uses the composite
//! inertias of compute_mass_matrix, which it runs first unless data already holds them at this q.
void compute_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

//! gradient[k] += <dA/dq_k, adjoint_mass> + <dJ/dq_k, adjoint_jacobian> for every k (Frobenius products;
//! adjoint_mass n x n, adjoint_jacobian 6 x n, gradient n, n = model.dof()): the reverse-mode step of a
//! scalar c(A, J) with adjoint_mass = dc/dA, adjoint_jacobian = dc/dJ. In O(n^2) spatial operations,
//! with the dA/dq_k and dJ/dq_k of compute_derivatives never formed (O(n^3) entries): with H = G + G^T
//! (G = adjoint_mass) and [a_i; b_i] column i of adjoint_jacobian,
//!     <dA/dq_k, G> = sum_{i<k} (S_i x S_k) . C_k (sum_{j<=k} H_ij S_j)
//!                  + sum_{j>k} (sum_{i<k} H_ij S_i x S_k) . (C_j S_j),
//!     <dJ/dq_k, [a; b]> = S_k . sum_{i>k} S_i x* [a_i; b_i + p x a_i] + (v_k + w_k x p) . sum_i a_i x w_i
//! (x* the cross product of a twist with a wrench), all prefix sums. Writes nothing into data but what
//! compute_mass_matrix writes, which it runs first unless data already holds it at q. With coupled
//! mimic followers (model.coupled) it falls back to compute_derivatives and the explicit contraction
//! (which leaves data.dmass_dq, data.djacobian_dq at q). Real-time safe: no allocation.
void add_contracted_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::MatrixXd>& adjoint_mass,
                                const Eigen::Ref<const Eigen::MatrixXd>& adjoint_jacobian,
                                Eigen::Ref<Eigen::VectorXd> gradient) noexcept;

}  // namespace natmotion
