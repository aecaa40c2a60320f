#include "natmotion/robot_torque.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "natmotion/dynamics.hpp"
#include "natmotion/operational_space.hpp"
#include "validation.hpp"

namespace natmotion {
void NullSpaceImpedance::validate() const {
    validation::non_negative("NullSpaceImpedance.stiffness", stiffness, "Nm/rad");
    validation::non_negative("NullSpaceImpedance.damping_ratio", damping_ratio);
    validation::non_negative("NullSpaceImpedance.damping_stiffness", damping_stiffness, "Nm/rad");
}

RobotTorqueController::RobotTorqueController(std::shared_ptr<const RobotModel> model, NullSpaceImpedance impedance,
                                             std::shared_ptr<const FrictionModel> friction,
                                             TorqueCompensation compensation)
    : model_(model ? std::move(model) : throw std::invalid_argument("RobotTorqueController needs a model")),
      impedance_(impedance),
      friction_(std::move(friction)),
      compensation_(compensation) {
    if (friction_ && friction_->dof() != model_->dof()) {
        throw std::invalid_argument("RobotTorqueController: friction must have " + std::to_string(model_->dof()) +
                                    " joints");
    }
    impedance_.validate();
    joint_impedance_.setZero(model_->dof());
    torque_.setZero(model_->dof());
    compensation_torque_.setZero(model_->dof());
    hand_motion_.setZero(model_->dof());
    no_self_motion_.setZero(model_->dof());
    tool_force_.setZero();
}

void RobotTorqueController::compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                                    const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept {
    compute(data, q, qd, q_desired, no_self_motion_);
}

void RobotTorqueController::compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                                    const Eigen::Ref<const Eigen::VectorXd>& q_desired,
                                    const Eigen::Ref<const Eigen::VectorXd>& self_motion) noexcept {
    compute_mass_matrix(*model_, data, q);                 // kinematics first unless data holds them at q
    compute_operational_blocks(data, false, false, true);  // N (and Lambda)
    compute_bias_torque(*model_, data, q, qd);
    for (int i = 0; i < dof(); ++i) {
        const double damping =
            2.0 * impedance_.damping_ratio * std::sqrt(impedance_.damping_stiffness * data.mass_matrix(i, i));
        joint_impedance_[i] = impedance_.stiffness * (q_desired[i] - q[i]) - damping * qd[i];
    }
    torque_ = data.bias_torque;
    torque_.noalias() += data.nullspace.transpose() * joint_impedance_;
    compensation_torque_.setZero();
    if (compensation_.self_motion_friction != SelfMotionFriction::off && friction_) {
        hand_motion_ = qd;
        hand_motion_.noalias() -= data.nullspace * qd;  // qd_h = J_bar J qd
        const bool measured = compensation_.self_motion_friction == SelfMotionFriction::measured;
        for (int i = 0; i < dof(); ++i) {
            const double total = measured ? qd[i] : hand_motion_[i] + self_motion[i];
            compensation_torque_[i] = friction_->torque(i, total) - friction_->torque(i, hand_motion_[i]);
        }
    }
    if (compensation_.tool_acceleration) {
        compute_jacobian_dot_qdot(*model_, data, qd);
        tool_force_.noalias() = -(data.lambda.inverse() * data.jdot_qdot);
        compensation_torque_.noalias() += data.jacobian.transpose() * tool_force_;
    }
    torque_ += compensation_torque_;
}

}  // namespace natmotion
