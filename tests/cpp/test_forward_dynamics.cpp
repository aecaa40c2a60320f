// compute_forward_dynamics (articulated-body algorithm) against KDL: qdd = A^-1 (tau - b - g) with A
// from KDL's ChainDynParam::JntToMass and b + g from KDL's recursive Newton-Euler, to 1e-10 relative,
// over random states of several robots (the LWR 4+, the planar 2R arm of test_planar.cpp and a
// general arm with tilted, negative and prismatic axes and off-axis inertias); and the identity
// RNE(q, qd, ABA(q, qd, tau)) = tau.
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

constexpr double kRelative = 1e-10;
constexpr int kStates = 200;

// The 2R arm of test_planar.cpp (x-z plane, gravity -z, axes -y).
const char* kPlanar2R = R"(<?xml version="1.0"?>
<robot name="planar_2r">
  <link name="base"/>
  <link name="link1"><inertial><origin xyz="0.2 0 0"/><mass value="2.0"/>
    <inertia ixx="0.02" iyy="0.05" izz="0.06" ixy="0" ixz="0.002" iyz="0"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0.15 0 0"/><mass value="1.2"/>
    <inertia ixx="0.01" iyy="0.03" izz="0.035" ixy="0" ixz="-0.001" iyz="0"/></inertial></link>
  <link name="ee"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/><limit lower="-3.2" upper="3.2" effort="50" velocity="3"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 -1 0"/><limit lower="-3.2" upper="3.2" effort="50" velocity="3"/></joint>
  <joint name="ee_joint" type="fixed"><parent link="link2"/><child link="ee"/><origin xyz="0.4 0 0"/></joint>
</robot>
)";

// Tilted axes, rotated origins, a prismatic joint, a fixed link lumped into its parent.
const char* kGeneralArm = R"(<?xml version="1.0"?>
<robot name="general_arm">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/><mass value="3.0"/>
    <inertia ixx="0.03" iyy="0.04" izz="0.02" ixy="0.001" ixz="-0.002" iyz="0.003"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.15 -0.01 0.02" rpy="-0.3 0.1 0.0"/><mass value="2.0"/>
    <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0.002" ixz="0" iyz="-0.001"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0 0.05"/><mass value="1.0"/>
    <inertia ixx="0.008" iyy="0.008" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.02 0.03 0.04" rpy="0.5 -0.4 0.2"/><mass value="0.8"/>
    <inertia ixx="0.002" iyy="0.003" izz="0.004" ixy="0.0002" ixz="0.0001" iyz="-0.0003"/></inertial></link>
  <link name="flange"><inertial><origin xyz="0 0 0.02"/><mass value="0.3"/>
    <inertia ixx="0.0004" iyy="0.0004" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="100" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.05 0 0.2" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0.6 0.8 0"/><limit lower="-2" upper="2" effort="100" velocity="2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0" rpy="0 0.4 0"/>
    <axis xyz="0 0 -1"/><limit lower="-0.2" upper="0.2" effort="100" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0 0.02 0.1" rpy="1.0 0 0"/>
    <axis xyz="0 -0.6 0.8"/><limit lower="-2.5" upper="2.5" effort="50" velocity="3"/></joint>
  <joint name="j5" type="continuous"><parent link="l4"/><child link="flange"/><origin xyz="0.1 0 0.05"/>
    <axis xyz="1 0 0"/></joint>
</robot>
)";

struct Robot {
    const char* name;
    std::shared_ptr<const RobotModel> model;
};

std::vector<Robot> robots() {
    return {{"kuka_lwr4plus", fixtures::lwr()},
            {"planar_2r", load_urdf_string(kPlanar2R)},
            {"general_arm", load_urdf_string(kGeneralArm)}};
}

Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale) {
    std::normal_distribution<double> normal(0.0, scale);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = normal(rng);
    return v;
}

Eigen::VectorXd bounded_configuration(const RobotModel& m, std::mt19937& rng) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
        const double lo = std::isfinite(m.lower_limits[i]) ? m.lower_limits[i] : -M_PI;
        const double hi = std::isfinite(m.upper_limits[i]) ? m.upper_limits[i] : M_PI;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    return q;
}

//! KDL's own forward dynamics: JntToMass, Newton-Euler b + g at qdd = 0, a dense solve.
Eigen::VectorXd kdl_forward_dynamics(Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& tau) {
    d.kdl_q.data = q;
    d.kdl_qd.data = qd;
    d.dynamics_solver.JntToMass(d.kdl_q, d.kdl_mass);
    d.kdl_qdd.data.setZero();
    d.newton_euler_solver.CartToJnt(d.kdl_q, d.kdl_qd, d.kdl_qdd, d.kdl_wrenches, d.kdl_torque);
    return d.kdl_mass.data.ldlt().solve(tau - d.kdl_torque.data);
}

double relative_error(const Eigen::VectorXd& value, const Eigen::VectorXd& reference) {
    return (value - reference).norm() / std::max(reference.norm(), 1e-300);
}

}  // namespace

TEST_CASE("compute_kinematics and compute_mass_matrix equal KDL's body frames, J and A on three robots") {
    // The general arm's tilted axes and rotated joint origins take the general Rodrigues path, the
    // LWR's and the 2R arm's coordinate axes the two-column one (Data::ChainJoint); a second model
    // with another mass on the same chain takes the inertias from its own segments.
    std::mt19937 rng(7);
    std::string heavier_arm = kGeneralArm;
    const std::string l2_mass = "<mass value=\"2.0\"/>";
    heavier_arm.replace(heavier_arm.find(l2_mass), l2_mass.size(), "<mass value=\"2.7\"/>");
    const auto heavier = load_urdf_string(heavier_arm);
    for (const Robot& robot : robots()) {
        const RobotModel& m = *robot.model;
        Data d(robot.model);
        KDL::ChainFkSolverPos_recursive pose_solver(d.chain);
        KDL::Frame reference_frame;
        double worst_frame = 0.0, worst_j = 0.0, worst_a = 0.0;
        for (int s = 0; s < kStates; ++s) {
            const Eigen::VectorXd q = bounded_configuration(m, rng);
            compute_mass_matrix(m, d, q);
            d.kdl_q.data = q;
            for (int k = 0; k < m.chain_dof(); ++k) {
                pose_solver.JntToCart(d.kdl_q, reference_frame, k + 1);
                const KDL::Twist difference = KDL::diff(reference_frame, d.body_frames[k]);
                worst_frame = std::max({worst_frame, difference.vel.Norm(), difference.rot.Norm()});
            }
            d.jacobian_solver.JntToJac(d.kdl_q, d.kdl_jacobian);
            worst_j = std::max(worst_j, (d.jacobian - d.kdl_jacobian.data).norm() / d.kdl_jacobian.data.norm());
            d.dynamics_solver.JntToMass(d.kdl_q, d.kdl_mass);
            worst_a = std::max(worst_a, (d.mass_matrix - d.kdl_mass.data).norm() / d.kdl_mass.data.norm());
        }
        std::printf("  %-14s worst |frame - KDL| %.2e, relative |J - J_kdl| %.2e, |A - A_kdl| %.2e\n", robot.name,
                    worst_frame, worst_j, worst_a);
        CHECK_MSG(worst_frame <= 1e-14, robot.name);
        CHECK_MSG(worst_j <= 1e-14, robot.name);
        CHECK_MSG(worst_a <= 1e-13, robot.name);
    }
    Data d(load_urdf_string(kGeneralArm)), reference(heavier);
    double worst = 0.0, smallest_change = 1.0;
    for (int s = 0; s < kStates; ++s) {
        const Eigen::VectorXd q = bounded_configuration(*heavier, rng);
        compute_mass_matrix(*heavier, d, q);
        reference.kdl_q.data = q;
        reference.dynamics_solver.JntToMass(reference.kdl_q, reference.kdl_mass);
        worst = std::max(worst, (d.mass_matrix - reference.kdl_mass.data).norm() / reference.kdl_mass.data.norm());
        d.kdl_q.data = q;
        d.dynamics_solver.JntToMass(d.kdl_q, d.kdl_mass);  // the lighter arm of d's own model
        smallest_change = std::min(smallest_change, (d.mass_matrix - d.kdl_mass.data).norm() / d.kdl_mass.data.norm());
    }
    std::printf(
        "  another model's inertias on the general arm's Data: worst relative |A - A_kdl| %.2e "
        "(%.2e from data's own)\n",
        worst, smallest_change);
    CHECK(worst <= 1e-13);
    CHECK(smallest_change > 1e-3);
}

TEST_CASE("compute_forward_dynamics equals KDL's A^-1 (tau - b - g) to 1e-10 relative on three robots") {
    std::mt19937 rng(2026);
    for (const Robot& robot : robots()) {
        const RobotModel& m = *robot.model;
        Data d(robot.model);
        double worst = 0.0;
        for (int s = 0; s < kStates; ++s) {
            const Eigen::VectorXd q = bounded_configuration(m, rng);
            const Eigen::VectorXd qd = random_vector(m.dof(), rng, 1.0);
            const Eigen::VectorXd tau = random_vector(m.dof(), rng, 10.0);
            compute_forward_dynamics(m, d, q, qd, tau);
            CHECK(d.forward_dynamics_valid);
            worst = std::max(worst, relative_error(d.qdd, kdl_forward_dynamics(d, q, qd, tau)));
        }
        std::printf("  %-14s worst relative error vs KDL over %d states: %.2e\n", robot.name, kStates, worst);
        CHECK_MSG(worst <= kRelative, robot.name);
    }
}

TEST_CASE("compute_forward_dynamics inverts KDL's Newton-Euler: ABA(q, qd, RNE(q, qd, qdd)) = qdd") {
    std::mt19937 rng(11);
    for (const Robot& robot : robots()) {
        const RobotModel& m = *robot.model;
        Data d(robot.model);
        double worst = 0.0;
        for (int s = 0; s < kStates; ++s) {
            const Eigen::VectorXd q = bounded_configuration(m, rng);
            const Eigen::VectorXd qd = random_vector(m.dof(), rng, 1.0);
            const Eigen::VectorXd qdd = random_vector(m.dof(), rng, 5.0);
            d.kdl_q.data = q;
            d.kdl_qd.data = qd;
            d.kdl_qdd.data = qdd;
            d.newton_euler_solver.CartToJnt(d.kdl_q, d.kdl_qd, d.kdl_qdd, d.kdl_wrenches, d.kdl_torque);
            const Eigen::VectorXd tau = d.kdl_torque.data;
            compute_forward_dynamics(m, d, q, qd, tau);
            worst = std::max(worst, relative_error(d.qdd, qdd));
        }
        std::printf("  %-14s worst relative error of the round trip: %.2e\n", robot.name, worst);
        CHECK_MSG(worst <= kRelative, robot.name);
    }
}

TEST_CASE("compute_forward_dynamics reuses the kinematics at the same q and recomputes them at another") {
    const auto model = fixtures::lwr();
    const RobotModel& m = *model;
    Data d(model), fresh(model);
    std::mt19937 rng(3);
    const Eigen::VectorXd q1 = bounded_configuration(m, rng), q2 = bounded_configuration(m, rng);
    const Eigen::VectorXd qd = random_vector(m.dof(), rng, 1.0), tau = random_vector(m.dof(), rng, 5.0);
    compute_kinematics(m, d, q1);
    compute_forward_dynamics(m, d, q2, qd, tau);  // stale kinematics at q1: must be recomputed
    compute_forward_dynamics(m, fresh, q2, qd, tau);
    CHECK((d.qdd - fresh.qdd).norm() == 0.0);
}

TEST_CASE("a chain with a coupled mimic follower takes the general path: A^-1 (tau - b - g) of the coordinates") {
    const auto model = fixtures::lwr_with_mimic();
    const RobotModel& m = *model;
    CHECK(m.coupled);
    Data d(model), reference(model);
    std::mt19937 rng(17);
    double worst = 0.0;
    for (int s = 0; s < kStates; ++s) {
        const Eigen::VectorXd q = fixtures::random_configuration(m, rng);
        const Eigen::VectorXd qd = random_vector(m.dof(), rng, 1.0), tau = random_vector(m.dof(), rng, 10.0);
        compute_forward_dynamics(m, d, q, qd, tau);
        CHECK(d.forward_dynamics_valid);
        // The coupled A and b + g (tested against a reference chain in test_mimic.cpp), a dense solve.
        compute_mass_matrix(m, reference, q);
        compute_bias_torque(m, reference, q, qd);
        const Eigen::VectorXd expected = reference.mass_matrix.ldlt().solve(tau - reference.bias_torque);
        worst = std::max(worst, relative_error(d.qdd, expected));
    }
    std::printf("  LWR with a mimic follower: worst relative error %.2e\n", worst);
    CHECK(worst <= kRelative);
}

TEST_MAIN()
