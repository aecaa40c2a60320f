// Analytic derivatives against high-accuracy central differences on random LWR 4+ configurations.
#include "check.hpp"
#include "fixtures.hpp"

#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

using namespace natmotion;

namespace {

double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - b).norm() / std::max(b.norm(), 1e-300);
}

}  // namespace

TEST_CASE("dA/dq and dJ/dq match central differences of KDL's A and J") {
    auto model = fixtures::lwr();
    Data data(model), probe(model);
    std::mt19937 rng(1);
    for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        compute_derivatives(*model, data, q);
        for (int k = 0; k < model->dof(); ++k) {
            const double h = 1e-4;
            Eigen::VectorXd qp = q, qm = q;
            qp[k] += h;
            qm[k] -= h;
            compute_mass_matrix(*model, probe, qp);
            Eigen::MatrixXd ap = probe.mass_matrix;
            compute_mass_matrix(*model, probe, qm);
            const Eigen::MatrixXd fd_a = (ap - probe.mass_matrix) / (2 * h);
            CHECK((data.dmass_dq[k] - fd_a).norm() <= 1e-6 * (1.0 + fd_a.norm()));
            compute_kinematics(*model, probe, qp);
            Matrix6Xd jp = probe.jacobian;
            compute_kinematics(*model, probe, qm);
            const Matrix6Xd fd_j = (jp - probe.jacobian) / (2 * h);
            CHECK((data.djacobian_dq[k] - fd_j).norm() <= 1e-6 * (1.0 + fd_j.norm()));
        }
    }
}

TEST_CASE("own kinematics pass: J equals KDL's ChainJntToJacSolver, dJ/dt qd equals KDL's ChainJntToJacDotSolver") {
    auto model = fixtures::lwr();
    Data data(model);
    KDL::ChainJntToJacSolver jacobian_solver(model->chain);
    KDL::ChainJntToJacDotSolver jacobian_dot_solver(model->chain);
    KDL::Jacobian reference(model->dof());
    KDL::JntArrayVel qvel(model->dof());
    KDL::Twist reference_jdot;
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> speed(-2.0, 2.0);
    double worst_j = 0.0, worst_jdot = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        Eigen::VectorXd qd(model->dof());
        for (int i = 0; i < model->dof(); ++i) qd[i] = speed(rng);
        compute_kinematics(*model, data, q);
        compute_jacobian_dot_qdot(*model, data, qd);
        qvel.q.data = q;
        qvel.qdot.data = qd;
        jacobian_solver.JntToJac(qvel.q, reference);
        jacobian_dot_solver.JntToJacDot(qvel, reference_jdot);
        worst_j = std::max(worst_j, (data.jacobian - reference.data).cwiseAbs().maxCoeff());
        Eigen::Matrix<double, 6, 1> r;
        r << reference_jdot.vel.x(), reference_jdot.vel.y(), reference_jdot.vel.z(), reference_jdot.rot.x(),
            reference_jdot.rot.y(), reference_jdot.rot.z();
        worst_jdot = std::max(worst_jdot, (data.jdot_qdot - r).cwiseAbs().maxCoeff() / (1.0 + r.norm()));
    }
    std::printf("  worst |J - J_kdl| %.2e, worst relative |Jdot qd - KDL| %.2e\n", worst_j, worst_jdot);
    CHECK(worst_j < 1e-12);
    CHECK(worst_jdot < 1e-10);
}

TEST_CASE("composite-rigid-body A and its hand-made inverse equal KDL's JntToMass and A^-1") {
    auto model = fixtures::lwr();
    Data data(model);
    std::mt19937 rng(5);
    double worst_a = 0.0, worst_inverse = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        compute_mass_matrix(*model, data, q);
        data.kdl_q.data = q;
        data.dynamics_solver.JntToMass(data.kdl_q, data.kdl_mass);
        worst_a = std::max(worst_a, (data.mass_matrix - data.kdl_mass.data).norm() / data.kdl_mass.data.norm());
        const Eigen::MatrixXd identity = data.mass_inverse * data.kdl_mass.data;
        worst_inverse = std::max(worst_inverse, (identity - Eigen::MatrixXd::Identity(7, 7)).norm());
    }
    std::printf("  worst relative |A - A_kdl| %.2e, worst |A^-1 A_kdl - I| %.2e\n", worst_a, worst_inverse);
    CHECK(worst_a < 1e-12);
    CHECK(worst_inverse < 1e-9);
}

TEST_CASE("every measure's gradient matches a sixth-order central difference to 1e-6 relative") {
    auto model = fixtures::lwr();
    Data data(model);
    auto friction = std::make_shared<AtanFriction>(model->dof(), 1.5, 10.0);
    const std::vector<MeasureTerm> terms = fixtures::every_kind();
    CHECK(fixtures::covers_every_kind(terms));
    std::mt19937 rng(2);
    for (const MeasureTerm& term : terms) {
        const Measure measure(*model, {term}, friction);
        double worst = 0.0;
        for (int trial = 0; trial < 20; ++trial) {
            const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
            Eigen::VectorXd gradient(model->dof());
            measure.value_and_gradient(*model, data, q, gradient);
            const Eigen::VectorXd fd = fixtures::central_difference(
                [&](const Eigen::VectorXd& x) { return measure.value(*model, data, x); }, q, 1e-3);
            worst = std::max(worst, relative_error(gradient, fd));
        }
        std::printf("  %-28s worst relative error %.2e\n", term.name().c_str(), worst);
        CHECK(worst < 1e-6);
    }
}

TEST_CASE("combined normalised measure: gradient is the weighted sum of the term gradients") {
    auto model = fixtures::lwr();
    Data data(model);
    auto friction = std::make_shared<AtanFriction>(model->dof());
    std::mt19937 rng(3);
    const Eigen::VectorXd q0 = fixtures::random_configuration(*model, rng);
    Measure combined(*model, {MeasureTerm::mass(0.5), MeasureTerm::friction_force(0.05, 0.5)}, friction);
    combined.normalize_at(*model, data, q0);
    double terms[2];
    const double c0 = combined.value(*model, data, q0, terms);
    CHECK_NEAR(c0, 0.5 * (-1.0) + 0.5 * 1.0, 1e-12);
    const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
    Eigen::VectorXd g(model->dof());
    combined.value_and_gradient(*model, data, q, g);
    const Eigen::VectorXd fd = fixtures::central_difference(
        [&](const Eigen::VectorXd& x) { return combined.value(*model, data, x); }, q, 1e-3);
    CHECK(relative_error(g, fd) < 1e-6);
}

TEST_MAIN()
