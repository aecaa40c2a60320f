#pragma once
//! Operational-space quantities of the tool point (method.md eq. 2-5): Lambda^-1 = J A^-1 J^T, Lambda,
//! the dynamically consistent inverses J_bar = A^-1 J^T Lambda and the null-space projector
//! N = I - J_bar J, for the linear block (v), the angular block (w) and the full 6 x 6 task.
//!
//! Singularities: Lambda^-1 is always exact. Lambda is its SpectralInverse, exact while every
//! eigenvalue of Lambda^-1 is above `singular_threshold` (default 1e-3 in SI units: an effective
//! mass of 1000 kg or rotational inertia of 1000 kg m^2) and bounded below it, so Lambda, J_bar
//! and N stay finite (no NaN, no blow-up) at and near singular configurations. There the identities
//! J J_bar = I and J N = 0 hold only on the non-singular directions.

#include <Eigen/Core>

#include "natmotion/data.hpp"

namespace natmotion {

//! Kinematics, A and every operational-space quantity at q -> data.
void compute_operational_space(const RobotModel& model, Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

//! Set the eigenvalue threshold below which Lambda_v, Lambda_w and Lambda are damped (setup time).
void set_singular_threshold(Data& data, double threshold);

}  // namespace natmotion
