// The parts of the extension module natmotion._core, one per concept; module.cpp calls them in this
// order (a type must be registered before a signature or a default argument names it).
#pragma once

#include <pybind11/pybind11.h>

#include "types.hpp"

namespace natmotion {
struct TankState;
}

namespace natmotion_python {

void bind_errors(pybind11::module_& m);                                    // expose_errors.cpp
pybind11::class_<Robot> bind_model(pybind11::module_& m);                  // expose_model.cpp
void bind_dynamics(pybind11::module_& m, pybind11::class_<Robot>& robot);  // expose_dynamics.cpp
void bind_pose(pybind11::module_& m);                                      // expose_pose.cpp
void bind_friction(pybind11::module_& m);                                  // expose_friction.cpp
void bind_measures(pybind11::module_& m);                                  // expose_measures.cpp
void bind_controller(pybind11::module_& m);                                // expose_controller.cpp
void bind_simulation(pybind11::module_& m);                                // expose_simulation.cpp
void bind_step(pybind11::module_& m);                                      // expose_step.cpp
void bind_posture_optimization(pybind11::module_& m);                      // expose_posture_optimization.cpp
void bind_hands_on_record(pybind11::module_& m);                           // expose_hands_on_record.cpp
void bind_hands_on(pybind11::module_& m);                                  // expose_hands_on.cpp

//! The energy tank's figures as a dict, in [J] (HandsOnRecord.tank, RobotTorqueController.tank).
pybind11::dict tank_out(const natmotion::TankState& t);  // expose_hands_on_record.cpp

}  // namespace natmotion_python
