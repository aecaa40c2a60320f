#include "natmotion/model/coupling.hpp"

namespace natmotion {

void expand_configuration(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                          Eigen::Ref<Eigen::VectorXd> q_chain) noexcept {
    if (!model.coupled) {
        q_chain = q;
        return;
    }
    for (int s = 0; s < model.chain_dof(); ++s) {
        q_chain[s] = model.chain_multiplier[s] * q[model.chain_coordinate[s]] + model.chain_offset[s];
    }
}

void expand_velocity(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& qd,
                     Eigen::Ref<Eigen::VectorXd> qd_chain) noexcept {
    if (!model.coupled) {
        qd_chain = qd;
        return;
    }
    for (int s = 0; s < model.chain_dof(); ++s) qd_chain[s] = model.chain_multiplier[s] * qd[model.chain_coordinate[s]];
}

void contract_force(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& chain,
                    Eigen::Ref<Eigen::VectorXd> reduced) noexcept {
    if (!model.coupled) {
        reduced = chain;
        return;
    }
    reduced.setZero();
    for (int s = 0; s < model.chain_dof(); ++s)
        reduced[model.chain_coordinate[s]] += model.chain_multiplier[s] * chain[s];
}

void add_contracted_columns(const RobotModel& model, double scale, const Eigen::Ref<const Eigen::MatrixXd>& chain,
                            Eigen::Ref<Eigen::MatrixXd> reduced) noexcept {
    for (int s = 0; s < model.chain_dof(); ++s) {
        reduced.col(model.chain_coordinate[s]) += (scale * model.chain_multiplier[s]) * chain.col(s);
    }
}

void add_contracted_matrix(const RobotModel& model, double scale, const Eigen::Ref<const Eigen::MatrixXd>& chain,
                           Eigen::Ref<Eigen::MatrixXd> reduced) noexcept {
    const int n_chain = model.chain_dof();
    for (int t = 0; t < n_chain; ++t) {
        const int column = model.chain_coordinate[t];
        const double column_scale = scale * model.chain_multiplier[t];
        for (int s = 0; s < n_chain; ++s) {
            reduced(model.chain_coordinate[s], column) += column_scale * model.chain_multiplier[s] * chain(s, t);
        }
    }
}

}  // namespace natmotion
