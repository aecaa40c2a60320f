// Python bindings of natmotion: the extension module natmotion._core.
//
// Conventions: every array argument is converted with numpy (lists, integer arrays, any memory order
// and non-contiguous views are accepted); its size is checked (ValueError naming the argument and the
// expected size) and so is every entry (ValueError naming argument and index for NaN or inf), before
// any noexcept core routine sees it. Every array returned is a fresh, C-ordered float64 array.
//
// Each concept is bound in its own file (bindings.hpp lists them); conversions.hpp holds the
// conversions and argument checks they share.
//
// Threads: the calls that run long release the GIL while they compute (optimize_posture,
// Robot.operational_space and the derivatives, Measure.value_and_gradient / gradient, Simulation.run,
// HandsOnSimulation.run); each says so in its docstring. A Robot is shared safely: its model is read-only
// and every evaluation leases a workspace (nm::Data) of its own (types.hpp). Other objects (Simulation,
// RealtimeStep, controllers, strategies) are used by one thread at a time.

#include <pybind11/pybind11.h>

#include "bindings.hpp"

#ifndef NATMOTION_VERSION
#define NATMOTION_VERSION "unknown"
#endif

namespace {

constexpr const char* kModuleDoc = R"doc(
natmotion._core: the C++ core of natmotion (null-space mass and friction optimization after
Petersen, Bowyer, Rodriguez y Baena, IEEE T-RO 2015), bound with pybind11.

Units are SI throughout: lengths in m, angles in rad, masses in kg, inertias in kg m^2, joint
speeds in rad/s, torques in Nm, forces in N. Array arguments accept any array-like of real
numbers (lists, integer arrays, any memory order); results are fresh C-ordered float64 arrays.
Wrong sizes and non-finite entries raise ValueError naming the argument.
)doc";

}  // namespace

PYBIND11_MODULE(_core, m) {
    using namespace natmotion_python;
    m.doc() = kModuleDoc;
    m.attr("__version__") = NATMOTION_VERSION;
    bind_errors(m);
    py::class_<Robot> robot = bind_model(m);
    bind_dynamics(m, robot);
    bind_pose(m);
    bind_friction(m);
    bind_measures(m);
    bind_controller(m);
    bind_simulation(m);
    bind_step(m);
    bind_posture_optimization(m);
    bind_hands_on_record(m);
    bind_hands_on(m);
}
