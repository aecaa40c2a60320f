// Hands-on trials: HandsOnSimulation, the robot's torque law (RobotTorqueController), HandImpedance.

#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/control/robot_torque.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/sim/hands_on.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

//! A RobotTorqueController with its own workspace (used under the GIL, like a Robot).
struct PyTorqueController {
    PyTorqueController(std::shared_ptr<const nm::RobotModel> m, nm::NullSpaceImpedance impedance,
                       std::shared_ptr<const nm::FrictionModel> friction, nm::TorqueCompensation compensation,
                       nm::TorqueLawOptions law)
        : controller(m, impedance, std::move(friction), compensation, law),
          data(std::make_unique<nm::Data>(std::move(m))) {}

    nm::RobotTorqueController controller;
    std::unique_ptr<nm::Data> data;
};

const char* self_motion_friction_name(nm::SelfMotionFriction f) {
    return f == nm::SelfMotionFriction::off ? "off" : f == nm::SelfMotionFriction::commanded ? "commanded" : "measured";
}

nm::SelfMotionFriction self_motion_friction_arg(const std::string& name) {
    for (auto f : {nm::SelfMotionFriction::off, nm::SelfMotionFriction::commanded, nm::SelfMotionFriction::measured}) {
        if (name == self_motion_friction_name(f)) return f;
    }
    throw py::value_error("self_motion_friction must be 'measured', 'commanded' or 'off', got '" + name + "'");
}

const char* torque_law_name(nm::TorqueLaw law) { return law == nm::TorqueLaw::passive ? "passive" : "paper"; }

nm::TorqueLaw torque_law_arg(const std::string& name) {
    for (auto law : {nm::TorqueLaw::passive, nm::TorqueLaw::paper}) {
        if (name == torque_law_name(law)) return law;
    }
    throw py::value_error("torque_law must be 'passive' or 'paper', got '" + name + "'");
}

nm::TorqueLawOptions law_options(const std::string& torque_law, const nm::EnergyTank& tank, double period) {
    nm::TorqueLawOptions law;
    law.law = torque_law_arg(torque_law);
    law.tank = tank;
    law.period = period;
    law.validate();
    return law;
}

constexpr const char* kTankDoc =
    "{'initial_level', 'level', 'min_level', 'capacity' (at the last q), 'supplied' (net work of the spring and "
    "compensation on the arm), 'refilled_damping', "
    "'refilled_friction', 'spilled' [J], 'scale' (alpha of the last period), 'scaled_periods'}";

void bind_energy_tank(py::module_& m) {
    py::class_<nm::EnergyTank> tank(m, "EnergyTank", R"doc(
The passive torque law's energy tank (robot_torque.hpp): the energy the null-space spring (and any
torque compensation) may still give the arm. Each period the work those torques did is taken from it,
the damping's dissipation and the robot friction model's dissipation estimate are put back. Its
capacity is the kinetic energy of the self-motion at `speed` (1/2 lambda_max(Lambda_nu) speed^2, the
step's self-motion speed bound by default); above it the rest is spilled. It starts full; the spring
is scaled down so that the level stays above reserve * capacity.
)doc");
    const nm::EnergyTank defaults;
    tank.def(py::init([](double speed, double reserve, bool friction_refill) {
                 const nm::EnergyTank t{speed, reserve, friction_refill};
                 t.validate();
                 return t;
             }),
             "speed"_a = defaults.speed, "reserve"_a = defaults.reserve,
             "friction_refill"_a = defaults.friction_refill);
    validated_field(tank, "speed", &nm::EnergyTank::speed,
                    "The self-motion speed whose kinetic energy is the capacity, in [rad/s].");
    validated_field(tank, "reserve", &nm::EnergyTank::reserve,
                    "The level the spring leaves unused, as a fraction of the capacity.");
    validated_field(tank, "friction_refill", &nm::EnergyTank::friction_refill,
                    "Refill by the robot's friction model's dissipation estimate.");
    tank.def("__repr__", [](const nm::EnergyTank& t) {
        return "EnergyTank(speed=" + number(t.speed) + ", reserve=" + number(t.reserve) +
               ", friction_refill=" + (t.friction_refill ? "True" : "False") + ")";
    });
}

void bind_null_space_impedance(py::module_& m) {
    py::class_<nm::NullSpaceImpedance> impedance(m, "NullSpaceImpedance", R"doc(
The robot's null-space joint impedance (robot_torque.hpp): stiffness K [Nm/rad] towards q_D, damping
ratio zeta of every null-space mode, K_d [Nm/rad] of the damping law (= K unless K = 0). The paper's
values are the defaults; RobotTorqueController, HandsOnSimulation and the trials read them from here.
)doc");
    const nm::NullSpaceImpedance defaults;
    impedance.def(py::init([](double stiffness, double damping_ratio, double damping_stiffness) {
                      const nm::NullSpaceImpedance i{stiffness, damping_ratio, damping_stiffness};
                      i.validate();
                      return i;
                  }),
                  "stiffness"_a = defaults.stiffness, "damping_ratio"_a = defaults.damping_ratio,
                  "damping_stiffness"_a = defaults.damping_stiffness);
    validated_field(impedance, "stiffness", &nm::NullSpaceImpedance::stiffness, "K, in [Nm/rad].");
    validated_field(impedance, "damping_ratio", &nm::NullSpaceImpedance::damping_ratio, "zeta.");
    validated_field(impedance, "damping_stiffness", &nm::NullSpaceImpedance::damping_stiffness,
                    "K_d of the damping law, in [Nm/rad].");
    impedance.def("__repr__", [](const nm::NullSpaceImpedance& i) {
        return "NullSpaceImpedance(stiffness=" + number(i.stiffness) + ", damping_ratio=" + number(i.damping_ratio) +
               ", damping_stiffness=" + number(i.damping_stiffness) + ")";
    });
}

}  // namespace

void bind_hands_on(py::module_& m) {
    bind_energy_tank(m);
    bind_null_space_impedance(m);
    const nm::NullSpaceImpedance null_space;
    const nm::HandImpedance hand_defaults;
    const nm::HandsOnOptions hands_on_defaults;
    m.attr("DEFAULT_TORQUE_LAW") = torque_law_name(nm::TorqueLawOptions{}.law);
    m.attr("TORQUE_LAWS") =
        py::make_tuple(torque_law_name(nm::TorqueLaw::passive), torque_law_name(nm::TorqueLaw::paper));
    // --- hands-on trial simulation ---------------------------------------------------------------
    py::class_<nm::HandsOnSimulation, std::shared_ptr<nm::HandsOnSimulation>> hands_on(m, "HandsOnSimulation", R"doc(
A hands-on trial in simulation: the "real" arm (rigid-body dynamics + joint friction), its torque
controller (RobotTorqueController: torque_law "passive", gravity compensated, every null-space mode
damped with ratio zeta, the null-space spring K (q_D - q) paid from an energy tank; or "paper",
b + g compensated and N^T (K (q_D - q) - D qd) with D_i = 2 zeta sqrt(K_d A_ii); both with zero
Cartesian stiffness and damping), a redundancy controller producing q_D (a RealtimeStep fed the
measured tool pose each period, or a fixed target) and a hand pulling the tool through a
spring-damper (translational K_h, D_h; tilt K_r, D_r, rotation about the tool axis free).

HandsOnSimulation(robot, *, friction=None, step=None, fixed_target=None, null_stiffness=100 [Nm/rad],
null_damping_ratio=0.1, null_damping_stiffness=100 [Nm/rad], hand_stiffness=300 [N/m],
hand_damping=15 [N s/m], hand_tilt_stiffness=2 [Nm/rad], hand_tilt_damping=0.1 [Nm s/rad],
dt=1e-3 [s], substeps=2, record_every=10, tool_axis=(0, 0, 1), self_motion_friction="off",
tool_acceleration_compensation=False, stop_at_speed_limit=True, torque_law="passive", tank=EnergyTank(),
plant_armature=None).
self_motion_friction: the robot supplies the friction the arm's self-motion adds, its friction model
being the plant's: "measured" (N qd), "commanded" (the step's self-motion velocity) or "off";
tool_acceleration_compensation: it adds J^T (-Lambda dJ/dt qd) (robot_torque.hpp).
stop_at_speed_limit: the robot's joint-speed monitor, as a real arm's safety stop: run() stops at the
first period whose measured |qd_i| exceeds the robot's velocity limit of joint i (its 'stop_time').
plant_armature: the drives' reflected inertia the plant carries, (n,) in [kg m^2]; None: the robot's
own dynamics_armature (armature_scale x armature), the plant the controller assumes. A robot with
armature_scale 0 and plant_armature=robot.armature is a controller that ignores the drives it turns.
)doc");
    hands_on.def(
        py::init([](py::object robot, py::object friction, py::object step, py::object fixed_target,
                    double null_stiffness, double null_damping_ratio, double null_damping_stiffness,
                    double hand_stiffness, double hand_damping, double hand_tilt_stiffness, double hand_tilt_damping,
                    double dt, int substeps, int record_every, py::handle tool_axis,
                    const std::string& self_motion_friction, bool tool_acceleration_compensation,
                    bool stop_at_speed_limit, const std::string& torque_law, const nm::EnergyTank& tank,
                    py::object plant_armature) {
            const Robot& r = object_arg<Robot>(robot, "robot", "a Robot");
            auto f = shared_arg<nm::FrictionModel>(friction, "friction", "a FrictionModel or None", true);
            auto s = shared_arg<nm::RealtimeStep>(step, "step", "a RealtimeStep or None", true);
            Vector target;
            if (!fixed_target.is_none()) target = to_vector(fixed_target, "fixed_target", r.dof());
            if (!s && fixed_target.is_none()) throw py::value_error("give a step or a fixed_target");
            nm::NullSpaceImpedance ns{null_stiffness, null_damping_ratio, null_damping_stiffness};
            nm::HandImpedance hand{hand_stiffness, hand_damping, hand_tilt_stiffness, hand_tilt_damping};
            nm::HandsOnOptions o;
            o.dt = dt;
            o.substeps = substeps;
            o.record_every = record_every;
            o.tool_axis = to_vector(tool_axis, "tool_axis", 3);
            o.robot_compensation =
                nm::TorqueCompensation{self_motion_friction_arg(self_motion_friction), tool_acceleration_compensation};
            o.stop_at_speed_limit = stop_at_speed_limit;
            if (!plant_armature.is_none()) o.plant_armature = to_vector(plant_armature, "plant_armature", r.dof());
            o.robot_law = law_options(torque_law, tank, dt > 0.0 ? dt : nm::TorqueLawOptions{}.period);
            return std::make_shared<nm::HandsOnSimulation>(r.model, f, s, target, ns, hand, o);
        }),
        "robot"_a, py::kw_only(), "friction"_a = py::none(), "step"_a = py::none(), "fixed_target"_a = py::none(),
        "null_stiffness"_a = null_space.stiffness, "null_damping_ratio"_a = null_space.damping_ratio,
        "null_damping_stiffness"_a = null_space.damping_stiffness, "hand_stiffness"_a = hand_defaults.stiffness,
        "hand_damping"_a = hand_defaults.damping, "hand_tilt_stiffness"_a = hand_defaults.tilt_stiffness,
        "hand_tilt_damping"_a = hand_defaults.tilt_damping, "dt"_a = hands_on_defaults.dt,
        "substeps"_a = hands_on_defaults.substeps, "record_every"_a = hands_on_defaults.record_every,
        "tool_axis"_a = py::make_tuple(hands_on_defaults.tool_axis[0], hands_on_defaults.tool_axis[1],
                                       hands_on_defaults.tool_axis[2]),
        "self_motion_friction"_a = self_motion_friction_name(nm::TorqueCompensation{}.self_motion_friction),
        "tool_acceleration_compensation"_a = nm::TorqueCompensation{}.tool_acceleration,
        "stop_at_speed_limit"_a = nm::HandsOnOptions{}.stop_at_speed_limit,
        "torque_law"_a = torque_law_name(nm::TorqueLawOptions{}.law), "tank"_a = nm::EnergyTank{},
        "plant_armature"_a = py::none());
    // the defaults a Python plant with this interface reads (trials/mujoco_plant.py)
    hands_on.attr("DEFAULT_DT") = hands_on_defaults.dt;
    hands_on.attr("DEFAULT_RECORD_EVERY") = hands_on_defaults.record_every;
    hands_on.attr("DEFAULT_TOOL_AXIS") =
        py::make_tuple(hands_on_defaults.tool_axis[0], hands_on_defaults.tool_axis[1], hands_on_defaults.tool_axis[2]);
    hands_on.def(
        "reset", [](nm::HandsOnSimulation& h, py::handle q) { h.reset(to_vector(q, "q", h.q().size())); }, "q"_a,
        "The arm at rest at q [rad] (the step reset there).");
    hands_on.def(
        "run",
        [](nm::HandsOnSimulation& h, py::array_t<double, py::array::c_style | py::array::forcecast> position,
           py::array_t<double, py::array::c_style | py::array::forcecast> velocity, py::handle normal) {
            const auto as_matrix = [](const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                      const char* name) {
                if (a.ndim() != 2 || a.shape(1) != 3) {
                    throw py::value_error(std::string(name) + " must have shape (N, 3)");
                }
                using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
                return Eigen::MatrixXd(Eigen::Map<const RowMajor>(a.data(), a.shape(0), 3));
            };
            const Eigen::MatrixXd p = as_matrix(position, "hand_position"), v = as_matrix(velocity, "hand_velocity");
            const Eigen::Vector3d n = to_vector(normal, "normal", 3);
            nm::HandsOnRecord record;
            {
                py::gil_scoped_release release;
                record = h.run(p, v, n);
            }
            return record;
        },
        "hand_position"_a, "hand_velocity"_a, "normal"_a,
        "Moves the hand along the reference (one row per period, (N, 3) in [m] and [m/s]) keeping the tool axis "
        "along normal (unit, base frame). Returns a HandsOnRecord: its samples (the tool's pose and the hand's wrench "
        "per recorded period), the self-motion's speeds, the joint friction's power, the joint-speed stop, the energy "
        "tank and the plant's energy balance. Releases the GIL "
        "while it runs: meanwhile no other thread may use this HandsOnSimulation or its step.");
    hands_on.def_property_readonly(
        "q", [](const nm::HandsOnSimulation& h) { return vector_out(h.q()); }, "Arm q [rad].");
    hands_on.def_property_readonly(
        "qd", [](const nm::HandsOnSimulation& h) { return vector_out(h.qd()); }, "Arm qd [rad/s].");
    hands_on.def_property_readonly(
        "q_desired", [](const nm::HandsOnSimulation& h) { return vector_out(h.q_desired()); },
        "Last null-space target q_D [rad].");

    py::class_<PyTorqueController> torque_controller(m, "RobotTorqueController", R"doc(
The robot's own 1 kHz joint-torque law (zero Cartesian stiffness and damping, a joint impedance
towards q_D in the dynamically consistent null space N of the tool), from the robot's model:
 - torque_law="passive": tau_cmd = g - Zbar^T D_nu Zbar qd + alpha N^T K (q_D - q): gravity
   compensated, every null-space mode damped with ratio zeta (D_nu = 2 zeta sqrt(K_d) Lambda_nu^1/2),
   the spring paid from an energy tank (EnergyTank; alpha in [0, 1]); it cannot add energy to the arm
   beyond the tank's.
 - torque_law="paper": tau_cmd = b + g + N^T (K (q_D - q) - D qd), D_i = 2 zeta sqrt(K_d A_ii).
The torque is meant to be held for one control period (period [s], the tank's prediction); call
torque() once per period. The same law drives HandsOnSimulation's arm.

RobotTorqueController(robot, *, stiffness=100 [Nm/rad], damping_ratio=0.1, damping_stiffness=100 [Nm/rad],
friction=None, self_motion_friction="off", tool_acceleration=False, torque_law="passive",
tank=EnergyTank(), period=1e-3 [s]).
)doc");
    torque_controller.def(
        py::init([](py::object robot, double stiffness, double damping_ratio, double damping_stiffness,
                    py::object friction, const std::string& self_motion_friction, bool tool_acceleration,
                    const std::string& torque_law, const nm::EnergyTank& tank, double period) {
            const Robot& r = object_arg<Robot>(robot, "robot", "a Robot");
            auto f = shared_arg<nm::FrictionModel>(friction, "friction", "a FrictionModel or None", true);
            return std::make_unique<PyTorqueController>(
                r.model, nm::NullSpaceImpedance{stiffness, damping_ratio, damping_stiffness}, f,
                nm::TorqueCompensation{self_motion_friction_arg(self_motion_friction), tool_acceleration},
                law_options(torque_law, tank, period));
        }),
        "robot"_a, py::kw_only(), "stiffness"_a = null_space.stiffness, "damping_ratio"_a = null_space.damping_ratio,
        "damping_stiffness"_a = null_space.damping_stiffness, "friction"_a = py::none(),
        "self_motion_friction"_a = self_motion_friction_name(nm::TorqueCompensation{}.self_motion_friction),
        "tool_acceleration"_a = nm::TorqueCompensation{}.tool_acceleration,
        "torque_law"_a = torque_law_name(nm::TorqueLawOptions{}.law), "tank"_a = nm::EnergyTank{},
        "period"_a = nm::TorqueLawOptions{}.period,
        "friction: the robot's model of its joint friction (None: none) for self_motion_friction: "
        "tau += tau_f(qd_h + qd_s) - tau_f(qd_h), qd_s the measured ('measured') or the step's "
        "('commanded') self-motion velocity, or 'off'; "
        "tool_acceleration: tau += J^T (-Lambda dJ/dt qd) (robot_torque.hpp).");
    torque_controller.def(
        "torque",
        [](PyTorqueController& c, py::handle q, py::handle qd, py::handle q_desired) {
            const int n = c.controller.dof();
            const Vector qv = to_vector(q, "q", n), qdv = to_vector(qd, "qd", n),
                         target = to_vector(q_desired, "q_desired", n);
            c.controller.compute(*c.data, qv, qdv, target);
            return vector_out(c.controller.torque());
        },
        "q"_a, "qd"_a, "q_desired"_a,
        "tau_cmd (n,) in [Nm] at the measured q [rad], qd [rad/s] towards the null-space target q_desired [rad].");
    torque_controller.def(
        "torque_from_step",
        [](PyTorqueController& c, nm::RealtimeStep& step, py::handle q, py::handle qd) {
            const int n = c.controller.dof();
            if (step.simulation()->model()->dof() != n) {
                throw py::value_error("step is for a robot with " + std::to_string(step.simulation()->model()->dof()) +
                                      " joints, the controller has " + std::to_string(n));
            }
            const Vector qv = to_vector(q, "q", n), qdv = to_vector(qd, "qd", n);
            nm::compute_kinematics(*c.controller.model(), *c.data, qv);
            const KDL::Frame& pose = c.data->tool_pose;
            double x, y, z, w;
            pose.M.GetQuaternion(x, y, z, w);
            const nm::StepStatus status =
                step.step(Eigen::Vector3d(pose.p.x(), pose.p.y(), pose.p.z()), Eigen::Vector4d(w, x, y, z), qv.data());
            c.controller.compute(*c.data, qv, qdv, step.q_desired(), step.self_motion_velocity());
            return py::make_tuple(
                vector_out(c.controller.torque()),
                py::reinterpret_borrow<py::object>(status_objects()[static_cast<std::size_t>(status)]));
        },
        "step"_a, "q"_a, "qd"_a,
        "One control period as on the robot: the tool pose measured by the robot's model at q feeds the "
        "RealtimeStep (q as its measured q), whose q_desired is the target of tau_cmd. Returns (tau_cmd (n,) in "
        "[Nm], StepStatus).");
    torque_controller.def_property_readonly(
        "stiffness", [](const PyTorqueController& c) { return c.controller.impedance().stiffness; }, "K, in [Nm/rad].");
    torque_controller.def_property_readonly(
        "damping_ratio", [](const PyTorqueController& c) { return c.controller.impedance().damping_ratio; }, "zeta.");
    torque_controller.def_property_readonly(
        "damping_stiffness", [](const PyTorqueController& c) { return c.controller.impedance().damping_stiffness; },
        "K_d of the damping law, in [Nm/rad].");
    torque_controller.def_property_readonly(
        "dof", [](const PyTorqueController& c) { return c.controller.dof(); }, "Number of joints (n).");
    torque_controller.def_property_readonly(
        "torque_law", [](const PyTorqueController& c) { return torque_law_name(c.controller.law().law); },
        "'passive' or 'paper'.");
    torque_controller.def_property_readonly(
        "tank", [](const PyTorqueController& c) { return tank_out(c.controller.tank()); },
        (std::string("The passive law's energy tank since reset_tank(): ") + kTankDoc + ".").c_str());
    torque_controller.def(
        "reset_tank", [](PyTorqueController& c) { c.controller.reset_tank(); },
        "The tank at its initial level, no previous period (where the arm starts).");
    torque_controller.def_property_readonly(
        "damping_torque", [](const PyTorqueController& c) { return vector_out(c.controller.damping_torque()); },
        "The passive law's damping torque -Zbar^T D_nu Zbar qd of the last torque() [Nm] (zero for the paper's).");
    torque_controller.def("__repr__", [](const PyTorqueController& c) {
        const nm::NullSpaceImpedance& i = c.controller.impedance();
        return "RobotTorqueController(stiffness=" + number(i.stiffness) + ", damping_ratio=" + number(i.damping_ratio) +
               ", damping_stiffness=" + number(i.damping_stiffness) + ", torque_law='" +
               torque_law_name(c.controller.law().law) + "')";
    });

    py::class_<nm::HandImpedance> hand(m, "HandImpedance", R"doc(
The simulated hand holding the tool: a spring-damper from the hand's reference to the tool point,
w = [K_h (x_h - x) + D_h (v_h - v);  K_r (a x n) - D_r (w - (w.a) a)] with a the tool axis and n the
target normal it is kept along (rotation about the tool axis is free). HandsOnSimulation's hand.

HandImpedance(stiffness=300 [N/m], damping=15 [N s/m], tilt_stiffness=2 [Nm/rad], tilt_damping=0.1 [Nm s/rad]).
)doc");
    hand.def(py::init([](double stiffness, double damping, double tilt_stiffness, double tilt_damping) {
                 const nm::HandImpedance h{stiffness, damping, tilt_stiffness, tilt_damping};
                 h.validate();
                 return h;
             }),
             "stiffness"_a = hand_defaults.stiffness, "damping"_a = hand_defaults.damping,
             "tilt_stiffness"_a = hand_defaults.tilt_stiffness, "tilt_damping"_a = hand_defaults.tilt_damping);
    validated_field(hand, "stiffness", &nm::HandImpedance::stiffness, "K_h, in [N/m].");
    validated_field(hand, "damping", &nm::HandImpedance::damping, "D_h, in [N s/m].");
    validated_field(hand, "tilt_stiffness", &nm::HandImpedance::tilt_stiffness, "K_r, in [Nm/rad].");
    validated_field(hand, "tilt_damping", &nm::HandImpedance::tilt_damping, "D_r, in [Nm s/rad].");
    hand.def(
        "wrench",
        [](const nm::HandImpedance& h, py::handle tool_position, py::handle tool_axis, py::handle tool_twist,
           py::handle hand_position, py::handle hand_velocity, py::handle normal) {
            const Eigen::Vector3d p = to_vector(tool_position, "tool_position", 3),
                                  a = to_vector(tool_axis, "tool_axis", 3);
            const Eigen::Matrix<double, 6, 1> twist = to_vector(tool_twist, "tool_twist", 6);
            const Eigen::Vector3d hp = to_vector(hand_position, "hand_position", 3),
                                  hv = to_vector(hand_velocity, "hand_velocity", 3), n = to_vector(normal, "normal", 3);
            Eigen::Matrix<double, 6, 1> wrench;
            nm::Matrix6d damping;
            nm::hand_wrench(h, p, a, twist, hp, hv, n, wrench, damping);
            return vector_out(wrench);
        },
        "tool_position"_a, "tool_axis"_a, "tool_twist"_a, "hand_position"_a, "hand_velocity"_a, "normal"_a,
        "The hand's wrench on the tool point (6,) [N; Nm], base frame, from the tool position [m], its unit axis, "
        "its twist [m/s; rad/s], the hand's reference position [m] and velocity [m/s] and the target normal (unit).");
    hand.def("__repr__", [](const nm::HandImpedance& h) {
        return "HandImpedance(stiffness=" + number(h.stiffness) + ", damping=" + number(h.damping) +
               ", tilt_stiffness=" + number(h.tilt_stiffness) + ", tilt_damping=" + number(h.tilt_damping) + ")";
    });
}

}  // namespace natmotion_python
