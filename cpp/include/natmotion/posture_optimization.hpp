#pragma once
//! Local posture optimum for a fixed tool pose (method.md eq. 19-20): the arm is simulated under the
//! controller (22) with the active strategy while the real-time step holds the tool on the pose, until
//! it comes to rest. Used to precompute q* for the fixed_posture strategy, and by the studies.

#include <memory>

#include <Eigen/Core>

#include "natmotion/measures.hpp"
#include "natmotion/strategies.hpp"

namespace natmotion {

struct PostureOptimizationOptions {
    SentisGains gains;                    //!< paper: kp 50, kd 10, w_max 10 rad/s
    GradientTiming timing = GradientTiming::zero_order_hold;
    double dt = 1e-3;                     //!< control period, in [s]
    double max_time = 30.0;               //!< give up after this much simulated time, in [s]
    double speed_tolerance = 1e-6;        //!< converged when |qd| stays below this, in [rad/s] ...
    double settle_time = 0.05;            //!< ... for this long, in [s]
    double limit_margin = 1e-3;           //!< a joint this close to a limit counts as stopped at the limit, in [rad]
};

struct PostureOptimizationResult {
    Eigen::VectorXd q;          //!< final configuration, in [rad]
    double value = 0.0;         //!< measure at q
    double initial_value = 0.0; //!< measure at the start
    double time = 0.0;          //!< simulated time used, in [s]
    bool converged = false;     //!< came to rest within max_time
    bool at_joint_limit = false;  //!< some joint ended within limit_margin of a limit
    double tool_position_error = 0.0;  //!< final distance of the tool from the start pose, in [m]
    double tool_rotation_error = 0.0;  //!< in [rad]
};

//! Optimize from q0 keeping the tool pose of q0. Throws std::invalid_argument on bad q0 or options.
PostureOptimizationResult optimize_posture(std::shared_ptr<const RobotModel> model, const Measure& measure,
                                           const Eigen::VectorXd& q0, const PostureOptimizationOptions& options = {});

}  // namespace natmotion
