#include "natmotion/derivatives.hpp"

#include "natmotion/coupling.hpp"
#include "natmotion/dynamics.hpp"

namespace natmotion {

void compute_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    const int n = data.n_chain;
    if (!data.has_mass_matrix || data.mass_q != q) compute_mass_matrix(model, data, q);
    for (int m = 0; m < n; ++m) {
        for (int j = 0; j <= m; ++j) data.composite_axis[m * n + j] = data.composite[m].momentum(data.joint_axes[j]);
    }
    const KDL::Vector tool = data.tool_pose.p;
    // With coupled mimic followers: the chain's derivatives first, contracted below.
    std::vector<Eigen::MatrixXd>& dmass = model.coupled ? data.chain_dmass_dq : data.dmass_dq;
    std::vector<Matrix6Xd>& djacobian = model.coupled ? data.chain_djacobian_dq : data.djacobian_dq;

    for (int k = 0; k < n; ++k) {
        const KDL::Twist& sk = data.joint_axes[k];
        Eigen::MatrixXd& da = dmass[k];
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
        Matrix6Xd& dj = djacobian[k];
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
    if (!model.coupled) return;
    // dX/dq_k = sum over the chain joints s of coordinate k of m_s dX_chain/dq_chain_s, contracted.
    for (int k = 0; k < data.n; ++k) {
        data.dmass_dq[k].setZero();
        data.djacobian_dq[k].setZero();
    }
    for (int s = 0; s < n; ++s) {
        const int k = model.chain_coordinate[s];
        const double m = model.chain_multiplier[s];
        add_contracted_matrix(model, m, data.chain_dmass_dq[s], data.dmass_dq[k]);
        add_contracted_columns(model, m, data.chain_djacobian_dq[s], data.djacobian_dq[k]);
    }
}

void add_contracted_derivatives(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::MatrixXd>& adjoint_mass,
                                const Eigen::Ref<const Eigen::MatrixXd>& adjoint_jacobian,
                                Eigen::Ref<Eigen::VectorXd> gradient) noexcept {
    if (model.coupled) {
        // The chain's prefix sums would need the adjoints expanded to the chain joints (G G_A G^T,
        // G_J G^T); mimic chains are rare, so they take the explicit contraction.
        compute_derivatives(model, data, q);
        for (int k = 0; k < data.n; ++k) {
            gradient[k] += data.dmass_dq[k].cwiseProduct(adjoint_mass).sum() +
                           data.djacobian_dq[k].cwiseProduct(adjoint_jacobian).sum();
        }
        return;
    }
    compute_mass_matrix(model, data, q);
    const int n = data.n;
    const std::vector<KDL::Twist>& s = data.joint_axes;
    const std::vector<SpatialInertia>& composite = data.composite;
    // <dA/dq_k, G> = sum_ij T_ij H_ij: T_ij = [i < k] (S_i x S_k) . (C_max(j,k) S_j), split at j = k.
    const auto h = [&adjoint_mass](int i, int j) { return adjoint_mass(i, j) + adjoint_mass(j, i); };
    // j <= k: C_k applied to P_ik = sum_{j<=k} H_ij S_j, which grows with k for each i.
    for (int i = 0; i + 1 < n; ++i) {
        KDL::Twist prefix = KDL::Twist::Zero();
        for (int j = 0; j <= i; ++j) prefix += h(i, j) * s[j];
        for (int k = i + 1; k < n; ++k) {
            prefix += h(i, k) * s[k];
            gradient[k] += KDL::dot(s[i] * s[k], composite[k].momentum(prefix));
        }
    }
    // j > k: C_j S_j once per j, against Y_kj x S_k with Y_kj = sum_{i<k} H_ij S_i growing with k.
    for (int j = 2; j < n; ++j) {
        const KDL::Wrench force = composite[j].momentum(s[j]);
        KDL::Twist prefix = KDL::Twist::Zero();
        for (int k = 1; k < j; ++k) {
            prefix += h(k - 1, j) * s[k - 1];
            gradient[k] += KDL::dot(prefix * s[k], force);
        }
    }
    // <dJ/dq_k, [a; b]>: column i is [v_i + w_i x p; w_i], so with [dv; dw] = dS_i/dq_k it gains
    // a_i . (dv + dw x p) + b_i . dw = dS_i/dq_k . E_i, E_i = [a_i; b_i + p x a_i], and
    // (S_k x S_i) . E_i = S_k . (S_i x* E_i); the moving tool point adds dp/dq_k . (a_i x w_i).
    const KDL::Vector tool = data.tool_pose.p;
    KDL::Wrench suffix = KDL::Wrench::Zero();  // sum_{i>k} S_i x* E_i
    KDL::Vector lever = KDL::Vector::Zero();   // sum_i a_i x w_i
    for (int k = n - 1; k >= 0; --k) {
        const KDL::Twist& sk = s[k];
        const KDL::Vector a(adjoint_jacobian(0, k), adjoint_jacobian(1, k), adjoint_jacobian(2, k));
        const KDL::Vector b(adjoint_jacobian(3, k), adjoint_jacobian(4, k), adjoint_jacobian(5, k));
        gradient[k] += KDL::dot(sk, suffix);
        suffix += sk * KDL::Wrench(a, b + tool * a);
        lever += a * sk.rot;
    }
    for (int k = 0; k < n; ++k) gradient[k] += KDL::dot(s[k].vel + s[k].rot * tool, lever);
}

}  // namespace natmotion
