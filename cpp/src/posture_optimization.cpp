#include "natmotion/posture_optimization.hpp"

#include <cmath>
#include <stdexcept>

#include "natmotion/controller.hpp"
#include "natmotion/dynamics.hpp"
#include "natmotion/simulation.hpp"
#include "natmotion/step.hpp"

namespace natmotion {

PostureOptimizationResult optimize_posture(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                           const Eigen::VectorXd& q0, const PostureOptimizationOptions& options) {
    if (!(options.dt > 0.0 && options.max_time > 0.0 && options.speed_tolerance > 0.0 && options.settle_time >= 0.0 &&
          options.limit_margin >= 0.0)) {
        throw std::invalid_argument("posture optimization options must be positive");
    }
    auto strategy = std::make_shared<ActiveStrategy>(model, measure, options.gains, options.timing);
    SimulationOptions simulation_options;
    simulation_options.dt = options.dt;
    auto simulation =
        std::make_shared<Simulation>(model, NullSpaceController::two_task(model, strategy), nullptr, simulation_options);
    RealtimeStep step(simulation);
    step.reset(q0);  // validates q0

    Data data(model);
    compute_kinematics(*model, data, q0);
    const KDL::Frame pose = data.tool_pose;
    double x, y, z, w;
    pose.M.GetQuaternion(x, y, z, w);
    const Eigen::Vector3d position(pose.p.x(), pose.p.y(), pose.p.z());
    const Eigen::Vector4d quaternion(w, x, y, z);

    PostureOptimizationResult result;
    result.initial_value = measure.value(*model, data, q0);
    const long max_steps = static_cast<long>(std::ceil(options.max_time / options.dt));
    const long settle_steps = std::max(1L, static_cast<long>(std::ceil(options.settle_time / options.dt)));
    long resting = 0, k = 0;
    for (; k < max_steps; ++k) {
        if (step.step(position, quaternion) != StepStatus::ok) break;
        resting = step.qd().norm() < options.speed_tolerance ? resting + 1 : 0;
        if (resting >= settle_steps) {
            result.converged = true;
            ++k;
            break;
        }
    }
    result.q = step.q_desired();
    result.time = static_cast<double>(k) * options.dt;
    result.value = measure.value(*model, data, result.q);
    result.tool_position_error = step.position_error();
    result.tool_rotation_error = step.rotation_error();
    for (int i = 0; i < model->dof(); ++i) {
        if (result.q[i] - model->lower_limits[i] < options.limit_margin ||
            model->upper_limits[i] - result.q[i] < options.limit_margin) {
            result.at_joint_limit = true;
        }
    }
    return result;
}

}  // namespace natmotion
