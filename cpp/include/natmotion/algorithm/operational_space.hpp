#pragma once
//! Operational-space quantities of the tool point (docs/method.md eq. 2-5): Lambda^-1 = J A^-1 J^T, Lambda,
//! the dynamically consistent inverses J_bar = A^-1 J^T Lambda and the null-space projector
//! N = I - J_bar J, for the linear block (v), the angular block (w) and the full 6 x 6 task.
//!
//! Singularities: Lambda^-1 is always exact. Lambda is its SpectralInverse, exact while every
//! eigenvalue of Lambda^-1 is above a threshold and bounded below it (largest eigenvalue of Lambda
//! at most 1.0664 / threshold), so Lambda, J_bar and N stay finite (no NaN, no blow-up) at and near
//! singular configurations; there the identities J J_bar = I and J N = 0 hold only on the
//! non-singular directions. Thresholds (SI): 1e-3 for Lambda_v^-1 [1/kg] and Lambda_w^-1
//! [1/(kg m^2)], i.e. damping starts at an effective mass of 1000 kg or inertia of 1000 kg m^2;
//! 1e-6 for the full 6 x 6 Lambda^-1, whose eigenvalues mix units and reach 1e-4 on about 1 % of
//! random LWR 4+ configurations that are far from singular.

#include <Eigen/Core>

#include "natmotion/model/data.hpp"

namespace natmotion {

//! Kinematics, A and every operational-space quantity at q -> data.
void compute_operational_space(const RobotModel& model, Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

//! Only the blocks asked for, from data.jacobian and data.mass_inverse (compute_kinematics and
//! compute_mass_matrix at the same q first): linear -> Lambda_v^-1, Lambda_v, Jv_bar; angular -> the
//! same for w; full -> Lambda^-1, Lambda, J_bar, N. data.minv_jt is always computed.
void compute_operational_blocks(Data& data, bool linear, bool angular, bool full) noexcept;

constexpr double kBlockSingularThreshold = 1e-3;  //!< for Lambda_v^-1 and Lambda_w^-1, SI units
constexpr double kFullSingularThreshold = 1e-6;   //!< for the 6 x 6 Lambda^-1, SI units

//! Set the eigenvalue thresholds below which Lambda_v, Lambda_w (block) and Lambda (full) are damped (setup time).
//! Throws std::invalid_argument naming the threshold and its value unless both are finite and > 0.
void set_singular_thresholds(Data& data, double block_threshold, double full_threshold);

}  // namespace natmotion
