#pragma once
//! Local posture optimum for a fixed tool pose (docs/method.md eq. 19-20), by one of two methods:
//!  - simulation (the paper's): the arm is simulated under the controller (22) with the active
//!    strategy (Sentis' descent (20)) while the real-time step holds the tool on the pose, until it
//!    comes to rest (see PostureOptimizationStatus for the tests).
//!  - kinematic (fast): steepest descent along the self-motion manifold. The gradient is projected
//!    into the kinematic null space of J, a step of length h [rad] is taken along it, the tool is
//!    put back on the pose by Newton steps q += J^T (J J^T)^-1 e, and h adapts (Armijo backtracking,
//!    doubling after a success). Converged when |N grad c| < gradient_tolerance; it also stops when no
//!    step longer than min_step decreases c. Both methods stop at the same stationary points
//!    (N_dyn^T grad c = 0 exactly when the kinematic projection of grad c is zero); the simulation's
//!    momentum may carry it past a shallow optimum, which the studies measure.
//! N below is the kinematic null-space projector I - J^T (J J^T)^-1 J of the tool at q, for both methods.
//! Joint limits: with respect_joint_limits a run that reaches a limit stops there (the self-motion of a
//! 7-joint arm on a 6-D pose is one-dimensional, so a joint at its limit blocks it); without, the
//! limits are ignored after the start pose (docs/method.md, "Choices of this project").
//! Used to precompute q* for the fixed_posture strategy, and by the studies.

#include <limits>
#include <memory>

#include <Eigen/Core>

#include "natmotion/algorithm/measures.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/control/strategies.hpp"

namespace natmotion {

enum class PostureOptimizationMethod { simulation, kinematic };

//! Why an optimisation stopped. N: the kinematic null-space projector at q (see above).
enum class PostureOptimizationStatus {
    //! At a stationary point of c on the self-motion manifold. simulation: |N qd| < speed_tolerance and
    //! |N grad c| < rest_gradient_tolerance, both throughout settle_time, and |N grad c| not above its
    //! value at the start of that time (it grows near a maximum or a saddle); kinematic: |N grad c| <
    //! gradient_tolerance.
    converged,
    //! simulation without a gradient test (rest_gradient_tolerance infinite): at rest, |N qd| <
    //! speed_tolerance throughout settle_time.
    stationary,
    //! kinematic: no step longer than min_step decreases c although |N grad c| >= gradient_tolerance (the
    //! decrease left is below what double precision resolves).
    no_descent,
    //! Stopped against a joint limit that blocks the descent (respect_joint_limits). simulation: at rest
    //! while the step drops the self-motion at a limit, throughout settle_time or, with stop_when_blocked,
    //! on the second step in a row that the limit stops (that step started from rest and ended where it
    //! began, so all later ones would repeat it); kinematic: the descent direction leaves the limits within
    //! min_step.
    joint_limit,
    //! simulation: the real-time step rejected a step (PostureOptimizationResult::step_status says why).
    step_rejected,
    //! simulation: not at rest after max_time.
    time_limit,
    //! kinematic: max_iterations steps tried.
    iteration_limit,
    //! kinematic: the measure or its gradient is not finite at q (a singular mass matrix, say).
    not_finite,
};

const char* to_string(PostureOptimizationStatus status) noexcept;
//! Stopped at a stationary point or against a joint limit (converged, stationary, no_descent, joint_limit),
//! not for a limit on time or steps nor a rejected step.
bool ended_at_rest(PostureOptimizationStatus status) noexcept;

struct PostureOptimizationOptions {
    PostureOptimizationMethod method = PostureOptimizationMethod::simulation;
    bool respect_joint_limits = true;  //!< stop at a joint limit (true) or ignore the limits after q0
    double limit_margin = 1e-3;        //!< a joint this close to a limit counts as stopped at the limit, in [rad]
    // --- simulation method
    SentisGains gains;  //!< paper: kp 50, kd 10, w_max 10 rad/s
    GradientTiming timing = GradientTiming::zero_order_hold;
    double dt = 1e-3;               //!< control period, in [s]
    double max_time = 30.0;         //!< give up after this much simulated time, in [s]
    double speed_tolerance = 1e-6;  //!< at rest when |N qd| stays below this, in [rad/s] ...
    double settle_time = 0.05;      //!< ... for this long, in [s]
    //! ... and converged when |N grad c| also stays below this meanwhile, in [units of c / rad]; the run
    //! goes on while it does not. In the overdamped end of the descent (20), kd N qd = -kp N grad c,
    //! so speed_tolerance * kd / kp is the matching value. Infinity: no gradient test (status stationary).
    double rest_gradient_tolerance = std::numeric_limits<double>::infinity();
    //! joint_limit as soon as two steps in a row drop their self-motion at a joint limit, instead of after
    //! settle_time: the second one starts from rest and returns the arm to that same state (the step is
    //! deterministic and the pose is held), so waiting changes nothing but the time (same q to rounding).
    bool stop_when_blocked = true;
    // --- kinematic method
    double initial_step = 0.05;        //!< first step length along the projected gradient, in [rad]
    double max_step = 0.2;             //!< longest step, in [rad]
    double min_step = 1e-9;            //!< no decrease with a step this short: no_descent, in [rad]
    double gradient_tolerance = 1e-9;  //!< converged when |N grad c| is below this, in [units of c / rad]
    int max_iterations = 10000;        //!< accepted or rejected steps before giving up

    //! Throws std::invalid_argument naming the field, its value and the allowed bound (setup time).
    void validate() const;
};

struct PostureOptimizationResult {
    PostureOptimizationStatus status = PostureOptimizationStatus::time_limit;
    StepStatus step_status = StepStatus::ok;  //!< the rejected step's status when status == step_rejected
    Eigen::VectorXd q;                        //!< final configuration, in [rad]
    double value = 0.0;                       //!< measure at q
    double initial_value = 0.0;               //!< measure at the start
    double time = 0.0;                        //!< simulated time used, in [s] (simulation method; 0 for kinematic)
    int iterations = 0;                       //!< control steps (simulation) or descent steps tried (kinematic)
    double gradient_norm = 0.0;               //!< |N grad c| at q, in [units of c / rad]
    bool converged = false;                   //!< ended_at_rest(status), kept for compatibility
    bool at_joint_limit = false;              //!< some joint ended within limit_margin of a limit
    double tool_position_error = 0.0;         //!< final distance of the tool from the start pose, in [m]
    double tool_rotation_error = 0.0;         //!< in [rad]
};

//! Optimize from q0 keeping the tool pose of q0. Throws std::invalid_argument on bad q0 (wrong size,
//! not finite, outside the joint limits) or options (options.validate()).
PostureOptimizationResult optimize_posture(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                           const Eigen::VectorXd& q0, const PostureOptimizationOptions& options = {});

}  // namespace natmotion
