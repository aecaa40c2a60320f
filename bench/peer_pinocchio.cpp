// Pinocchio's ABA as the benchmark's peer (see peer_pinocchio.hpp), header-only: compiled with this
// build's flags, no Pinocchio library linked (the wheel's library and -march=native disagree on
// Eigen's alignment).
#include "peer_pinocchio.hpp"

#include <cmath>
#include <stdexcept>

#include <kdl/chain.hpp>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/multibody.hpp>  // Model, Data (Pinocchio >= 4; pinocchio/multibody/model.hpp is deprecated)

namespace bench {

namespace {

pinocchio::SE3 to_se3(const KDL::Frame& f) {
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r(i, j) = f.M(i, j);
    }
    return pinocchio::SE3(r, Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z()));
}

//! A rotation taking `axis` (unit, in the frame) onto +x, +y or +z when it lies along one of them,
//! so that the joint can be Pinocchio's specialised joint; index 0/1/2, or -1 (unaligned).
int aligned_axis(const KDL::Vector& axis, KDL::Rotation& flip) {
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        KDL::Vector unit = KDL::Vector::Zero(), other = KDL::Vector::Zero();
        unit[i] = 1.0;
        other[j] = 1.0;
        if ((axis - unit).Norm() < 1e-12) {
            flip = KDL::Rotation::Identity();
            return i;
        }
        if ((axis + unit).Norm() < 1e-12) {
            flip = KDL::Rotation::Rot2(other, M_PI);  // a half turn about a perpendicular axis
            return i;
        }
    }
    return -1;
}

}  // namespace

struct PinocchioPeer::Impl {
    pinocchio::Model model;
    pinocchio::Data data;
    pinocchio::Convention convention = pinocchio::Convention::LOCAL;
};

PinocchioPeer::PinocchioPeer(const natmotion::RobotModel& robot, bool world) : impl_(std::make_unique<Impl>()) {
    if (robot.coupled) throw std::invalid_argument("peer: chains with coupled mimic followers are not mapped");
    pinocchio::Model& model = impl_->model;
    // carry: the previous segment's tip frame seen from the previous Pinocchio joint frame.
    KDL::Frame carry = KDL::Frame::Identity();
    pinocchio::JointIndex parent = 0;
    for (int k = 0; k < robot.dof(); ++k) {
        const KDL::Segment& segment = robot.chain.getSegment(static_cast<unsigned>(k));
        const KDL::Joint& joint = segment.getJoint();
        const KDL::Frame tip = segment.pose(0.0);  // the tip at q = 0, in the segment's root frame
        const KDL::Joint::JointType type = joint.getType();
        const bool prismatic = type == KDL::Joint::TransAxis || type == KDL::Joint::TransX ||
                               type == KDL::Joint::TransY || type == KDL::Joint::TransZ;
        const bool revolute = type == KDL::Joint::RotAxis || type == KDL::Joint::RotX || type == KDL::Joint::RotY ||
                              type == KDL::Joint::RotZ;
        if (!prismatic && !revolute) throw std::invalid_argument("peer: unsupported joint type on " + joint.getName());
        // The joint frame: the tip's orientation at q = 0, its origin on the axis (a revolute joint's
        // axis point; the tip for a prismatic joint), turned so that an aligned axis points along +x/y/z.
        const KDL::Vector origin = revolute ? joint.JointOrigin() : tip.p;
        KDL::Frame joint_frame(tip.M, origin);
        KDL::Vector axis = tip.M.Inverse() * joint.JointAxis();
        axis.Normalize();
        KDL::Rotation flip;
        const int aligned = aligned_axis(axis, flip);
        joint_frame.M = joint_frame.M * flip;
        axis = flip.Inverse() * axis;
        const KDL::Frame body = joint_frame.Inverse() * tip;  // the tip (body frame) seen from the joint frame
        const pinocchio::SE3 placement = to_se3(carry * joint_frame);
        const Eigen::Vector3d unaligned(axis.x(), axis.y(), axis.z());
        pinocchio::JointIndex id;
        const std::string name = joint.getName();
        if (revolute) {
            switch (aligned) {
                case 0: id = model.addJoint(parent, pinocchio::JointModelRX(), placement, name); break;
                case 1: id = model.addJoint(parent, pinocchio::JointModelRY(), placement, name); break;
                case 2: id = model.addJoint(parent, pinocchio::JointModelRZ(), placement, name); break;
                default:
                    id = model.addJoint(parent, pinocchio::JointModelRevoluteUnaligned(unaligned), placement, name);
            }
        } else {
            switch (aligned) {
                case 0: id = model.addJoint(parent, pinocchio::JointModelPX(), placement, name); break;
                case 1: id = model.addJoint(parent, pinocchio::JointModelPY(), placement, name); break;
                case 2: id = model.addJoint(parent, pinocchio::JointModelPZ(), placement, name); break;
                default:
                    id = model.addJoint(parent, pinocchio::JointModelPrismaticUnaligned(unaligned), placement, name);
            }
        }
        // KDL holds the lumped inertia in the tip frame about the tip origin; Pinocchio wants it in the
        // joint frame as (mass, centre of mass, rotational inertia about the centre of mass).
        const KDL::RigidBodyInertia inertia = body * segment.getInertia();
        const double mass = inertia.getMass();
        const KDL::Vector com = inertia.getCOG();
        const KDL::RotationalInertia about_origin = inertia.getRotationalInertia();
        Eigen::Matrix3d rotational = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(about_origin.data);
        const Eigen::Vector3d c(com.x(), com.y(), com.z());
        rotational -= mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
        model.appendBodyToJoint(id, pinocchio::Inertia(mass, c, rotational), pinocchio::SE3::Identity());
        parent = id;
        carry = body;
    }
    model.gravity.linear(robot.gravity);
    impl_->data = pinocchio::Data(model);
    impl_->convention = world ? pinocchio::Convention::WORLD : pinocchio::Convention::LOCAL;
}

PinocchioPeer::~PinocchioPeer() = default;

void PinocchioPeer::forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qd,
                                     const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qdd) noexcept {
    qdd = pinocchio::aba(impl_->model, impl_->data, q, qd, tau, impl_->convention);
}

std::string PinocchioPeer::version() { return PINOCCHIO_VERSION; }

}  // namespace bench
