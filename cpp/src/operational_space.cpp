#include "natmotion/operational_space.hpp"

#include <stdexcept>

#include "natmotion/dynamics.hpp"

namespace natmotion {

void compute_operational_space(const RobotModel& model, Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    compute_kinematics(model, data, q);
    compute_mass_matrix(model, data, q);
    data.minv_jt.noalias() = data.mass_inverse * data.jacobian.transpose();
    data.lambda_inv.noalias() = data.jacobian * data.minv_jt;
    data.lambda_inv = 0.5 * (data.lambda_inv + data.lambda_inv.transpose()).eval();
    data.lambda_v_inv = data.lambda_inv.topLeftCorner<3, 3>();
    data.lambda_w_inv = data.lambda_inv.bottomRightCorner<3, 3>();
    data.lambda_v.compute(data.lambda_v_inv);
    data.lambda_w.compute(data.lambda_w_inv);
    data.lambda.compute(data.lambda_inv);
    data.jv_bar.noalias() = data.minv_jt.leftCols<3>() * data.lambda_v.inverse();
    data.jw_bar.noalias() = data.minv_jt.rightCols<3>() * data.lambda_w.inverse();
    data.j_bar.noalias() = data.minv_jt * data.lambda.inverse();
    data.nullspace.setIdentity();
    data.nullspace.noalias() -= data.j_bar * data.jacobian;
}

void set_singular_threshold(Data& data, double threshold) {
    if (!(threshold > 0.0)) throw std::invalid_argument("singular_threshold must be positive");
    data.lambda_v.set_threshold(threshold);
    data.lambda_w.set_threshold(threshold);
    data.lambda.set_threshold(threshold);
}

}  // namespace natmotion
