#pragma once
//! Putting a configuration back on a tool pose: Newton steps along the (optionally damped)
//! minimum-norm inverse of the tool Jacobian, dq = J^T (J J^T + damping I)^-1 e, e = pose_error().
//! The one projection of the offline code: the posture optimisation's descent between its steps,
//! the self-motion path of the descent calibration, the studies' self-motion sweep and the trials'
//! start postures. It allocates (setup time and offline only); the real-time step projects with its
//! own preallocated, dynamically consistent inverse (step.hpp).

#include <Eigen/Core>
#include <kdl/frames.hpp>

#include "natmotion/model/data.hpp"
#include "natmotion/model/model.hpp"

namespace natmotion {

//! Which part of the target pose the projection reaches.
enum class PoseConstraint {
    full_pose,  //!< tool position and orientation (6 rows)
    tool_axis,  //!< tool position and the direction of the tool z axis; the rotation about it is free (5 rows)
};

//! What the projection does with the joint limits of the model.
enum class JointLimitHandling {
    ignore,  //!< the limits play no part (e.g. to trace a whole self-motion loop)
    clamp,   //!< q is clamped into the limits after every Newton step
    reject,  //!< a projected q beyond a limit by more than limit_tolerance is reported as outside_joint_limits
};

struct PoseProjectionOptions {
    PoseConstraint constraint = PoseConstraint::full_pose;
    JointLimitHandling joint_limits = JointLimitHandling::ignore;
    //! reject: how far beyond a limit still counts as within [rad] ([m] for prismatic joints), >= 0
    double limit_tolerance = 0.0;
    //! Levenberg-Marquardt damping added to the diagonal of J J^T (SI, rows in [m] and [rad]), >= 0;
    //! 0: the exact minimum-norm Newton step
    double damping = 0.0;
    //! the iteration stops once |e| (position [m] and rotation [rad] stacked) is below this, > 0
    double tolerance = 1e-12;
    //! after max_iterations, |e| below this still counts as converged (>= tolerance)
    double acceptance = 1e-9;
    int max_iterations = 30;  //!< Newton steps at most, >= 1

    //! std::invalid_argument naming the field, its value and the bound when an option is out of range.
    void validate() const;
};

enum class PoseProjectionStatus {
    converged,             //!< on the target (within tolerance, or acceptance after max_iterations)
    not_converged,         //!< max_iterations done, |e| still above acceptance
    singular,              //!< J J^T could not be factored or a step was not finite (at a singularity)
    outside_joint_limits,  //!< on the target but beyond a joint limit (JointLimitHandling::reject)
};

//! "converged", "not_converged", ...
const char* to_string(PoseProjectionStatus status) noexcept;

struct PoseProjectionResult {
    PoseProjectionStatus status = PoseProjectionStatus::not_converged;
    Eigen::VectorXd q;            //!< the projected configuration (the last iterate when not converged)
    double position_error = 0.0;  //!< |p_target - p(q)| [m]
    double rotation_error = 0.0;  //!< rotation angle left [rad] (tool_axis: angle between the tool z axes)
    int iterations = 0;           //!< Newton steps taken
    bool converged() const noexcept { return status == PoseProjectionStatus::converged; }
};

//! q0 carried onto `target` (base frame) by Newton steps; data holds the kinematics at result.q
//! afterwards. q0 needs model.dof() finite entries (std::invalid_argument otherwise); it may lie
//! outside the joint limits. Throws std::invalid_argument for invalid options (validate()).
PoseProjectionResult project_to_pose(const RobotModel& model, Data& data, const KDL::Frame& target,
                                     const Eigen::VectorXd& q0, const PoseProjectionOptions& options = {});

}  // namespace natmotion
