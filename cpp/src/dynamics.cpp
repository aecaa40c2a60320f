#include "natmotion/dynamics.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>

namespace natmotion {

namespace {
void load(KDL::JntArray& target, const Eigen::Ref<const Eigen::VectorXd>& source) { target.data = source; }
}  // namespace

void compute_kinematics(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    data.q = q;
    load(data.kdl_q, q);
    // Tool pose: product of the segment poses (the chain has one segment per joint).
    KDL::Frame pose = KDL::Frame::Identity();
    for (int k = 0; k < data.n; ++k) pose = pose * model.chain.getSegment(k).pose(q[k]);
    data.tool_pose = pose;
    data.jacobian_solver.JntToJac(data.kdl_q, data.kdl_jacobian);
    data.jacobian = data.kdl_jacobian.data;
}

void compute_mass_matrix(const RobotModel&, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    load(data.kdl_q, q);
    data.dynamics_solver.JntToMass(data.kdl_q, data.kdl_mass);
    data.mass_matrix = data.kdl_mass.data;
    data.mass_llt.compute(data.mass_matrix);
    data.mass_inverse.setIdentity();
    data.mass_llt.solveInPlace(data.mass_inverse);
}

void compute_coriolis(const RobotModel&, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    load(data.kdl_q, q);
    load(data.kdl_qd, qd);
    data.dynamics_solver.JntToCoriolis(data.kdl_q, data.kdl_qd, data.kdl_torque);
    data.coriolis = data.kdl_torque.data;
}

void compute_gravity(const RobotModel&, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    load(data.kdl_q, q);
    data.dynamics_solver.JntToGravity(data.kdl_q, data.kdl_torque);
    data.gravity_torque = data.kdl_torque.data;
}

void compute_bias_torque(const RobotModel&, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    load(data.kdl_q, q);
    load(data.kdl_qd, qd);
    data.kdl_qdd.data.setZero();
    data.newton_euler_solver.CartToJnt(data.kdl_q, data.kdl_qd, data.kdl_qdd, data.kdl_wrenches, data.kdl_torque);
    data.bias_torque = data.kdl_torque.data;
}

void compute_jacobian_dot_qdot(const RobotModel&, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
    load(data.kdl_qvel.q, q);
    load(data.kdl_qvel.qdot, qd);
    data.jacobian_dot_solver.JntToJacDot(data.kdl_qvel, data.kdl_twist);
    for (int r = 0; r < 3; ++r) {
        data.jdot_qdot[r] = data.kdl_twist.vel[r];
        data.jdot_qdot[r + 3] = data.kdl_twist.rot[r];
    }
}

}  // namespace natmotion
