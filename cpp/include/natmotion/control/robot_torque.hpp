#pragma once
//! The robot's own 1 kHz joint-torque law (docs/method.md, "Real-time implementation on the robot"): the
//! torque the arm's controller commands each period, given the measured (q, qd) and the null-space
//! target q_D of a redundancy controller, with zero Cartesian stiffness and damping (the hand moves the
//! tool freely) and a joint impedance towards q_D in the dynamically consistent null space of the tool.
//! Two laws (TorqueLaw):
//!
//!  - passive (the default; Ott 2008, ch. 3 and 5; Dietrich, Ott, Albu-Schaeffer, IJRR 2015; Dietrich,
//!    Ott, Stramigioli, RA-L 2016):
//!        tau_cmd = g(q) - Zbar^T D_nu Zbar qd + alpha N^T K (q_D - q),
//!    with nu = Zbar qd the null-space velocity (Z^T an orthonormal basis of null(J), Lambda_nu = Z A Z^T,
//!    Zbar = Lambda_nu^-1 Z A: qd = J_bar J qd + Z^T nu, and the kinetic energy splits into the tool's and
//!    1/2 nu^T Lambda_nu nu). The damping D_nu = 2 zeta sqrt(K_d) Lambda_nu^(1/2) gives every null-space
//!    mode of the linearised arm (inertia Lambda_nu, stiffness K_d Z Z^T = K_d) the damping ratio zeta
//!    exactly (double diagonalisation, Albu-Schaeffer et al. 2003), and its power -nu^T D_nu nu is never
//!    positive. No Coriolis and centrifugal compensation: exact compensation of b(q, qd) is not workless
//!    (qd^T b = 1/2 qd^T dA/dt qd feeds the kinetic energy), and the decoupling terms that are (Ott's
//!    task/null-space cross-coupling) are left out. The spring N^T K (q_D - q) is not the gradient of a
//!    potential (N changes with q, q_D moves), so all its work, and that of any TorqueCompensation, is
//!    paid from an energy tank (EnergyTank): alpha in [0, 1] scales it down so that the tank never falls
//!    below its reserve. With the tank, the energy the controller gives the arm never exceeds the tank's
//!    initial level plus what the tank was refilled with: the damping's dissipation and, when the robot has
//!    a friction model, the dissipation that model ascribes to the measured motion.
//!  - paper (Petersen et al. 2015, as KUKA documents its Cartesian impedance mode):
//!        tau_cmd = b(q, qd) + g(q) + N(q)^T (K (q_D - q) - D qd),   D_i = 2 zeta sqrt(K_d A_ii(q)),
//!    Coriolis compensated and a diagonal damping: not passive (the Coriolis compensation and the spring
//!    can pump energy into the self-motion: docs/method.md), and zeta is the ratio of a joint's own
//!    diagonal, not of the null-space modes (0.08-0.41 for zeta = 0.1 on the LWR 4+).
//!
//! Real-time safe: compute() allocates nothing, throws nothing; everything is sized at construction.

#include <memory>

#include <Eigen/Core>

#include "natmotion/algorithm/friction.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/model/data.hpp"
#include "natmotion/model/model.hpp"

namespace natmotion {
namespace internal {
class NullSpaceModes;
}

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
    double damping_ratio = 0.1;        //!< zeta (paper: 0.1): of every null-space mode (passive law)
    double damping_stiffness = 100.0;  //!< K_d of the damping law, in [Nm/rad] (= K unless K = 0)

    //! std::invalid_argument naming the field, the bound and the value: every field finite and >= 0.
    void validate() const;
};

enum class TorqueLaw { passive, paper };

//! The passive law's energy tank (Ferraguti, Secchi, Fantuzzi, ICRA 2013; Dietrich, Ott, Stramigioli, RA-L
//! 2016). Its level E is what the spring (and any TorqueCompensation) may still give the arm: each period the
//! work these torques did over the last period, tau . (q_k - q_(k-1)) (exact for a torque held over the
//! period), is taken from it, and the work the damping took out of the arm, and the friction model's
//! dissipation estimate tau_f(qd) . (q_k - q_(k-1)) where positive, are put back.
//! Capacity: the kinetic energy of the self-motion at the step's self-motion speed bound,
//! E_max(q) = 1/2 lambda_max(Lambda_nu(q)) speed^2 (SelfMotionLimits::joint_speed, 0.5 rad/s): the tank never holds
//! more than the self-motion's kinetic energy at the speed it is allowed (with one null-space coordinate, as on
//! a 7-joint arm, exactly that speed); above it the rest is dropped (spilled). It starts full, at E_max of the
//! first period's q. Degenerate cases leave it empty, and the spring then off: no null space (r = 0), A not
//! invertible.
//! What the bound covers: with no friction refill, the arm's kinetic energy never exceeds its initial value plus
//! the tank's initial level plus the hand's work. The friction refill adds what the robot's friction model says
//! the joints dissipated: exact for a perfectly identified robot (the simulated trials), and a real arm whose
//! model overestimates its friction can gain that surplus (friction_refill = false makes the bound strict, at
//! the price of a spring that stops once it has paid E_max against friction). Gravity compensation held over a
//! period is not workless in discrete time either: the kinetic energy changes by -1/2 dq^T (d^2 V / dq^2) dq per
//! period (about 4 uJ at 0.5 rad/s on the LWR 4+), which the tank does not book.
//! The spring may spend the level only as far as the self-motion's kinetic energy, 1/2 (N qd)^T A (N qd), stays
//! within E_max: the friction refill keeps the tank full while the hand moves the arm, and without this gate the
//! spring, paid anew every period, drove the self-motion of the simulated active trials to 1.7 rad/s (median of
//! the trials' peaks) against the 0.5 rad/s it is commanded at.
//! Before a period the spring is scaled by the largest alpha in [0, 1] whose predicted work leaves the reserve:
//! W(alpha) = alpha tau_a . (qd dt + dt^2 A^-1 (tau_d - b)) + alpha^2 dt^2 tau_a . A^-1 tau_a, the work over the
//! motion qd dt + dt^2 qdd of the free arm at the acceleration qdd the torques give it: twice the exact motion's
//! acceleration terms, what a first-order (Euler) step moves (3/2 of it for two semi-implicit substeps from rest,
//! as the native plant takes). A prediction, not a bound (a negative cross term can under-predict): the reserve
//! absorbs the rest.
struct EnergyTank {
    double speed = SelfMotionLimits{}.joint_speed;  //!< the self-motion speed whose kinetic energy is E_max, [rad/s]
    double reserve = 0.01;                          //!< E_min as a fraction of E_max: the spring pays nothing below it
    bool friction_refill = true;                    //!< refill by the robot's friction model (none without a model)

    //! std::invalid_argument naming the field, the bound and the value: speed finite and > 0, reserve in [0, 1).
    void validate() const;
};

struct TorqueLawOptions {
    TorqueLaw law = TorqueLaw::passive;
    EnergyTank tank;       //!< the passive law's (unused by the paper's)
    double period = 1e-3;  //!< the control period the torque is held for, in [s] (the tank's prediction)
    //! std::invalid_argument naming the field, the bound and the value.
    void validate() const;
};

//! The passive law's tank over the periods since reset_tank(), in [J].
struct TankState {
    double initial_level = 0.0;      //!< E at the first period (E_max there)
    double level = 0.0;              //!< E now
    double min_level = 0.0;          //!< the lowest E
    double capacity = 0.0;           //!< E_max at the last period's q
    double supplied = 0.0;           //!< work the spring and compensation did on the arm, net (taken from the tank)
    double refilled_damping = 0.0;   //!< work the damping took out of the arm (put in)
    double refilled_friction = 0.0;  //!< the friction model's dissipation (put in)
    double spilled = 0.0;            //!< dropped above capacity
    double scale = 1.0;              //!< alpha of the last period
    int scaled_periods = 0;          //!< periods with alpha < 1
};

class RobotTorqueController {
public:
    //! Throws std::invalid_argument for a null model or an impedance parameter that is not finite and >= 0.
    //! friction: the robot's own model of its joint friction, for TorqueCompensation (nullptr: none).
    RobotTorqueController(std::shared_ptr<const RobotModel> model, NullSpaceImpedance impedance,
                          std::shared_ptr<const FrictionModel> friction = nullptr, TorqueCompensation compensation = {},
                          TorqueLawOptions law = {});
    ~RobotTorqueController();
    RobotTorqueController(const RobotTorqueController&) = delete;
    RobotTorqueController& operator=(const RobotTorqueController&) = delete;

    //! The tank at its initial level and no previous period (call where the arm starts; construction does).
    void reset_tank() noexcept;

    //! tau_cmd at the measured (q, qd) [rad, rad/s] towards q_desired [rad] -> torque() [Nm]. data (of
    //! the same model) holds the kinematics, A, N and b + g at (q, qd) on return (either law); kinematics
    //! already computed at q are reused. The passive law first books the last period's work in the tank
    //! (q moved from the last call's q): call it once per period. Sizes must be dof(); no checks here.
    void compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                 const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
    //! The same with the commanded self-motion velocity qd_s [rad/s] for the friction feed-forward.
    void compute(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                 const Eigen::Ref<const Eigen::VectorXd>& q_desired,
                 const Eigen::Ref<const Eigen::VectorXd>& self_motion) noexcept;
    //! The compensation part of the last torque(), in [Nm].
    const Eigen::VectorXd& compensation_torque() const { return compensation_torque_; }
    const TorqueCompensation& compensation() const { return compensation_; }
    const TorqueLawOptions& law() const { return law_; }
    const TankState& tank() const { return tank_; }
    //! The passive law's damping torque -Zbar^T D_nu Zbar qd of the last torque(), in [Nm] (zero for the paper's).
    const Eigen::VectorXd& damping_torque() const { return damping_torque_; }

    const Eigen::VectorXd& torque() const { return torque_; }
    const NullSpaceImpedance& impedance() const { return impedance_; }
    const std::shared_ptr<const RobotModel>& model() const { return model_; }
    int dof() const { return static_cast<int>(torque_.size()); }

private:
    void paper_torque(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd,
                      const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
    void passive_torque(Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd,
                        const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept;
    //! Books the work of the last period's torques over q - previous_q_ (passive law).
    void book_last_period(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
    //! Every null-space mode damped (damping_torque_), E_max at q (tank_.capacity), from data at q.
    void null_space_damping(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
    //! alpha for active_torque_ (tank_.scale) from the predicted work of the period.
    double tank_scale(const Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;
    void add_compensation(Data& data, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          const Eigen::Ref<const Eigen::VectorXd>& self_motion) noexcept;

    std::shared_ptr<const RobotModel> model_;
    NullSpaceImpedance impedance_;
    std::shared_ptr<const FrictionModel> friction_;
    TorqueCompensation compensation_;
    TorqueLawOptions law_;
    std::unique_ptr<internal::NullSpaceModes> modes_;
    Eigen::VectorXd joint_impedance_;  //!< K (q_D - q) - D qd, in [Nm]
    Eigen::VectorXd torque_, compensation_torque_, hand_motion_, no_self_motion_;
    Eigen::Matrix<double, 6, 1> tool_force_;
    // passive law
    Eigen::VectorXd damping_torque_;         //!< -Zbar^T D_nu Zbar qd, in [Nm]
    Eigen::VectorXd active_torque_;          //!< alpha (N^T K (q_D - q) + compensation), in [Nm]
    Eigen::VectorXd free_motion_, scratch_;  //!< the period's predicted motion without the spring [rad]; A^-1 tau
    Eigen::VectorXd mode_column_;            //!< a column of A Z^T V (n)
    Eigen::VectorXd previous_q_, previous_qd_;
    bool has_previous_ = false;
    TankState tank_;
};

}  // namespace natmotion
