#include "natmotion/control/make_step.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "natmotion/control/controller.hpp"
#include "natmotion/control/simulation.hpp"
#include "natmotion/model/data.hpp"
#include "validation.hpp"

namespace natmotion {

void ActiveStepOptions::validate() const {
    namespace v = validation;
    const std::string where = "ActiveStepOptions.";
    if (!std::isfinite(mass_weight)) v::fail(where + "mass_weight", "finite", v::number(mass_weight));
    if (!std::isfinite(friction_weight)) v::fail(where + "friction_weight", "finite", v::number(friction_weight));
    if (!std::isfinite(joint_limit_weight))
        v::fail(where + "joint_limit_weight", "finite", v::number(joint_limit_weight));
    const MeasureParameter& s = traits(MeasureTerm::Kind::friction_force).speed;
    v::positive_at_most(where + "speed", speed, s.upper, s.unit);
    const MeasureParameter& m = traits(MeasureTerm::Kind::joint_limits).margin;
    v::in_half_open(where + "joint_limit_margin", joint_limit_margin, m.lower, m.upper, m.unit);
    v::non_negative(where + "tau_max", tau_max, "Nm");
    v::positive(where + "beta", beta, "s/rad");
    v::non_negative(where + "time_constant", time_constant, "s");
    gains.validate();
    step.validate();
}

std::vector<MeasureTerm> default_active_terms(const ActiveStepOptions& options) {
    return {MeasureTerm::mass(options.mass_weight), MeasureTerm::friction_force(options.speed, options.friction_weight),
            MeasureTerm::joint_limits(options.joint_limit_margin, options.joint_limit_weight)};
}

Measure default_active_measure(const std::shared_ptr<const RobotModel>& model, const Eigen::VectorXd& q0,
                               const ActiveStepOptions& options) {
    if (!model) throw std::invalid_argument("default_active_measure needs a model");
    check_configuration(*model, q0, "q0");
    Measure measure(*model, default_active_terms(options),
                    std::make_shared<AtanFriction>(model->dof(), options.tau_max, options.beta));
    Data data(model);
    measure.normalize_at(*model, data, q0);
    return measure;
}

std::unique_ptr<RealtimeStep> make_active_step(const std::shared_ptr<const RobotModel>& model,
                                               const Eigen::VectorXd& q0, const ActiveStepOptions& options) {
    options.validate();
    Measure measure = default_active_measure(model, q0, options);
    SentisGains gains = options.gains;
    if (options.time_constant > 0.0 && gains.kd > 0.0 &&
        std::isfinite(gains.kd)) {  // a bad kd: ActiveStrategy names it
        DescentTiming timing;
        timing.time_constant = options.time_constant;
        gains.kp = calibrate_descent(model, measure, q0, gains.kd, timing).kp;
        gains.w_max = std::numeric_limits<double>::infinity();  // the step's SelfMotionLimits bound the self-motion
    }
    auto strategy = std::make_shared<ActiveStrategy>(model, std::move(measure), gains, options.timing);
    auto simulation = std::make_shared<Simulation>(model, NullSpaceController::two_task(model, strategy));
    auto step = std::make_unique<RealtimeStep>(simulation, options.step);
    step->reset(q0);
    return step;
}

}  // namespace natmotion
