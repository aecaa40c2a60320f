// Robot: loading a URDF into a RobotModel and the model's description.

#include <map>
#include <optional>
#include <string>

#include "natmotion/data.hpp"
#include "natmotion/model.hpp"
#include "natmotion/operational_space.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

std::unique_ptr<Robot> load(bool from_file, const std::string& source, const std::optional<std::string>& base,
                            const std::optional<std::string>& tip, py::object tool, py::object gravity,
                            const std::optional<std::map<std::string, double>>& locked, bool strict) {
    if ((base && base->empty()) || (tip && tip->empty())) {
        throw py::value_error(std::string(base && base->empty() ? "base" : "tip") +
                              " must be a link name or None, got an empty string");
    }
    nm::ModelOptions options;
    options.strict = strict;
    if (base) options.base = *base;
    if (tip) options.tip = *tip;
    if (!tool.is_none()) options.tool = to_frame(tool, "tool");
    if (!gravity.is_none()) options.gravity = to_vector(gravity, "gravity", 3);
    if (locked) {
        for (const auto& [name, value] : *locked) {
            if (!std::isfinite(value)) {
                throw py::value_error("locked['" + name + "'] must be finite, got " + number(value));
            }
        }
        options.locked_positions = *locked;
    }
    auto model = from_file ? nm::load_urdf_file(source, options) : nm::load_urdf_string(source, options);
    return std::make_unique<Robot>(std::move(model));
}

std::string path_string(py::handle path) {
    py::module_ os = py::module_::import("os");
    const std::string p = os.attr("fsdecode")(path).cast<std::string>();
    if (os.attr("path").attr("isdir")(p).cast<bool>()) {
        PyErr_SetString(PyExc_IsADirectoryError, ("URDF path is a directory: '" + p + "'").c_str());
        throw py::error_already_set();
    }
    return p;
}

constexpr const char* kLoadArgs = R"doc(
base: base link of the chain; None: the URDF's root link.
tip: tip link of the chain; None: the single leaf below the base (ModelError when the tree
    below the base has several leaves).
tool: 4x4 homogeneous transform of the tool centre point in the tip link frame (position in m);
    None: identity. Must be finite with a proper orthonormal rotation block.
gravity: gravity acceleration in the base frame, 3 entries in m/s^2; None: [0, 0, -9.81].
locked: positions (rad or m) by joint name of movable joints off the chain (fingers, ...), which
    are then lumped at that position, or of chain joints, which are then removed from the chain.
    Off-chain joints not named are locked at 0; mimic joints on the chain are always locked.
strict: False skips the inertia checks some real files fail: the triangle inequality of the
    principal moments, positive semi-definiteness, no inertia without mass. Every other check stays.

Off-chain bodies are lumped into the chain link that carries them.
Raises ModelError (a ValueError) for unknown or ambiguous links, a malformed URDF or bad
options, ValueError for malformed tool/gravity arrays)doc";

}  // namespace

py::class_<Robot> bind_model(py::module_& m) {
    py::class_<Robot> robot(m, "Robot", R"doc(
A serial chain loaded from a URDF (base link to tip link, with an optional tool transform), with
its own preallocated workspace. Create one with Robot.from_urdf or Robot.from_urdf_string (or
natmotion.models.lwr4plus()).

Every method takes the joint configuration q (dof entries, in [rad], or [m] for prismatic joints).
A Robot is not thread-safe: its workspace is shared by its methods and by every Measure made
for it.
)doc");
    robot.def_static(
        "from_urdf",
        [](py::object path, std::optional<std::string> base, std::optional<std::string> tip, py::object tool,
           py::object gravity, std::optional<std::map<std::string, double>> locked, bool strict) {
            return load(true, path_string(path), base, tip, tool, gravity, locked, strict);
        },
        "path"_a, "base"_a = py::none(), "tip"_a = py::none(), "tool"_a = py::none(), "gravity"_a = py::none(),
        "locked"_a = py::none(), "strict"_a = true,
        (std::string("Load a robot from a URDF file.\n\npath: the URDF file (str or os.PathLike).\n") + kLoadArgs +
         ", FileNotFoundError when the file does not exist.")
            .c_str());
    robot.def_static(
        "from_urdf_string",
        [](const std::string& xml, std::optional<std::string> base, std::optional<std::string> tip, py::object tool,
           py::object gravity, std::optional<std::map<std::string, double>> locked, bool strict) {
            return load(false, xml, base, tip, tool, gravity, locked, strict);
        },
        "xml"_a, "base"_a = py::none(), "tip"_a = py::none(), "tool"_a = py::none(), "gravity"_a = py::none(),
        "locked"_a = py::none(), "strict"_a = true,
        (std::string("Load a robot from URDF text.\n\nxml: the URDF document.\n") + kLoadArgs + ".").c_str());

    robot.def_property_readonly("dof", &Robot::dof, "Number of movable joints on the chain (n).");
    robot.def_property_readonly("name", [](const Robot& r) { return r.model->robot_name; }, "The URDF robot name.");
    robot.def_property_readonly("joint_names", [](const Robot& r) { return r.model->joint_names; },
                                "Names of the chain's movable joints, base to tip (the order of q).");
    robot.def_property_readonly("base_link", [](const Robot& r) { return r.model->base_link; },
                                "Base link of the chain (the frame of every Cartesian quantity).");
    robot.def_property_readonly("tip_link", [](const Robot& r) { return r.model->tip_link; },
                                "Tip link of the chain (the tool transform follows it).");
    robot.def_property_readonly("lower_limits", [](const Robot& r) { return vector_out(r.model->lower_limits); },
                                "Lower position limits (n,), in [rad] ([m] for prismatic); -inf for continuous joints.");
    robot.def_property_readonly("upper_limits", [](const Robot& r) { return vector_out(r.model->upper_limits); },
                                "Upper position limits (n,), in [rad] ([m] for prismatic); +inf for continuous joints.");
    robot.def_property_readonly("velocity_limits", [](const Robot& r) { return vector_out(r.model->velocity_limits); },
                                "Velocity limits (n,), in [rad/s]; +inf where the URDF gives none.");
    robot.def_property_readonly("effort_limits", [](const Robot& r) { return vector_out(r.model->effort_limits); },
                                "Effort limits (n,), in [Nm]; +inf where the URDF gives none.");
    robot.def_property_readonly("urdf_friction", [](const Robot& r) { return vector_out(r.model->urdf_friction); },
                                "URDF <dynamics friction> per joint (Coulomb), in [Nm]; 0 where absent.");
    robot.def_property_readonly("urdf_damping", [](const Robot& r) { return vector_out(r.model->urdf_damping); },
                                "URDF <dynamics damping> per joint (viscous), in [Nm s/rad]; 0 where absent.");
    robot.def_property_readonly("gravity", [](const Robot& r) { return vector_out(r.model->gravity); },
                                "Gravity acceleration in the base frame (3,), in [m/s^2].");
    robot.def_property_readonly("tool", [](const Robot& r) { return matrix_out(frame_matrix(r.model->tool)); },
                                "Tool transform after the tip link, 4x4 homogeneous (position in [m]).");
    robot.def_property_readonly("moving_mass", [](const Robot& r) { return r.model->moving_mass; },
                                "Total mass moved by the joints (lumped bodies included), in [kg].");
    robot.def_property_readonly("lumped_links", [](const Robot& r) { return r.model->lumped_links; },
                                "Names of the off-chain links lumped into a chain link.");
    robot.def_property(
        "block_singular_threshold", [](const Robot& r) { return r.data->lambda_v.threshold(); },
        [](Robot& r, double t) {
            if (!(std::isfinite(t) && t > 0.0)) {
                throw py::value_error("block_singular_threshold must be finite and > 0, got " + number(t));
            }
            nm::set_singular_thresholds(*r.data, t, r.data->lambda.threshold());
        },
        "Eigenvalue of Lambda_v^-1 [1/kg] and of Lambda_w^-1 [1/(kg m^2)] below which Lambda_v and Lambda_w are "
        "damped (default 1e-3: an effective mass of 1000 kg, an inertia of 1000 kg m^2). Applies to everything "
        "evaluated on this Robot.");
    robot.def_property(
        "full_singular_threshold", [](const Robot& r) { return r.data->lambda.threshold(); },
        [](Robot& r, double t) {
            if (!(std::isfinite(t) && t > 0.0)) {
                throw py::value_error("full_singular_threshold must be finite and > 0, got " + number(t));
            }
            nm::set_singular_thresholds(*r.data, r.data->lambda_v.threshold(), t);
        },
        "Eigenvalue of the full 6x6 Lambda^-1 (SI units, mixed) below which Lambda, J_bar and N are damped "
        "(default 1e-6). Applies to everything evaluated on this Robot.");

    robot.def("__repr__", [](const Robot& r) {
        return "<natmotion.Robot '" + r.model->robot_name + "' " + std::to_string(r.dof()) + " dof, " +
               r.model->base_link + " -> " + r.model->tip_link + ">";
    });
    return robot;
}

}  // namespace natmotion_python
