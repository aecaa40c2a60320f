#pragma once
//! Forward simulation of the arm under the null-space controller (docs/method.md "Simulation (IV)"):
//!     A(q) qdd + b(q, qd) + g(q) + tau_f(qd) = Gamma(q, qd) + J^T w_tool,
//! integrated with the Dormand-Prince 5(4) tableau through Boost.Odeint (explicit_generic_rk with
//! the six stages of DP5's fifth-order solution: a fixed step has no use for the embedded error
//! estimate or the seventh, first-same-as-last stage). One step() is one control period.

#include <memory>

#include <Eigen/Core>

#include "natmotion/algorithm/friction.hpp"
#include "natmotion/control/controller.hpp"
#include "natmotion/model/data.hpp"

namespace natmotion {

struct SimulationOptions {
    double dt = 1e-3;  //!< control period, in [s]
    int substeps = 1;  //!< Dormand-Prince steps per control period (raise it for stiff friction)
    //! Throws std::invalid_argument naming the field, its value and the bound (Simulation's constructor calls it).
    void validate() const;
};

class Simulation {
public:
    //! model: the simulated arm (the plant). The controller may hold another model of it (an estimate): it then
    //! computes its torque from its own model, and the plant moves by its own A, b + g and J.
    //! friction: joint friction of the simulated arm (none by default). Throws std::invalid_argument.
    Simulation(std::shared_ptr<const RobotModel> model, std::shared_ptr<NullSpaceController> controller,
               std::shared_ptr<const FrictionModel> friction = nullptr, SimulationOptions options = {});
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    //! Set the state (setup time; throws on sizes or non-finite values). Time restarts at 0.
    void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
    //! External wrench on the tool point, base frame, [N; Nm] (held until changed).
    void set_tool_wrench(const Eigen::Matrix<double, 6, 1>& wrench) noexcept { tool_wrench_ = wrench; }

    //! Advance one control period: controller.begin_step, then the Dormand-Prince steps. Real-time safe.
    void step() noexcept;

    Eigen::Ref<const Eigen::VectorXd> q() const { return state_.head(n_); }
    Eigen::Ref<const Eigen::VectorXd> qd() const { return state_.tail(n_); }
    //! The state [q; qd], writable between steps (the real-time step projects it onto the measured pose).
    Eigen::VectorXd& state() { return state_; }
    double time() const { return time_; }
    const SimulationOptions& options() const { return options_; }
    const std::shared_ptr<NullSpaceController>& controller() const { return controller_; }
    const std::shared_ptr<const RobotModel>& model() const { return model_; }
    //! The plant's dynamics at the last evaluated stage (and the controller's quantities when it shares the model);
    //! after a RealtimeStep::step that shares it, its kinematics are those of the projected q instead.
    const Data& data() const { return data_; }
    //! The same Data, writable: a RealtimeStep whose controller shares the plant's model computes its
    //! kinematics, A and tool task space in it, so that the first stage (at the same q, same model)
    //! finds them there instead of recomputing.
    Data& workspace() noexcept { return data_; }
    //! Number of right-hand-side evaluations so far.
    long evaluations() const { return evaluations_; }

    //! The right-hand side dx/dt = [qd; qdd] (Boost.Odeint system function).
    void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dxdt, double t) noexcept;

private:
    struct Stepper;
    std::shared_ptr<const RobotModel> model_;
    std::shared_ptr<NullSpaceController> controller_;
    std::shared_ptr<const FrictionModel> friction_;
    SimulationOptions options_;
    int n_;
    Data data_;
    //! The controller's own workspace when its model is not the plant's (null when it is).
    std::unique_ptr<Data> controller_data_;
    Eigen::VectorXd state_;
    Eigen::VectorXd torque_;
    Eigen::Matrix<double, 6, 1> tool_wrench_ = Eigen::Matrix<double, 6, 1>::Zero();
    std::unique_ptr<Stepper> stepper_;
    double time_ = 0.0;
    long evaluations_ = 0;
    bool cancel_bias_ = false;  // plant and controller share the model and b + g cancel exactly (see constructor)
};

}  // namespace natmotion
