#include "natmotion/derivatives.hpp"

namespace natmotion {

void compute_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    const int n = data.n;
    // Joint twists and body inertias in the base frame.
    KDL::Frame parent = KDL::Frame::Identity();
    for (int k = 0; k < n; ++k) {
        const KDL::Segment& segment = model.chain.getSegment(k);
        const KDL::Joint& joint = segment.getJoint();
        const KDL::Vector axis = parent.M * joint.JointAxis();
        const KDL::Vector origin = parent * joint.JointOrigin();
        const bool prismatic = joint.getType() >= KDL::Joint::TransAxis && joint.getType() <= KDL::Joint::TransZ;
        data.joint_axes[k] = prismatic ? KDL::Twist(axis, KDL::Vector::Zero()) : KDL::Twist(origin * axis, axis);
        parent = parent * segment.pose(q[k]);
        data.composite[k] = parent * segment.getInertia();
    }
    const KDL::Vector tool = parent.p;
    for (int k = n - 2; k >= 0; --k) data.composite[k] = data.composite[k] + data.composite[k + 1];
    for (int m = 0; m < n; ++m) {
        for (int j = 0; j <= m; ++j) data.composite_axis[m * n + j] = data.composite[m] * data.joint_axes[j];
    }

    for (int k = 0; k < n; ++k) {
        const KDL::Twist& sk = data.joint_axes[k];
        Eigen::MatrixXd& da = data.dmass_dq[k];
        da.setZero();
        for (int i = 0; i < k; ++i) {
            const KDL::Twist cross = data.joint_axes[i] * sk;
            for (int j = 0; j < n; ++j) {
                const int m = j > k ? j : k;
                const double t = KDL::dot(cross, data.composite_axis[m * n + j]);
                da(i, j) += t;
                da(j, i) += t;
            }
        }
        const KDL::Vector dtool = sk.vel + sk.rot * tool;  // velocity of the tool point for a unit qd_k
        Matrix6Xd& dj = data.djacobian_dq[k];
        for (int i = 0; i < n; ++i) {
            const KDL::Twist& si = data.joint_axes[i];
            const KDL::Twist dsi = k < i ? sk * si : KDL::Twist::Zero();
            const KDL::Vector dv = dsi.vel + dsi.rot * tool + si.rot * dtool;
            for (int r = 0; r < 3; ++r) {
                dj(r, i) = dv[r];
                dj(r + 3, i) = dsi.rot[r];
            }
        }
    }
}

}  // namespace natmotion
