// optimize_posture: the local optimum of a measure for a tool pose, and its options and result.

#include <string>
#include <utility>

#include "natmotion/sim/posture_optimization.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

void bind_posture_optimization(py::module_& m) {
    // --- posture optimization -------------------------------------------------------------------
    py::enum_<nm::PostureOptimizationMethod>(m, "PostureOptimizationMethod", R"doc(
How optimize_posture() reaches the local optimum: simulation (the paper's controller (22) with
Sentis' descent (20), held on the pose by the real-time step) or kinematic (steepest descent along
the self-motion with pose correction; fast).
)doc")
        .value("simulation", nm::PostureOptimizationMethod::simulation)
        .value("kinematic", nm::PostureOptimizationMethod::kinematic);

    py::class_<nm::PostureOptimizationOptions> po_options(m, "PostureOptimizationOptions", R"doc(
Options of optimize_posture(), given as keywords; validated (ValueError naming the field, its value
and the bound) when constructed and by optimize_posture(), not on assignment: the relations between
fields (min_step <= initial_step <= max_step) would depend on the order of assignment.

method: PostureOptimizationMethod (default simulation).
respect_joint_limits: stop at a joint limit (default True) or ignore the limits after q0.
limit_margin: a joint this close to a limit counts as stopped at the limit, in [rad] (default 1e-3).
Simulation method:
  gains: SentisGains of the active strategy (paper: kp 50, kd 10, w_max 10 rad/s).
  timing: GradientTiming (default zero_order_hold).
  dt: control period, in [s] (default 1e-3).
  max_time: give up after this much simulated time, in [s] (default 30).
  speed_tolerance: at rest when |N qd| stays below this, in [rad/s] (default 1e-6) ...
  settle_time: ... for this long, in [s] (default 0.05) ...
  rest_gradient_tolerance: ... and converged when |N grad c| also stays below this meanwhile, in [units
    of c per rad] (default inf: no gradient test, status stationary). speed_tolerance * kd / kp matches
    speed_tolerance: in the overdamped end of the descent kd qd = -kp N grad c.
  stop_when_blocked: joint_limit on the second step in a row that a joint limit stops (default True): that
    step starts from rest and ends where it began, so every later step repeats it; False waits settle_time.
Kinematic method:
  initial_step, max_step, min_step: step lengths along the projected gradient, in [rad]
    (defaults 0.05, 0.2, 1e-9; no decrease at min_step: status no_descent).
  gradient_tolerance: converged when |N grad c| is below this, in [units of c per rad] (default 1e-9).
  max_iterations: descent steps tried before giving up (default 10000).
)doc");
    po_options.def(py::init([](py::kwargs kwargs) {
                       py::object self = py::cast(nm::PostureOptimizationOptions{});
                       for (auto item : kwargs) {
                           const std::string key = py::str(item.first);
                           if (key.empty() || key[0] == '_' || !py::hasattr(self, key.c_str())) {
                               throw py::type_error("PostureOptimizationOptions has no field '" + key + "'");
                           }
                           py::setattr(self, key.c_str(), item.second);
                       }
                       const auto options = self.cast<nm::PostureOptimizationOptions>();
                       options.validate();
                       return options;
                   }),
                   "PostureOptimizationOptions(**fields): see the class documentation for the fields and defaults.");
    po_options.def_property(
        "method", [](const nm::PostureOptimizationOptions& o) { return o.method; },
        [](nm::PostureOptimizationOptions& o, py::handle v) {
            if (!py::isinstance<nm::PostureOptimizationMethod>(v)) {
                throw py::type_error("method must be a PostureOptimizationMethod, got " + type_name(v));
            }
            o.method = v.cast<nm::PostureOptimizationMethod>();
        },
        "PostureOptimizationMethod.");
    struct Flag {
        const char* name;
        bool nm::PostureOptimizationOptions::* field;
        const char* doc;
    };
    const Flag flags[] = {
        {"respect_joint_limits", &nm::PostureOptimizationOptions::respect_joint_limits,
         "Stop at a joint limit (True) or ignore the limits after q0."},
        {"stop_when_blocked", &nm::PostureOptimizationOptions::stop_when_blocked,
         "Simulation: joint_limit on the second step in a row that a joint limit stops (True) or after settle_time."}};
    for (const Flag& flag : flags) {
        po_options.def_property(
            flag.name, [field = flag.field](const nm::PostureOptimizationOptions& o) { return o.*field; },
            [name = std::string(flag.name), field = flag.field](nm::PostureOptimizationOptions& o, py::handle v) {
                if (!py::isinstance<py::bool_>(v)) throw py::type_error(name + " must be a bool, got " + type_name(v));
                o.*field = v.cast<bool>();
            },
            flag.doc);
    }
    po_options.def_property(
        "timing", [](const nm::PostureOptimizationOptions& o) { return o.timing; },
        [](nm::PostureOptimizationOptions& o, py::handle v) { o.timing = timing_arg(v); }, "GradientTiming.");
    po_options.def_property(
        "max_iterations", [](const nm::PostureOptimizationOptions& o) { return o.max_iterations; },
        [](nm::PostureOptimizationOptions& o, py::handle v) {
            if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) {
                throw py::type_error("max_iterations must be an int, got " + type_name(v));
            }
            o.max_iterations = v.cast<int>();
        },
        "Kinematic method: descent steps tried before giving up (>= 1).");
    const std::pair<const char*, double nm::PostureOptimizationOptions::*> fields[] = {
        {"initial_step", &nm::PostureOptimizationOptions::initial_step},
        {"max_step", &nm::PostureOptimizationOptions::max_step},
        {"min_step", &nm::PostureOptimizationOptions::min_step},
        {"gradient_tolerance", &nm::PostureOptimizationOptions::gradient_tolerance},
        {"dt", &nm::PostureOptimizationOptions::dt},
        {"max_time", &nm::PostureOptimizationOptions::max_time},
        {"speed_tolerance", &nm::PostureOptimizationOptions::speed_tolerance},
        {"settle_time", &nm::PostureOptimizationOptions::settle_time},
        {"rest_gradient_tolerance", &nm::PostureOptimizationOptions::rest_gradient_tolerance},
        {"limit_margin", &nm::PostureOptimizationOptions::limit_margin}};
    for (const auto& [name, field] : fields) po_options.def_readwrite(name, field, "See the class documentation.");
    po_options.def_property(
        "gains",
        py::cpp_function([](nm::PostureOptimizationOptions& o) -> nm::SentisGains& { return o.gains; },
                         py::return_value_policy::reference_internal),
        [](nm::PostureOptimizationOptions& o, py::handle v) { o.gains = gains_arg(v); },
        "SentisGains of the active strategy (edited in place).");
    po_options.def("__repr__", [](const nm::PostureOptimizationOptions& o) {
        return std::string("PostureOptimizationOptions(method=") +
               (o.method == nm::PostureOptimizationMethod::simulation ? "simulation" : "kinematic") +
               ", respect_joint_limits=" + (o.respect_joint_limits ? "True" : "False") +
               ", limit_margin=" + number(o.limit_margin) + ", gains=" + gains_repr(o.gains) +
               ", timing=" + timing_string(o.timing) + ", dt=" + number(o.dt) + ", max_time=" + number(o.max_time) +
               ", speed_tolerance=" + number(o.speed_tolerance) + ", settle_time=" + number(o.settle_time) +
               ", rest_gradient_tolerance=" + number(o.rest_gradient_tolerance) +
               ", stop_when_blocked=" + (o.stop_when_blocked ? "True" : "False") +
               ", initial_step=" + number(o.initial_step) + ", max_step=" + number(o.max_step) +
               ", min_step=" + number(o.min_step) + ", gradient_tolerance=" + number(o.gradient_tolerance) +
               ", max_iterations=" + std::to_string(o.max_iterations) + ")";
    });

    using Status = nm::PostureOptimizationStatus;
    py::enum_<Status> status(m, "PostureOptimizationStatus", R"doc(
Why optimize_posture() stopped (N: the kinematic null-space projector of the tool at q).
converged: at a stationary point (simulation: |N qd| < speed_tolerance and |N grad c| <
    rest_gradient_tolerance for settle_time; kinematic: |N grad c| < gradient_tolerance).
stationary: simulation without the gradient test: at rest for settle_time.
no_descent: kinematic: no step longer than min_step decreases c.
joint_limit: stopped against a joint limit that blocks the descent (respect_joint_limits).
step_rejected: simulation: the real-time step rejected a step (result.step_status says why).
time_limit: simulation: still moving after max_time.
iteration_limit: kinematic: max_iterations steps tried.
not_finite: kinematic: the measure or its gradient is not finite.
str(status) is its name.
)doc");
    for (Status s : {Status::converged, Status::stationary, Status::no_descent, Status::joint_limit,
                     Status::step_rejected, Status::time_limit, Status::iteration_limit, Status::not_finite}) {
        status.value(nm::to_string(s), s);
    }
    status.def("__str__", [](Status s) { return std::string(nm::to_string(s)); });

    py::class_<nm::PostureOptimizationResult> po_result(m, "PostureOptimizationResult", R"doc(
Result of optimize_posture(): the local optimum of the measure for the tool pose of q0, and why the
optimization stopped (status).
)doc");
    po_result.def_readonly("status", &nm::PostureOptimizationResult::status, "PostureOptimizationStatus.");
    po_result.def_readonly("step_status", &nm::PostureOptimizationResult::step_status,
                           "The StepStatus of the rejected step when status is step_rejected (ok otherwise).");
    po_result.def_readonly("gradient_norm", &nm::PostureOptimizationResult::gradient_norm,
                           "|N grad c| at q, in [units of c per rad].");
    po_result.def_property_readonly(
        "q", [](const nm::PostureOptimizationResult& r) { return vector_out(r.q); },
        "Final configuration (n,), in [rad].");
    po_result.def_readonly("value", &nm::PostureOptimizationResult::value, "Measure at q.");
    po_result.def_readonly("initial_value", &nm::PostureOptimizationResult::initial_value, "Measure at q0.");
    po_result.def_readonly("time", &nm::PostureOptimizationResult::time, "Simulated time used, in [s].");
    po_result.def_readonly("iterations", &nm::PostureOptimizationResult::iterations,
                           "Control steps (simulation) or descent steps tried (kinematic).");
    po_result.def_readonly("converged", &nm::PostureOptimizationResult::converged,
                           "Ended at rest (status converged, stationary, no_descent or joint_limit), not at a limit "
                           "on time or steps nor at a rejected step.");
    po_result.def_readonly("at_joint_limit", &nm::PostureOptimizationResult::at_joint_limit,
                           "Some joint ended within limit_margin of a limit.");
    po_result.def_readonly("tool_position_error", &nm::PostureOptimizationResult::tool_position_error,
                           "Final distance of the tool from the pose of q0, in [m].");
    po_result.def_readonly("tool_rotation_error", &nm::PostureOptimizationResult::tool_rotation_error,
                           "Final rotation of the tool from the pose of q0, in [rad].");
    po_result.def("__repr__", [](const nm::PostureOptimizationResult& r) {
        return "<natmotion.PostureOptimizationResult value " + number(r.value) + " (from " + number(r.initial_value) +
               "), " + number(r.time) + " s, " + nm::to_string(r.status) + ", at_joint_limit " +
               (r.at_joint_limit ? "True" : "False") + ">";
    });

    m.def(
        "optimize_posture",
        [](py::object robot, py::object measure, py::handle q0, py::object options) {
            const Robot& r = object_arg<Robot>(robot, "robot", "a Robot");
            const PyMeasure& pm = object_arg<PyMeasure>(measure, "measure", "a Measure");
            if (pm.robot->dof() != r.dof()) {
                throw py::value_error("measure is for a robot with " + std::to_string(pm.robot->dof()) +
                                      " joints, robot has " + std::to_string(r.dof()));
            }
            const Vector q = to_vector(q0, "q0", r.dof());
            const auto o =
                object_arg<nm::PostureOptimizationOptions>(options, "options", "a PostureOptimizationOptions");
            const nm::Measure measure_copy = pm.measure;  // normalize_at may change the Measure meanwhile
            py::gil_scoped_release release;  // long-running, touches no Python object: threads may run studies
            return nm::optimize_posture(r.model, measure_copy, q, o);
        },
        "robot"_a, "measure"_a, "q0"_a, "options"_a = nm::PostureOptimizationOptions{},
        "Local optimum of the measure for the tool pose of q0 (docs/method.md eqs. 19-20). method simulation: the arm "
        "is "
        "simulated under the controller (22) with the active strategy while the real-time step holds the tool at "
        "the pose of q0, until it comes to rest (or max_time); method kinematic: steepest descent along the "
        "self-motion with pose correction. q0 in [rad], within the joint limits. Returns a "
        "PostureOptimizationResult. Releases the GIL while it runs: threads may optimise on one Robot and Measure "
        "in parallel.");
}

}  // namespace natmotion_python
