#include "natmotion/control/strategies.hpp"

#include "natmotion/model/coupling.hpp"

#include <cmath>
#include <stdexcept>

#include "validation.hpp"

namespace natmotion {
namespace {

//! Damping of a joint impedance of stiffness K and damping ratio zeta on inertia A_ii: 2 zeta sqrt(K A_ii).
double joint_damping(double stiffness, double damping_ratio, double inertia) {
    return 2.0 * damping_ratio * std::sqrt(stiffness * std::max(inertia, 0.0));
}

}  // namespace

void SentisGains::validate() const {
    validation::positive("SentisGains.kp", kp);
    validation::positive("SentisGains.kd", kd, "Nm s/rad");
    validation::positive_or_infinite("SentisGains.w_max", w_max, "rad/s");
}

void sentis_force(const SentisGains& gains, const Eigen::Ref<const Eigen::VectorXd>& gradient,
                  const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> force) noexcept {
    // w_des = -(kp/kd) grad; v = min(1, w_max/|w_des|); F_p = -kd (qd - v w_des)
    const double speed = (gains.kp / gains.kd) * gradient.norm();
    const double v = speed > gains.w_max ? gains.w_max / speed : 1.0;
    force = -gains.kd * qd - v * gains.kp * gradient;
}

ActiveStrategy::ActiveStrategy(std::shared_ptr<const RobotModel> model, Measure measure, SentisGains gains,
                               GradientTiming timing)
    : model_(std::move(model)),
      measure_(std::move(measure)),
      gains_(gains),
      timing_(timing),
      data_(model_),
      gradient_(Eigen::VectorXd::Zero(model_->dof())) {
    gains_.validate();
}

void ActiveStrategy::begin_step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>&) noexcept {
    if (timing_ == GradientTiming::zero_order_hold) value_ = measure_.value_and_gradient(*model_, data_, q, gradient_);
}

void ActiveStrategy::begin_step(Data& workspace, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    if (timing_ != GradientTiming::zero_order_hold) return;
    // The step's first stage and the gradient share q: one set of kinematics and A serves both.
    Data& data = workspace.model == model_ ? workspace : data_;
    value_ = measure_.value_and_gradient(*model_, data, q, gradient_);
    (void)qd;
}

void ActiveStrategy::posture_force(const Data&, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qd,
                                   Eigen::Ref<Eigen::VectorXd> force) noexcept {
    if (timing_ == GradientTiming::every_stage) value_ = measure_.value_and_gradient(*model_, data_, q, gradient_);
    sentis_force(gains_, gradient_, qd, force);
}

FixedPostureStrategy::FixedPostureStrategy(const Eigen::VectorXd& target, double stiffness, double damping_ratio)
    : target_(target), stiffness_(stiffness), damping_ratio_(damping_ratio) {
    if (!target_.allFinite()) throw std::invalid_argument("fixed posture target must be finite");
    validation::positive("FixedPostureStrategy.stiffness", stiffness, "Nm/rad");
    validation::non_negative("FixedPostureStrategy.damping_ratio", damping_ratio);
}

void FixedPostureStrategy::posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         Eigen::Ref<Eigen::VectorXd> force) noexcept {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
        const double d = joint_damping(stiffness_, damping_ratio_, dynamics.mass_matrix(i, i));
        force[i] = stiffness_ * (target_[i] - q[i]) - d * qd[i];
    }
}

ElbowUpStrategy::ElbowUpStrategy(std::shared_ptr<const RobotModel> model, SentisGains gains, int elbow_joint)
    : model_(std::move(model)),
      gains_(gains),
      elbow_joint_(elbow_joint < 0 ? model_->dof() / 2 : elbow_joint),
      chain_(model_->chain),
      jacobian_solver_(chain_),
      kdl_q_(model_->chain_dof()),
      jacobian_(model_->chain_dof()),
      chain_gradient_(Eigen::VectorXd::Zero(model_->chain_dof())),
      gradient_(Eigen::VectorXd::Zero(model_->dof())) {
    gains_.validate();
    if (elbow_joint < -1 || elbow_joint_ >= model_->dof()) {
        validation::fail("ElbowUpStrategy.elbow_joint",
                         "-1 (the middle joint) or in [0, " + std::to_string(model_->dof()) + ")",
                         std::to_string(elbow_joint));
    }
    elbow_segment_ = model_->coordinate_chain_joint[elbow_joint_];
}

void ElbowUpStrategy::posture_force(const Data&, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                                    Eigen::Ref<Eigen::VectorXd> force) noexcept {
    expand_configuration(*model_, q, kdl_q_.data);
    // Jacobian of the elbow frame's origin (columns after the elbow are zero); c = -z, grad c = -Jv_z,
    // contracted to the coordinates (coupling.hpp).
    jacobian_solver_.JntToJac(kdl_q_, jacobian_, elbow_segment_ + 1);
    chain_gradient_ = -jacobian_.data.row(2).transpose();
    contract_force(*model_, chain_gradient_, gradient_);
    KDL::Frame elbow = KDL::Frame::Identity();
    for (int k = 0; k <= elbow_segment_; ++k) elbow = elbow * chain_.getSegment(k).pose(kdl_q_(k));
    height_ = elbow.p.z();
    sentis_force(gains_, gradient_, qd, force);
}

DampedStrategy::DampedStrategy(double reference_stiffness, double damping_ratio)
    : stiffness_(reference_stiffness), damping_ratio_(damping_ratio) {
    validation::positive("DampedStrategy.reference_stiffness", reference_stiffness, "Nm/rad");
    validation::positive("DampedStrategy.damping_ratio", damping_ratio);
}

void DampedStrategy::posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qd,
                                   Eigen::Ref<Eigen::VectorXd> force) noexcept {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
        force[i] = -joint_damping(stiffness_, damping_ratio_, dynamics.mass_matrix(i, i)) * qd[i];
    }
}

}  // namespace natmotion
