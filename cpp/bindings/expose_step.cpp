// The real-time step: SelfMotionLimits, StepOptions, StepStatus, RealtimeStep, ActiveStepOptions
// (the defaults of make_step) and the descent timing (DescentTiming, calibrate_descent).

#include <iterator>
#include <utility>

#include "natmotion/control/descent_timing.hpp"
#include "natmotion/control/make_step.hpp"
#include "natmotion/control/step.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

//! An array of exactly n entries for the real-time step: sizes and types are checked, values are
//! not (non-finite entries are the step's to report). Zero-copy for a C-contiguous float64 array.
FloatArray step_array(py::handle obj, const char* name, py::ssize_t n) {
    FloatArray a = float_array(obj, name);
    if (a.ndim() != 1 || a.shape(0) != n) {
        throw py::value_error(std::string(name) + " must be a 1-D array with " + std::to_string(n) + " entries, got " +
                              (a.ndim() == 0 ? std::string("a scalar") : "shape " + shape_string(a)));
    }
    return a;
}

std::string limits_repr(const nm::SelfMotionLimits& l) {
    return "SelfMotionLimits(joint_speed=" + number(l.joint_speed) + ", link_speed=" + number(l.link_speed) +
           ", joint_acceleration=" + number(l.joint_acceleration) + ")";
}

void bind_self_motion_limits(py::module_& m) {
    const nm::SelfMotionLimits d;
    py::class_<nm::SelfMotionLimits> limits(m, "SelfMotionLimits", R"doc(
Bounds on the self-motion a RealtimeStep commands (its velocity qd_s in the null space of the
tool); see step.hpp for the reasons of the defaults (ISO 10218-1 reduced speed, ISO/TS 15066).

joint_speed: |qd_s|, Euclidean norm over the joints, in [rad/s] (default 0.5).
link_speed: speed of every link frame origin due to qd_s, in [m/s] (default 0.25).
joint_acceleration: |change of qd_s| per second, in [rad/s^2] (default 2).
Every field > 0; float("inf") switches a bound off. SelfMotionLimits.unbounded(): all off.
)doc");
    limits.def(py::init([](double joint_speed, double link_speed, double joint_acceleration) {
                   const nm::SelfMotionLimits l{joint_speed, link_speed, joint_acceleration};
                   l.validate();
                   return l;
               }),
               py::kw_only(), "joint_speed"_a = d.joint_speed, "link_speed"_a = d.link_speed,
               "joint_acceleration"_a = d.joint_acceleration,
               "SelfMotionLimits(*, joint_speed=0.5 [rad/s], link_speed=0.25 [m/s], joint_acceleration=2 [rad/s^2]).");
    const std::pair<const char*, double nm::SelfMotionLimits::*> fields[] = {
        {"joint_speed", &nm::SelfMotionLimits::joint_speed},
        {"link_speed", &nm::SelfMotionLimits::link_speed},
        {"joint_acceleration", &nm::SelfMotionLimits::joint_acceleration}};
    for (const auto& [name, field] : fields) validated_field(limits, name, field, "Bound (> 0, inf: off).");
    limits.def_static("unbounded", &nm::SelfMotionLimits::unbounded, "Every bound off (the paper's descent).");
    limits.def("__repr__", &limits_repr);
}

void bind_descent_timing(py::module_& m) {
    const nm::DescentTiming d;
    py::class_<nm::DescentTiming> timing(m, "DescentTiming", R"doc(
How calibrate_descent() chooses the spring gain kp of the descent (20): kp = kd / (tau kappa), kappa
the curvature of the cost along the self-motion at its optimum, so that the self-motion settles onto
the optimum with time constant tau (descent_timing.hpp).

time_constant: tau, in [s] (default 2). probe_step: arc length of the curvature probes, in [rad]
(default 0.02). search_step: first step of the search for the optimum, in [rad] (default 0.05).
max_search_steps: steps of the search at most (default 400).
)doc");
    timing.def(py::init([](double time_constant, double probe_step, double search_step, int max_search_steps) {
                   const nm::DescentTiming t{time_constant, probe_step, search_step, max_search_steps};
                   t.validate();
                   return t;
               }),
               py::kw_only(), "time_constant"_a = d.time_constant, "probe_step"_a = d.probe_step,
               "search_step"_a = d.search_step, "max_search_steps"_a = d.max_search_steps);
    validated_field(timing, "time_constant", &nm::DescentTiming::time_constant, "tau, in [s] (> 0).");
    validated_field(timing, "probe_step", &nm::DescentTiming::probe_step, "In [rad] (> 0).");
    validated_field(timing, "search_step", &nm::DescentTiming::search_step, "In [rad] (> 0).");
    timing.def_readonly("max_search_steps", &nm::DescentTiming::max_search_steps);
    timing.def("__repr__", [](const nm::DescentTiming& t) {
        return "DescentTiming(time_constant=" + number(t.time_constant) + ", probe_step=" + number(t.probe_step) +
               ", search_step=" + number(t.search_step) + ", max_search_steps=" + std::to_string(t.max_search_steps) +
               ")";
    });
    py::class_<nm::DescentCalibration> calibration(m, "DescentCalibration", "Result of calibrate_descent().");
    calibration.def_property_readonly(
        "q_optimum", [](const nm::DescentCalibration& c) { return vector_out(c.q_optimum); },
        "Local optimum q* along the self-motion from q0 (n,), in [rad].");
    calibration.def_readonly("distance", &nm::DescentCalibration::distance, "Arc length from q0 to q*, in [rad].");
    calibration.def_readonly("curvature", &nm::DescentCalibration::curvature,
                             "kappa = d^2 c / ds^2 at q*, in [units of c / rad^2].");
    calibration.def_readonly("kp", &nm::DescentCalibration::kp, "kd / (tau kappa).");
    calibration.def_readonly("at_joint_limit", &nm::DescentCalibration::at_joint_limit,
                             "q* at a joint limit (kappa from the secant through q0 and q*).");
    m.def(
        "calibrate_descent",
        [](const Robot& r, const PyMeasure& measure, py::handle q0, double kd, const nm::DescentTiming& t) {
            const Vector q = r.q(q0, "q0");
            return nm::calibrate_descent(r.model, measure.measure, q, kd, t);
        },
        "robot"_a, "measure"_a, "q0"_a, "kd"_a = nm::SentisGains{}.kd, "timing"_a = nm::DescentTiming{},
        "Optimum of the measure along the self-motion from q0, its curvature there and kp = kd / (tau kappa). "
        "ValueError when there is no local minimum with curvature > 0.");
    m.def(
        "calibrate_elbow_descent",
        [](const Robot& r, py::handle q0, int elbow_joint, double kd, const nm::DescentTiming& t) {
            const Vector q = r.q(q0, "q0");
            return nm::calibrate_elbow_descent(r.model, q, elbow_joint, kd, t);
        },
        "robot"_a, "q0"_a, "elbow_joint"_a = -1, "kd"_a = nm::SentisGains{}.kd, "timing"_a = nm::DescentTiming{},
        "calibrate_descent() for ElbowUpStrategy's cost -z_elbow [m].");
}

}  // namespace

std::vector<PyObject*>& status_objects() {
    static auto* objects = new std::vector<PyObject*>();  // never freed: outlives the interpreter's teardown
    return *objects;
}

void bind_step(py::module_& m) {
    // --- SelfMotionLimits, StepOptions, StepStatus, RealtimeStep ---------------------------------
    bind_self_motion_limits(m);
    const nm::StepOptions default_step;
    py::class_<nm::StepOptions> step_options(m, "StepOptions", R"doc(
Options of the real-time step (RealtimeStep); every field is validated on construction and
assignment (ValueError naming the field).

max_position_jump: largest accepted tool displacement in one step, in [m] (> 0; default 0.005).
max_rotation_jump: largest accepted tool rotation in one step, in [rad] (> 0; default 0.05).
quaternion_tolerance: accepted | |quaternion| - 1 |, inside which it is renormalised (in (0, 1);
    default 1e-3).
limit_tolerance: a measured q may exceed a joint limit by this much, in [rad] (>= 0; default 1e-6).
projection_iterations: Newton steps onto the measured pose at most (>= 1; default 4).
projection_tolerance: stop when the pose error is below this, in [m] and [rad] (> 0; default 1e-10).
resync_tolerance: a measured q whose tool pose is within this of the measured pose may resync
    the simulation, in [m] and [rad] (> 0; default 1e-3).
)doc");
    step_options.def(
        py::init([](double max_position_jump, double max_rotation_jump, double quaternion_tolerance,
                    double limit_tolerance, int projection_iterations, double projection_tolerance,
                    double resync_tolerance, py::object self_motion) {
            nm::StepOptions o;
            if (!self_motion.is_none()) {
                o.self_motion = object_arg<nm::SelfMotionLimits>(self_motion, "self_motion", "a SelfMotionLimits");
            }
            o.max_position_jump = max_position_jump;
            o.max_rotation_jump = max_rotation_jump;
            o.quaternion_tolerance = quaternion_tolerance;
            o.limit_tolerance = limit_tolerance;
            o.projection_iterations = projection_iterations;
            o.projection_tolerance = projection_tolerance;
            o.resync_tolerance = resync_tolerance;
            o.validate();
            return o;
        }),
        py::kw_only(), "max_position_jump"_a = default_step.max_position_jump,
        "max_rotation_jump"_a = default_step.max_rotation_jump,
        "quaternion_tolerance"_a = default_step.quaternion_tolerance,
        "limit_tolerance"_a = default_step.limit_tolerance,
        "projection_iterations"_a = default_step.projection_iterations,
        "projection_tolerance"_a = default_step.projection_tolerance,
        "resync_tolerance"_a = default_step.resync_tolerance, "self_motion"_a = py::none(),
        "StepOptions(*, max_position_jump=0.005 [m], max_rotation_jump=0.05 [rad], quaternion_tolerance=1e-3, "
        "limit_tolerance=1e-6 [rad], projection_iterations=4, projection_tolerance=1e-10, resync_tolerance=1e-3, "
        "self_motion=None (SelfMotionLimits())).");
    step_options.def_property(
        "self_motion",
        py::cpp_function([](nm::StepOptions& o) -> nm::SelfMotionLimits& { return o.self_motion; },
                         py::return_value_policy::reference_internal),
        [](nm::StepOptions& o, py::handle v) {
            o.self_motion = object_arg<nm::SelfMotionLimits>(v, "self_motion", "a SelfMotionLimits");
        },
        "SelfMotionLimits: the bounds on the commanded self-motion (edited in place).");
    validated_field(step_options, "max_position_jump", &nm::StepOptions::max_position_jump,
                    "Largest accepted tool displacement in one step, in [m] (> 0).");
    validated_field(step_options, "max_rotation_jump", &nm::StepOptions::max_rotation_jump,
                    "Largest accepted tool rotation in one step, in [rad] (> 0).");
    validated_field(step_options, "quaternion_tolerance", &nm::StepOptions::quaternion_tolerance,
                    "Accepted | |quaternion| - 1 |, in (0, 1); inside it the quaternion is renormalised.");
    validated_field(step_options, "limit_tolerance", &nm::StepOptions::limit_tolerance,
                    "A measured q may exceed a joint limit by this much, in [rad] (>= 0).");
    validated_field(step_options, "projection_iterations", &nm::StepOptions::projection_iterations,
                    "Newton steps onto the measured pose at most (>= 1).");
    validated_field(step_options, "projection_tolerance", &nm::StepOptions::projection_tolerance,
                    "Projection stops when the pose error is below this, in [m] and [rad] (> 0).");
    validated_field(step_options, "resync_tolerance", &nm::StepOptions::resync_tolerance,
                    "A measured q whose tool pose is within this of the measured pose may resync the simulation, in "
                    "[m] and [rad] (> 0).");
    step_options.def("__repr__", [](const nm::StepOptions& o) {
        return "StepOptions(max_position_jump=" + number(o.max_position_jump) +
               ", max_rotation_jump=" + number(o.max_rotation_jump) +
               ", quaternion_tolerance=" + number(o.quaternion_tolerance) +
               ", limit_tolerance=" + number(o.limit_tolerance) +
               ", projection_iterations=" + std::to_string(o.projection_iterations) +
               ", projection_tolerance=" + number(o.projection_tolerance) +
               ", resync_tolerance=" + number(o.resync_tolerance) + ", self_motion=" + limits_repr(o.self_motion) + ")";
    });

    using S = nm::StepStatus;
    py::enum_<S> status(m, "StepStatus", R"doc(
Result of RealtimeStep.step(). Every value but ok means the input was rejected: q_desired keeps
its last valid value (never NaN), and good input afterwards resumes. str(status) is its name.
)doc");
    const std::pair<S, const char*> statuses[] = {
        {S::ok, "The step was taken; q_desired is new."},
        {S::not_initialized, "No reset() yet and no usable measured q."},
        {S::invalid_pose, "NaN or inf in the position or quaternion."},
        {S::non_unit_quaternion, "Quaternion norm off 1 by more than quaternion_tolerance."},
        {S::pose_jump, "The pose moved more than max_position_jump / max_rotation_jump since the last accepted one."},
        {S::invalid_configuration, "NaN or inf in the measured q."},
        {S::configuration_out_of_limits, "Measured q outside the joint limits (by more than limit_tolerance)."},
        {S::projection_failed, "The simulated tool could not be brought onto the pose (singular)."},
        {S::simulation_diverged, "The simulation produced a non-finite state (rolled back)."},
        {S::joint_limit_reached, "Following the pose would take a joint past its limit."},
        {S::velocity_limit,
         "q_desired would move a joint faster than its velocity limit (RealtimeStep.velocity_limited_joint)."},
    };
    for (const auto& [value, doc] : statuses) status.value(nm::to_string(value), value, doc);
    status.attr("__str__") =
        py::cpp_function([](S s) { return std::string(nm::to_string(s)); }, py::is_method(status), py::name("__str__"));
    auto& objects = status_objects();
    objects.assign(std::size(statuses), nullptr);
    for (const auto& [value, doc] : statuses) {
        (void)doc;
        py::object member = status.attr(nm::to_string(value));
        objects[static_cast<std::size_t>(value)] = member.release().ptr();  // a reference kept for good
    }

    py::class_<nm::RealtimeStep, std::shared_ptr<nm::RealtimeStep>> realtime(m, "RealtimeStep", R"doc(
The 1 ms step of Fig. 7 (docs/method.md "Real-time implementation on the robot"): each control
period the measured tool pose x_EE becomes the tool pose of the simulated arm, the simulation
advances one period under the null-space controller (22), and its joint angles q_desired are the
target of the robot's null-space joint impedance. q_desired never leaves the joint limits.

RealtimeStep(simulation, options=StepOptions()); then reset(q0).
step() never raises on bad values (NaN or inf, a non-unit quaternion, a pose jump, a bad
measured q): it returns a StepStatus and keeps the last valid q_desired. Only wrong array sizes
or types raise (ValueError / TypeError).
)doc");
    realtime.def(py::init([](py::object sim, py::object options) {
                     auto s = shared_arg<nm::Simulation>(sim, "simulation", "a Simulation");
                     const nm::StepOptions& o = object_arg<nm::StepOptions>(options, "options", "a StepOptions");
                     return std::make_shared<nm::RealtimeStep>(std::move(s), o);
                 }),
                 "simulation"_a, "options"_a = nm::StepOptions{}, "RealtimeStep(simulation, options=StepOptions()).");
    realtime.def(
        "reset",
        [](nm::RealtimeStep& r, py::handle q) {
            const nm::RobotModel& model = *r.simulation()->model();
            r.reset(to_vector(q, "q", model.dof()));
        },
        "q"_a, "Start (or restart) at q in [rad], at rest: q_desired = q. ValueError for a bad q (size, NaN, limits).");
    realtime.def(
        "step",
        [](nm::RealtimeStep& r, py::handle position, py::handle quaternion, py::handle measured_q) {
            const FloatArray p = step_array(position, "position", 3);
            const FloatArray w = step_array(quaternion, "quaternion_wxyz", 4);
            const Eigen::Vector3d pv(p.data()[0], p.data()[1], p.data()[2]);
            const Eigen::Vector4d wv(w.data()[0], w.data()[1], w.data()[2], w.data()[3]);
            S result;
            if (measured_q.is_none()) {
                result = r.step(pv, wv);
            } else {
                const FloatArray q = step_array(measured_q, "measured_q", r.simulation()->model()->dof());
                result = r.step(pv, wv, q.data());
            }
            return py::reinterpret_borrow<py::object>(status_objects()[static_cast<std::size_t>(result)]);
        },
        "position"_a, "quaternion_wxyz"_a, "measured_q"_a = py::none(),
        "One control period. position: measured tool position in the base frame, in [m] (3 entries); "
        "quaternion_wxyz: its orientation (w, x, y, z) (4 entries); measured_q: optional measured joint angles "
        "in [rad] (dof entries), validated, and used to start or resync the simulation when none is running or "
        "the last input was rejected. Returns a StepStatus; never raises on bad values, only on wrong sizes.");
    realtime.def_property_readonly(
        "q_desired", [](const nm::RealtimeStep& r) { return vector_out(r.q_desired()); },
        "Joint target for the robot's null-space impedance: the last valid simulated q "
        "(n,), in [rad].");
    realtime.def_property_readonly(
        "q", [](const nm::RealtimeStep& r) { return vector_out(r.q()); }, "Simulated joint angles (n,), in [rad].");
    realtime.def_property_readonly(
        "qd", [](const nm::RealtimeStep& r) { return vector_out(r.qd()); }, "Simulated joint speeds (n,), in [rad/s].");
    realtime.def_property_readonly(
        "position_error", &nm::RealtimeStep::position_error,
        "Distance of the simulated tool from the pose after the last accepted step, in [m].");
    realtime.def_property_readonly(
        "rotation_error", &nm::RealtimeStep::rotation_error,
        "Rotation of the simulated tool from the pose after the last accepted step, in [rad].");
    realtime.def_property_readonly("limited", &nm::RealtimeStep::limited,
                                   "True when the last step's self-motion was dropped at a joint limit.");
    realtime.def_property_readonly(
        "self_motion_velocity", [](const nm::RealtimeStep& r) { return vector_out(r.self_motion_velocity()); },
        "Self-motion velocity qd_s = N qd of the last accepted step, after the bounds (n,), in [rad/s].");
    realtime.def_property_readonly(
        "self_motion_link_speed", &nm::RealtimeStep::self_motion_link_speed,
        "Largest speed of a link frame origin due to the last step's self-motion, in [m/s].");
    realtime.def_property_readonly("self_motion_bounded", &nm::RealtimeStep::self_motion_bounded,
                                   "True when the last step's self-motion was scaled down by a bound.");
    realtime.def_property_readonly(
        "acceleration_infeasible", &nm::RealtimeStep::acceleration_infeasible,
        "True when the last step could not keep |qd_s(k) - qd_s(k-1)| within joint_acceleration * dt: the null space "
        "turned too fast, or a joint limit came closer than the braking distance (near a singularity, or the hand "
        "pushing a joint towards its limit).");
    realtime.def_property_readonly(
        "velocity_limited_joint", &nm::RealtimeStep::velocity_limited_joint,
        "The joint whose velocity limit the last step's q_desired would have exceeded (status velocity_limit), else "
        "-1.");
    realtime.def_static("brake_speed", &nm::RealtimeStep::brake_speed, "distance"_a, "deceleration"_a, "dt"_a,
                        "The largest speed [rad/s] at which a joint distance [rad] from its limit still stops before "
                        "it at deceleration [rad/s^2] in steps of dt [s] (v^2 + a dt v = 2 a d).");
    realtime.def_property_readonly("initialized", &nm::RealtimeStep::initialized,
                                   "True once reset() or a usable measured q has started the simulation.");
    realtime.def_property_readonly("simulation", &nm::RealtimeStep::simulation, "The Simulation.");
    realtime.def_property_readonly(
        "options", [](const nm::RealtimeStep& r) { return nm::StepOptions(r.options()); }, "The StepOptions (a copy).");
    realtime.def_property_readonly(
        "dof", [](const nm::RealtimeStep& r) { return r.simulation()->model()->dof(); }, "Number of joints (n).");

    // --- ActiveStepOptions: the defaults of make_step, defined once in C++ (make_step.hpp) -------
    py::class_<nm::ActiveStepOptions> active_options(m, "ActiveStepOptions", R"doc(
What the default 'active' step is made of (C++: natmotion::make_active_step); the defaults are
defined once, in C++, and natmotion.controllers.make_step reads them from here. The measure is
mass_weight * mass (8) + friction_weight * friction_force(speed) (15), each divided by its magnitude
at q0, plus joint_limits(joint_limit_margin, joint_limit_weight); the friction (23) has tau_max [Nm]
and beta [s/rad]; speed is in [m/s]. Values are checked where they are used (Measure, AtanFriction).
)doc");
    active_options.def(py::init<>(), "ActiveStepOptions() with the defaults.");
    active_options.def_readwrite("mass_weight", &nm::ActiveStepOptions::mass_weight, "Weight of the mass term (8).");
    active_options.def_readwrite("friction_weight", &nm::ActiveStepOptions::friction_weight,
                                 "Weight of the friction force term (15).");
    active_options.def_readwrite("speed", &nm::ActiveStepOptions::speed, "Potential tool speed s of (15), in [m/s].");
    active_options.def_readwrite("tau_max", &nm::ActiveStepOptions::tau_max, "Friction (23) sliding torque, in [Nm].");
    active_options.def_readwrite("beta", &nm::ActiveStepOptions::beta, "Friction (23) slope, in [s/rad].");
    active_options.def_readwrite("joint_limit_margin", &nm::ActiveStepOptions::joint_limit_margin,
                                 "The barrier starts this fraction of each joint's range from a limit.");
    active_options.def_readwrite("joint_limit_weight", &nm::ActiveStepOptions::joint_limit_weight,
                                 "Weight of the joint-limit barrier (not normalised).");
    active_options.def_readwrite("gains", &nm::ActiveStepOptions::gains, "SentisGains of the descent (20).");
    active_options.def_readwrite("timing", &nm::ActiveStepOptions::timing, "GradientTiming of the gradient.");
    active_options.def_readwrite("step", &nm::ActiveStepOptions::step, "StepOptions of the RealtimeStep.");
    active_options.def_readwrite("time_constant", &nm::ActiveStepOptions::time_constant,
                                 "Time constant tau of the descent, in [s]: > 0 sets kp from it and w_max = inf "
                                 "(descent_timing.hpp); 0: the gains as given.");
    active_options.def(
        "terms", [](const nm::ActiveStepOptions& o) { return nm::default_active_terms(o); },
        "The MeasureTerms of the default measure (scales 1; Measure.normalize_at(q0) sets them).");
    bind_descent_timing(m);
}

}  // namespace natmotion_python
