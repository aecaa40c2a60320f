#include "natmotion/posture_optimization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "natmotion/controller.hpp"
#include "natmotion/dynamics.hpp"
#include "natmotion/pose.hpp"
#include "natmotion/pose_projection.hpp"
#include "natmotion/simulation.hpp"
#include "natmotion/step.hpp"

namespace natmotion {
namespace {

void check_options(const PostureOptimizationOptions& o) {
    const auto positive = [](double v, const char* name) {
        if (!(v > 0.0 && std::isfinite(v))) {
            throw std::invalid_argument(std::string("PostureOptimizationOptions: ") + name + " must be finite and > 0");
        }
    };
    positive(o.dt, "dt");
    positive(o.max_time, "max_time");
    positive(o.speed_tolerance, "speed_tolerance");
    positive(o.initial_step, "initial_step");
    positive(o.max_step, "max_step");
    positive(o.min_step, "min_step");
    positive(o.gradient_tolerance, "gradient_tolerance");
    if (!(o.settle_time >= 0.0 && std::isfinite(o.settle_time))) {
        throw std::invalid_argument("PostureOptimizationOptions: settle_time must be finite and >= 0");
    }
    if (!(o.limit_margin >= 0.0 && std::isfinite(o.limit_margin))) {
        throw std::invalid_argument("PostureOptimizationOptions: limit_margin must be finite and >= 0");
    }
    if (o.max_iterations < 1) throw std::invalid_argument("PostureOptimizationOptions: max_iterations must be >= 1");
    if (o.min_step > o.initial_step || o.initial_step > o.max_step) {
        throw std::invalid_argument("PostureOptimizationOptions: need min_step <= initial_step <= max_step");
    }
}

bool near_limit(const RobotModel& model, const Eigen::VectorXd& q, double margin) {
    for (int i = 0; i < model.dof(); ++i) {
        if (q[i] - model.lower_limits[i] < margin || model.upper_limits[i] - q[i] < margin) return true;
    }
    return false;
}

void simulate(const std::shared_ptr<const RobotModel>& model, const Measure& measure, const Eigen::VectorXd& q0,
              const KDL::Frame& pose, const PostureOptimizationOptions& options, PostureOptimizationResult& result) {
    auto strategy = std::make_shared<ActiveStrategy>(model, measure, options.gains, options.timing);
    SimulationOptions simulation_options;
    simulation_options.dt = options.dt;
    auto simulation =
        std::make_shared<Simulation>(model, NullSpaceController::two_task(model, strategy), nullptr, simulation_options);
    StepOptions step_options;
    step_options.enforce_joint_limits = options.respect_joint_limits;
    step_options.self_motion = SelfMotionLimits::unbounded();  // the paper's descent, offline
    RealtimeStep step(simulation, step_options);
    step.reset(q0);

    double x, y, z, w;
    pose.M.GetQuaternion(x, y, z, w);
    const Eigen::Vector3d position(pose.p.x(), pose.p.y(), pose.p.z());
    const Eigen::Vector4d quaternion(w, x, y, z);
    const long max_steps = static_cast<long>(std::ceil(options.max_time / options.dt));
    const long settle_steps = std::max(1L, static_cast<long>(std::ceil(options.settle_time / options.dt)));
    long resting = 0, k = 0;
    for (; k < max_steps; ++k) {
        const StepStatus status = step.step(position, quaternion);
        if (status == StepStatus::joint_limit_reached) {  // cannot happen with the tool at rest; kept as a stop
            result.converged = true;
            ++k;
            break;
        }
        if (status != StepStatus::ok) break;
        resting = step.qd().norm() < options.speed_tolerance ? resting + 1 : 0;
        if (resting >= settle_steps) {
            result.converged = true;
            ++k;
            break;
        }
    }
    result.q = step.q_desired();
    result.time = static_cast<double>(k) * options.dt;
    result.iterations = static_cast<int>(k);
}

//! Puts q back on the tool pose by exact Newton steps (project_to_pose): to 1e-13, or 1e-10 after 20 steps.
bool correct_pose(const RobotModel& model, Data& data, const KDL::Frame& pose, Eigen::VectorXd& q) {
    static const PoseProjectionOptions options = [] {
        PoseProjectionOptions o;
        o.tolerance = 1e-13;
        o.acceptance = 1e-10;
        o.max_iterations = 20;
        return o;
    }();
    PoseProjectionResult projected = project_to_pose(model, data, pose, q, options);
    q = std::move(projected.q);
    return projected.converged();
}

void descend(const std::shared_ptr<const RobotModel>& model_ptr, const Measure& measure, const Eigen::VectorXd& q0, const KDL::Frame& pose,
             const PostureOptimizationOptions& options, PostureOptimizationResult& result) {
    const RobotModel& model = *model_ptr;
    const int n = model.dof();
    const double inf = std::numeric_limits<double>::infinity();
    Data data(model_ptr);
    Eigen::VectorXd q = q0, gradient(n), direction(n), trial(n);
    Eigen::LDLT<Eigen::Matrix<double, 6, 6>> jjt;
    double c = measure.value_and_gradient(model, data, q, gradient);
    double h = options.initial_step;
    int iteration = 0;
    bool fresh_gradient = true;  // gradient (and data) belong to q
    bool data_at_q = true;       // false after a rejected trial overwrote data's kinematics
    for (; iteration < options.max_iterations; ++iteration) {
        if (!fresh_gradient) {
            c = measure.value_and_gradient(model, data, q, gradient);
            fresh_gradient = data_at_q = true;
        } else if (!data_at_q) {
            compute_kinematics(model, data, q);  // J at q for the projection, not at the rejected trial
            data_at_q = true;
        }
        // Steepest descent within the self-motion: -(I - J^T (J J^T)^-1 J) grad c.
        jjt.compute(data.jacobian * data.jacobian.transpose());
        direction = -(gradient - data.jacobian.transpose() * jjt.solve(data.jacobian * gradient));
        const double slope = direction.norm();
        if (!(slope >= options.gradient_tolerance)) {
            result.converged = std::isfinite(slope);
            break;
        }
        direction /= slope;
        // Longest step before a joint crosses its limit.
        double reach = inf;
        if (options.respect_joint_limits) {
            for (int i = 0; i < n; ++i) {
                if (direction[i] > 0.0) reach = std::min(reach, (model.upper_limits[i] - q[i]) / direction[i]);
                if (direction[i] < 0.0) reach = std::min(reach, (model.lower_limits[i] - q[i]) / direction[i]);
            }
            if (reach < options.min_step) {  // blocked by a joint at its limit
                result.converged = true;
                break;
            }
        }
        const double length = std::min(h, reach);
        trial = q + length * direction;
        bool accepted = false;
        data_at_q = false;  // correct_pose and value() below evaluate at the trial point
        if (correct_pose(model, data, pose, trial)) {
            bool inside = true;
            if (options.respect_joint_limits) {
                for (int i = 0; i < n; ++i) {
                    // The pose correction may overshoot a limit the step just reached; tiny excesses are clamped at the end.
                    if (trial[i] > model.upper_limits[i] + 1e-9 || trial[i] < model.lower_limits[i] - 1e-9) inside = false;
                }
            }
            if (inside) {
                const double c_trial = measure.value(model, data, trial);
                accepted = std::isfinite(c_trial) && c_trial <= c - 1e-4 * length * slope;
                if (accepted) {
                    q = trial;
                    c = c_trial;
                    fresh_gradient = false;
                }
            }
        }
        if (accepted) {
            h = std::min(2.0 * length, options.max_step);
        } else {
            h = 0.5 * length;
            if (h < options.min_step) {  // no decrease along the manifold at any resolvable step
                result.converged = true;
                break;
            }
        }
    }
    if (options.respect_joint_limits) {
        for (int i = 0; i < n; ++i) q[i] = std::min(std::max(q[i], model.lower_limits[i]), model.upper_limits[i]);
    }
    result.q = q;
    result.iterations = iteration;
}

}  // namespace

PostureOptimizationResult optimize_posture(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                           const Eigen::VectorXd& q0, const PostureOptimizationOptions& options) {
    if (!model) throw std::invalid_argument("optimize_posture needs a model");
    check_options(options);
    check_configuration(*model, q0, "q0");

    Data data(model);
    compute_kinematics(*model, data, q0);
    const KDL::Frame pose = data.tool_pose;

    PostureOptimizationResult result;
    result.initial_value = measure.value(*model, data, q0);
    if (options.method == PostureOptimizationMethod::simulation) {
        simulate(model, measure, q0, pose, options, result);
    } else {
        descend(model, measure, q0, pose, options, result);
    }
    result.value = measure.value(*model, data, result.q);
    const Eigen::Matrix<double, 6, 1> e = pose_error(data.tool_pose, pose);
    result.tool_position_error = e.head<3>().norm();
    result.tool_rotation_error = e.tail<3>().norm();
    result.at_joint_limit = near_limit(*model, result.q, options.limit_margin);
    return result;
}

}  // namespace natmotion
