#pragma once
//! A hands-on trial in simulation (docs/method.md, "Real-time implementation" and "User trials"): the
//! "real" arm, its torque controller, a redundancy controller producing q_D, and a hand that moves the
//! tool through a spring-damper. Offline (it allocates only at construction and for the record).
//!
//! Plant:   (A + B_plant) qdd + b + g + tau_f(qd) = tau_cmd + J^T w_hand (A the links' mass matrix, B_plant the
//!          drives' reflected inertia the plant carries, HandsOnOptions::plant_armature), integrated with a linearly
//!          implicit Euler step (friction slope and hand damping implicit, so beta = 100 s/rad is stable at the 1 ms
//!          period).
//! Robot:   tau_cmd of RobotTorqueController (robot_torque.hpp): by default the passive law, g - Zbar^T D_nu
//!          Zbar qd + alpha N^T K (q_D - q) with its energy tank; or the paper's, b + g + N^T (K (q_D - q) - D qd);
//!          held for each 1 ms period.
//! q_D:     from a RealtimeStep fed the measured tool pose and q every period (active, elbow_up), or
//!          a constant (fixed_posture; damped uses K = 0 so q_D is unused).
//! Hand:    w = [K_h (x_h - x) + D_h (v_h - v);  K_r (a x n) - D_r (w - (w.a) a)], x, v the tool point,
//!          a the tool axis, n the target normal the hand keeps it along: rotation about the tool
//!          axis is free. The record holds this wrench, the F/T sensor's reading at the tool point.

#include <limits>
#include <memory>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "natmotion/algorithm/friction.hpp"
#include "natmotion/control/robot_torque.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/model/data.hpp"

namespace natmotion {

struct HandImpedance {
    double stiffness = 300.0;     //!< translational, in [N/m]
    double damping = 15.0;        //!< translational, in [N s/m]
    double tilt_stiffness = 2.0;  //!< about axes orthogonal to the tool axis, in [Nm/rad]
    double tilt_damping = 0.1;    //!< in [Nm s/rad]

    //! std::invalid_argument naming the field, the bound and the value: every field finite and >= 0.
    void validate() const;
};

//! The hand's wrench on the tool point (base frame, [N; Nm]) from the tool's position [m], unit axis and
//! twist [m/s; rad/s] and the hand's reference position, velocity and target normal (the formula above),
//! and its derivative with respect to the tool twist (-twist_damping, for an implicit integrator).
void hand_wrench(const HandImpedance& hand, const Eigen::Vector3d& tool_position, const Eigen::Vector3d& tool_axis,
                 const Eigen::Matrix<double, 6, 1>& tool_twist, const Eigen::Vector3d& hand_position,
                 const Eigen::Vector3d& hand_velocity, const Eigen::Vector3d& normal,
                 Eigen::Matrix<double, 6, 1>& wrench, Eigen::Matrix<double, 6, 6>& twist_damping) noexcept;

struct HandsOnOptions {
    double dt = 1e-3;                                      //!< robot control period, in [s]
    int substeps = 2;                                      //!< plant integration steps per period
    int record_every = 10;                                 //!< record every k-th period (and the last)
    Eigen::Vector3d tool_axis = Eigen::Vector3d::UnitZ();  //!< tool axis in the tool frame (unit)
    //! What the robot's torque law adds for the step's commanded self-motion (robot_torque.hpp); its
    //! friction model is the plant's (a perfectly identified robot).
    TorqueCompensation robot_compensation;
    //! The robot's torque law and its tank (its period is dt).
    TorqueLawOptions robot_law;
    //! The robot's joint-speed monitor, as a real arm's safety stop: the run stops at the first period whose
    //! measured |qd_i| exceeds the model's velocity limit of joint i (LWR 4+: 1.9 to 3.6 rad/s; no stop for a
    //! joint without a limit). Off: the plant integrates whatever the torque law does (a runaway included).
    bool stop_at_speed_limit = true;
    //! The drives' reflected inertia the plant carries, B_plant per joint in [kg m^2] (docs/robot-model.md 6). Empty:
    //! the model's own, RobotModel::dynamics_armature, so that the controller knows the plant exactly. Otherwise the
    //! plant's drives may differ from what the robot's torque law assumes: the model's dynamics_armature (the
    //! controller with or without its drives) against the physical RobotModel::armature the plant turns.
    Eigen::VectorXd plant_armature;
    //! Throws std::invalid_argument naming the field, its value and the bound (HandsOnSimulation's constructor calls
    //! it).
    void validate() const;
};

struct HandsOnRecord {
    //! The first column of each part of a sample row, and the row's width: t [s], the tool point p (3) [m] and
    //! orientation (quaternion w x y z), the hand's force (3) [N] and torque (3) [Nm] on the tool (base frame,
    //! tool point).
    static constexpr int kTimeColumn = 0;
    static constexpr int kPositionColumn = 1;
    static constexpr int kQuaternionColumn = 4;
    static constexpr int kForceColumn = 8;
    static constexpr int kTorqueColumn = 11;
    static constexpr int kSampleColumns = 14;
    //! One row per recorded period, columns as above.
    Eigen::MatrixXd samples = Eigen::MatrixXd(0, kSampleColumns);
    int rejected_steps = 0;         //!< RealtimeStep statuses other than ok
    int limited_steps = 0;          //!< steps whose self-motion was dropped at a joint limit
    double max_tool_speed = 0.0;    //!< in [m/s]
    double mean_joint_speed = 0.0;  //!< mean of |qd| over the periods, in [rad/s]
    //! The arm's self-motion qd_s = N qd (N the dynamically consistent null-space projector of the tool):
    double mean_self_motion_speed = 0.0;  //!< mean of |qd_s| over the periods, in [rad/s]
    double max_self_motion_speed = 0.0;   //!< in [rad/s]
    //! The self-motion the step commands (RealtimeStep::self_motion_velocity; 0 without a step):
    double mean_commanded_self_motion_speed = 0.0;  //!< in [rad/s]
    double max_commanded_self_motion_speed = 0.0;   //!< in [rad/s]
    //! Mean power of the plant's joint friction, tau_f(qd) . qd, and its part along the self-motion,
    //! tau_f(qd) . qd_s, in [W] (0 without friction).
    double friction_power = 0.0;
    double self_motion_friction_power = 0.0;
    //! The robot's joint-speed stop (HandsOnOptions::stop_at_speed_limit): the time [s] of the period at which a
    //! joint's measured speed was beyond its velocity limit, and that joint; NaN and -1 when the run went to its
    //! end. The samples end with that period; the means above are over the periods run.
    double stop_time = std::numeric_limits<double>::quiet_NaN();
    int stop_joint = -1;
    double max_joint_speed = 0.0;  //!< the largest measured |qd_i| of the run, in [rad/s]
    //! The largest |qd_s(k) - qd_s(k-1)| / dt of the step's commanded self-motion, in [rad/s^2] (0 without a step).
    double max_commanded_self_motion_acceleration = 0.0;
    //! The passive law's energy tank over the run (RobotTorqueController::tank(); zero for the paper's law), in [J].
    TankState tank;
    //! Where the hand's work goes: the plant's energy balance over the run, in [J]. Per plant substep of length h,
    //! with qd' the velocity it ends with and the implicit terms as integrated:
    //!   hand_work = h (J qd') . (w - D_w J dqd), friction_work = h qd' . (tau_f(qd) + F' dqd),
    //!   robot_work = h qd' . (tau_cmd - g(q_k)) (the torque law's work beyond gravity compensation, g at the
    //!   period's start), and kinetic_energy_change = T(end) - T(start), T = 1/2 qd^T (A + B_plant) qd,
    //! so that kinetic_energy_change = hand_work + robot_work - friction_work up to the integrator's error. Split
    //! along the tool's motion by the plant's own dynamically consistent inverse (qd = Jbar J qd + N qd):
    //!   tool_kinetic_energy_change: of 1/2 v^T Lambda v, v = J qd, Lambda = (J (A + B_plant)^-1 J^T)^-1;
    //!   tool_friction_work: dt tau_f(qd) . Jbar J qd per period, the friction the hand feels at the tool.
    double hand_work = 0.0;
    double friction_work = 0.0;
    double robot_work = 0.0;
    double kinetic_energy_change = 0.0;
    double tool_kinetic_energy_change = 0.0;
    double tool_friction_work = 0.0;
    //! sum over periods of |change of 1/2 v^T Lambda v|: the felt mass's work both ways, which a rest-to-rest
    //! trial's tool_kinetic_energy_change (about 0) does not show. The split's quantities are NaN wherever
    //! J (A + B_plant)^-1 J^T is singular (fewer than 6 joints, a singular posture).
    double tool_kinetic_energy_swing = 0.0;
};

class HandsOnSimulation {
public:
    //! friction: the plant's joint friction (nullptr: none). step: the redundancy controller's step
    //! (nullptr: q_D = fixed_target). Throws std::invalid_argument on sizes or bad parameters.
    HandsOnSimulation(std::shared_ptr<const RobotModel> model, std::shared_ptr<const FrictionModel> friction,
                      std::shared_ptr<RealtimeStep> step, Eigen::VectorXd fixed_target, NullSpaceImpedance robot,
                      HandImpedance hand, HandsOnOptions options = {});
    HandsOnSimulation(const HandsOnSimulation&) = delete;
    HandsOnSimulation& operator=(const HandsOnSimulation&) = delete;

    //! The arm at rest at q (and the step reset there). Throws on bad q.
    void reset(const Eigen::VectorXd& q);

    //! Moves the hand along the reference, one row per period: hand_position (N x 3) [m],
    //! hand_velocity (N x 3) [m/s]; normal: the target normal (unit, base frame). Throws on sizes.
    HandsOnRecord run(const Eigen::MatrixXd& hand_position, const Eigen::MatrixXd& hand_velocity,
                      const Eigen::Vector3d& normal);

    const Eigen::VectorXd& q() const { return q_; }
    const Eigen::VectorXd& qd() const { return qd_; }
    const Eigen::VectorXd& q_desired() const { return q_desired_; }

private:
    void hand_wrench(const Eigen::Vector3d& hand_position, const Eigen::Vector3d& hand_velocity,
                     const Eigen::Vector3d& normal) noexcept;
    //! Adds this period's self-motion figures to the record (data_ holds N at (q, qd)).
    void record_self_motion(HandsOnRecord& record, double periods) noexcept;
    //! The first joint whose |qd| exceeds its velocity limit, or -1.
    int joint_beyond_speed_limit() const noexcept;
    void integrate(const Eigen::Vector3d& hand_position, const Eigen::Vector3d& hand_velocity,
                   const Eigen::Vector3d& normal, HandsOnRecord& record) noexcept;
    //! The plant's A + B_plant and its split of qd along the tool (tool_velocity_ = Jbar J qd) at data_'s q, and the
    //! kinetic energies (whole, tool part) at (q, qd), in [J]. data_ holds the kinematics and mass matrix at q.
    void plant_split(double& kinetic_energy, double& tool_kinetic_energy) noexcept;

    std::shared_ptr<const RobotModel> model_;
    std::shared_ptr<const FrictionModel> friction_;
    std::shared_ptr<RealtimeStep> step_;
    Eigen::VectorXd fixed_target_;
    RobotTorqueController robot_;
    HandImpedance hand_;
    HandsOnOptions options_;
    Data data_;
    int n_;
    Eigen::VectorXd q_, qd_, q_desired_, rhs_;
    //! plant_armature - model.dynamics_armature: what the plant's mass matrix adds to the controller model's
    Eigen::VectorXd plant_armature_offset_;
    Eigen::VectorXd self_motion_;            // scratch of record_self_motion
    Eigen::VectorXd last_commanded_motion_;  // the step's qd_s of the last period
    Eigen::MatrixXd system_;
    Eigen::LLT<Eigen::MatrixXd> llt_;
    // plant_split's workspace: A + B_plant, its factor, (A + B_plant)^-1 J^T, Lambda^-1 and its factor, Jbar J qd
    Eigen::MatrixXd plant_mass_;
    Eigen::LLT<Eigen::MatrixXd> plant_llt_;
    Eigen::MatrixXd inverse_jacobian_;
    Eigen::Matrix<double, 6, 6> inverse_lambda_;
    Eigen::LDLT<Eigen::Matrix<double, 6, 6>> lambda_ldlt_;
    Eigen::VectorXd tool_velocity_, velocity_change_, momentum_;
    Eigen::MatrixXd damped_jacobian_;        // J^T D_w (n x 6), integrate's scratch
    double last_tool_kinetic_energy_ = 0.0;  // record_self_motion's, for the swing
    Eigen::Matrix<double, 6, 1> wrench_;
    Eigen::Matrix<double, 6, 6> wrench_damping_;
};

}  // namespace natmotion
