#pragma once
//! Redundancy strategies: the joint torque F_p of the posture task before the controller projects it
//! into the null space of the tool (docs/method.md eq. 20-22). All share one interface so that a
//! simulation or a trial can swap them.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "natmotion/algorithm/measures.hpp"
#include "natmotion/model/data.hpp"

namespace natmotion {

//! Sentis' velocity-saturated gradient descent, eq. (20), Petersen 2015 values.
struct SentisGains {
    double kp = 50.0;  //!< spring gain (multiplies the measure gradient)
    double kd = 10.0;  //!< damping gain, in [Nm s/rad]
    //! maximum desired joint speed |w_des|, in [rad/s]; inf: no saturation (the step's SelfMotionLimits
    //! then bound the self-motion itself: w_des is not projected, and its range-space part, which moves
    //! nothing, would only slow the descent down)
    double w_max = 10.0;
    //! Throws std::invalid_argument naming the field, its value and the bound.
    void validate() const;
};

//! F_p = -kd (qd - v w_des), w_des = -(kp/kd) grad, v = min(1, w_max/|w_des|) -> force.
void sentis_force(const SentisGains& gains, const Eigen::Ref<const Eigen::VectorXd>& gradient,
                  const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> force) noexcept;

//! When the measure gradient is evaluated inside a 1 ms control period.
enum class GradientTiming {
    zero_order_hold,  //!< once at the start of the period, held for every integrator stage (as a 1 kHz controller does)
    every_stage,      //!< at every integrator stage (the paper's continuous-time controller)
};

class RedundancyStrategy {
public:
    virtual ~RedundancyStrategy() = default;
    //! Once per control period, before the integrator stages (real-time safe).
    virtual void begin_step(const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
        (void)q;
        (void)qd;
    }
    //! The same, given `workspace`: a Data of the controller's model that may already hold the kinematics
    //! and A at q (the simulation's, after the real-time step's velocity setting), which a strategy may
    //! reuse instead of recomputing them in a Data of its own. It may leave any result of the workspace
    //! at q overwritten; the kinematics and A stay those of q. Default: begin_step(q, qd).
    virtual void begin_step(Data& workspace, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
        (void)workspace;
        begin_step(q, qd);
    }
    //! Posture torque F_p in [Nm] at (q, qd); `dynamics` holds A(q) at the same q (real-time safe).
    virtual void posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               Eigen::Ref<Eigen::VectorXd> force) noexcept = 0;
    virtual std::string name() const = 0;
    //! Joints the strategy is sized for; -1 when it adapts to any robot.
    virtual int dof() const { return -1; }
};

//! `active`: gradient descent (20) on a measure (any weighted combination, eq. 18).
class ActiveStrategy : public RedundancyStrategy {
public:
    ActiveStrategy(std::shared_ptr<const RobotModel> model, Measure measure, SentisGains gains = {},
                   GradientTiming timing = GradientTiming::zero_order_hold);
    void begin_step(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept override;
    //! Takes the zero-order-hold gradient in `workspace` when it is a Data of this strategy's model (it reuses
    //! the kinematics and A held there at q), else in the strategy's own Data.
    void begin_step(Data& workspace, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept override;
    void posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                       Eigen::Ref<Eigen::VectorXd> force) noexcept override;
    std::string name() const override { return "active"; }
    int dof() const override { return model_->dof(); }

    const Measure& measure() const { return measure_; }
    const SentisGains& gains() const { return gains_; }
    GradientTiming timing() const { return timing_; }
    //! Measure value and gradient at the last evaluation.
    double last_value() const { return value_; }
    const Eigen::VectorXd& last_gradient() const { return gradient_; }

private:
    std::shared_ptr<const RobotModel> model_;
    Measure measure_;
    SentisGains gains_;
    GradientTiming timing_;
    Data data_;  // the measure's own workspace (every_stage, or no shared workspace): never the controller's
    Eigen::VectorXd gradient_;
    double value_ = 0.0;
};

//! `fixed_posture`: null-space joint PD towards q*, F_p = K (q* - q) - D qd with D_i = 2 zeta sqrt(K A_ii(q)).
//! Defaults: K = 100 Nm/rad, zeta = 0.1 (the paper's null-space joint impedance).
class FixedPostureStrategy : public RedundancyStrategy {
public:
    FixedPostureStrategy(const Eigen::VectorXd& target, double stiffness = 100.0, double damping_ratio = 0.1);
    void posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                       Eigen::Ref<Eigen::VectorXd> force) noexcept override;
    std::string name() const override { return "fixed_posture"; }
    int dof() const override { return static_cast<int>(target_.size()); }
    const Eigen::VectorXd& target() const { return target_; }

private:
    Eigen::VectorXd target_;
    double stiffness_;
    double damping_ratio_;
};

//! `elbow_up`: keeps the elbow away from a work area below it by maximising the elbow's height,
//! i.e. gradient descent (20) on c = -z_elbow(q), where the elbow is the origin of the link frame
//! after joint `elbow_joint` (-1, the default: the middle joint, A3 on the LWR 4+).
class ElbowUpStrategy : public RedundancyStrategy {
public:
    ElbowUpStrategy(std::shared_ptr<const RobotModel> model, SentisGains gains = {}, int elbow_joint = -1);
    void posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                       Eigen::Ref<Eigen::VectorXd> force) noexcept override;
    std::string name() const override { return "elbow_up"; }
    int dof() const override { return model_->dof(); }
    //! Height of the elbow above the base origin at the last evaluation, in [m].
    double elbow_height() const { return height_; }
    int elbow_joint() const { return elbow_joint_; }

private:
    std::shared_ptr<const RobotModel> model_;
    SentisGains gains_;
    int elbow_joint_;
    int elbow_segment_;  // the chain joint of coordinate elbow_joint_ (RobotModel::coordinate_chain_joint)
    KDL::Chain chain_;   // own copy: KDL joints cache poses in mutable members (model.hpp)
    KDL::ChainJntToJacSolver jacobian_solver_;
    KDL::JntArray kdl_q_;     // q_chain
    KDL::Jacobian jacobian_;  // of the chain's joints
    Eigen::VectorXd chain_gradient_;
    Eigen::VectorXd gradient_;
    double height_ = 0.0;
};

//! `damped`: gravity compensation plus damping of the redundancy (KUKA's default hand-guiding
//! behaviour): F_p = -D qd with D_i = 2 zeta sqrt(K A_ii(q)), K = 100 Nm/rad, zeta = 0.7 by default.
class DampedStrategy : public RedundancyStrategy {
public:
    explicit DampedStrategy(double reference_stiffness = 100.0, double damping_ratio = 0.7);
    void posture_force(const Data& dynamics, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                       Eigen::Ref<Eigen::VectorXd> force) noexcept override;
    std::string name() const override { return "damped"; }

private:
    double stiffness_;
    double damping_ratio_;
};

}  // namespace natmotion
