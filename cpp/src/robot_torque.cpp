#include "natmotion/control/robot_torque.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "internal/nullspace_modes.hpp"
#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/algorithm/operational_space.hpp"
#include "validation.hpp"

namespace natmotion {
void NullSpaceImpedance::validate() const {
    validation::non_negative("NullSpaceImpedance.stiffness", stiffness, "Nm/rad");
    validation::non_negative("NullSpaceImpedance.damping_ratio", damping_ratio);
    validation::non_negative("NullSpaceImpedance.damping_stiffness", damping_stiffness, "Nm/rad");
}

void EnergyTank::validate() const {
    validation::positive("EnergyTank.speed", speed, "rad/s");
    if (!(reserve >= 0.0 && reserve < 1.0))
        validation::fail("EnergyTank.reserve", "in [0, 1)", validation::number(reserve));
}

void TorqueLawOptions::validate() const {
    if (law != TorqueLaw::passive && law != TorqueLaw::paper)
        validation::fail("TorqueLawOptions.law", "passive or paper", std::to_string(static_cast<int>(law)));
    validation::positive("TorqueLawOptions.period", period, "s");
    tank.validate();
}

RobotTorqueController::RobotTorqueController(std::shared_ptr<const RobotModel> model, NullSpaceImpedance impedance,
                                             std::shared_ptr<const FrictionModel> friction,
                                             TorqueCompensation compensation, TorqueLawOptions law)
    : model_(model ? std::move(model) : throw std::invalid_argument("RobotTorqueController needs a model")),
      impedance_(impedance),
      friction_(std::move(friction)),
      compensation_(compensation),
      law_(law) {
    if (friction_ && friction_->dof() != model_->dof()) {
        throw std::invalid_argument("RobotTorqueController: friction must have " + std::to_string(model_->dof()) +
                                    " joints");
    }
    impedance_.validate();
    law_.validate();
    const int n = model_->dof();
    modes_ = std::make_unique<internal::NullSpaceModes>(n, 6);
    joint_impedance_.setZero(n);
    torque_.setZero(n);
    compensation_torque_.setZero(n);
    hand_motion_.setZero(n);
    no_self_motion_.setZero(n);
    tool_force_.setZero();
    damping_torque_.setZero(n);
    active_torque_.setZero(n);
    free_motion_.setZero(n);
    scratch_.setZero(n);
    mode_column_.setZero(n);
    previous_q_.setZero(n);
    previous_qd_.setZero(n);
    reset_tank();
}

RobotTorqueController::~RobotTorqueController() = default;

void RobotTorqueController::reset_tank() noexcept {
    tank_ = TankState{};
    has_previous_ = false;  // the first period fills the tank to its capacity there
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
    compute_bias_torque(*model_, data, q, qd);             // b + g: the paper's law, and the plants' dynamics
    add_compensation(data, qd, self_motion);
    if (law_.law == TorqueLaw::paper) {
        paper_torque(data, q, qd, q_desired);
    } else {
        passive_torque(data, q, qd, q_desired);
    }
}

void RobotTorqueController::add_compensation(Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                             const Eigen::Ref<const Eigen::VectorXd>& self_motion) noexcept {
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
}

void RobotTorqueController::paper_torque(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept {
    for (int i = 0; i < dof(); ++i) {
        const double damping =
            2.0 * impedance_.damping_ratio * std::sqrt(impedance_.damping_stiffness * data.mass_matrix(i, i));
        joint_impedance_[i] = impedance_.stiffness * (q_desired[i] - q[i]) - damping * qd[i];
    }
    torque_ = data.bias_torque;
    torque_.noalias() += data.nullspace.transpose() * joint_impedance_;
    torque_ += compensation_torque_;
}

void RobotTorqueController::book_last_period(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    // A torque held over the period does work tau . (q_k - q_(k-1)) on the arm, whatever its path.
    double supplied = 0.0, damped = 0.0, friction = 0.0;
    for (int i = 0; i < dof(); ++i) {
        const double step = q[i] - previous_q_[i];
        supplied += active_torque_[i] * step;
        damped -= damping_torque_[i] * step;
        if (friction_ && law_.tank.friction_refill) friction += friction_->torque(i, previous_qd_[i]) * step;
    }
    friction = std::max(friction, 0.0);  // an estimate: never book friction as a source of energy
    tank_.supplied += supplied;
    tank_.refilled_damping += damped;
    tank_.refilled_friction += friction;
    tank_.level += damped + friction - supplied;
}

void RobotTorqueController::null_space_damping(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    // tau_d = -(A Z^T V) diag(2 zeta sqrt(K_d) mu^-3/2) (A Z^T V)^T qd = -Zbar^T D_nu Zbar qd.
    damping_torque_.setZero();
    tank_.capacity = 0.0;
    if (modes_->dimension() == 0 || !data.mass_matrix_invertible) return;
    modes_->compute(data.jacobian, data.mass_matrix);
    const Eigen::MatrixXd& mass_basis = modes_->mass_basis();
    const Eigen::MatrixXd& v = modes_->eigenvectors();
    const double gain = 2.0 * impedance_.damping_ratio * std::sqrt(impedance_.damping_stiffness);
    double largest = 0.0;
    for (int k = 0; k < modes_->dimension(); ++k) {
        const double mu = modes_->eigenvalues()[k];
        largest = std::max(largest, mu);
        if (!(mu > 0.0)) continue;
        mode_column_.noalias() = mass_basis * v.col(k);  // column k of A Z^T V
        damping_torque_ -= (gain * mode_column_.dot(qd) / (mu * std::sqrt(mu))) * mode_column_;
    }
    tank_.capacity = 0.5 * largest * law_.tank.speed * law_.tank.speed;
}

double RobotTorqueController::tank_scale(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    // W(alpha) = alpha P + alpha^2 S <= E - E_min over the period's motion dq = qd dt + dt^2 A^-1 tau (see the header).
    const double dt = law_.period;
    // What the spring may give: the tank's level, and no more than keeps the self-motion's kinetic energy
    // 1/2 (N qd)^T A (N qd) within E_max, the energy of the self-motion at its speed bound.
    free_motion_.noalias() = data.nullspace * qd;
    scratch_.noalias() = data.mass_matrix * free_motion_;
    const double headroom = tank_.capacity - 0.5 * free_motion_.dot(scratch_);
    scratch_ = damping_torque_ - (data.bias_torque - data.gravity_torque);  // tau_d - b
    free_motion_.noalias() = data.mass_inverse * scratch_;
    free_motion_ = dt * qd + (dt * dt) * free_motion_;
    scratch_.noalias() = data.mass_inverse * active_torque_;
    const double p = active_torque_.dot(free_motion_), s = dt * dt * active_torque_.dot(scratch_);
    const double available = std::min(tank_.level, headroom) - law_.tank.reserve * tank_.capacity;
    if (!(std::isfinite(p) && std::isfinite(s) && std::isfinite(available))) return 0.0;  // nothing unpaid
    if (p + s <= available) return 1.0;                                                   // W(1) fits
    if (!(s > 0.0)) return p > 0.0 ? std::clamp(available / p, 0.0, 1.0) : 1.0;
    // the root of S alpha^2 + P alpha - available (W is convex, W(0) = 0)
    const double root = (-p + std::sqrt(std::max(p * p + 4.0 * s * available, 0.0))) / (2.0 * s);
    return std::clamp(std::isfinite(root) ? root : 0.0, 0.0, 1.0);
}

void RobotTorqueController::passive_torque(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd,
                                           const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept {
    compute_gravity(*model_, data, q);       // gravity alone is compensated: b is not (see the header)
    if (has_previous_) book_last_period(q);  // with the torques held over the last period, before they change
    null_space_damping(data, qd);
    if (!has_previous_) tank_.level = tank_.initial_level = tank_.min_level = tank_.capacity;
    if (tank_.level > tank_.capacity) {
        tank_.spilled += tank_.level - tank_.capacity;
        tank_.level = tank_.capacity;
    }
    tank_.min_level = std::min(tank_.min_level, tank_.level);
    // The spring and the compensation, paid from the tank.
    joint_impedance_ = impedance_.stiffness * (q_desired - q);
    active_torque_ = compensation_torque_;
    active_torque_.noalias() += data.nullspace.transpose() * joint_impedance_;
    tank_.scale = tank_scale(data, qd);
    if (tank_.scale < 1.0) ++tank_.scaled_periods;
    active_torque_ *= tank_.scale;
    torque_ = data.gravity_torque + damping_torque_ + active_torque_;
    previous_q_ = q;
    previous_qd_ = qd;
    has_previous_ = true;
}

}  // namespace natmotion
