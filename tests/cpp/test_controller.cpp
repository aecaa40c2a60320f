// The null-space controller (21)-(22), its strategies and the simulation, on the LWR 4+.
#include "check.hpp"
#include "fixtures.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

using namespace natmotion;

namespace {

std::shared_ptr<ActiveStrategy> mass_friction_strategy(const std::shared_ptr<const RobotModel>& model,
                                                       const Eigen::VectorXd& q0,
                                                       GradientTiming timing = GradientTiming::zero_order_hold) {
    Data data(model);
    Measure measure(
        *model, {MeasureTerm::mass(0.5), MeasureTerm::friction_force(0.05, 0.5), MeasureTerm::joint_limits(0.1, 1.0)},
        std::make_shared<AtanFriction>(model->dof()));
    measure.normalize_at(*model, data, q0);
    return std::make_shared<ActiveStrategy>(model, measure, SentisGains{}, timing);
}

Eigen::VectorXd random_velocity(int n, std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
}

//! A third task for the generic recursion: a 1-D joint PD that holds joint `joint` at `target`.
class JointHoldTask : public Task {
public:
    JointHoldTask(int dof, int joint, double target) : dof_(dof), joint_(joint), target_(target) {}
    int dimension() const override { return 1; }
    void jacobian(const Data&, const Eigen::Ref<const Eigen::VectorXd>&,
                  Eigen::Ref<Eigen::MatrixXd> j) noexcept override {
        j.setZero();
        j(0, joint_) = 1.0;
    }
    void force(const TaskContext& c, Eigen::Ref<Eigen::VectorXd> f) noexcept override {
        f[0] = c.lambda(0, 0) * (100.0 * (target_ - c.q[joint_]) - 20.0 * c.qd[joint_]);
    }
    std::string name() const override { return "joint_hold"; }

private:
    int dof_, joint_;
    double target_;
};

}  // namespace

TEST_CASE("null-space torques produce no tool acceleration: J A^-1 N^T F = 0 and J_bar^T N^T F = 0") {
    auto model = fixtures::lwr();
    std::mt19937 rng(11);
    Data data(model);
    double worst = 0.0, worst_condition = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        const Eigen::VectorXd qd = random_velocity(model->dof(), rng, 1.0);
        auto controller = NullSpaceController::two_task(model, mass_friction_strategy(model, q));
        controller->begin_step(q, qd);
        controller->compute(data, q, qd);
        // Compare with the tool acceleration the same force would give unprojected, J A^-1 F. The
        // identity is as exact as the inverse of the 6 x 6 Lambda^-1: allow 1e-14 times its condition.
        const Eigen::MatrixXd lambda_inv = data.jacobian * data.mass_inverse * data.jacobian.transpose();
        const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lambda_inv).eigenvalues();
        const double tolerance = 1e-14 * eig.maxCoeff() / eig.minCoeff() + 1e-12;
        const auto* posture_task = dynamic_cast<const PostureTask*>(controller->tasks()[1].get());
        const Eigen::VectorXd force = posture_task->posture_force() + data.bias_torque;
        const Eigen::VectorXd& posture = controller->task_torque(1);
        const Eigen::Matrix<double, 6, 1> tool_acceleration = data.jacobian * (data.mass_inverse * posture);
        const Eigen::Matrix<double, 6, 1> unprojected = data.jacobian * (data.mass_inverse * force);
        const double ratio = tool_acceleration.norm() / unprojected.norm();
        worst = std::max(worst, ratio);
        worst_condition = std::max(worst_condition, eig.maxCoeff() / eig.minCoeff());
        CHECK(ratio < tolerance);
        // J_bar^T N^T F = 0 for every F, i.e. N A^-1 J^T = 0.
        CHECK((controller->nullspace_after(0) * data.mass_inverse * data.jacobian.transpose()).norm() <
              tolerance * (data.mass_inverse * data.jacobian.transpose()).norm());
        CHECK(posture.norm() > 0.0);
    }
    std::printf("  worst |J A^-1 N^T F| / |J A^-1 F| = %.2e (largest condition of Lambda^-1: %.1e)\n", worst,
                worst_condition);
}

TEST_CASE("under (22) the tool is a free body: xdd = Lambda^-1 w for a wrench w at the tool") {
    auto model = fixtures::lwr();
    std::mt19937 rng(12);
    Data data(model), reference(model);
    double worst = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        const Eigen::VectorXd qd = random_velocity(model->dof(), rng, 1.0);
        Eigen::Matrix<double, 6, 1> wrench;
        wrench << random_velocity(6, rng, 10.0);
        auto controller = NullSpaceController::two_task(model, mass_friction_strategy(model, q));
        controller->begin_step(q, qd);
        controller->compute(data, q, qd);
        // Plant: A qdd + b + g = Gamma + J^T w, with b + g from an independent RNE call.
        compute_bias_torque(*model, reference, q, qd);
        compute_operational_space(*model, reference, q);
        const Eigen::VectorXd qdd = reference.mass_matrix.llt().solve(controller->torque() - reference.bias_torque +
                                                                      reference.jacobian.transpose() * wrench);
        compute_jacobian_dot_qdot(*model, reference, qd);
        const Eigen::Matrix<double, 6, 1> xdd = reference.jacobian * qdd + reference.jdot_qdot;
        const Eigen::Matrix<double, 6, 1> expected = reference.lambda_inv * wrench;
        worst = std::max(worst, (xdd - expected).norm() / expected.norm());
    }
    std::printf("  worst relative |xdd - Lambda^-1 w| = %.2e\n", worst);
    CHECK(worst < 1e-8);
}

TEST_CASE("simulated self-motion: the tool twist stays at numerical zero while the posture moves") {
    auto model = fixtures::lwr();
    std::mt19937 rng(13);
    Data data(model);
    for (int trial = 0; trial < 3; ++trial) {
        const Eigen::VectorXd q0 = fixtures::random_configuration(*model, rng, 0.5);
        auto controller = NullSpaceController::two_task(model, mass_friction_strategy(model, q0));
        Simulation simulation(model, controller);
        simulation.reset(q0, Eigen::VectorXd::Zero(model->dof()));
        compute_kinematics(*model, data, q0);
        const KDL::Frame start = data.tool_pose;
        double max_twist = 0.0, max_drift = 0.0, max_rotation = 0.0, moved = 0.0;
        for (int k = 0; k < 2000; ++k) {  // 2 s, no projection: the controller alone holds the tool
            simulation.step();
            compute_kinematics(*model, data, simulation.q());
            max_twist = std::max(max_twist, (data.jacobian * simulation.qd()).norm());
            const Eigen::Matrix<double, 6, 1> drift = pose_error(start, data.tool_pose);
            max_drift = std::max(max_drift, drift.head<3>().norm());
            max_rotation = std::max(max_rotation, drift.tail<3>().norm());
            moved = std::max(moved, (simulation.q() - q0).norm());
        }
        std::printf("  trial %d: posture moved %.3f rad, max tool twist %.2e, drift %.2e m / %.2e rad over 2 s\n",
                    trial, moved, max_twist, max_drift, max_rotation);
        CHECK(moved > 1e-3);
        CHECK(max_twist < 1e-6);
        CHECK(max_drift < 1e-6);
        CHECK(max_rotation < 1e-6);
    }
}

TEST_CASE("a third task slots into the recursion (21) without touching the controller") {
    auto model = fixtures::lwr();
    std::mt19937 rng(14);
    Data data(model);
    const int n = model->dof();
    const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
    const Eigen::VectorXd qd = random_velocity(n, rng, 0.5);
    {
        // Three tasks with room for each: hold joint 0, hold joint 2, optimize the rest.
        NullSpaceController controller(model, {std::make_shared<JointHoldTask>(n, 0, q[0] + 0.1),
                                               std::make_shared<JointHoldTask>(n, 2, q[2] - 0.1),
                                               std::make_shared<PostureTask>(n, mass_friction_strategy(model, q))});
        controller.begin_step(q, qd);
        controller.compute(data, q, qd);
        const Eigen::VectorXd a2 = data.mass_inverse * controller.task_torque(1);
        const Eigen::VectorXd a3 = data.mass_inverse * controller.task_torque(2);
        const Eigen::RowVectorXd j1 = Eigen::RowVectorXd::Unit(n, 0);
        const Eigen::RowVectorXd j21 = Eigen::RowVectorXd::Unit(n, 2) * controller.nullspace_after(0);
        CHECK(a2.norm() > 1e-3 && a3.norm() > 1e-3);
        CHECK(std::abs(j1.dot(a2)) < 1e-12 * a2.norm());   // task 2 leaves task 1 alone
        CHECK(std::abs(j1.dot(a3)) < 1e-12 * a3.norm());   // task 3 leaves task 1 alone
        CHECK(std::abs(j21.dot(a3)) < 1e-12 * a3.norm());  // and task 2
        CHECK((controller.torque() - controller.task_torque(0) - controller.task_torque(1) - controller.task_torque(2))
                  .norm() < 1e-12 * controller.torque().norm());
    }
    {
        // Tool (6) + joint hold (1) use all 7 joints: nothing is left for the posture.
        NullSpaceController controller(model,
                                       {std::make_shared<ToolTask>(), std::make_shared<JointHoldTask>(n, 0, q[0] + 0.1),
                                        std::make_shared<PostureTask>(n, mass_friction_strategy(model, q))});
        controller.begin_step(q, qd);
        controller.compute(data, q, qd);
        const Eigen::VectorXd a2 = data.mass_inverse * controller.task_torque(1);
        const Eigen::VectorXd a3 = data.mass_inverse * controller.task_torque(2);
        CHECK(a2.norm() > 1e-3);
        CHECK((data.jacobian * a2).norm() < 1e-10 * a2.norm());
        CHECK(a3.norm() < 1e-8 * a2.norm());
    }
}

TEST_CASE("a last PostureTask: its torque without N_prec formed, and N_prec formed when asked, equal the eager path") {
    // compute() skips N_prec of a last PostureTask (N_prec^T F = F - sum_l J_l^T J_bar_l^T F) and nullspace_after()
    // forms it when asked; a subclass of PostureTask takes the eager path (N_prec formed in compute()), the reference.
    struct EagerPostureTask : PostureTask {
        using PostureTask::PostureTask;
    };
    auto model = fixtures::lwr();
    std::mt19937 rng(15);
    Data data(model), eager_data(model);
    const int n = model->dof();
    const Eigen::VectorXd q_normalize = fixtures::random_configuration(*model, rng);
    // Tool + posture (the paper's); two joint holds + posture; tool + a joint hold + posture (no room left).
    for (int layout = 0; layout < 3; ++layout) {
        std::vector<std::shared_ptr<Task>> upper;
        if (layout != 1) upper.push_back(std::make_shared<ToolTask>());
        if (layout >= 1) upper.push_back(std::make_shared<JointHoldTask>(n, 0, 0.1));
        if (layout == 1) upper.push_back(std::make_shared<JointHoldTask>(n, 2, -0.1));
        auto posture = std::make_shared<PostureTask>(n, mass_friction_strategy(model, q_normalize));
        auto eager_posture = std::make_shared<EagerPostureTask>(n, mass_friction_strategy(model, q_normalize));
        std::vector<std::shared_ptr<Task>> tasks = upper, eager_tasks = upper;
        tasks.push_back(posture);
        eager_tasks.push_back(eager_posture);
        NullSpaceController controller(model, tasks), eager(model, eager_tasks);
        // Exactly [ToolTask, PostureTask] compensates b + g; a subclass might not.
        CHECK(controller.compensates_bias() == (layout == 0));
        CHECK(!eager.compensates_bias());
        const int last = static_cast<int>(tasks.size()) - 1;
        for (int trial = 0; trial < 3; ++trial) {  // in a row: a stale N_prec would show
            const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
            const Eigen::VectorXd qd = random_velocity(n, rng, 0.5);
            controller.begin_step(q, qd);
            controller.compute(data, q, qd);
            eager.begin_step(q, qd);
            eager.compute(eager_data, q, qd);
            // RealtimeStep's projection asks for the tool level's inverse at another q (twice: a projection
            // iterates) before N_prec is read; the inverse is that of the new q.
            for (int moves = 0; moves < (trial >= 1 ? 2 : 0); ++moves) {
                const Eigen::VectorXd q_moved = fixtures::random_configuration(*model, rng);
                const Eigen::MatrixXd* moved = controller.compute_tool_inverse(data, q_moved);
                const Eigen::MatrixXd* eager_moved = eager.compute_tool_inverse(eager_data, q_moved);
                CHECK((moved != nullptr) == (layout != 1) && (eager_moved != nullptr) == (layout != 1));
                if (moved && eager_moved) CHECK((*moved - *eager_moved).norm() == 0.0);
            }
            if (trial == 1) {  // and back to compute()'s q: the cached level must be recomputed, not the kept one
                const Eigen::MatrixXd* back = controller.compute_tool_inverse(data, q);
                const Eigen::MatrixXd* eager_back = eager.compute_tool_inverse(eager_data, q);
                if (back && eager_back) CHECK((*back - *eager_back).norm() == 0.0);
            }
            const double force = (eager_posture->posture_force() + eager_data.bias_torque).norm();
            if (layout != 2) CHECK(eager.task_torque(last).norm() > 1e-3 * force);
            CHECK((controller.task_torque(last) - eager.task_torque(last)).norm() < 1e-13 * force);
            CHECK((controller.torque() - eager.torque()).norm() < 1e-13 * (force + eager.torque().norm()));
            for (int k = 0; k <= last; ++k)
                CHECK((controller.nullspace_after(k) - eager.nullspace_after(k)).norm() == 0.0);
        }
    }
}

TEST_CASE("strategies: fixed posture pulls towards q*, damped only damps, elbow_up raises the elbow") {
    auto model = fixtures::lwr();
    std::mt19937 rng(15);
    Data data(model);
    const int n = model->dof();
    const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
    compute_mass_matrix(*model, data, q);
    Eigen::VectorXd f(n);

    FixedPostureStrategy fixed(q + Eigen::VectorXd::Constant(n, 0.1));
    fixed.posture_force(data, q, Eigen::VectorXd::Zero(n), f);
    CHECK((f - Eigen::VectorXd::Constant(n, 10.0)).norm() < 1e-12);  // K (q* - q) with K = 100 Nm/rad
    const Eigen::VectorXd qd = random_velocity(n, rng, 1.0);
    fixed.posture_force(data, q + Eigen::VectorXd::Constant(n, 0.1), qd, f);
    for (int i = 0; i < n; ++i) CHECK_NEAR(f[i], -2.0 * 0.1 * std::sqrt(100.0 * data.mass_matrix(i, i)) * qd[i], 1e-12);

    DampedStrategy damped;
    damped.posture_force(data, q, qd, f);
    CHECK(f.dot(qd) < 0.0);  // dissipative
    damped.posture_force(data, q, Eigen::VectorXd::Zero(n), f);
    CHECK(f.norm() == 0.0);

    ElbowUpStrategy elbow(model);
    elbow.posture_force(data, q, Eigen::VectorXd::Zero(n), f);
    const double height = elbow.elbow_height();
    // A small step along F_p (a descent direction of -z_elbow at rest) raises the elbow.
    elbow.posture_force(data, q + 1e-4 * f.normalized(), Eigen::VectorXd::Zero(n), f);
    CHECK(elbow.elbow_height() > height);
    // Elbow height equals the z of the link frame after joint A3 (segment 3), computed by hand.
    KDL::Frame frame = KDL::Frame::Identity();
    for (int k = 0; k <= 3; ++k) frame = frame * model->chain.getSegment(k).pose(q[k]);
    elbow.posture_force(data, q, Eigen::VectorXd::Zero(n), f);
    CHECK_NEAR(elbow.elbow_height(), frame.p.z(), 1e-12);
}

TEST_CASE("Sentis saturation (20): |w_des| <= w_max and F_p = -kd (qd - v w_des)") {
    const SentisGains gains;
    Eigen::VectorXd gradient(3), qd = Eigen::VectorXd::Zero(3), f(3);
    gradient << 10.0, -20.0, 5.0;  // w_des = -(50/10) grad, |w_des| = 114.6 > 10: saturated
    sentis_force(gains, gradient, qd, f);
    CHECK_NEAR((f / gains.kd).norm(), gains.w_max, 1e-12);
    CHECK(f.dot(gradient) < 0.0);
    gradient *= 1e-3;  // |w_des| = 0.1146: not saturated
    sentis_force(gains, gradient, qd, f);
    CHECK((f + gains.kp * gradient).norm() < 1e-15);
}

TEST_CASE("a controller of another model: the plant moves by its own A and b + g under the controller's torque") {
    // The controller's model has every link 20 % heavier than the plant's (a payload estimate off, say).
    auto plant = fixtures::lwr();
    std::ifstream file(fixtures::lwr_path());
    std::ostringstream text;
    text << file.rdbuf();
    std::string urdf = text.str();
    const std::string key = "<mass value=\"";
    for (std::size_t at = urdf.find(key); at != std::string::npos; at = urdf.find(key, at + 1)) {
        const std::size_t begin = at + key.size(), end = urdf.find('"', begin);
        urdf.replace(begin, end - begin, std::to_string(1.2 * std::stod(urdf.substr(begin, end - begin))));
    }
    auto estimate = load_urdf_string(urdf);
    const int n = plant->dof();
    const Eigen::VectorXd target = Eigen::VectorXd::Constant(n, 0.2);
    auto controller = NullSpaceController::two_task(estimate, std::make_shared<FixedPostureStrategy>(target));
    auto reference = NullSpaceController::two_task(estimate, std::make_shared<FixedPostureStrategy>(target));
    Simulation simulation(plant, controller);
    Data plant_data(plant), estimate_data(estimate);
    std::mt19937 rng(21);
    double worst = 0.0, difference = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*plant, rng);
        const Eigen::VectorXd qd = random_velocity(n, rng, 0.5);
        Eigen::VectorXd x(2 * n), dxdt(2 * n);
        x << q, qd;
        simulation(x, dxdt, 0.0);
        reference->compute(estimate_data, q, qd);  // the controller's torque from its own model
        compute_mass_matrix(*plant, plant_data, q);
        compute_bias_torque(*plant, plant_data, q, qd);
        const Eigen::VectorXd expected =
            plant_data.mass_matrix.llt().solve(reference->torque() - plant_data.bias_torque);
        worst = std::max(worst, (dxdt.tail(n) - expected).norm() / expected.norm());
        // The same torque on the estimate's own dynamics accelerates differently: the test can tell them apart.
        compute_mass_matrix(*estimate, estimate_data, q);
        const Eigen::VectorXd on_estimate =
            estimate_data.mass_matrix.llt().solve(reference->torque() - estimate_data.bias_torque);
        difference = std::max(difference, (on_estimate - expected).norm() / expected.norm());
    }
    std::printf("  worst relative |qdd - A_plant^-1 (tau - b - g)_plant| = %.2e (the estimate's own: %.2e off)\n",
                worst, difference);
    CHECK(worst < 1e-10);
    CHECK(difference > 1e-3);
}

TEST_MAIN()
