#pragma once
// Independent reference computations for the tests: rigid-body kinematics and dynamics of a serial
// chain written from first principles with Eigen only (no KDL, no urdfdom, no natmotion), inertia
// merging with the parallel-axis theorem, and small helpers that write URDF text from numbers.
//
// Conventions (URDF): a joint's origin is the pose of the joint frame in the parent body's frame;
// revolute joints rotate about `axis` (joint frame) by q, prismatic ones translate along it by q;
// the child body frame is the joint frame after the joint motion. rpy = Rz(yaw) Ry(pitch) Rx(roll).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reference {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

inline Mat3 rpy(double roll, double pitch, double yaw) {
    return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
            Eigen::AngleAxisd(roll, Vec3::UnitX()))
        .toRotationMatrix();
}

inline Pose pose(const Vec3& xyz, const Vec3& rpy_angles = Vec3::Zero()) {
    Pose p = Pose::Identity();
    p.linear() = rpy(rpy_angles[0], rpy_angles[1], rpy_angles[2]);
    p.translation() = xyz;
    return p;
}

inline Mat3 skew(const Vec3& v) {
    Mat3 s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

//! A rigid body: mass, centre of mass and inertia about the centre of mass, both in some frame F.
struct Body {
    double mass = 0.0;
    Vec3 com = Vec3::Zero();
    Mat3 inertia = Mat3::Zero();  //!< about com, axes of F
};

//! The same body described in frame G, given the pose of F in G.
inline Body transformed(const Body& b, const Pose& g_from_f) {
    Body out;
    out.mass = b.mass;
    out.com = g_from_f * b.com;
    out.inertia = g_from_f.linear() * b.inertia * g_from_f.linear().transpose();
    return out;
}

//! Parallel-axis theorem: inertia of a point set about a point displaced by d from its centre of mass.
inline Mat3 parallel_axis(double mass, const Vec3& d) {
    return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

//! Two bodies in the same frame merged into one.
inline Body merged(const Body& a, const Body& b) {
    Body out;
    out.mass = a.mass + b.mass;
    out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
    out.inertia =
        a.inertia + parallel_axis(a.mass, a.com - out.com) + b.inertia + parallel_axis(b.mass, b.com - out.com);
    return out;
}

//! Inertia about the frame origin (what KDL's RigidBodyInertia::getRotationalInertia returns).
inline Mat3 inertia_about_origin(const Body& b) { return b.inertia + parallel_axis(b.mass, b.com); }

struct Joint {
    Pose origin = Pose::Identity();  //!< joint frame in the parent body frame
    Vec3 axis = Vec3::UnitZ();       //!< in the joint frame (normalised here)
    bool prismatic = false;
};

struct Chain {
    Pose base = Pose::Identity();  //!< frame of the first joint's parent body in the chain base frame
    std::vector<Joint> joints;
    std::vector<Body> bodies;      //!< body k after joint k, in its own (child link) frame
    Pose tool = Pose::Identity();  //!< tool frame in the last body's frame
    Vec3 gravity{0.0, 0.0, -9.81};
    int dof() const { return static_cast<int>(joints.size()); }
};

struct Kinematics {
    std::vector<Pose> body;    //!< body frames in the base frame
    std::vector<Vec3> axis;    //!< joint axes in the base frame
    std::vector<Vec3> origin;  //!< joint origins in the base frame
    std::vector<bool> prismatic;
    Pose tool;
};

inline Kinematics forward(const Chain& c, const Eigen::VectorXd& q) {
    Kinematics k;
    Pose parent = c.base;
    for (int i = 0; i < c.dof(); ++i) {
        const Joint& j = c.joints[i];
        const Vec3 a = j.axis.normalized();
        const Pose joint_frame = parent * j.origin;
        Pose motion = Pose::Identity();
        if (j.prismatic) {
            motion.translation() = a * q[i];
        } else {
            motion.linear() = Eigen::AngleAxisd(q[i], a).toRotationMatrix();
        }
        k.axis.push_back(joint_frame.linear() * a);
        k.origin.push_back(joint_frame.translation());
        k.prismatic.push_back(j.prismatic);
        parent = joint_frame * motion;
        k.body.push_back(parent);
    }
    k.tool = parent * c.tool;
    return k;
}

//! 6 x n geometric Jacobian [Jv; Jw] of a point p (base frame) moved by joints 0..last.
inline Eigen::MatrixXd point_jacobian(const Kinematics& k, const Vec3& p, int last) {
    const int n = static_cast<int>(k.axis.size());
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6, n);
    for (int j = 0; j <= last; ++j) {
        if (k.prismatic[j]) {
            jac.block<3, 1>(0, j) = k.axis[j];
        } else {
            jac.block<3, 1>(0, j) = k.axis[j].cross(p - k.origin[j]);
            jac.block<3, 1>(3, j) = k.axis[j];
        }
    }
    return jac;
}

inline Eigen::MatrixXd tool_jacobian(const Chain& c, const Eigen::VectorXd& q) {
    const Kinematics k = forward(c, q);
    return point_jacobian(k, k.tool.translation(), c.dof() - 1);
}

//! A(q) = sum_i m_i Jv_ci^T Jv_ci + Jw_i^T (R_i I_i R_i^T) Jw_i (kinetic energy of every body).
inline Eigen::MatrixXd mass_matrix(const Chain& c, const Eigen::VectorXd& q) {
    const Kinematics k = forward(c, q);
    const int n = c.dof();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
        const Body& b = c.bodies[i];
        const Vec3 com = k.body[i] * b.com;
        const Eigen::MatrixXd jac = point_jacobian(k, com, i);
        const Mat3 r = k.body[i].linear();
        const Mat3 inertia = r * b.inertia * r.transpose();
        a += b.mass * jac.topRows<3>().transpose() * jac.topRows<3>() +
             jac.bottomRows<3>().transpose() * inertia * jac.bottomRows<3>();
    }
    return a;
}

//! g(q) = dV/dq with V = -sum_i m_i gravity . p_ci.
inline Eigen::VectorXd gravity_torque(const Chain& c, const Eigen::VectorXd& q) {
    const Kinematics k = forward(c, q);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(c.dof());
    for (int i = 0; i < c.dof(); ++i) {
        const Vec3 com = k.body[i] * c.bodies[i].com;
        g -= c.bodies[i].mass * point_jacobian(k, com, i).topRows<3>().transpose() * c.gravity;
    }
    return g;
}

//! Tool frame in the base frame.
inline Pose tool_pose(const Chain& c, const Eigen::VectorXd& q) { return forward(c, q).tool; }

//! b(q, qd) from the Christoffel symbols of a mass-matrix function A(q) (fourth-order central
//! differences): b_i = sum_jk (dA_ij/dq_k - 1/2 dA_jk/dq_i) qd_j qd_k.
template <class MassFn>
Eigen::VectorXd coriolis_from_mass(MassFn&& mass, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                   double h = 1e-4) {
    const int n = static_cast<int>(q.size());
    std::vector<Eigen::MatrixXd> da(n);
    for (int k = 0; k < n; ++k) {
        auto at = [&](double s) {
            Eigen::VectorXd x = q;
            x[k] += s * h;
            return Eigen::MatrixXd(mass(x));
        };
        da[k] = (8.0 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12.0 * h);
    }
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) b[i] += (da[k](i, j) - 0.5 * da[i](j, k)) * qd[j] * qd[k];
    return b;
}

// --- URDF text ---------------------------------------------------------------------------------

inline std::string num(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}
inline std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

//! <link> with an <inertial> whose inertia (about the centre of mass) is given in the inertial
//! frame rotated by com_rpy relative to the link frame.
inline std::string link(const std::string& name, const Body& b, const Vec3& com_rpy = Vec3::Zero()) {
    const Mat3& i = b.inertia;
    return "  <link name=\"" + name + "\"><inertial><origin xyz=\"" + vec(b.com) + "\" rpy=\"" + vec(com_rpy) +
           "\"/><mass value=\"" + num(b.mass) + "\"/><inertia ixx=\"" + num(i(0, 0)) + "\" iyy=\"" + num(i(1, 1)) +
           "\" izz=\"" + num(i(2, 2)) + "\" ixy=\"" + num(i(0, 1)) + "\" ixz=\"" + num(i(0, 2)) + "\" iyz=\"" +
           num(i(1, 2)) + "\"/></inertial></link>\n";
}
inline std::string empty_link(const std::string& name) { return "  <link name=\"" + name + "\"/>\n"; }

//! <joint>; `extra` is inserted verbatim (limits, dynamics, mimic).
inline std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                         const std::string& child, const Vec3& xyz, const Vec3& rpy_angles = Vec3::Zero(),
                         const Vec3& axis = Vec3::UnitZ(), const std::string& extra = "") {
    std::string s = "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
                    "\"/><child link=\"" + child + "\"/><origin xyz=\"" + vec(xyz) + "\" rpy=\"" + vec(rpy_angles) +
                    "\"/>";
    if (type != "fixed") s += "<axis xyz=\"" + vec(axis) + "\"/>";
    if (type == "revolute" || type == "prismatic") {
        s += extra.find("<limit") == std::string::npos
                 ? "<limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"5\"/>"
                 : "";
    }
    return s + extra + "</joint>\n";
}

inline std::string robot(const std::string& name, const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<robot name=\"" + name + "\">\n" + body + "</robot>\n";
}

//! A symmetric positive definite inertia (about the centre of mass) satisfying the triangle inequality.
inline Mat3 inertia_tensor(double ixx, double iyy, double izz, double ixy, double ixz, double iyz) {
    Mat3 i;
    i << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    return i;
}

}  // namespace reference
