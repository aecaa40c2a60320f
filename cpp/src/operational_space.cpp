#include "natmotion/algorithm/operational_space.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "natmotion/algorithm/dynamics.hpp"

namespace natmotion {

void compute_operational_space(const RobotModel& model, Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    compute_kinematics(model, data, q);
    compute_mass_matrix(model, data, q);
    compute_operational_blocks(data, true, true, true);
}

void compute_operational_blocks(Data& data, bool linear, bool angular, bool full) noexcept {
    data.minv_jt.noalias() = data.mass_inverse.lazyProduct(data.jacobian.transpose());
    data.lambda_inv.noalias() = data.jacobian.lazyProduct(data.minv_jt);
    data.lambda_inv = 0.5 * (data.lambda_inv + data.lambda_inv.transpose()).eval();
    if (linear) {
        data.lambda_v_inv = data.lambda_inv.topLeftCorner<3, 3>();
        data.lambda_v.compute(data.lambda_v_inv);
        data.jv_bar.noalias() = data.minv_jt.leftCols<3>() * data.lambda_v.inverse();
    }
    if (angular) {
        data.lambda_w_inv = data.lambda_inv.bottomRightCorner<3, 3>();
        data.lambda_w.compute(data.lambda_w_inv);
        data.jw_bar.noalias() = data.minv_jt.rightCols<3>() * data.lambda_w.inverse();
    }
    if (full) {
        data.lambda.compute(data.lambda_inv);
        data.j_bar.noalias() = data.minv_jt * data.lambda.inverse();
        data.nullspace.setIdentity();
        data.nullspace.noalias() -= data.j_bar.lazyProduct(data.jacobian);
    }
}

void set_singular_thresholds(Data& data, double block_threshold, double full_threshold) {
    for (const auto& [name, threshold] : {std::pair<const char*, double>{"block_singular_threshold", block_threshold},
                                          std::pair<const char*, double>{"full_singular_threshold", full_threshold}}) {
        if (!(threshold > 0.0 && std::isfinite(threshold))) {
            std::ostringstream message;
            message << name << " must be finite and > 0, got " << threshold;
            throw std::invalid_argument(message.str());
        }
    }
    data.lambda_v.set_threshold(block_threshold);
    data.lambda_w.set_threshold(block_threshold);
    data.lambda.set_threshold(full_threshold);
}

}  // namespace natmotion
