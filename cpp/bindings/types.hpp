// The wrapped types more than one binding file uses, and the helpers of their concepts that other
// concepts' bindings call.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "conversions.hpp"
#include "natmotion/algorithm/friction.hpp"
#include "natmotion/algorithm/measures.hpp"
#include "natmotion/algorithm/operational_space.hpp"
#include "natmotion/control/controller.hpp"
#include "natmotion/control/strategies.hpp"
#include "natmotion/model/data.hpp"
#include "natmotion/model/model.hpp"

namespace natmotion_python {

//! A loaded model and the workspaces the evaluations on it use. The model is shared by every thread;
//! a workspace (nm::Data) serves one evaluation at a time: each evaluation leases one from the Robot's
//! pool (made when none is free, so there are as many as evaluations run at once) and gives it back.
//! Evaluations may so run without the GIL, from any number of threads, on one Robot.
struct Robot {
    explicit Robot(std::shared_ptr<const nm::RobotModel> m) : model(std::move(m)) {}

    int dof() const { return model->dof(); }
    //! q within the magnitude bound of model.hpp (beyond it products overflow), qd likewise.
    Vector q(py::handle obj, const char* name = "q") const {
        return within_bound(to_vector(obj, name, dof()), name, nm::kMaxJointPosition, "rad or m");
    }
    Vector qd(py::handle obj) const {
        return within_bound(to_vector(obj, "qd", dof()), "qd", nm::kMaxSpeed, "rad/s or m/s");
    }

    //! A workspace of this Robot for one evaluation, with the Robot's singular thresholds. Neither the
    //! lease nor its end touches a Python object (either may run without the GIL).
    class Workspace {
    public:
        explicit Workspace(const Robot& robot);
        ~Workspace();
        Workspace(const Workspace&) = delete;
        Workspace& operator=(const Workspace&) = delete;
        nm::Data& operator*() const { return *data_; }
        nm::Data* operator->() const { return data_.get(); }
        //! After an evaluation at q: A(q), if it was computed, was positive definite; else ValueError.
        void require_invertible_mass_matrix(const Vector& q) const;

    private:
        const Robot& robot_;
        std::unique_ptr<nm::Data> data_;
    };

    double block_singular_threshold() const;
    double full_singular_threshold() const;
    //! Both thresholds, validated by the core (std::invalid_argument naming the bad one), for every later evaluation.
    void set_singular_thresholds(double block, double full);

    std::shared_ptr<const nm::RobotModel> model;

private:
    mutable std::mutex mutex_;  // guards the pool and the thresholds; held only to take or return a workspace
    mutable std::vector<std::unique_ptr<nm::Data>> pool_;
    double block_threshold_ = nm::kBlockSingularThreshold, full_threshold_ = nm::kFullSingularThreshold;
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
    PyController(py::object robot_object, const Robot& r, std::vector<std::shared_ptr<nm::Task>> tasks,
                 double threshold)
        : nm::NullSpaceController(r.model, std::move(tasks), threshold),
          robot(std::move(robot_object)),
          data(r.model) {}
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
