#pragma once
// Shared test fixtures: the LWR 4+ from the source tree, random configurations, finite differences.
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "natmotion/natmotion.hpp"

namespace fixtures {

inline std::string lwr_path() { return std::string(NATMOTION_SOURCE_DIR) + "/models/kuka_lwr4plus.urdf"; }

inline std::shared_ptr<const natmotion::RobotModel> lwr() { return natmotion::load_urdf_file(lwr_path()); }

//! The LWR 4+ with a mimic follower inserted on the chain after A3 (between lwr_link_3 and lwr_link_4):
//! joint lwr_a3_mimic about x, q = -0.5 q_E1 + 0.1, limits [-1, 1] (so E1 in [-1.8, 2.2]), with a
//! 0.4 kg body. Seven coordinates, eight chain joints.
inline std::string lwr_with_mimic_urdf() {
    std::ifstream file(lwr_path());
    std::ostringstream text;
    text << file.rdbuf();
    std::string urdf = text.str();
    const std::string child = "<child link=\"lwr_link_4\"/>";
    urdf.replace(urdf.find(child), child.size(), "<child link=\"lwr_link_3b\"/>");
    const std::string follower = R"(
  <link name="lwr_link_3b">
    <inertial><origin xyz="0.01 0.02 0.03"/><mass value="0.4"/>
      <inertia ixx="0.001" iyy="0.0012" izz="0.0008" ixy="0.0001" ixz="0" iyz="0.00005"/></inertial>
  </link>
  <joint name="lwr_a3_mimic" type="revolute">
    <parent link="lwr_link_3b"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0.01 0.02" rpy="0.1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
    <dynamics damping="0.2" friction="0.4"/>
    <mimic joint="lwr_e1" multiplier="-0.5" offset="0.1"/>
  </joint>
)";
    urdf.insert(urdf.rfind("</robot>"), follower);
    return urdf;
}
inline std::shared_ptr<const natmotion::RobotModel> lwr_with_mimic() {
    return natmotion::load_urdf_string(lwr_with_mimic_urdf());
}

//! Whether terms hold a term of every kind of natmotion::kMeasureKinds (a test that lists kinds by
//! hand must not miss one added to the table).
inline bool covers_every_kind(const std::vector<natmotion::MeasureTerm>& terms) {
    for (const natmotion::MeasureKindTraits& k : natmotion::kMeasureKinds) {
        bool found = false;
        for (const natmotion::MeasureTerm& t : terms) found = found || t.kind == k.kind;
        if (!found) return false;
    }
    return true;
}

//! One term of every kind of natmotion::kMeasureKinds, both exponents of the directional ones, along
//! u = (1, -2, 0.5)/|.| and with a joint-limit margin of 0.3 (wide, so that random poses reach it).
inline std::vector<natmotion::MeasureTerm> every_kind() {
    using natmotion::MeasureTerm;
    const Eigen::Vector3d u = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    return {
        MeasureTerm::mass(),
        MeasureTerm::inertia(),
        MeasureTerm::directional_mass(u, 1),
        MeasureTerm::directional_mass(u, -1),
        MeasureTerm::directional_inertia(u, 1),
        MeasureTerm::directional_inertia(u, -1),
        MeasureTerm::friction_force(),
        MeasureTerm::friction_torque(),
        MeasureTerm::directional_friction_force(u),
        MeasureTerm::directional_friction_torque(u),
        MeasureTerm::joint_limits(0.3),
    };
}

//! Uniform within the joint limits, shrunk by `margin` [rad] so finite differences stay inside.
inline Eigen::VectorXd random_configuration(const natmotion::RobotModel& m, std::mt19937& rng, double margin = 0.05) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
        std::uniform_real_distribution<double> u(m.lower_limits[i] + margin, m.upper_limits[i] - margin);
        q[i] = u(rng);
    }
    return q;
}

//! A KDL frame as an Eigen isometry (the reference computations' pose type).
inline Eigen::Isometry3d to_pose(const KDL::Frame& f) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
        p.translation()[i] = f.p[i];
        for (int j = 0; j < 3; ++j) p.linear()(i, j) = f.M(i, j);
    }
    return p;
}

//! |translation difference| + |rotation matrix difference| (Frobenius).
inline double pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() + (a.linear() - b.linear()).norm();
}

//! Sixth-order central difference of a scalar function along each coordinate.
template <class F>
Eigen::VectorXd central_difference(F&& f, const Eigen::VectorXd& q, double h = 1e-3) {
    Eigen::VectorXd g(q.size());
    for (int k = 0; k < q.size(); ++k) {
        auto at = [&](double s) {
            Eigen::VectorXd x = q;
            x[k] += s * h;
            return f(x);
        };
        g[k] = (45.0 * (at(1) - at(-1)) - 9.0 * (at(2) - at(-2)) + (at(3) - at(-3))) / (60.0 * h);
    }
    return g;
}

}  // namespace fixtures
