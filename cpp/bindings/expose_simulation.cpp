// Simulation: the arm under a null-space controller, integrated with Dormand-Prince 5.

#include "natmotion/control/simulation.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

void bind_simulation(py::module_& m) {
    const nm::SimulationOptions default_simulation;
    py::class_<nm::Simulation, std::shared_ptr<nm::Simulation>> simulation(m, "Simulation", R"doc(
Forward simulation of the arm under a null-space controller (docs/method.md "Simulation (IV)"):
    A(q) qdd + b(q, qd) + g(q) + tau_f(qd) = Gamma(q, qd) + J^T w_tool,
integrated with the six stages of Dormand-Prince 5 at a fixed step. One step() is one control
period of dt seconds (substeps integrator steps).

Simulation(robot, controller, friction=None, dt=1e-3, substeps=1)
robot: the simulated Robot (the plant). controller: a NullSpaceController for robot.dof joints; its robot may
be another model of the arm (an estimate): the controller then computes its torque from its own model, and
the plant moves by the robot's own dynamics.
friction: joint friction of the simulated arm (a FrictionModel with robot.dof joints), or None.
dt: control period in [s] (finite, > 0). substeps: integrator steps per period (>= 1).
The state starts at q = 0, qd = 0, time 0; use reset().
)doc");
    simulation.def(py::init([](py::object robot, py::object c, py::object friction, double dt, int substeps) {
                       const Robot& r = object_arg<Robot>(robot, "robot", "a Robot");
                       auto ctrl = shared_arg<PyController>(c, "controller", "a NullSpaceController");
                       auto f = shared_arg<nm::FrictionModel>(friction, "friction", "a FrictionModel", true);
                       nm::SimulationOptions options;
                       options.dt = dt;
                       options.substeps = substeps;  // Simulation validates the options
                       return std::make_shared<nm::Simulation>(r.model, std::move(ctrl), std::move(f), options);
                   }),
                   "robot"_a, "controller"_a, "friction"_a = py::none(), "dt"_a = default_simulation.dt,
                   "substeps"_a = default_simulation.substeps,
                   "Simulation(robot, controller, friction=None, dt=1e-3 [s], substeps=1).");
    simulation.def(
        "reset",
        [](nm::Simulation& s, py::handle q, py::handle qd) {
            const int n = s.model()->dof();
            const Vector qv = to_vector(q, "q", n);
            const Vector qdv = qd.is_none() ? Vector::Zero(n) : to_vector(qd, "qd", n);
            s.reset(qv, qdv);
        },
        "q"_a, "qd"_a = py::none(), "Set the state: q in [rad], qd in [rad/s] (None: at rest); time restarts at 0.");
    simulation.def("step", &nm::Simulation::step, "Advance one control period (dt seconds).");
    simulation.def(
        "run",
        [](nm::Simulation& s, long long steps) {
            if (steps < 0) throw py::value_error("steps must be >= 0, got " + std::to_string(steps));
            py::gil_scoped_release release;  // touches no Python object
            for (long long k = 0; k < steps; ++k) s.step();
        },
        "steps"_a,
        "Advance `steps` control periods in one C++ loop (returns nothing; read q, qd, time after). Releases the "
        "GIL while it runs: meanwhile no other thread may use this Simulation, its controller or their strategies.");
    simulation.def(
        "set_tool_wrench", [](nm::Simulation& s, py::handle w) { s.set_tool_wrench(to_vector(w, "wrench", 6)); },
        "wrench"_a, "External wrench on the tool point in the base frame, [N; Nm] (6 entries), held until changed.");
    simulation.def_property_readonly(
        "q", [](const nm::Simulation& s) { return vector_out(s.q()); }, "Joint angles (n,), in [rad].");
    simulation.def_property_readonly(
        "qd", [](const nm::Simulation& s) { return vector_out(s.qd()); }, "Joint speeds (n,), in [rad/s].");
    simulation.def_property_readonly("time", &nm::Simulation::time, "Simulated time since reset(), in [s].");
    simulation.def_property_readonly("evaluations", &nm::Simulation::evaluations,
                                     "Number of right-hand-side (controller) evaluations so far.");
    simulation.def_property_readonly(
        "dt", [](const nm::Simulation& s) { return s.options().dt; }, "Control period, in [s].");
    simulation.def_property_readonly(
        "substeps", [](const nm::Simulation& s) { return s.options().substeps; },
        "Integrator steps per control period.");
    simulation.def_property_readonly(
        "controller", [](const nm::Simulation& s) { return std::static_pointer_cast<PyController>(s.controller()); },
        "The NullSpaceController.");
}

}  // namespace natmotion_python
