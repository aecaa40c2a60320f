#include "natmotion/control/simulation.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "natmotion/algorithm/dynamics.hpp"

#include "internal/dormand_prince.hpp"

#include "validation.hpp"

namespace natmotion {

//! The library's DP5 stepper (internal/dormand_prince.hpp), behind the header's forward declaration.
struct Simulation::Stepper {
    internal::DormandPrince5 rk = internal::make_dormand_prince5();
};

Simulation::Simulation(std::shared_ptr<const RobotModel> model, std::shared_ptr<NullSpaceController> controller,
                       std::shared_ptr<const FrictionModel> friction, SimulationOptions options)
    : model_(std::move(model)),
      controller_(std::move(controller)),
      friction_(std::move(friction)),
      options_(options),
      n_(model_->dof()),
      data_(model_),
      state_(Eigen::VectorXd::Zero(2 * model_->dof())),
      torque_(Eigen::VectorXd::Zero(model_->dof())),
      stepper_(std::make_unique<Stepper>()) {
    if (!controller_) throw std::invalid_argument("Simulation needs a controller");
    if (controller_->model()->dof() != n_) {
        throw std::invalid_argument("controller is for " + std::to_string(controller_->model()->dof()) +
                                    " joints, robot has " + std::to_string(n_));
    }
    if (friction_ && friction_->dof() != n_) {
        throw std::invalid_argument("friction has " + std::to_string(friction_->dof()) + " joints, robot has " +
                                    std::to_string(n_));
    }
    options_.validate();
    stepper_->rk.adjust_size(state_);  // size the stage buffers now, not in the first step
    // The controller's model is the plant's: its b + g compensation and the plant's b + g cancel exactly,
    // so neither is computed (saves one Newton-Euler pass per stage). A different plant model keeps both, and
    // the controller evaluates its model in a Data of its own.
    cancel_bias_ = controller_->model() == model_ && controller_->compensates_bias();
    if (controller_->model() != model_) controller_data_ = std::make_unique<Data>(controller_->model());
}

Simulation::~Simulation() = default;

void Simulation::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    if (q.size() != n_ || qd.size() != n_) {
        throw std::invalid_argument("q and qd must have " + std::to_string(n_) + " entries");
    }
    if (!q.allFinite() || !qd.allFinite()) throw std::invalid_argument("q and qd must be finite");
    state_ << q, qd;
    time_ = 0.0;
}

void Simulation::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dxdt, double) noexcept {
    ++evaluations_;
    const auto q = x.head(n_);
    const auto qd = x.tail(n_);
    if (controller_data_) {
        controller_->compute(*controller_data_, q, qd);
        compute_mass_matrix(*model_, data_, q);  // the plant's kinematics, A and A^-1
        compute_bias_torque(*model_, data_, q, qd);
    } else {
        controller_->compute(data_, q, qd, !cancel_bias_);  // fills data_ with A^-1, J, b + g (or 0) at (q, qd)
    }
    torque_ = controller_->torque() - data_.bias_torque;
    if (!(tool_wrench_.array() == 0.0).all()) torque_.noalias() += data_.jacobian.transpose().lazyProduct(tool_wrench_);
    if (friction_) {
        for (int i = 0; i < n_; ++i) torque_[i] -= friction_->torque(i, qd[i]);
    }
    dxdt.head(n_) = qd;
    dxdt.tail(n_).noalias() = data_.mass_inverse.lazyProduct(torque_);
}

void Simulation::step() noexcept {
    // The workspace may hold the kinematics and A at q (RealtimeStep's velocity setting): the gradient of a
    // zero-order-hold strategy and the first stage reuse them.
    controller_->begin_step(controller_data_ ? *controller_data_ : data_, state_.head(n_), state_.tail(n_));
    const double h = options_.dt / options_.substeps;
    for (int s = 0; s < options_.substeps; ++s) {
        stepper_->rk.do_step(std::ref(*this), state_, time_, h);
        time_ += h;
    }
}

void SimulationOptions::validate() const {
    validation::positive("SimulationOptions.dt", dt, "s");
    validation::at_least("SimulationOptions.substeps", substeps, 1);
}

}  // namespace natmotion
