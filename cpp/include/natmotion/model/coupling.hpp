#pragma once
//! The mimic coupling of a chain (RobotModel::chain_coordinate, chain_multiplier, chain_offset): the
//! model's coordinates q drive the chain's joints as q_chain = G q + o. Every algorithm evaluates the
//! chain at q_chain and contracts what it computed to the coordinates, where G^T is the map of
//! generalised forces by virtual work:
//!     J = J_chain G,   A = G^T A_chain G,   tau = G^T tau_chain   (b, g, friction),
//!     dX/dq_k = sum over the chain joints s of coordinate k of m_s dX_chain/dq_s.
//! The one place where chain and coordinates meet. Real-time safe: noexcept, no allocation; sizes are
//! the caller's (chain_dof() for chain quantities, dof() for the coordinates').
//! A recursion that solves for accelerations joint by joint (the articulated-body algorithm) does not
//! contract this way: the coupling constrains joints across the tree (Pinocchio's ABA refuses mimic
//! joints too); with model.coupled, forward dynamics is A^-1 (tau - b - g) of the contracted A.

#include <Eigen/Core>

#include "natmotion/model/model.hpp"

namespace natmotion {

//! q_chain = G q + o.
void expand_configuration(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                          Eigen::Ref<Eigen::VectorXd> q_chain) noexcept;

//! qd_chain = G qd (also accelerations and any other tangent vector).
void expand_velocity(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& qd,
                     Eigen::Ref<Eigen::VectorXd> qd_chain) noexcept;

//! reduced = G^T chain: a generalised force (torque) on the chain joints felt through the coordinates.
void contract_force(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& chain,
                    Eigen::Ref<Eigen::VectorXd> reduced) noexcept;

//! reduced += scale * chain G (rows unchanged, e.g. a Jacobian, 6 x chain_dof() -> 6 x dof()).
void add_contracted_columns(const RobotModel& model, double scale, const Eigen::Ref<const Eigen::MatrixXd>& chain,
                            Eigen::Ref<Eigen::MatrixXd> reduced) noexcept;

//! reduced += scale * G^T chain G (e.g. the mass matrix, chain_dof()^2 -> dof()^2).
void add_contracted_matrix(const RobotModel& model, double scale, const Eigen::Ref<const Eigen::MatrixXd>& chain,
                           Eigen::Ref<Eigen::MatrixXd> reduced) noexcept;

}  // namespace natmotion
