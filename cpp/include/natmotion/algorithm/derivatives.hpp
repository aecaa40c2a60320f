#pragma once
//! Analytic partial derivatives of the mass matrix and of the tool Jacobian with respect to q.
//!
//! With S_i the unit twist of joint i and C_m the composite inertia of bodies m..n, both in the base
//! frame at the base origin, A_ij = S_i . (C_max(i,j) S_j). Moving joint k rigidly moves every body
//! after it, which gives (i, j, k zero-based)
//!     dA_ij/dq_k = T_ij + T_ji,   T_ij = [i < k] (S_i x S_k) . (C_max(j,k) S_j)
//! and, for the tool point p with J_i = [v_i + w_i x p; w_i],
//!     dS_i/dq_k = [k < i] S_k x S_i,   dp/dq_k = v_k + w_k x p.

#include <Eigen/Core>

#include "natmotion/model/data.hpp"

namespace natmotion {

//! dA/dq_k and dJ/dq_k for every k at q -> data.dmass_dq, data.djacobian_dq. Uses the composite
//! inertias of compute_mass_matrix, which it runs first unless data already holds them at this q.
void compute_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

}  // namespace natmotion
