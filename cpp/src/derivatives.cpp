#include "natmotion/derivatives.hpp"

#include "natmotion/dynamics.hpp"

namespace natmotion {

void compute_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    const int n = data.n;
    if (!data.has_mass_matrix || data.mass_q != q) compute_mass_matrix(model, data, q);
    const KDL::Vector tool = data.tool_pose.p;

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
