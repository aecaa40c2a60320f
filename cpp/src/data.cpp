#include "natmotion/model/data.hpp"

#include "natmotion/algorithm/operational_space.hpp"

#include <cmath>

namespace natmotion {

namespace {
KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
}  // namespace

Data::Data(std::shared_ptr<const RobotModel> model_in)
    : model(std::move(model_in)),
      n(model->dof()),
      n_chain(model->chain_dof()),
      q(Eigen::VectorXd::Zero(n)),
      mass_q(Eigen::VectorXd::Zero(n)),
      q_chain(Eigen::VectorXd::Zero(n_chain)),
      qd_chain(Eigen::VectorXd::Zero(n_chain)),
      body_frames(n_chain),
      joint_axes(n_chain),
      jacobian(Matrix6Xd::Zero(6, n)),
      mass_matrix(Eigen::MatrixXd::Identity(n, n)),
      mass_factor(Eigen::MatrixXd::Identity(n, n)),
      mass_inverse(Eigen::MatrixXd::Identity(n, n)),
      coriolis(Eigen::VectorXd::Zero(n)),
      gravity_torque(Eigen::VectorXd::Zero(n)),
      bias_torque(Eigen::VectorXd::Zero(n)),
      jdot_qdot(Eigen::Matrix<double, 6, 1>::Zero()),
      chain_jacobian(Matrix6Xd::Zero(6, model->coupled ? n_chain : 0)),
      chain_mass_matrix(Eigen::MatrixXd::Zero(model->coupled ? n_chain : 0, model->coupled ? n_chain : 0)),
      qdd(Eigen::VectorXd::Zero(n)),
      articulated_inertia(n, Matrix6d::Zero()),
      articulated_bias(n, Vector6d::Zero()),
      velocity_product(n, Vector6d::Zero()),
      articulated_axis(n, Vector6d::Zero()),
      articulated_d(Eigen::VectorXd::Zero(n)),
      articulated_u(Eigen::VectorXd::Zero(n)),
      minv_jt(Eigen::MatrixXd::Zero(n, 6)),
      lambda_v_inv(Eigen::Matrix3d::Zero()),
      lambda_w_inv(Eigen::Matrix3d::Zero()),
      lambda_inv(Matrix6d::Zero()),
      lambda_v(kBlockSingularThreshold),
      lambda_w(kBlockSingularThreshold),
      lambda(kFullSingularThreshold),
      jv_bar(Eigen::MatrixXd::Zero(n, 3)),
      jw_bar(Eigen::MatrixXd::Zero(n, 3)),
      j_bar(Eigen::MatrixXd::Zero(n, 6)),
      nullspace(Eigen::MatrixXd::Identity(n, n)),
      composite(n_chain),
      composite_axis(n_chain * n_chain),
      dmass_dq(n, Eigen::MatrixXd::Zero(n, n)),
      djacobian_dq(n, Matrix6Xd::Zero(6, n)),
      chain_dmass_dq(model->coupled ? n_chain : 0, Eigen::MatrixXd::Zero(n_chain, n_chain)),
      chain_djacobian_dq(model->coupled ? n_chain : 0, Matrix6Xd::Zero(6, n_chain)),
      dlambda_v_inv_dq(n, Eigen::Matrix3d::Zero()),
      dlambda_w_inv_dq(n, Eigen::Matrix3d::Zero()),
      djv_bar_dq(n, Eigen::MatrixXd::Zero(n, 3)),
      djw_bar_dq(n, Eigen::MatrixXd::Zero(n, 3)),
      scratch_n3(Eigen::MatrixXd::Zero(n, 3)),
      scratch_qd(Eigen::VectorXd::Zero(n)),
      scratch_tau(Eigen::VectorXd::Zero(n)),
      scratch_slope(Eigen::VectorXd::Zero(n)),
      scratch_dqd(Eigen::VectorXd::Zero(n)),
      measure_gradient(Eigen::VectorXd::Zero(n)),
      adjoint_lambda_v_inv(Eigen::Matrix3d::Zero()),
      adjoint_lambda_w_inv(Eigen::Matrix3d::Zero()),
      adjoint_jv_bar(Eigen::MatrixXd::Zero(n, 3)),
      adjoint_jw_bar(Eigen::MatrixXd::Zero(n, 3)),
      adjoint_x(Eigen::MatrixXd::Zero(n, 3)),
      adjoint_mass(Eigen::MatrixXd::Zero(n, n)),
      adjoint_jacobian(Matrix6Xd::Zero(6, n)),
      chain(model->chain),
      kdl_q(n_chain),
      kdl_qd(n_chain),
      kdl_qdd(n_chain),
      kdl_torque(n_chain),
      kdl_qvel(n_chain),
      kdl_wrenches(model->chain.getNrOfSegments(), KDL::Wrench::Zero()),
      kdl_jacobian(n_chain),
      kdl_mass(n_chain),
      jacobian_solver(chain),
      dynamics_solver(chain, to_kdl(model->gravity)),
      newton_euler_solver(chain, to_kdl(model->gravity)),
      jacobian_dot_solver(chain) {
    chain_joints.resize(n_chain);
    for (int k = 0; k < n_chain; ++k) {
        const KDL::Segment& segment = chain.getSegment(k);
        const KDL::Joint& joint = segment.getJoint();
        ChainJoint& c = chain_joints[k];
        const KDL::Vector axis = joint.JointAxis(), origin = joint.JointOrigin();
        c.axis = Eigen::Vector3d(axis.x(), axis.y(), axis.z());
        c.origin = Eigen::Vector3d(origin.x(), origin.y(), origin.z());
        const KDL::Frame tip = segment.pose(0.0);
        c.tip_rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(tip.M.data);
        c.tip_rotated = c.tip_rotation != Eigen::Matrix3d::Identity();
        c.body_axis = c.tip_rotation.transpose() * c.axis;
        c.body_axis_index = -1;
        for (int i = 0; i < 3; ++i) {
            const bool others_zero = c.body_axis[(i + 1) % 3] == 0.0 && c.body_axis[(i + 2) % 3] == 0.0;
            if (others_zero && std::abs(c.body_axis[i]) == 1.0) {
                c.body_axis_index = i;
                c.body_axis_sign = c.body_axis[i];
            }
        }
        c.tip_offset = c.tip_rotation.transpose() * (Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z()) - c.origin);
        c.tip_at_origin = c.tip_offset.isZero(0.0);
        c.prismatic = joint.getType() >= KDL::Joint::TransAxis && joint.getType() <= KDL::Joint::TransZ;
        c.inertia = SpatialInertia::from_kdl(segment.getInertia());
    }
}

}  // namespace natmotion
