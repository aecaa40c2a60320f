#pragma once
//! The robot's own 1 kHz joint-torque law (docs/method.md, "Real-time implementation on the robot"): the
//! torque the arm's controller commands each period, given the measured (q, qd) and the null-space
//! target q_D of a redundancy controller,
//!
//!     tau_cmd = b(q, qd) + g(q) + N(q)^T (K (q_D - q) - D qd),   D_i = 2 zeta sqrt(K_d A_ii(q)),
//!
//! i.e. Cartesian impedance with zero Cartesian stiffness and damping, Coriolis and gravity
//! compensated with the robot's model, and a joint impedance towards q_D acting only in the
//! dynamically consistent null space of the tool (N^T = I - J^T J_bar^T). Real-time safe: compute()
//! allocates nothing, throws nothing; everything is sized at construction.

#include <memory>

#include <Eigen/Core>

#include "natmotion/data.hpp"
#include "natmotion/friction.hpp"
#include "natmotion/model.hpp"

namespace natmotion {

//! What the torque law may add so that the arm's self-motion does not push on the tool and the hand.
//!
//! KUKA's controller, as documented (Albu-Schaeffer, Ott, Hirzinger, IJRR 2007; Albu-Schaeffer et al.,
//! Industrial Robot 2007): joint torque feedback on every joint scales the motor-side inertia and
//! friction down, gravity (and in the Cartesian impedance mode the model's dynamics) is compensated,
//! and the FRI interface adds a commanded joint torque; no compensation of the friction of a null-space
//! motion is documented. What remains of the joint friction the hand feels, and the self-motion's share
//! of it is not dynamically consistent: it acts on the tool. The options, each computable on the real
//! arm and sendable as FRI's additional torque:
//!  - self_motion_friction: tau += tau_f(qd_h + qd_s) - tau_f(qd_h), qd_h = J_bar J qd the measured
//!    motion the hand causes, tau_f the robot's own friction model: the friction the self-motion adds on
//!    top of the hand's is supplied by the robot, the hand's own is not (that is what the posture
//!    optimisation reduces). qd_s: `commanded`, the step's self-motion velocity (feed-forward), or
//!    `measured`, N qd (feedback). Default `off`, the robot as documented, because both were measured to
//!    do harm in the simulated trials: `commanded` over-compensates while the arm lags q_D and pushes the
//!    tool (more work, not less); `measured` cancels the friction that is the only damping of motions the
//!    hand leaves free (the rotation about the tool axis: J_bar J of a joint-7 spin is not the spin, so
//!    part of it counts as self-motion) and the arm spins up to about 10 rad/s. With no friction model
//!    (nullptr) it is zero.
//!  - tool_acceleration: tau += J^T (-Lambda dJ/dt qd), the task-space Coriolis term of (22), so the
//!    tool moves as the free mass Lambda under the hand's wrench also while the null space turns.
//!    Default off (not part of the paper's robot controller, and it also acts on the hand's own motion).
enum class SelfMotionFriction { off, commanded, measured };

struct TorqueCompensation {
    SelfMotionFriction self_motion_friction = SelfMotionFriction::off;
    bool tool_acceleration = false;
};

struct NullSpaceImpedance {
    double stiffness = 100.0;          //!< K, in [Nm/rad] (paper: 100)
    double damping_ratio = 0.1;        //!< zeta (paper: 0.1)
    double damping_stiffness = 100.0;  //!< K_d of the damping law, in [Nm/rad] (= K unless K = 0)

    //! std::invalid_argument naming the field, the bound and the value: every field finite and >= 0.
    void validate() const;
};

class RobotTorqueController {
public:
    //! Throws std::invalid_argument for a null model or an impedance parameter that is not finite and >= 0.
    //! friction: the robot's own model of its joint friction, for TorqueCompensation (nullptr: none).
    RobotTorqueController(std::shared_ptr<const RobotModel> model, NullSpaceImpedance impedance,
                          std::shared_ptr<const FrictionModel> friction = nullptr,
                          TorqueCompensation compensation = {});

    //! tau_cmd at the measured (q, qd) [rad, rad/s] towards q_desired [rad] -> torque() [Nm]. data (of
    //! the same model) holds the kinematics, A, N and b + g at (q, qd) on return; kinematics already
    //! computed at q are reused. Sizes must be dof(); no checks here (real-time path).
    void compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                 const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
    //! The same with the commanded self-motion velocity qd_s [rad/s] for the friction feed-forward.
    void compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                 const Eigen::Ref<const Eigen::VectorXd>& q_desired,
                 const Eigen::Ref<const Eigen::VectorXd>& self_motion) noexcept;
    //! The compensation part of the last torque(), in [Nm].
    const Eigen::VectorXd& compensation_torque() const { return compensation_torque_; }
    const TorqueCompensation& compensation() const { return compensation_; }

    const Eigen::VectorXd& torque() const { return torque_; }
    const NullSpaceImpedance& impedance() const { return impedance_; }
    const std::shared_ptr<const RobotModel>& model() const { return model_; }
    int dof() const { return static_cast<int>(torque_.size()); }

private:
    std::shared_ptr<const RobotModel> model_;
    NullSpaceImpedance impedance_;
    std::shared_ptr<const FrictionModel> friction_;
    TorqueCompensation compensation_;
    Eigen::VectorXd joint_impedance_;  //!< K (q_D - q) - D qd, in [Nm]
    Eigen::VectorXd torque_, compensation_torque_, hand_motion_, no_self_motion_;
    Eigen::Matrix<double, 6, 1> tool_force_;
};

}  // namespace natmotion
