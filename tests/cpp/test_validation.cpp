// validate() of every options struct names the field, its value and the bound; the measure kinds
// table is consistent with the MeasureTerm factories, names, flags and checks.
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"
#include "natmotion/algorithm/friction.hpp"
#include "natmotion/algorithm/measures.hpp"
#include "natmotion/control/descent_timing.hpp"
#include "natmotion/control/make_step.hpp"
#include "natmotion/control/robot_torque.hpp"
#include "natmotion/control/simulation.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/control/strategies.hpp"
#include "natmotion/model/model.hpp"
#include "natmotion/sim/hands_on.hpp"
#include "natmotion/sim/posture_optimization.hpp"

using namespace natmotion;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

//! A bad value for one field: validate() must throw a message naming the field and the value.
struct BadField {
    std::string field;  // as the message names it
    std::string value;  // as the message prints it
    std::function<void()> validate;
};

template <class Options, class Change>
std::function<void()> with(Change change) {
    return [change] {
        Options o;
        change(o);
        o.validate();
    };
}

void check_bad_fields(const std::vector<BadField>& cases) {
    for (const BadField& c : cases) {
        const std::string message = message_of(c.validate);
        const bool named = contains(message, c.field + " must be") && contains(message, "got " + c.value);
        if (!named) std::printf("  %s = %s: \"%s\"\n", c.field.c_str(), c.value.c_str(), message.c_str());
        CHECK(named);
    }
}

}  // namespace

TEST_CASE("default options validate") {
    CHECK(message_of([] { PostureOptimizationOptions().validate(); }).empty());
    CHECK(message_of([] { StepOptions().validate(); }).empty());
    CHECK(message_of([] { SelfMotionLimits().validate(); }).empty());
    CHECK(message_of([] { SelfMotionLimits::unbounded().validate(); }).empty());
    CHECK(message_of([] { SimulationOptions().validate(); }).empty());
    CHECK(message_of([] { HandsOnOptions().validate(); }).empty());
    CHECK(message_of([] { ActiveStepOptions().validate(); }).empty());
    CHECK(message_of([] { SentisGains().validate(); }).empty());
    CHECK(message_of([] { DescentTiming().validate(); }).empty());
}

TEST_CASE("PostureOptimizationOptions::validate names the field, the value and the bound") {
    using O = PostureOptimizationOptions;
    check_bad_fields({
        {"PostureOptimizationOptions.dt", "0 s", with<O>([](O& o) { o.dt = 0.0; })},
        {"PostureOptimizationOptions.max_time", "nan s", with<O>([](O& o) { o.max_time = kNan; })},
        {"PostureOptimizationOptions.speed_tolerance", "-1 rad/s", with<O>([](O& o) { o.speed_tolerance = -1.0; })},
        {"PostureOptimizationOptions.settle_time", "-0.1 s", with<O>([](O& o) { o.settle_time = -0.1; })},
        {"PostureOptimizationOptions.rest_gradient_tolerance", "0",
         with<O>([](O& o) { o.rest_gradient_tolerance = 0.0; })},
        {"PostureOptimizationOptions.limit_margin", "inf rad", with<O>([](O& o) { o.limit_margin = kInf; })},
        {"PostureOptimizationOptions.initial_step", "-1 rad", with<O>([](O& o) { o.initial_step = -1.0; })},
        {"PostureOptimizationOptions.max_step", "0 rad", with<O>([](O& o) { o.max_step = 0.0; })},
        {"PostureOptimizationOptions.min_step", "nan rad", with<O>([](O& o) { o.min_step = kNan; })},
        {"PostureOptimizationOptions.min_step", "0.1 rad", with<O>([](O& o) { o.min_step = 0.1; })},
        {"PostureOptimizationOptions.initial_step", "0.3 rad", with<O>([](O& o) { o.initial_step = 0.3; })},
        {"PostureOptimizationOptions.gradient_tolerance", "0", with<O>([](O& o) { o.gradient_tolerance = 0.0; })},
        {"PostureOptimizationOptions.max_iterations", "0", with<O>([](O& o) { o.max_iterations = 0; })},
        {"SentisGains.kp", "nan", with<O>([](O& o) { o.gains.kp = kNan; })},
    });
    // optimize_posture validates before it starts.
    auto model = fixtures::lwr();
    PostureOptimizationOptions bad;
    bad.dt = -1.0;
    const Measure mass(*model, {MeasureTerm::mass()});
    const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(model->dof(), 0.3);
    CHECK(contains(message_of([&] { optimize_posture(model, mass, q0, bad); }), "PostureOptimizationOptions.dt"));
}

TEST_CASE("StepOptions and SelfMotionLimits::validate name the field; RealtimeStep calls it") {
    using O = StepOptions;
    check_bad_fields({
        {"StepOptions.max_position_jump", "0 m", with<O>([](O& o) { o.max_position_jump = 0.0; })},
        {"StepOptions.max_rotation_jump", "nan rad", with<O>([](O& o) { o.max_rotation_jump = kNan; })},
        {"StepOptions.quaternion_tolerance", "inf", with<O>([](O& o) { o.quaternion_tolerance = kInf; })},
        {"StepOptions.quaternion_tolerance", "1", with<O>([](O& o) { o.quaternion_tolerance = 1.0; })},
        {"StepOptions.limit_tolerance", "-1e-09 rad", with<O>([](O& o) { o.limit_tolerance = -1e-9; })},
        {"StepOptions.projection_iterations", "0", with<O>([](O& o) { o.projection_iterations = 0; })},
        {"StepOptions.projection_tolerance", "0", with<O>([](O& o) { o.projection_tolerance = 0.0; })},
        {"StepOptions.resync_tolerance", "-1", with<O>([](O& o) { o.resync_tolerance = -1.0; })},
        {"StepOptions.self_motion.joint_speed", "0 rad/s", with<O>([](O& o) { o.self_motion.joint_speed = 0.0; })},
        {"StepOptions.self_motion.link_speed", "nan m/s", with<O>([](O& o) { o.self_motion.link_speed = kNan; })},
        {"StepOptions.self_motion.joint_acceleration", "-2 rad/s^2",
         with<O>([](O& o) { o.self_motion.joint_acceleration = -2.0; })},
        {"SelfMotionLimits.joint_speed", "-1 rad/s",
         with<SelfMotionLimits>([](SelfMotionLimits& l) { l.joint_speed = -1.0; })},
    });
    auto model = fixtures::lwr();
    auto strategy = std::make_shared<DampedStrategy>();
    auto simulation = std::make_shared<Simulation>(model, NullSpaceController::two_task(model, strategy));
    StepOptions bad;
    bad.max_rotation_jump = -0.5;
    CHECK(contains(message_of([&] { RealtimeStep step(simulation, bad); }), "StepOptions.max_rotation_jump"));
}

TEST_CASE("SimulationOptions, HandsOnOptions, ActiveStepOptions, SentisGains, DescentTiming::validate name the field") {
    check_bad_fields({
        {"SimulationOptions.dt", "0 s", with<SimulationOptions>([](SimulationOptions& o) { o.dt = 0.0; })},
        {"SimulationOptions.substeps", "0", with<SimulationOptions>([](SimulationOptions& o) { o.substeps = 0; })},
        {"HandsOnOptions.dt", "nan s", with<HandsOnOptions>([](HandsOnOptions& o) { o.dt = kNan; })},
        {"HandsOnOptions.substeps", "-1", with<HandsOnOptions>([](HandsOnOptions& o) { o.substeps = -1; })},
        {"HandsOnOptions.record_every", "0", with<HandsOnOptions>([](HandsOnOptions& o) { o.record_every = 0; })},
        {"HandsOnOptions.tool_axis", "norm 2",
         with<HandsOnOptions>([](HandsOnOptions& o) { o.tool_axis = Eigen::Vector3d(0.0, 0.0, 2.0); })},
        {"ActiveStepOptions.mass_weight", "nan",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.mass_weight = kNan; })},
        {"ActiveStepOptions.friction_weight", "inf",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.friction_weight = kInf; })},
        {"ActiveStepOptions.joint_limit_weight", "nan",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.joint_limit_weight = kNan; })},
        {"ActiveStepOptions.speed", "0 m/s", with<ActiveStepOptions>([](ActiveStepOptions& o) { o.speed = 0.0; })},
        {"ActiveStepOptions.joint_limit_margin", "0.6",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.joint_limit_margin = 0.6; })},
        {"ActiveStepOptions.tau_max", "-1 Nm", with<ActiveStepOptions>([](ActiveStepOptions& o) { o.tau_max = -1.0; })},
        {"ActiveStepOptions.beta", "0 s/rad", with<ActiveStepOptions>([](ActiveStepOptions& o) { o.beta = 0.0; })},
        {"ActiveStepOptions.time_constant", "-2 s",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.time_constant = -2.0; })},
        {"SentisGains.kd", "0 Nm s/rad", with<ActiveStepOptions>([](ActiveStepOptions& o) { o.gains.kd = 0.0; })},
        {"StepOptions.resync_tolerance", "0",
         with<ActiveStepOptions>([](ActiveStepOptions& o) { o.step.resync_tolerance = 0.0; })},
        {"SentisGains.kp", "-50", with<SentisGains>([](SentisGains& g) { g.kp = -50.0; })},
        {"SentisGains.w_max", "0 rad/s", with<SentisGains>([](SentisGains& g) { g.w_max = 0.0; })},
        {"DescentTiming.time_constant", "0 s", with<DescentTiming>([](DescentTiming& t) { t.time_constant = 0.0; })},
        {"DescentTiming.probe_step", "nan rad", with<DescentTiming>([](DescentTiming& t) { t.probe_step = kNan; })},
        {"DescentTiming.search_step", "-1 rad", with<DescentTiming>([](DescentTiming& t) { t.search_step = -1.0; })},
        {"DescentTiming.max_search_steps", "0", with<DescentTiming>([](DescentTiming& t) { t.max_search_steps = 0; })},
    });
    CHECK(message_of([] {
              SentisGains g;
              g.w_max = kInf;
              g.validate();
          }).empty());  // inf: no saturation
}

TEST_CASE("ModelOptions, HandImpedance, NullSpaceImpedance::validate name the field; their users call it") {
    using M = ModelOptions;
    using H = HandImpedance;
    using N = NullSpaceImpedance;
    check_bad_fields({
        {"ModelOptions.gravity[1]", "nan m/s^2", with<M>([](M& o) { o.gravity[1] = kNan; })},
        {"ModelOptions.gravity (its norm)", "2000 m/s^2", with<M>([](M& o) { o.gravity << 0.0, 0.0, -2000.0; })},
        {"ModelOptions.tool position[2]", "inf m", with<M>([](M& o) { o.tool.p[2] = kInf; })},
        {"ModelOptions.tool position[0]", "1001 m", with<M>([](M& o) { o.tool.p[0] = 1001.0; })},
        {"ModelOptions.tool rotation(1, 1)", "nan", with<M>([](M& o) { o.tool.M(1, 1) = kNan; })},
        {"ModelOptions.locked_positions: locked['finger']", "nan rad or m",
         with<M>([](M& o) { o.locked_positions["finger"] = kNan; })},
        {"ModelOptions.locked_positions: locked['finger']", "20000 rad or m",
         with<M>([](M& o) { o.locked_positions["finger"] = 2e4; })},
        {"HandImpedance.stiffness", "-1 N/m", with<H>([](H& h) { h.stiffness = -1.0; })},
        {"HandImpedance.damping", "nan N s/m", with<H>([](H& h) { h.damping = kNan; })},
        {"HandImpedance.tilt_stiffness", "inf Nm/rad", with<H>([](H& h) { h.tilt_stiffness = kInf; })},
        {"HandImpedance.tilt_damping", "-0.1 Nm s/rad", with<H>([](H& h) { h.tilt_damping = -0.1; })},
        {"NullSpaceImpedance.stiffness", "nan Nm/rad", with<N>([](N& n) { n.stiffness = kNan; })},
        {"NullSpaceImpedance.damping_ratio", "-0.1", with<N>([](N& n) { n.damping_ratio = -0.1; })},
        {"NullSpaceImpedance.damping_stiffness", "inf Nm/rad", with<N>([](N& n) { n.damping_stiffness = kInf; })},
    });
    CHECK(message_of([] { ModelOptions().validate(); }).empty());
    CHECK(message_of([] { HandImpedance().validate(); }).empty());
    CHECK(message_of([] { NullSpaceImpedance().validate(); }).empty());
    H zero{0.0, 0.0, 0.0, 0.0};  // >= 0: a hand that holds nothing
    CHECK(message_of([&] { zero.validate(); }).empty());

    // The users: loading, the robot's torque law, the hands-on simulation.
    auto model = fixtures::lwr();
    ModelOptions bad_model;
    bad_model.gravity[0] = kInf;
    CHECK(contains(message_of([&] { load_urdf_file(fixtures::lwr_path(), bad_model); }), "ModelOptions.gravity[0]"));
    N bad_impedance;
    bad_impedance.damping_ratio = kNan;
    CHECK(contains(message_of([&] { RobotTorqueController controller(model, bad_impedance); }),
                   "NullSpaceImpedance.damping_ratio must be finite and >= 0, got nan"));
    H bad_hand;
    bad_hand.tilt_damping = -1.0;
    const std::string hands_on = message_of([&] {
        HandsOnSimulation simulation(model, nullptr, nullptr, Eigen::VectorXd::Zero(model->dof()), N{}, bad_hand);
    });
    CHECK(contains(hands_on, "hand impedance") && contains(hands_on, "HandImpedance.tilt_damping must be"));
}

TEST_CASE("constructor arguments: the core's message names the field, the value and the bound") {
    auto model = fixtures::lwr();
    const int n = model->dof();
    const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(n, 0.3);
    const auto names = [](const std::function<void()>& f, const std::string& field, const std::string& value) {
        const std::string message = message_of(f);
        const bool named = contains(message, field + " must be") && contains(message, "got " + value);
        if (!named) std::printf("  %s = %s: \"%s\"\n", field.c_str(), value.c_str(), message.c_str());
        CHECK(named);
    };
    names([&] { FixedPostureStrategy s(q0, 0.0, 0.1); }, "FixedPostureStrategy.stiffness", "0 Nm/rad");
    names([&] { FixedPostureStrategy s(q0, 100.0, -0.1); }, "FixedPostureStrategy.damping_ratio", "-0.1");
    names([&] { DampedStrategy s(kNan, 0.7); }, "DampedStrategy.reference_stiffness", "nan Nm/rad");
    names([&] { DampedStrategy s(100.0, 0.0); }, "DampedStrategy.damping_ratio", "0");
    names([&] { ElbowUpStrategy s(model, SentisGains{}, n); }, "ElbowUpStrategy.elbow_joint", std::to_string(n));
    names([&] { ElbowUpStrategy s(model, SentisGains{}, -2); }, "ElbowUpStrategy.elbow_joint", "-2");
    names([&] { NullSpaceController c(model, {std::make_shared<ToolTask>()}, 0.0); },
          "NullSpaceController.singular_threshold", "0");
    names([&] { NullSpaceController c(model, {std::make_shared<ToolTask>()}, kNan); },
          "NullSpaceController.singular_threshold", "nan");
    names([&] { ToolTask().set_impedance(-1.0, 0.0); }, "ToolTask.stiffness", "-1 1/s^2");
    names([&] { ToolTask().set_impedance(0.0, kInf); }, "ToolTask.damping", "inf 1/s");
    names([&] { calibrate_elbow_descent(model, q0, -1, -5.0); }, "calibrate_descent kd", "-5 Nm s/rad");
    names([&] { calibrate_elbow_descent(model, q0, n + 1, 5.0); }, "calibrate_elbow_descent elbow_joint",
          std::to_string(n + 1));
    names([] { AtanFriction f(0, 1.5, 100.0); }, "dof", "0");
    names([] { AtanFriction f{Eigen::VectorXd(), Eigen::VectorXd()}; }, "dof", "0");
    names([] { CoulombViscousFriction f(Eigen::VectorXd(), Eigen::VectorXd(), 1e-3); }, "dof", "0");
    CHECK(check_friction_dof(3) == 3);
}

TEST_CASE("the measure kinds table: one entry per kind, read by the factories, names, flags and checks") {
    CHECK(kMeasureKindCount == static_cast<int>(MeasureTerm::Kind::joint_limits) + 1);
    for (const MeasureKindTraits& k : kMeasureKinds) {
        const MeasureTerm t = MeasureTerm::of_kind(k.kind, 2.0);
        CHECK(t.kind == k.kind && t.weight == 2.0 && &traits(k.kind) == &k);
        CHECK(t.name() == k.name);
        CHECK(t.uses_friction() == (k.form == MeasureForm::friction || k.form == MeasureForm::directional_friction));
        CHECK(t.uses_linear_block() == (k.block == MeasureBlock::linear));
        CHECK(t.uses_angular_block() == (k.block == MeasureBlock::angular));
        CHECK(k.direction == (k.form == MeasureForm::directional || k.form == MeasureForm::directional_friction));
        CHECK(k.exponent == (k.form == MeasureForm::directional));
        CHECK(k.speed.used == t.uses_friction());
        CHECK(k.margin.used == (k.form == MeasureForm::joint_limits));
        CHECK((k.block == MeasureBlock::none) == (k.form == MeasureForm::joint_limits));
        if (k.speed.used) {
            CHECK(t.speed == k.speed.default_value);
            CHECK(std::string(k.speed.unit) == (k.block == MeasureBlock::linear ? "m/s" : "rad/s"));
        }
        if (k.margin.used) CHECK(t.margin == k.margin.default_value);
        CHECK(message_of([&] { t.validate(); }).empty());  // the defaults are within the bounds

        // Each parameter the kind uses is checked against its bounds, with the field, value and unit named;
        // a parameter it does not use is not checked.
        MeasureTerm bad = t;
        bad.speed = -1.0;
        const std::string speed = message_of([&] { bad.validate(); });
        CHECK(k.speed.used ? contains(speed, "speed must be finite and > 0") &&
                                 contains(speed, "got -1 " + std::string(k.speed.unit))
                           : speed.empty());
        bad = t;
        bad.speed = 2.0 * k.speed.upper;
        CHECK(message_of([&] { bad.validate(); }).empty() != k.speed.used);
        bad = t;
        bad.margin = 0.75;
        const std::string margin = message_of([&] { bad.validate(); });
        CHECK(k.margin.used ? contains(margin, "margin must be in (0, 0.5], got 0.75") : margin.empty());
        bad = t;
        bad.exponent = 2;
        CHECK(message_of([&] { bad.validate(); }).empty() != k.exponent);
        bad = t;
        bad.direction = Eigen::Vector3d(1.0, 1.0, 0.0);
        const std::string direction = message_of([&] { bad.validate(); });
        CHECK(k.direction ? contains(direction, "u must be a unit vector, got norm 1.41421") : direction.empty());
        bad = t;
        bad.weight = kNan;
        CHECK(contains(message_of([&] { bad.validate(); }), "weight must be finite, got nan"));
        bad = t;
        bad.scale = 0.0;
        CHECK(contains(message_of([&] { bad.validate(); }), "scale must be finite and > 0, got 0"));
    }
    // The named factories make their kind with the table's defaults.
    const Eigen::Vector3d u = Eigen::Vector3d::UnitY();
    CHECK(MeasureTerm::mass().kind == MeasureTerm::Kind::mass);
    CHECK(MeasureTerm::directional_inertia(u, -1).kind == MeasureTerm::Kind::directional_inertia);
    CHECK(MeasureTerm::friction_torque().speed == traits(MeasureTerm::Kind::friction_torque).speed.default_value);
    CHECK(MeasureTerm::directional_friction_force(u).speed ==
          traits(MeasureTerm::Kind::directional_friction_force).speed.default_value);
    CHECK(MeasureTerm::joint_limits().margin == traits(MeasureTerm::Kind::joint_limits).margin.default_value);
    // Measure names the term's index and kind in front of the term's message.
    auto model = fixtures::lwr();
    const std::string message =
        message_of([&] { Measure m(*model, {MeasureTerm::mass(), MeasureTerm::joint_limits(0.9)}); });
    CHECK(contains(message, "measure term 1 (joint_limits): margin must be in (0, 0.5], got 0.9"));
}

int main() { return check::run_all(); }
