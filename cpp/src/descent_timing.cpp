#include "natmotion/control/descent_timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SVD>

#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/algorithm/pose_projection.hpp"
#include "natmotion/model/data.hpp"
#include "validation.hpp"

namespace natmotion {
namespace {

//! Walks along the self-motion of the tool pose of q0 (setup time; allocates freely).
class SelfMotionPath {
public:
    SelfMotionPath(std::shared_ptr<const RobotModel> model, const Eigen::VectorXd& q0)
        : model_(std::move(model)), data_(model_) {
        compute_kinematics(*model_, data_, q0);
        pose_ = data_.tool_pose;
    }

    //! Unit tangent of the self-motion at q (the kernel of J), signed along `along`.
    Eigen::VectorXd tangent(const Eigen::VectorXd& q, const Eigen::VectorXd& along) {
        compute_kinematics(*model_, data_, q);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(data_.jacobian), Eigen::ComputeFullV);
        Eigen::VectorXd t = svd.matrixV().col(model_->dof() - 1);
        return t.dot(along) < 0.0 ? Eigen::VectorXd(-t) : t;
    }

    //! q + h t put back on the tool pose by Newton steps; false if that fails or leaves the limits.
    bool move(const Eigen::VectorXd& q, const Eigen::VectorXd& t, double h, Eigen::VectorXd& out) {
        PoseProjectionOptions options;
        options.joint_limits = JointLimitHandling::reject;
        PoseProjectionResult projected = project_to_pose(*model_, data_, pose_, q + h * t, options);
        out = std::move(projected.q);
        return projected.converged();
    }

private:
    std::shared_ptr<const RobotModel> model_;
    Data data_;
    KDL::Frame pose_;
};

}  // namespace

void DescentTiming::validate() const {
    validation::positive("DescentTiming.time_constant", time_constant, "s");
    validation::positive("DescentTiming.probe_step", probe_step, "rad");
    validation::positive("DescentTiming.search_step", search_step, "rad");
    validation::at_least("DescentTiming.max_search_steps", max_search_steps, 1);
}

DescentCalibration calibrate_descent(std::shared_ptr<const RobotModel> model, const PostureCost& cost,
                                     const Eigen::VectorXd& q0, double kd, const DescentTiming& timing) {
    if (!model) throw std::invalid_argument("calibrate_descent needs a model");
    check_configuration(*model, q0, "q0");
    validation::positive("calibrate_descent kd", kd, "Nm s/rad");
    timing.validate();
    SelfMotionPath path(model, q0);
    DescentCalibration result;
    Eigen::VectorXd q = q0, next;
    Eigen::VectorXd t = path.tangent(q, Eigen::VectorXd::Ones(model->dof()));
    double c = cost(q);
    // Descend by steps of h along the tangent; where neither direction decreases c, quarter h. The
    // path is kept as (arc length from q0, c) for the descent time below.
    std::vector<std::pair<double, double>> profile{{0.0, c}};
    int steps = 0;
    double position = 0.0;  // signed arc length from q0 along t
    for (double h = timing.search_step; h > 1e-5 && steps < timing.max_search_steps;) {
        bool moved = false;
        for (double sign : {1.0, -1.0}) {
            if (!path.move(q, t, sign * h, next)) {
                result.at_joint_limit = true;
                continue;
            }
            const double c_next = cost(next);
            if (c_next < c) {
                position += sign * (next - q).norm();
                t = path.tangent(next, sign * t);
                if (sign < 0.0) t = -t;  // keep t's orientation along the path
                q = next;
                c = c_next;
                profile.emplace_back(position, c);
                moved = true;
                ++steps;
                break;
            }
        }
        if (!moved) h *= 0.25;
    }
    if (steps >= timing.max_search_steps) {
        throw std::invalid_argument("calibrate_descent: no local minimum of the cost within " +
                                    std::to_string(timing.max_search_steps) + " search steps along the self-motion");
    }
    result.q_optimum = q;
    result.distance = std::abs(position);
    Eigen::VectorXd plus, minus;
    const double p = timing.probe_step;
    if (path.move(q, t, p, plus) && path.move(q, t, -p, minus)) {
        // Three-point second derivative on the (slightly uneven) arc lengths s- < 0 < s+.
        const double sp = (plus - q).norm(), sm = -(minus - q).norm();
        result.curvature = 2.0 * ((cost(plus) - c) / sp - (cost(minus) - c) / sm) / (sp - sm);
        result.at_joint_limit = false;
    } else {
        result.at_joint_limit = true;
    }
    if (result.distance >= 2.0 * timing.search_step) {
        // Time of the first-order descent s' = -(kp/kd) dc/ds from q0 over (1 - 1/e) of the distance:
        // (kd/kp) T1 with T1 = integral of ds / |dc/ds| (secant slopes of the path). kp sets it to tau.
        const double reach = (1.0 - std::exp(-1.0)) * result.distance, direction = position > 0.0 ? 1.0 : -1.0;
        double unit_time = 0.0;
        for (std::size_t i = 1; i < profile.size(); ++i) {
            const double from = direction * profile[i - 1].first, to = direction * profile[i].first;
            if (from >= reach || to <= from) break;  // reached, or the search turned back near q*
            const double slope = (profile[i - 1].second - profile[i].second) / (to - from);
            unit_time += (std::min(to, reach) - from) / slope;
        }
        result.from_start = true;
        result.kp = kd * unit_time / timing.time_constant;
    } else if (result.curvature > 0.0 && std::isfinite(result.curvature)) {
        result.kp = kd / (timing.time_constant * result.curvature);  // near q*: tau = kd / (kp kappa)
    } else {
        throw std::invalid_argument("calibrate_descent: q0 is within " + std::to_string(2.0 * timing.search_step) +
                                    " rad of the optimum and the cost has no curvature > 0 there (curvature " +
                                    std::to_string(result.curvature) + ")");
    }
    if (!(result.kp > 0.0 && std::isfinite(result.kp))) {
        throw std::invalid_argument("calibrate_descent: no finite kp > 0 (got " + std::to_string(result.kp) + ")");
    }
    return result;
}

DescentCalibration calibrate_descent(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                     const Eigen::VectorXd& q0, double kd, const DescentTiming& timing) {
    if (!model) throw std::invalid_argument("calibrate_descent needs a model");
    auto data = std::make_shared<Data>(model);
    const RobotModel& m = *model;
    return calibrate_descent(
        model, [&, data](const Eigen::VectorXd& q) { return measure.value(m, *data, q); }, q0, kd, timing);
}

DescentCalibration calibrate_elbow_descent(std::shared_ptr<const RobotModel> model, const Eigen::VectorXd& q0,
                                           int elbow_joint, double kd, const DescentTiming& timing) {
    if (!model) throw std::invalid_argument("calibrate_elbow_descent needs a model");
    const int elbow = elbow_joint < 0 ? model->dof() / 2 : elbow_joint;
    if (elbow_joint < -1 || elbow >= model->dof()) {
        validation::fail("calibrate_elbow_descent elbow_joint",
                         "-1 (the middle joint) or in [0, " + std::to_string(model->dof()) + ")",
                         std::to_string(elbow_joint));
    }
    auto data = std::make_shared<Data>(model);
    const RobotModel& m = *model;
    return calibrate_descent(
        model,
        [&, data, elbow](const Eigen::VectorXd& q) {
            compute_kinematics(m, *data, q);
            return -data->body_frames[m.coordinate_chain_joint[elbow]].p.z();
        },
        q0, kd, timing);
}

}  // namespace natmotion
