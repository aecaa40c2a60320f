#pragma once
//! A rigid body's inertia, or the sum of several, in one frame about that frame's origin: what the
//! composite-rigid-body algorithm adds up in the base frame and the articulated-body algorithm starts
//! from (dynamics.cpp). KDL::RigidBodyInertia holds
//! the same; this form is transformed and summed with fixed-size Eigen products (about 5x fewer
//! instructions than KDL's operators, which the tests' KDL references still use).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>

namespace natmotion {

struct SpatialInertia {
    double mass = 0.0;                                       //!< m, in [kg]
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  //!< h = m c (c the centre of mass), in [kg m]
    Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();    //!< about the origin, in [kg m^2]

    static SpatialInertia from_kdl(const KDL::RigidBodyInertia& body) {
        SpatialInertia s;
        s.mass = body.getMass();
        const KDL::Vector h = body.getCOG() * body.getMass();
        s.first_moment = Eigen::Vector3d(h.x(), h.y(), h.z());
        s.rotational = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(body.getRotationalInertia().data);
        return s;
    }

    //! The same body in a frame where this one's frame sits at `pose` (rotation R, origin p):
    //! h' = R h + m p, I' = R I R^T + (m p.p + 2 p.u) 1 - (m p p^T + u p^T + p u^T) with u = R h
    //! (the parallel-axis theorem, -sum m_i [r_i]x^2 with r_i = p + R rho_i), in the form
    //! I' = R I R^T + p.(w + u) 1 - (w p^T + p u^T) with w = m p + u = h'.
    void transform_into(const KDL::Frame& pose, SpatialInertia& out) const {
        // R copied out of KDL's row-major storage: Eigen's products with a row-major Map vectorise
        // into shuffles (about 1.4x the instructions, callgrind).
        const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pose.M.data);
        const Eigen::Map<const Eigen::Vector3d> p(pose.p.data);
        const Eigen::Vector3d u = r * first_moment;
        const Eigen::Vector3d w = mass * p + u;
        out.mass = mass;
        out.first_moment = w;
        const Eigen::Matrix3d ri = r * rotational;
        out.rotational.noalias() = ri * r.transpose();
        out.rotational.noalias() -= w * p.transpose() + p * u.transpose();
        out.rotational.diagonal().array() += p.dot(w + u);
    }

    //! The 6x6 spatial inertia [[m 1, -[h]x], [[h]x, I]] acting on motions [linear; angular].
    void to_matrix(Eigen::Matrix<double, 6, 6>& out) const {
        Eigen::Matrix3d hx;
        hx << 0.0, -first_moment.z(), first_moment.y(), first_moment.z(), 0.0, -first_moment.x(), -first_moment.y(),
            first_moment.x(), 0.0;
        out.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
        out.topRightCorner<3, 3>() = -hx;
        out.bottomLeftCorner<3, 3>() = hx;
        out.bottomRightCorner<3, 3>() = rotational;
    }

    SpatialInertia& operator+=(const SpatialInertia& other) {
        mass += other.mass;
        first_moment += other.first_moment;
        rotational += other.rotational;
        return *this;
    }

    //! Spatial momentum C s of the body moving with twist s = [v; w] (at the origin):
    //! [m v - h x w; I w + h x v], as KDL's RigidBodyInertia * Twist.
    KDL::Wrench momentum(const KDL::Twist& s) const {
        const Eigen::Map<const Eigen::Vector3d> v(s.vel.data), w(s.rot.data);
        const Eigen::Vector3d force = mass * v - first_moment.cross(w);
        const Eigen::Vector3d moment = rotational * w + first_moment.cross(v);
        return KDL::Wrench(KDL::Vector(force.x(), force.y(), force.z()),
                           KDL::Vector(moment.x(), moment.y(), moment.z()));
    }
};

}  // namespace natmotion
