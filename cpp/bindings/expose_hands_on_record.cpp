// HandsOnRecord: what a hands-on run records (HandsOnSimulation.run, and the MuJoCo plant's run in Python), a
// typed record with the sample columns named, and the energy tank's figures.

#include "natmotion/sim/hands_on.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

py::dict tank_out(const nm::TankState& t) {
    py::dict out;
    out["initial_level"] = t.initial_level;
    out["level"] = t.level;
    out["capacity"] = t.capacity;
    out["min_level"] = t.min_level;
    out["supplied"] = t.supplied;
    out["refilled_damping"] = t.refilled_damping;
    out["refilled_friction"] = t.refilled_friction;
    out["spilled"] = t.spilled;
    out["scale"] = t.scale;
    out["scaled_periods"] = t.scaled_periods;
    return out;
}

namespace {

using Record = nm::HandsOnRecord;

//! The tank from a dict of tank_out's keys (all of them: a missing or unknown key is a KeyError / ValueError).
nm::TankState tank_in(const py::dict& d) {
    const py::dict known = tank_out(nm::TankState{});
    for (const auto& item : d) {
        if (!known.contains(item.first)) {
            throw py::value_error("HandsOnRecord.tank: unknown key " + py::repr(item.first).cast<std::string>());
        }
    }
    nm::TankState t;
    t.initial_level = d["initial_level"].cast<double>();
    t.level = d["level"].cast<double>();
    t.capacity = d["capacity"].cast<double>();
    t.min_level = d["min_level"].cast<double>();
    t.supplied = d["supplied"].cast<double>();
    t.refilled_damping = d["refilled_damping"].cast<double>();
    t.refilled_friction = d["refilled_friction"].cast<double>();
    t.spilled = d["spilled"].cast<double>();
    t.scale = d["scale"].cast<double>();
    t.scaled_periods = d["scaled_periods"].cast<int>();
    return t;
}

//! The samples of a record whose width is the layout's (a C++ caller may have set any matrix).
const Eigen::MatrixXd& checked_samples(const Record& r) {
    if (r.samples.cols() != Record::kSampleColumns) {
        throw py::value_error("HandsOnRecord.samples has " + std::to_string(r.samples.cols()) + " columns, not " +
                              std::to_string(Record::kSampleColumns));
    }
    return r.samples;
}

//! Columns [first, first + count) of the samples, a fresh (M, count) array.
py::array_t<double> columns(const Record& r, int first, int count) {
    return matrix_out(checked_samples(r).middleCols(first, count));
}

//! The scalar fields, pickled by name (beside the samples and the tank).
// clang-format off
#define NATMOTION_RECORD_SCALARS(X) \
    X(rejected_steps) \
    X(limited_steps) \
    X(max_tool_speed) \
    X(mean_joint_speed) \
    X(mean_self_motion_speed) \
    X(max_self_motion_speed) \
    X(mean_commanded_self_motion_speed) \
    X(max_commanded_self_motion_speed) \
    X(friction_power) \
    X(self_motion_friction_power) \
    X(stop_time) \
    X(stop_joint) \
    X(max_joint_speed) \
    X(max_commanded_self_motion_acceleration) \
    X(hand_work) \
    X(friction_work) \
    X(robot_work) \
    X(kinetic_energy_change) \
    X(tool_kinetic_energy_change) \
    X(tool_friction_work) \
    X(tool_kinetic_energy_swing)
// clang-format on

using SamplesArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

//! The samples from an (M, kSampleColumns) array (the setter's and the unpickling's one check).
Eigen::MatrixXd samples_in(const SamplesArray& a) {
    if (a.ndim() != 2 || a.shape(1) != Record::kSampleColumns) {
        throw py::value_error("HandsOnRecord.samples must be (M, " + std::to_string(Record::kSampleColumns) +
                              "), got " + shape_string(a));
    }
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Record::kSampleColumns, Eigen::RowMajor>;
    return Eigen::Map<const RowMajor>(a.data(), a.shape(0), Record::kSampleColumns);
}

py::tuple record_state(const Record& r) {
    py::dict scalars;
#define NATMOTION_SAVE(field) scalars[#field] = r.field;
    NATMOTION_RECORD_SCALARS(NATMOTION_SAVE)
#undef NATMOTION_SAVE
    return py::make_tuple(matrix_out(r.samples), tank_out(r.tank), scalars);
}

Record record_from_state(const py::tuple& state) {
    if (state.size() != 3)
        throw py::value_error("HandsOnRecord: a pickled state of 3 parts, got " + std::to_string(state.size()));
    Record r;
    r.samples = samples_in(state[0].cast<SamplesArray>());
    r.tank = tank_in(state[1].cast<py::dict>());
    const py::dict scalars = state[2].cast<py::dict>();
#define NATMOTION_LOAD(field) r.field = scalars[#field].cast<decltype(r.field)>();
    NATMOTION_RECORD_SCALARS(NATMOTION_LOAD)
#undef NATMOTION_LOAD
    return r;
}

}  // namespace

void bind_hands_on_record(py::module_& m) {
    py::class_<Record> record(m, "HandsOnRecord",
                              "What a hands-on run records: the samples (one row per recorded period) and the "
                              "run's figures (C++ natmotion::HandsOnRecord, which documents each).");
    record.def(py::init<>(), "An empty record (a plant written in Python fills one).");
    record.def(py::pickle(&record_state, &record_from_state));
    record.def("__copy__", [](const Record& r) { return r; });
    record.def("__deepcopy__", [](const Record& r, const py::dict&) { return r; }, "memo"_a);
    py::dict layout;
    layout["time"] = py::make_tuple(Record::kTimeColumn, Record::kPositionColumn);
    layout["tool_position"] = py::make_tuple(Record::kPositionColumn, Record::kQuaternionColumn);
    layout["tool_quaternion_wxyz"] = py::make_tuple(Record::kQuaternionColumn, Record::kForceColumn);
    layout["hand_force"] = py::make_tuple(Record::kForceColumn, Record::kTorqueColumn);
    layout["hand_torque"] = py::make_tuple(Record::kTorqueColumn, Record::kSampleColumns);
    record.attr("SAMPLE_COLUMNS") = layout;
    record.def_property(
        "samples", [](const Record& r) { return matrix_out(r.samples); },
        [](Record& r, const SamplesArray& a) { r.samples = samples_in(a); },
        "(M, 14): t [s], tool point p (3) [m], quaternion w x y z, the hand's force (3) [N] and torque (3) [Nm] on "
        "the tool (base frame, tool point); the parts by name: SAMPLE_COLUMNS and the properties below. Each read "
        "is a fresh copy: change the record by assigning the whole array.");
    record.def_property_readonly(
        "time", [](const Record& r) { return vector_out(checked_samples(r).col(Record::kTimeColumn)); }, "(M,) t [s].");
    record.def_property_readonly(
        "tool_position", [](const Record& r) { return columns(r, Record::kPositionColumn, 3); }, "(M, 3) [m].");
    record.def_property_readonly(
        "tool_quaternion_wxyz", [](const Record& r) { return columns(r, Record::kQuaternionColumn, 4); },
        "(M, 4) w x y z.");
    record.def_property_readonly(
        "hand_force", [](const Record& r) { return columns(r, Record::kForceColumn, 3); }, "(M, 3) [N].");
    record.def_property_readonly(
        "hand_torque", [](const Record& r) { return columns(r, Record::kTorqueColumn, 3); }, "(M, 3) [Nm].");
    record.def_property(
        "tank", [](const Record& r) { return tank_out(r.tank); },
        [](Record& r, const py::dict& d) { r.tank = tank_in(d); },
        "The passive law's energy tank over the run [J], a dict of RobotTorqueController.tank's keys (a fresh copy "
        "on each read: assign a whole dict to change it).");
    record.def_readwrite("rejected_steps", &Record::rejected_steps, "RealtimeStep statuses other than ok.")
        .def_readwrite("limited_steps", &Record::limited_steps, "Steps whose self-motion was dropped at a limit.")
        .def_readwrite("max_tool_speed", &Record::max_tool_speed, "[m/s].")
        .def_readwrite("mean_joint_speed", &Record::mean_joint_speed, "Mean |qd| [rad/s].")
        .def_readwrite("mean_self_motion_speed", &Record::mean_self_motion_speed, "Mean |N qd| [rad/s].")
        .def_readwrite("max_self_motion_speed", &Record::max_self_motion_speed, "[rad/s].")
        .def_readwrite("mean_commanded_self_motion_speed", &Record::mean_commanded_self_motion_speed,
                       "The step's commanded self-motion, mean [rad/s].")
        .def_readwrite("max_commanded_self_motion_speed", &Record::max_commanded_self_motion_speed, "[rad/s].")
        .def_readwrite("friction_power", &Record::friction_power, "Mean tau_f . qd [W].")
        .def_readwrite("self_motion_friction_power", &Record::self_motion_friction_power, "Mean tau_f . N qd [W].")
        .def_readwrite("stop_time", &Record::stop_time, "The joint-speed stop's time [s] (nan: none).")
        .def_readwrite("stop_joint", &Record::stop_joint, "The joint-speed stop's joint (-1: none).")
        .def_readwrite("max_joint_speed", &Record::max_joint_speed, "The largest |qd_i| [rad/s].")
        .def_readwrite("max_commanded_self_motion_acceleration", &Record::max_commanded_self_motion_acceleration,
                       "The largest |qd_s(k) - qd_s(k-1)| / dt of the step's [rad/s^2].")
        .def_readwrite("hand_work", &Record::hand_work, "The plant's energy balance [J]: the hand's work.")
        .def_readwrite("friction_work", &Record::friction_work, "[J].")
        .def_readwrite("robot_work", &Record::robot_work, "The torque law's work beyond gravity compensation [J].")
        .def_readwrite("kinetic_energy_change", &Record::kinetic_energy_change, "[J].")
        .def_readwrite("tool_kinetic_energy_change", &Record::tool_kinetic_energy_change,
                       "Of 1/2 v^T Lambda v, v = J qd [J].")
        .def_readwrite("tool_friction_work", &Record::tool_friction_work, "The friction felt at the tool [J].")
        .def_readwrite("tool_kinetic_energy_swing", &Record::tool_kinetic_energy_swing,
                       "Sum of the absolute changes of the tool's kinetic energy [J].");
    record.def("__repr__", [](const Record& r) {
        return "HandsOnRecord(" + std::to_string(r.samples.rows()) +
               " samples, rejected_steps=" + std::to_string(r.rejected_steps) +
               ", stop_joint=" + std::to_string(r.stop_joint) + ")";
    });
}

}  // namespace natmotion_python
