#pragma once
//! The default real-time step in one call: make_active_step(model, q0) builds what
//! cpp/examples/realtime_loop.cpp and Python's natmotion.make_step(robot, "active", q0) use,
//! the measure, the 'active' strategy, the two-task controller (22), the simulation and the 1 ms
//! RealtimeStep, reset at q0. ActiveStepOptions holds the defaults, here and nowhere else: the Python
//! side reads them through the bindings.
//!
//!   auto model = natmotion::load_urdf_file(natmotion::installed_model_path("kuka_lwr4plus.urdf"));
//!   auto step = natmotion::make_active_step(model, q0);            // setup time: allocates, may throw
//!   natmotion::StepStatus s = step->step(position, quaternion_wxyz); // every 1 ms: real-time safe
//!   const Eigen::VectorXd& q_d = step->q_desired();                // target of the null-space impedance

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "natmotion/algorithm/friction.hpp"
#include "natmotion/algorithm/measures.hpp"
#include "natmotion/control/descent_timing.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/control/strategies.hpp"

namespace natmotion {

//! What the default 'active' step is made of (docs/method.md, "Choices of this project").
struct ActiveStepOptions {
    //! Measure (18): mass_weight * mass (8) + friction_weight * friction_force (15), each term divided
    //! by its magnitude at q0 (Measure::normalize_at), plus the joint-limit barrier.
    double mass_weight = 0.5;
    double friction_weight = 0.5;
    double speed = MeasureTerm::kDefaultLinearSpeed;  //!< potential tool speed s of (15), in [m/s]
    double tau_max = AtanFriction::kDefaultTauMax;    //!< friction (23) sliding torque, in [Nm]
    double beta = AtanFriction::kDefaultBeta;         //!< friction (23) slope, in [s/rad]
    double joint_limit_margin = 0.1;                  //!< barrier starts this fraction of a joint's range from a limit
    double joint_limit_weight = 1.0;                  //!< barrier weight (the barrier is not normalised)
    SentisGains gains{};                              //!< descent (20): kp 50, kd 10 Nm s/rad, w_max 10 rad/s
    //! Time constant tau of the descent, in [s] (descent_timing.hpp): when > 0, gains.kp is replaced by the
    //! kp that settles onto the optimum along the self-motion from q0 in tau, and gains.w_max by inf (the
    //! step's SelfMotionLimits bound the self-motion instead); 0: gains as given (the paper's descent).
    double time_constant = DescentTiming{}.time_constant;
    GradientTiming timing = GradientTiming::zero_order_hold;
    StepOptions step{};
    //! Throws std::invalid_argument naming the field, its value and the bound (make_active_step calls it).
    void validate() const;
};

//! The terms of the default measure (weights and speed from options, scales 1: normalise at q0).
std::vector<MeasureTerm> default_active_terms(const ActiveStepOptions& options = {});

//! The default measure, normalised at q0 (setup time; throws std::invalid_argument on bad q0 or options).
Measure default_active_measure(const std::shared_ptr<const RobotModel>& model, const Eigen::VectorXd& q0,
                               const ActiveStepOptions& options = {});

//! The default 'active' RealtimeStep for model, reset at q0 (dof() entries within the joint limits,
//! in [rad]). Setup time: allocates, throws std::invalid_argument naming what is wrong.
std::unique_ptr<RealtimeStep> make_active_step(const std::shared_ptr<const RobotModel>& model,
                                               const Eigen::VectorXd& q0, const ActiveStepOptions& options = {});

}  // namespace natmotion
