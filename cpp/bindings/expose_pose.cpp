// Bindings of pose.hpp and pose_projection.hpp: the pose error and the projection onto a tool pose.

#include <string>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "natmotion/algorithm/pose_projection.hpp"
#include "natmotion/math/pose.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

std::string options_repr(const nm::PoseProjectionOptions& o) {
    return std::string("PoseProjectionOptions(constraint=") +
           (o.constraint == nm::PoseConstraint::full_pose ? "full_pose" : "tool_axis") + ", joint_limits=" +
           (o.joint_limits == nm::JointLimitHandling::ignore  ? "ignore"
            : o.joint_limits == nm::JointLimitHandling::clamp ? "clamp"
                                                              : "reject") +
           ", limit_tolerance=" + number(o.limit_tolerance) + ", damping=" + number(o.damping) +
           ", tolerance=" + number(o.tolerance) + ", acceptance=" + number(o.acceptance) +
           ", max_iterations=" + std::to_string(o.max_iterations) + ")";
}

}  // namespace

void bind_pose(py::module_& m) {
    m.def(
        "pose_error",
        [](py::handle from, py::handle to) {
            return vector_out(nm::pose_error(to_frame(from, "from_pose"), to_frame(to, "to_pose")));
        },
        "from_pose"_a, "to_pose"_a, R"doc(
The twist that carries from_pose onto to_pose (both 4x4 homogeneous transforms in the base frame)
in unit time: (6,) = [p_to - p_from; rotation vector of R_to R_from^T], in [m] and [rad]. Exact
down to rounding at any angle (the rotation angle by atan2 of sine and cosine, through the
quaternion): a 1e-8 rad rotation reads 1e-8 rad, where an arccos of the trace reads 0.
)doc");

    py::enum_<nm::PoseConstraint>(m, "PoseConstraint", "Which part of the target pose project_to_pose reaches.")
        .value("full_pose", nm::PoseConstraint::full_pose, "tool position and orientation (6 rows)")
        .value("tool_axis", nm::PoseConstraint::tool_axis,
               "tool position and the direction of the tool z axis; the rotation about it is free (5 rows)");
    py::enum_<nm::JointLimitHandling>(m, "JointLimitHandling", "What project_to_pose does with the joint limits.")
        .value("ignore", nm::JointLimitHandling::ignore, "the limits play no part")
        .value("clamp", nm::JointLimitHandling::clamp, "q is clamped into the limits after every Newton step")
        .value("reject", nm::JointLimitHandling::reject,
               "a result beyond a limit by more than limit_tolerance has status outside_joint_limits");
    py::enum_<nm::PoseProjectionStatus>(m, "PoseProjectionStatus", "How project_to_pose ended.")
        .value("converged", nm::PoseProjectionStatus::converged,
               "on the target (within tolerance, or acceptance after max_iterations)")
        .value("not_converged", nm::PoseProjectionStatus::not_converged, "max_iterations done, still off the target")
        .value("singular", nm::PoseProjectionStatus::singular, "J J^T could not be factored or a step was not finite")
        .value("outside_joint_limits", nm::PoseProjectionStatus::outside_joint_limits,
               "on the target but beyond a joint limit (JointLimitHandling.reject)");

    py::class_<nm::PoseProjectionOptions> options(m, "PoseProjectionOptions", R"doc(
Options of project_to_pose(), given as keywords; project_to_pose() validates them (ValueError
naming the field, its value and the bound), and so does validate().

constraint: PoseConstraint (default full_pose).
joint_limits: JointLimitHandling (default ignore).
limit_tolerance: with reject, how far beyond a limit still counts as within, in [rad] (default 0).
damping: added to the diagonal of J J^T (Levenberg-Marquardt), >= 0 (default 0: exact Newton).
tolerance: stop once |e| ([m] and [rad] stacked) is below this, > 0 (default 1e-12).
acceptance: after max_iterations, |e| below this still counts as converged, >= tolerance (default 1e-9).
max_iterations: Newton steps at most, >= 1 (default 30).
)doc");
    options.def(py::init([](py::kwargs kwargs) {
                    py::object self = py::cast(nm::PoseProjectionOptions{});
                    for (auto item : kwargs) {
                        const std::string key = py::str(item.first);
                        if (key.empty() || key[0] == '_' || key == "validate" || !py::hasattr(self, key.c_str())) {
                            throw py::type_error("PoseProjectionOptions has no field '" + key + "'");
                        }
                        py::setattr(self, key.c_str(), item.second);
                    }
                    return self.cast<nm::PoseProjectionOptions>();
                }),
                "PoseProjectionOptions(**fields): see the class documentation for the fields and defaults.");
    options.def_readwrite("constraint", &nm::PoseProjectionOptions::constraint, "PoseConstraint.");
    options.def_readwrite("joint_limits", &nm::PoseProjectionOptions::joint_limits, "JointLimitHandling.");
    options.def_readwrite("limit_tolerance", &nm::PoseProjectionOptions::limit_tolerance,
                          "With reject: how far beyond a limit still counts as within, in [rad] (>= 0).");
    options.def_readwrite("damping", &nm::PoseProjectionOptions::damping,
                          "Added to the diagonal of J J^T (>= 0; 0: the exact minimum-norm Newton step).");
    options.def_readwrite("tolerance", &nm::PoseProjectionOptions::tolerance,
                          "Stop once |e| ([m] and [rad] stacked) is below this (> 0).");
    options.def_readwrite("acceptance", &nm::PoseProjectionOptions::acceptance,
                          "After max_iterations, |e| below this still counts as converged (>= tolerance).");
    options.def_readwrite("max_iterations", &nm::PoseProjectionOptions::max_iterations, "Newton steps at most (>= 1).");
    options.def("validate", &nm::PoseProjectionOptions::validate,
                "ValueError naming the field, its value and the bound when an option is out of range.");
    options.def("__repr__", &options_repr);

    py::class_<nm::PoseProjectionResult> result(m, "PoseProjectionResult", "Result of project_to_pose().");
    result.def_readonly("status", &nm::PoseProjectionResult::status, "PoseProjectionStatus.");
    result.def_property_readonly("converged", &nm::PoseProjectionResult::converged, "status == converged.");
    result.def_property_readonly(
        "q", [](const nm::PoseProjectionResult& r) { return vector_out(r.q); },
        "The projected configuration (n,), in [rad] (the last iterate when not converged).");
    result.def_readonly("position_error", &nm::PoseProjectionResult::position_error, "|p_target - p(q)|, in [m].");
    result.def_readonly("rotation_error", &nm::PoseProjectionResult::rotation_error,
                        "Rotation angle left, in [rad] (tool_axis: the angle between the tool z axes).");
    result.def_readonly("iterations", &nm::PoseProjectionResult::iterations, "Newton steps taken.");
    result.def("__repr__", [](const nm::PoseProjectionResult& r) {
        return std::string("<natmotion.PoseProjectionResult ") + nm::to_string(r.status) + " after " +
               std::to_string(r.iterations) + " steps, " + number(r.position_error) + " m, " +
               number(r.rotation_error) + " rad>";
    });

    m.def(
        "project_to_pose",
        [](const Robot& robot, py::handle target, py::handle q0, const nm::PoseProjectionOptions& options) {
            const Robot::Workspace w(robot);
            return nm::project_to_pose(*robot.model, *w, to_frame(target, "target"), robot.q(q0, "q0"), options);
        },
        "robot"_a, "target"_a, "q0"_a, "options"_a = nm::PoseProjectionOptions{}, R"doc(
q0 carried onto the tool pose `target` (4x4 homogeneous transform, base frame) by Newton steps
along the (damped) minimum-norm inverse of the tool Jacobian: dq = J^T (J J^T + damping I)^-1 e,
e = pose_error(tool pose, target) (with PoseConstraint.tool_axis, the position and the tool z axis
only). q0 (dof entries, in [rad]) may lie outside the joint limits. Returns a PoseProjectionResult
(its status says whether the pose was reached); ValueError for invalid options.
)doc");
}

}  // namespace natmotion_python
