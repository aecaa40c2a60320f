// The wrapped types more than one binding file uses, and the helpers of their concepts that other
// concepts' bindings call.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "conversions.hpp"
#include "natmotion/controller.hpp"
#include "natmotion/data.hpp"
#include "natmotion/friction.hpp"
#include "natmotion/measures.hpp"
#include "natmotion/model.hpp"
#include "natmotion/strategies.hpp"

namespace natmotion_python {

//! A loaded model and the workspace every evaluation on it uses.
struct Robot {
    explicit Robot(std::shared_ptr<const nm::RobotModel> m)
        : model(std::move(m)), data(std::make_unique<nm::Data>(model)) {}

    int dof() const { return model->dof(); }
    //! q within the magnitude bound of model.hpp (beyond it products overflow), qd likewise.
    Vector q(py::handle obj, const char* name = "q") const {
        return within_bound(to_vector(obj, name, dof()), name, nm::kMaxJointPosition, "rad or m");
    }
    Vector qd(py::handle obj) const { return within_bound(to_vector(obj, "qd", dof()), "qd", nm::kMaxSpeed, "rad/s or m/s"); }
    //! After an evaluation at q: A(q), if it was computed, was positive definite; else ValueError.
    void require_invertible_mass_matrix(const Vector& q) const {
        if (data->has_mass_matrix && data->mass_q == q && !data->mass_matrix_invertible) {
            throw py::value_error("the mass matrix A(q) is not positive definite at this q (a joint moves no inertia)");
        }
    }

    std::shared_ptr<const nm::RobotModel> model;
    std::unique_ptr<nm::Data> data;
};

//! A Measure bound to the Robot it was made for (kept alive by py::keep_alive).
struct PyMeasure {
    Robot* robot;
    std::shared_ptr<nm::FrictionModel> friction;
    nm::Measure measure;
};

//! The controller as Python sees it: the core controller plus the Robot it was made for and the
//! workspace compute() evaluates into (the Simulation has its own).
struct PyController : nm::NullSpaceController {
    PyController(py::object robot_object, const Robot& r, std::vector<std::shared_ptr<nm::Task>> tasks, double threshold)
        : nm::NullSpaceController(r.model, std::move(tasks), threshold), robot(std::move(robot_object)), data(r.model) {}
    py::object robot;
    nm::Data data;
};

// Shared helpers of the controller's bindings (expose_controller.cpp).
std::string timing_string(nm::GradientTiming t);
nm::GradientTiming timing_arg(py::handle obj);
nm::SentisGains gains_arg(py::handle obj);
std::string gains_repr(const nm::SentisGains& g);

// Shared helper of the step's bindings (expose_step.cpp).
//! The StepStatus members as Python objects, built once (step() returns them without allocating).
std::vector<PyObject*>& status_objects();

}  // namespace natmotion_python
