#pragma once
// The benchmark's peer (built by `make bench` only, never part of the library): Pinocchio's
// articulated-body algorithm on a Pinocchio model built from natmotion's loaded chain, behind a plain
// interface so that Pinocchio's headers stay in bench/peer_pinocchio.cpp.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "natmotion/model/model.hpp"

namespace bench {

class PinocchioPeer {
public:
    //! One Pinocchio joint per chain joint (revolute or prismatic; an axis along +-x, y or z of the
    //! joint frame becomes Pinocchio's specialised RX/RY/RZ/PX/PY/PZ joint, as its URDF parser
    //! does), the chain's lumped body inertias and gravity. `world`: Convention::WORLD instead of
    //! Pinocchio's default LOCAL. Throws std::invalid_argument on a joint type it cannot map.
    PinocchioPeer(const natmotion::RobotModel& model, bool world = false);
    ~PinocchioPeer();
    PinocchioPeer(const PinocchioPeer&) = delete;
    PinocchioPeer& operator=(const PinocchioPeer&) = delete;

    //! qdd = pinocchio::aba(q, qd, tau). No allocation.
    void forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qdd) noexcept;

    static std::string version();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace bench
