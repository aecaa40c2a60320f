// add_contracted_derivatives (the prefix-sum contraction that never forms dA/dq_k and dJ/dq_k)
// against the explicit contraction of compute_derivatives' matrices, and against central differences
// of the linear function c(q) = <A(q), G_A> + <J(q), G_J>, whose gradient it is exactly.
#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

// Tilted axes, a prismatic joint (S = [axis; 0]) between revolute ones, off-axis inertias.
const char* kPrismaticArm = R"(<?xml version="1.0"?>
<robot name="prismatic_arm">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.02 0.01 0.08" rpy="0.2 0.1 0"/><mass value="2.5"/>
    <inertia ixx="0.03" iyy="0.025" izz="0.02" ixy="0.001" ixz="0" iyz="0.002"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.1 0 0.03"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="-0.001" iyz="0"/></inertial></link>
  <link name="c"><inertial><origin xyz="0 0.03 0.02" rpy="0 0.3 -0.2"/><mass value="0.7"/>
    <inertia ixx="0.003" iyy="0.002" izz="0.004" ixy="0.0003" ixz="0" iyz="0.0001"/></inertial></link>
  <link name="d"><inertial><origin xyz="0.01 0 0.05"/><mass value="0.4"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0.2" rpy="0.4 0 0.1"/>
    <axis xyz="0.6 0 0.8"/><limit lower="-0.3" upper="0.3" effort="50" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.25 0 0" rpy="0 0.5 0"/>
    <axis xyz="0 0.8 -0.6"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j4" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0.05 0.15" rpy="-0.7 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
</robot>
)";

Eigen::MatrixXd random_matrix(int rows, int cols, std::mt19937& rng) {
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::MatrixXd m(rows, cols);
    for (int c = 0; c < cols; ++c) {
        for (int r = 0; r < rows; ++r) m(r, c) = normal(rng);
    }
    return m;
}

//! Norm-wise relative differences |g - g_ref| / |g_ref|, the worst over the poses. Not per coordinate:
//! a coordinate whose exact value is zero (the LWR's last joint turns a body symmetric about its axis,
//! with the tool on that axis) comes out at rounding level, ~1e-17, differently in the two.
struct Worst {
    double euclidean = 0.0;  //!< in the 2-norm
    double largest = 0.0;    //!< in the max norm: the largest coordinate difference over the largest |g_ref_k|
};

//! Both contractions at q for adjoints g_a, g_j; the gradient starts at `start` (the function adds).
void compare(const RobotModel& model, Data& data, Data& reference, const Eigen::VectorXd& q, const Eigen::MatrixXd& g_a,
             const Eigen::MatrixXd& g_j, Worst& worst) {
    const int n = model.dof();
    const Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd g = start;
    add_contracted_derivatives(model, data, q, g_a, g_j, g);
    compute_derivatives(model, reference, q);
    Eigen::VectorXd g_ref(n);
    for (int k = 0; k < n; ++k) {
        g_ref[k] = reference.dmass_dq[k].cwiseProduct(g_a).sum() + reference.djacobian_dq[k].cwiseProduct(g_j).sum();
    }
    const Eigen::VectorXd difference = g - start - g_ref;
    const double euclidean = difference.norm() / std::max(g_ref.norm(), 1e-300);
    const double largest = difference.lpNorm<Eigen::Infinity>() / std::max(g_ref.lpNorm<Eigen::Infinity>(), 1e-300);
    worst.euclidean = std::max(worst.euclidean, std::isfinite(euclidean) ? euclidean : INFINITY);
    worst.largest = std::max(worst.largest, std::isfinite(largest) ? largest : INFINITY);
}

//! `trials` random poses and adjoints (general, not symmetric) on one model; q from draw_q.
template <class DrawQ>
Worst compare_on(const std::shared_ptr<const RobotModel>& model, int trials, unsigned seed, DrawQ&& draw_q) {
    Data data(model), reference(model);
    std::mt19937 rng(seed);
    const int n = model->dof();
    Worst worst;
    for (int trial = 0; trial < trials; ++trial) {
        const Eigen::VectorXd q = draw_q(*model, rng);
        const Eigen::MatrixXd g_a = random_matrix(n, n, rng);
        const Eigen::MatrixXd g_j = random_matrix(6, n, rng);
        compare(*model, data, reference, q, g_a, g_j, worst);
    }
    return worst;
}

Eigen::VectorXd within_limits(const RobotModel& model, std::mt19937& rng) {
    return fixtures::random_configuration(model, rng, 0.0);
}

}  // namespace

TEST_CASE("contracted derivatives equal the explicit contraction on 200 random LWR 4+ poses") {
    const Worst w = compare_on(fixtures::lwr(), 200, 11, within_limits);
    std::printf("  LWR 4+: worst |g - g_ref|/|g_ref| %.1e (2-norm), %.1e (max norm)\n", w.euclidean, w.largest);
    CHECK(w.euclidean < 1e-12);
    CHECK(w.largest < 1e-12);
}

TEST_CASE("contracted derivatives at the stretched LWR 4+ (q = 0, aligned axes) and near it") {
    auto model = fixtures::lwr();
    std::mt19937 rng(12);
    const Eigen::VectorXd direction = fixtures::random_configuration(*model, rng, 0.0);
    int call = 0;
    const Worst w = compare_on(model, 4, 13, [&](const RobotModel&, std::mt19937&) {
        const double t[] = {0.0, 1e-8, 1e-4, 1e-2};
        return Eigen::VectorXd(t[call++] * direction);
    });
    std::printf("  LWR 4+ stretched: worst |g - g_ref|/|g_ref| %.1e (2-norm), %.1e (max norm)\n", w.euclidean,
                w.largest);
    CHECK(w.euclidean < 1e-12);
    CHECK(w.largest < 1e-12);
}

TEST_CASE("contracted derivatives with a prismatic joint and tilted axes") {
    const Worst w = compare_on(load_urdf_string(kPrismaticArm), 100, 14, within_limits);
    std::printf("  prismatic arm: worst |g - g_ref|/|g_ref| %.1e (2-norm), %.1e (max norm)\n", w.euclidean, w.largest);
    CHECK(w.euclidean < 1e-12);
    CHECK(w.largest < 1e-12);
}

TEST_CASE("contracted derivatives on the LWR 4+ with a coupled mimic follower (explicit fallback)") {
    auto model = fixtures::lwr_with_mimic();
    CHECK(model->coupled);
    const Worst w = compare_on(model, 100, 15, within_limits);
    std::printf("  LWR 4+ with mimic: worst |g - g_ref|/|g_ref| %.1e (2-norm), %.1e (max norm)\n", w.euclidean,
                w.largest);
    CHECK(w.euclidean < 1e-12);
    CHECK(w.largest < 1e-12);
}

TEST_CASE("contracted derivatives are the gradient of <A(q), G_A> + <J(q), G_J> (central differences)") {
    const std::pair<const char*, std::shared_ptr<const RobotModel>> models[] = {
        {"LWR 4+", fixtures::lwr()},
        {"prismatic arm", load_urdf_string(kPrismaticArm)},
        {"LWR 4+ with mimic", fixtures::lwr_with_mimic()}};
    for (const auto& [name, model] : models) {
        Data data(model), probe(model);
        std::mt19937 rng(16);
        const int n = model->dof();
        double worst = 0.0;
        for (int trial = 0; trial < 10; ++trial) {
            const Eigen::VectorXd q = fixtures::random_configuration(*model, rng, 0.05);
            const Eigen::MatrixXd g_a = random_matrix(n, n, rng);
            const Eigen::MatrixXd g_j = random_matrix(6, n, rng);
            auto c = [&](const Eigen::VectorXd& x) {
                compute_mass_matrix(*model, probe, x);
                return probe.mass_matrix.cwiseProduct(g_a).sum() +
                       Eigen::MatrixXd(probe.jacobian).cwiseProduct(g_j).sum();
            };
            const Eigen::VectorXd fd = fixtures::central_difference(c, q, 1e-3);
            Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
            add_contracted_derivatives(*model, data, q, g_a, g_j, g);
            worst = std::max(worst, (g - fd).norm() / std::max(fd.norm(), 1e-300));
        }
        std::printf("  %s: worst |g - central difference|/|g| %.1e\n", name, worst);
        CHECK(worst < 1e-8);
    }
}

TEST_CASE("contracted derivatives recompute the mass matrix when data holds another pose") {
    auto model = fixtures::lwr();
    Data data(model), reference(model);
    std::mt19937 rng(17);
    const Eigen::VectorXd other = fixtures::random_configuration(*model, rng);
    const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
    compute_mass_matrix(*model, data, other);  // composites and axes of `other` in data
    Worst w;
    compare(*model, data, reference, q, random_matrix(7, 7, rng), random_matrix(6, 7, rng), w);
    CHECK(w.euclidean < 1e-12);
    CHECK(((data.mass_q - q).norm() == 0.0));
}

TEST_MAIN()
