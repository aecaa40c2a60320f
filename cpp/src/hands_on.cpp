#include "natmotion/sim/hands_on.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "natmotion/algorithm/dynamics.hpp"
#include "validation.hpp"

namespace natmotion {
namespace {

//! The smallest pivot of J (A + B)^-1 J^T, relative to its largest, for which the tool/self-motion split is computed
//! (plant_split): 1e-10, a condition number of 1e10 (Lambda's largest mass 1e10 times its smallest).
constexpr double kSplitPivotRatio = 1e-10;

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("HandsOnSimulation: " + what);
}

//! The robot's law with the plant's period (the options validated first, so that a bad dt is named as such).
TorqueLawOptions robot_law_of(const HandsOnOptions& options) {
    options.validate();
    TorqueLawOptions law = options.robot_law;
    law.period = options.dt;
    return law;
}

}  // namespace

void HandsOnOptions::validate() const {
    namespace v = validation;
    v::positive("HandsOnOptions.dt", dt, "s");
    v::at_least("HandsOnOptions.substeps", substeps, 1);
    v::at_least("HandsOnOptions.record_every", record_every, 1);
    if (!(tool_axis.allFinite() && std::abs(tool_axis.norm() - 1.0) < 1e-9)) {
        v::fail("HandsOnOptions.tool_axis", "a unit vector (|axis| = 1 within 1e-9)",
                "norm " + v::number(tool_axis.norm()));
    }
}

void HandImpedance::validate() const {
    validation::non_negative("HandImpedance.stiffness", stiffness, "N/m");
    validation::non_negative("HandImpedance.damping", damping, "N s/m");
    validation::non_negative("HandImpedance.tilt_stiffness", tilt_stiffness, "Nm/rad");
    validation::non_negative("HandImpedance.tilt_damping", tilt_damping, "Nm s/rad");
}

void hand_wrench(const HandImpedance& hand, const Eigen::Vector3d& tool_position, const Eigen::Vector3d& tool_axis,
                 const Eigen::Matrix<double, 6, 1>& tool_twist, const Eigen::Vector3d& hand_position,
                 const Eigen::Vector3d& hand_velocity, const Eigen::Vector3d& normal,
                 Eigen::Matrix<double, 6, 1>& wrench, Eigen::Matrix<double, 6, 6>& twist_damping) noexcept {
    const Eigen::Matrix3d orthogonal = Eigen::Matrix3d::Identity() - tool_axis * tool_axis.transpose();
    wrench.head<3>() =
        hand.stiffness * (hand_position - tool_position) + hand.damping * (hand_velocity - tool_twist.head<3>());
    wrench.tail<3>() =
        hand.tilt_stiffness * tool_axis.cross(normal) - hand.tilt_damping * (orthogonal * tool_twist.tail<3>());
    twist_damping.setZero();
    twist_damping.topLeftCorner<3, 3>() = hand.damping * Eigen::Matrix3d::Identity();
    twist_damping.bottomRightCorner<3, 3>() = hand.tilt_damping * orthogonal;
}

HandsOnSimulation::HandsOnSimulation(std::shared_ptr<const RobotModel> model,
                                     std::shared_ptr<const FrictionModel> friction, std::shared_ptr<RealtimeStep> step,
                                     Eigen::VectorXd fixed_target, NullSpaceImpedance robot, HandImpedance hand,
                                     HandsOnOptions options)
    : model_(model ? std::move(model) : throw std::invalid_argument("HandsOnSimulation needs a model")),
      friction_(std::move(friction)),
      step_(std::move(step)),
      fixed_target_(std::move(fixed_target)),
      robot_(model_, robot, friction_, options.robot_compensation, robot_law_of(options)),
      hand_(hand),
      options_(options),
      data_(model_),
      n_(model_->dof()) {
    require(!friction_ || friction_->dof() == n_, "friction must have " + std::to_string(n_) + " joints");
    require(!step_ || step_->simulation()->model()->dof() == n_, "step is for a robot with another number of joints");
    require(step_ || fixed_target_.size() == n_, "fixed_target must have " + std::to_string(n_) + " entries");
    require(fixed_target_.size() == 0 || fixed_target_.allFinite(), "fixed_target must be finite");
    try {
        hand_.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("HandsOnSimulation: hand impedance: ") + e.what());
    }
    options_.validate();
    const Eigen::VectorXd& plant = options_.plant_armature;
    if (plant.size() != 0) {
        require(plant.size() == n_,
                "plant_armature must have " + std::to_string(n_) + " entries, got " + std::to_string(plant.size()));
        for (int i = 0; i < n_; ++i) {
            // the model's own armature bound (ModelOptions::armature)
            validation::in_closed("HandsOnOptions.plant_armature[" + std::to_string(i) + "]", plant[i], 0.0,
                                  kMaxInertia, "kg m^2");
        }
    }
    plant_armature_offset_ =
        plant.size() ? Eigen::VectorXd(plant - model_->dynamics_armature) : Eigen::VectorXd::Zero(n_);
    q_.setZero(n_);
    qd_.setZero(n_);
    q_desired_.setZero(n_);
    rhs_.setZero(n_);
    self_motion_.setZero(n_);
    last_commanded_motion_.setZero(n_);
    system_.setZero(n_, n_);
    llt_.compute(Eigen::MatrixXd::Identity(n_, n_));  // sized and computed: never copied uncomputed
    plant_mass_.setIdentity(n_, n_);
    plant_llt_.compute(plant_mass_);
    inverse_jacobian_.setZero(n_, 6);
    inverse_lambda_.setIdentity();
    lambda_ldlt_.compute(inverse_lambda_);
    tool_velocity_.setZero(n_);
    velocity_change_.setZero(n_);
    momentum_.setZero(n_);
    damped_jacobian_.setZero(n_, 6);
    wrench_.setZero();
    wrench_damping_.setZero();
}

void HandsOnSimulation::reset(const Eigen::VectorXd& q) {
    require(q.size() == n_ && q.allFinite(), "q must have " + std::to_string(n_) + " finite entries");
    q_ = q;
    qd_.setZero();
    robot_.reset_tank();
    last_commanded_motion_.setZero();
    if (step_) step_->reset(q);
    q_desired_ = step_ ? step_->q_desired() : fixed_target_;
}

void HandsOnSimulation::hand_wrench(const Eigen::Vector3d& hand_position, const Eigen::Vector3d& hand_velocity,
                                    const Eigen::Vector3d& normal) noexcept {
    // data_ holds the kinematics at q_.
    const KDL::Frame& pose = data_.tool_pose;
    const Eigen::Matrix<double, 6, 1> twist = data_.jacobian * qd_;
    const Eigen::Vector3d position(pose.p.x(), pose.p.y(), pose.p.z());
    Eigen::Vector3d axis;
    for (int i = 0; i < 3; ++i) {
        axis[i] = pose.M(i, 0) * options_.tool_axis[0] + pose.M(i, 1) * options_.tool_axis[1] +
                  pose.M(i, 2) * options_.tool_axis[2];
    }
    natmotion::hand_wrench(hand_, position, axis, twist, hand_position, hand_velocity, normal, wrench_,
                           wrench_damping_);
}

void HandsOnSimulation::integrate(const Eigen::Vector3d& hand_position, const Eigen::Vector3d& hand_velocity,
                                  const Eigen::Vector3d& normal, HandsOnRecord& record) noexcept {
    const double h = options_.dt / options_.substeps;
    // g at the period's start, where the robot's controller left data_ (the robot_work's gravity compensation)
    compute_gravity(*model_, data_, q_);
    for (int s = 0; s < options_.substeps; ++s) {
        if (s > 0) {  // the first substep starts where the robot's controller left data_
            compute_kinematics(*model_, data_, q_);
            compute_mass_matrix(*model_, data_, q_);
            compute_bias_torque(*model_, data_, q_, qd_);
            compute_gravity(*model_, data_, q_);  // robot_work's g at this substep's q, as the plant's
        }
        hand_wrench(hand_position, hand_velocity, normal);
        // (A + B_plant + h F' + h J^T D_w J) dqd = h (tau + J^T w - b - g - tau_f): friction and hand damping
        // implicit. data_.mass_matrix is the controller model's A + B_model.
        system_ = data_.mass_matrix;
        system_.diagonal() += plant_armature_offset_;
        damped_jacobian_.noalias() = data_.jacobian.transpose() * wrench_damping_;  // J^T D_w, no temporary
        system_.noalias() += h * damped_jacobian_ * data_.jacobian;
        rhs_ = robot_.torque() - data_.bias_torque;
        rhs_.noalias() += data_.jacobian.transpose() * wrench_;
        if (friction_) {
            for (int i = 0; i < n_; ++i) {
                system_(i, i) += h * friction_->slope(i, qd_[i]);
                rhs_[i] -= friction_->torque(i, qd_[i]);
            }
        }
        llt_.compute(system_);
        velocity_change_ = llt_.solve(rhs_);  // into the preallocated vector (h * solve() would allocate)
        velocity_change_ *= h;
        // the energy flows of this substep, with the implicit terms as integrated (HandsOnRecord)
        const Eigen::Matrix<double, 6, 1> twist = data_.jacobian * qd_ + data_.jacobian * velocity_change_;
        const Eigen::Matrix<double, 6, 1> wrench = wrench_ - wrench_damping_ * (data_.jacobian * velocity_change_);
        record.hand_work += h * twist.dot(wrench);
        for (int i = 0; i < n_; ++i) {
            const double speed = qd_[i] + velocity_change_[i];
            if (friction_) {
                record.friction_work +=
                    h * speed * (friction_->torque(i, qd_[i]) + friction_->slope(i, qd_[i]) * velocity_change_[i]);
            }
            record.robot_work += h * speed * (robot_.torque()[i] - data_.gravity_torque[i]);
        }
        qd_ += velocity_change_;
        q_.noalias() += h * qd_;
    }
}

void HandsOnSimulation::plant_split(double& kinetic_energy, double& tool_kinetic_energy) noexcept {
    plant_mass_ = data_.mass_matrix;
    plant_mass_.diagonal() += plant_armature_offset_;
    plant_llt_.compute(plant_mass_);
    inverse_jacobian_ = plant_llt_.solve(data_.jacobian.transpose());  // (A + B_plant)^-1 J^T
    inverse_lambda_.noalias() = data_.jacobian * inverse_jacobian_;
    lambda_ldlt_.compute(inverse_lambda_);
    const Eigen::Matrix<double, 6, 1> twist = data_.jacobian * qd_;
    momentum_.noalias() = plant_mass_ * qd_;
    kinetic_energy = 0.5 * qd_.dot(momentum_);
    // Near a singularity (or with fewer than 6 joints) J (A + B)^-1 J^T has no inverse: the split is undefined
    // there, and NaN says so in the record rather than a number from a vanishing pivot.
    const auto pivots = lambda_ldlt_.vectorD().cwiseAbs();
    if (lambda_ldlt_.info() != Eigen::Success || !(pivots.minCoeff() > kSplitPivotRatio * pivots.maxCoeff())) {
        tool_velocity_.setConstant(std::numeric_limits<double>::quiet_NaN());
        tool_kinetic_energy = std::numeric_limits<double>::quiet_NaN();
        return;
    }
    const Eigen::Matrix<double, 6, 1> force = lambda_ldlt_.solve(twist);  // Lambda v
    tool_velocity_.noalias() = inverse_jacobian_ * force;                 // Jbar J qd
    tool_kinetic_energy = 0.5 * twist.dot(force);
}

void HandsOnSimulation::record_self_motion(HandsOnRecord& record, double periods) noexcept {
    self_motion_.noalias() = data_.nullspace * qd_;
    const double speed = self_motion_.norm();
    record.mean_self_motion_speed += speed / periods;
    record.max_self_motion_speed = std::max(record.max_self_motion_speed, speed);
    if (step_) {
        const Eigen::VectorXd& commanded = step_->self_motion_velocity();
        const double speed_commanded = commanded.norm();
        record.mean_commanded_self_motion_speed += speed_commanded / periods;
        record.max_commanded_self_motion_speed = std::max(record.max_commanded_self_motion_speed, speed_commanded);
        const double acceleration = (commanded - last_commanded_motion_).norm() / options_.dt;
        record.max_commanded_self_motion_acceleration =
            std::max(record.max_commanded_self_motion_acceleration, acceleration);
        last_commanded_motion_ = commanded;
    }
    double kinetic_energy = 0.0, tool_kinetic_energy = 0.0;
    plant_split(kinetic_energy, tool_kinetic_energy);
    // the felt mass's work both ways: what the hand puts into the tool's kinetic energy and takes back
    if (std::isfinite(last_tool_kinetic_energy_) && std::isfinite(tool_kinetic_energy)) {
        record.tool_kinetic_energy_swing += std::abs(tool_kinetic_energy - last_tool_kinetic_energy_);
    }
    last_tool_kinetic_energy_ = tool_kinetic_energy;
    if (friction_) {
        for (int i = 0; i < n_; ++i) {
            const double tau = friction_->torque(i, qd_[i]);
            record.friction_power += tau * qd_[i] / periods;
            record.self_motion_friction_power += tau * self_motion_[i] / periods;
            record.tool_friction_work += options_.dt * tau * tool_velocity_[i];
        }
    }
}

int HandsOnSimulation::joint_beyond_speed_limit() const noexcept {
    for (int i = 0; i < n_; ++i) {
        if (!(std::abs(qd_[i]) <= model_->velocity_limits[i])) return i;  // a NaN speed stops too; +inf: no limit
    }
    return -1;
}

HandsOnRecord HandsOnSimulation::run(const Eigen::MatrixXd& hand_position, const Eigen::MatrixXd& hand_velocity,
                                     const Eigen::Vector3d& normal) {
    require(hand_position.cols() == 3 && hand_velocity.cols() == 3 && hand_position.rows() == hand_velocity.rows() &&
                hand_position.rows() >= 1,
            "hand_position and hand_velocity must both be N x 3 with N >= 1");
    require(hand_position.allFinite() && hand_velocity.allFinite(), "the hand reference must be finite");
    require(normal.allFinite() && std::abs(normal.norm() - 1.0) < 1e-6, "normal must be a unit vector");
    const long periods = hand_position.rows();
    const long records = (periods - 1) / options_.record_every + 1 + ((periods - 1) % options_.record_every ? 1 : 0);
    HandsOnRecord record;
    record.samples.setZero(records, HandsOnRecord::kSampleColumns);
    long row = 0;
    Eigen::Vector3d position;
    Eigen::Vector4d quaternion;
    // the plant's kinetic energies at the run's start (and below at its end), whole and along the tool
    const auto kinetic_energies = [this](double& whole, double& tool) {
        compute_kinematics(*model_, data_, q_);
        compute_mass_matrix(*model_, data_, q_);
        plant_split(whole, tool);
    };
    double start_energy = 0.0, start_tool_energy = 0.0;
    kinetic_energies(start_energy, start_tool_energy);
    last_tool_kinetic_energy_ = start_tool_energy;
    for (long k = 0; k < periods; ++k) {
        const Eigen::Vector3d hp = hand_position.row(k).transpose(), hv = hand_velocity.row(k).transpose();
        const int over = options_.stop_at_speed_limit ? joint_beyond_speed_limit() : -1;
        record.max_joint_speed = std::max(record.max_joint_speed, qd_.cwiseAbs().maxCoeff());  // the stop's too
        compute_kinematics(*model_, data_, q_);
        const KDL::Frame pose = data_.tool_pose;
        double x, y, z, w;
        pose.M.GetQuaternion(x, y, z, w);
        position << pose.p.x(), pose.p.y(), pose.p.z();
        quaternion << w, x, y, z;
        if (k % options_.record_every == 0 || k == periods - 1 || over >= 0) {
            hand_wrench(hp, hv, normal);
            auto sample = record.samples.row(row);
            sample[HandsOnRecord::kTimeColumn] = k * options_.dt;
            sample.segment<3>(HandsOnRecord::kPositionColumn) = position.transpose();
            sample.segment<4>(HandsOnRecord::kQuaternionColumn) = quaternion.transpose();
            static_assert(HandsOnRecord::kTorqueColumn == HandsOnRecord::kForceColumn + 3 &&
                          HandsOnRecord::kSampleColumns == HandsOnRecord::kTorqueColumn + 3);
            sample.segment<6>(HandsOnRecord::kForceColumn) = wrench_.transpose();  // force, then torque
            ++row;
        }
        if (over >= 0) {
            record.stop_time = k * options_.dt;
            record.stop_joint = over;
            // the means were summed over `periods`: make them means over the k periods run
            const double scale = k > 0 ? static_cast<double>(periods) / static_cast<double>(k) : 0.0;
            for (double* mean :
                 {&record.mean_joint_speed, &record.mean_self_motion_speed, &record.mean_commanded_self_motion_speed,
                  &record.friction_power, &record.self_motion_friction_power}) {
                *mean *= scale;
            }
            record.samples.conservativeResize(row, Eigen::NoChange);
            break;
        }
        record.max_tool_speed = std::max(record.max_tool_speed, (data_.jacobian.topRows<3>() * qd_).norm());
        record.mean_joint_speed += qd_.norm() / static_cast<double>(periods);
        if (step_) {
            const StepStatus status = step_->step(position, quaternion, q_.data());
            if (status != StepStatus::ok) ++record.rejected_steps;
            if (step_->limited()) ++record.limited_steps;
            q_desired_ = step_->q_desired();
        }
        // leaves data_ at (q, qd) for the first substep, with N
        if (step_) {
            robot_.compute(data_, q_, qd_, q_desired_, step_->self_motion_velocity());
        } else {
            robot_.compute(data_, q_, qd_, q_desired_);
        }
        record_self_motion(record, static_cast<double>(periods));
        integrate(hp, hv, normal, record);
    }
    double end_energy = 0.0, end_tool_energy = 0.0;
    kinetic_energies(end_energy, end_tool_energy);
    record.kinetic_energy_change = end_energy - start_energy;
    record.tool_kinetic_energy_change = end_tool_energy - start_tool_energy;
    record.tank = robot_.tank();
    return record;
}

}  // namespace natmotion
