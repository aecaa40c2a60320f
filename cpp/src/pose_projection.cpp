#include "natmotion/algorithm/pose_projection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/math/pose.hpp"

namespace natmotion {
namespace {

[[noreturn]] void invalid(const char* field, double value, const char* bound) {
    std::ostringstream message;
    message << "PoseProjectionOptions." << field << " must be " << bound << ", got " << value;
    throw std::invalid_argument(message.str());
}

//! The error the projection drives to zero and, in `rows`, the Jacobian rows it acts on.
//! full_pose: pose_error() and J. tool_axis: the position error and the rotation carrying the tool
//! z axis a onto the target's n, both expressed in two unit vectors perpendicular to a, and the
//! matching rows of J_w: the rotation about a, which moves neither, is left free.
Eigen::VectorXd task_error(const Data& data, const KDL::Frame& target, PoseConstraint constraint, Eigen::MatrixXd& rows,
                           Eigen::Matrix<double, 6, 1>& full) {
    full = pose_error(data.tool_pose, target);
    if (constraint == PoseConstraint::full_pose) {
        rows = data.jacobian;
        return full;
    }
    const KDL::Vector a_kdl = data.tool_pose.M.UnitZ(), n_kdl = target.M.UnitZ();
    const Eigen::Vector3d a(a_kdl.x(), a_kdl.y(), a_kdl.z()), n(n_kdl.x(), n_kdl.y(), n_kdl.z());
    const Eigen::Vector3d cross = a.cross(n);
    const double sine = cross.norm(), angle = std::atan2(sine, a.dot(n));
    Eigen::Matrix<double, 3, 2> perpendicular;  // orthonormal, both perpendicular to a
    perpendicular.col(0) = a.unitOrthogonal();
    perpendicular.col(1) = a.cross(perpendicular.col(0));
    // Rotation vector a -> n (perpendicular to a); for antiparallel axes any perpendicular axis does.
    const Eigen::Vector3d rotation =
        sine > 0.0 ? Eigen::Vector3d(cross * (angle / sine)) : Eigen::Vector3d(perpendicular.col(0) * angle);
    full.tail<3>() = rotation;
    rows.resize(5, data.jacobian.cols());
    rows.topRows<3>() = data.jacobian.topRows<3>();
    rows.bottomRows<2>() = perpendicular.transpose() * data.jacobian.bottomRows<3>();
    Eigen::VectorXd e(5);
    e << full.head<3>(), perpendicular.transpose() * rotation;
    return e;
}

}  // namespace

void PoseProjectionOptions::validate() const {
    if (!(tolerance > 0.0 && std::isfinite(tolerance))) invalid("tolerance", tolerance, "finite and > 0");
    if (!(acceptance >= tolerance && std::isfinite(acceptance)))
        invalid("acceptance", acceptance, "finite and >= tolerance");
    if (!(damping >= 0.0 && std::isfinite(damping))) invalid("damping", damping, "finite and >= 0");
    if (!(limit_tolerance >= 0.0 && std::isfinite(limit_tolerance))) {
        invalid("limit_tolerance", limit_tolerance, "finite and >= 0");
    }
    if (max_iterations < 1) invalid("max_iterations", max_iterations, ">= 1");
}

const char* to_string(PoseProjectionStatus status) noexcept {
    switch (status) {
        case PoseProjectionStatus::converged: return "converged";
        case PoseProjectionStatus::not_converged: return "not_converged";
        case PoseProjectionStatus::singular: return "singular";
        case PoseProjectionStatus::outside_joint_limits: return "outside_joint_limits";
    }
    return "unknown";
}

PoseProjectionResult project_to_pose(const RobotModel& model, Data& data, const KDL::Frame& target,
                                     const Eigen::VectorXd& q0, const PoseProjectionOptions& options) {
    options.validate();
    const int n = model.dof();
    if (q0.size() != n) throw std::invalid_argument("q0 must have " + std::to_string(n) + " entries");
    if (!q0.allFinite()) throw std::invalid_argument("q0 must be finite");

    PoseProjectionResult result;
    result.q = q0;
    Eigen::VectorXd& q = result.q;
    Eigen::MatrixXd rows;
    Eigen::Matrix<double, 6, 1> full;
    Eigen::LDLT<Eigen::MatrixXd> gram;
    const auto measure = [&]() {  // kinematics, error and Jacobian rows at q; returns |e|
        compute_kinematics(model, data, q);
        const Eigen::VectorXd e = task_error(data, target, options.constraint, rows, full);
        result.position_error = full.head<3>().norm();
        result.rotation_error = full.tail<3>().norm();
        return e;
    };
    bool on_target = false;
    for (;; ++result.iterations) {
        const Eigen::VectorXd e = measure();
        if (full.norm() < options.tolerance) {
            on_target = true;
            break;
        }
        if (result.iterations == options.max_iterations) {
            on_target = full.norm() < options.acceptance;
            break;
        }
        Eigen::MatrixXd jjt = rows * rows.transpose();
        jjt.diagonal().array() += options.damping;
        gram.compute(jjt);
        if (gram.info() != Eigen::Success) {
            result.status = PoseProjectionStatus::singular;
            return result;
        }
        q.noalias() += rows.transpose() * gram.solve(e);
        if (!q.allFinite()) {
            result.status = PoseProjectionStatus::singular;
            return result;
        }
        if (options.joint_limits == JointLimitHandling::clamp)
            q = q.cwiseMax(model.lower_limits).cwiseMin(model.upper_limits);
    }
    if (!on_target) {
        result.status = PoseProjectionStatus::not_converged;
        return result;
    }
    if (options.joint_limits == JointLimitHandling::reject) {
        for (int i = 0; i < n; ++i) {
            if (q[i] > model.upper_limits[i] + options.limit_tolerance ||
                q[i] < model.lower_limits[i] - options.limit_tolerance) {
                result.status = PoseProjectionStatus::outside_joint_limits;
                return result;
            }
        }
    }
    result.status = PoseProjectionStatus::converged;
    return result;
}

}  // namespace natmotion
