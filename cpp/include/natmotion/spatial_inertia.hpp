#pragma once
//! A rigid body's inertia, or the sum of several, in one frame about that frame's origin: what the
//! composite-rigid-body algorithm adds up in the base frame (dynamics.cpp). KDL::RigidBodyInertia holds
//! the same; this form is transformed and summed with fixed-size Eigen products (about 5x fewer
//! instructions than KDL's operators, which the tests' KDL references still use).

#include <Eigen/Core>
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
    //! (the parallel-axis theorem, -sum m_i [r_i]x^2 with r_i = p + R rho_i).
    void transform_into(const KDL::Frame& pose, SpatialInertia& out) const {
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(pose.M.data);
        const Eigen::Map<const Eigen::Vector3d> p(pose.p.data);
        const Eigen::Vector3d u = r * first_moment;
        out.mass = mass;
        out.first_moment = u + mass * p;
        const Eigen::Matrix3d ri = r * rotational;
        out.rotational.noalias() = ri * r.transpose();
        const Eigen::Vector3d mp = mass * p;
        out.rotational.noalias() -= mp * p.transpose() + u * p.transpose() + p * u.transpose();
        out.rotational.diagonal().array() += mp.dot(p) + 2.0 * p.dot(u);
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
