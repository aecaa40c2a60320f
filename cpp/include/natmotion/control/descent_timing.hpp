#pragma once
//! Setup-time choice of the spring gain kp of Sentis' descent (20) from a time constant, so that the
//! gradient of any measure, whatever its units or normalisation, has a stated meaning.
//!
//! Along the self-motion (the one-dimensional set of configurations that keep the tool pose, arc
//! length s in [rad], unit tangent t) the controller (22) with F_p = -kd qd - kp grad c moves s as
//! m_t s'' + kd s' = -kp dc/ds (m_t = t^T A t, the self-motion's inertia). While m_t / kd is small
//! against tau (LWR 4+ link model: m_t of 0.007 / 0.046 / 0.175 kg m^2 at the 5th / 50th / 95th percentile of
//! random poses, 0.04-0.05 at the trials' starts; kd = 10 Nm s/rad: 1-18 ms) this is the first-order
//! descent s' = -(kp / kd) dc/ds, whose time from q0 to q* scales as kd / kp. calibrate_descent finds
//! q* along the self-motion from q0 and sets kp so that this descent covers (1 - 1/e) of the way from
//! q0 to q* in tau: the time constant of the descent from the start to the optimum (for a quadratic
//! c = c* + kappa s^2 / 2 exactly tau = kd / (kp kappa), which is used when q0 is already within
//! 2 search steps of q*). Far from q* the self-motion bounds of the step (SelfMotionLimits) cap its speed.
//!
//! Default tau = 2 s: the self-motion must be slow against the voluntary hand motion it accompanies,
//! so that the user feels a slow drift of the arm and never has to react to it. A surgeon's
//! point-to-point moves last 0.5-1.5 s (minimum-jerk reaching, Flash and Hogan 1985; hands-on tool
//! speeds around 5 cm/s); tau = 2 s is longer than one move, and a typical reconfiguration of
//! 0.5-1 rad then starts at 0.25-0.5 rad/s, within the step's 0.5 rad/s bound.

#include <functional>
#include <memory>

#include <Eigen/Core>

#include "natmotion/algorithm/measures.hpp"
#include "natmotion/model/model.hpp"

namespace natmotion {

struct DescentTiming {
    double time_constant = 2.0;  //!< tau, in [s] (see the header)
    double probe_step = 0.02;    //!< arc length of the curvature probes about q*, in [rad]
    double search_step = 0.05;   //!< first step of the search for q* along the self-motion, in [rad]
    int max_search_steps = 400;  //!< steps of the search before giving up
    //! Throws std::invalid_argument naming the field, its value and the bound.
    void validate() const;
};

struct DescentCalibration {
    Eigen::VectorXd q_optimum;    //!< local optimum q* of the cost along the self-motion from q0, in [rad]
    double distance = 0.0;        //!< arc length from q0 to q*, in [rad]
    double curvature = 0.0;       //!< kappa = d^2 c / ds^2 at q*, in [units of c / rad^2] (0 at a joint limit)
    double kp = 0.0;              //!< the spring gain for tau, in [Nm / (units of c)]
    bool at_joint_limit = false;  //!< q* is at a joint limit (curvature 0: not computed)
    bool from_start = false;      //!< kp from the descent time from q0 (true) or from kappa at q* (q0 near q*)
};

//! The cost c(q) to minimise, evaluated at setup time only.
using PostureCost = std::function<double(const Eigen::VectorXd&)>;

//! Finds q* from q0 along the self-motion (joint limits respected), kappa there, and kp for gains kd and
//! timing. Throws std::invalid_argument on bad input or when c has no local minimum with kappa > 0.
DescentCalibration calibrate_descent(std::shared_ptr<const RobotModel> model, const PostureCost& cost,
                                     const Eigen::VectorXd& q0, double kd, const DescentTiming& timing = {});
//! The same for a measure (its value as normalised).
DescentCalibration calibrate_descent(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                     const Eigen::VectorXd& q0, double kd, const DescentTiming& timing = {});
//! The same for ElbowUpStrategy's cost c = -z_elbow [m] (elbow_joint as there: -1, the middle joint).
DescentCalibration calibrate_elbow_descent(std::shared_ptr<const RobotModel> model, const Eigen::VectorXd& q0,
                                           int elbow_joint, double kd, const DescentTiming& timing = {});

}  // namespace natmotion
