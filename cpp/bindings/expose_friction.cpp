// Joint friction models: FrictionModel, AtanFriction, CoulombViscousFriction.

#include <optional>
#include <vector>

#include "natmotion/algorithm/friction.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

//! FrictionModel.torque / slope on an array: a last axis of dof entries, or any shape for one joint.
py::object friction_eval(const nm::FrictionModel& f, py::handle qd_obj, std::optional<int> joint, bool slope) {
    const FloatArray a = float_array(qd_obj, "qd");
    const int dof = f.dof();
    if (joint) {
        if (*joint < 0 || *joint >= dof) {
            throw py::value_error("joint must be in [0, " + std::to_string(dof) + "), got " + std::to_string(*joint));
        }
    } else if (a.ndim() == 0 || a.shape(a.ndim() - 1) != dof) {
        if (a.ndim() == 1) {
            throw py::value_error("qd must have " + std::to_string(dof) + " entries, got " +
                                  std::to_string(a.shape(0)));
        }
        throw py::value_error(
            "qd must have " + std::to_string(dof) + " entries along its last axis, got " +
            (a.ndim() == 0 ? std::string("a scalar (pass joint= for one joint)") : "shape " + shape_string(a)));
    }
    check_finite(a, "qd");
    std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
    py::array_t<double> out(shape);
    const double* in = a.data();
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < a.size(); ++i) {
        const int j = joint ? *joint : static_cast<int>(i % dof);
        o[i] = slope ? f.slope(j, in[i]) : f.torque(j, in[i]);
    }
    if (a.ndim() == 0) return py::float_(o[0]);
    return std::move(out);
}

//! Per-joint parameter: a scalar broadcast to dof entries, or an array of dof entries; -1 dof: from the array.
Vector per_joint(py::handle obj, const std::string& name, int dof) {
    const FloatArray a = float_array(obj, name);
    if (a.ndim() == 0) {
        if (dof < 0) return Vector();  // caller decides
        return Vector::Constant(dof, to_scalar(a.data()[0], name));
    }
    return to_vector(obj, name, dof < 0 ? a.shape(0) : dof);
}

}  // namespace

void bind_friction(py::module_& m) {
    py::class_<nm::FrictionModel, std::shared_ptr<nm::FrictionModel>> friction(m, "FrictionModel", R"doc(
Joint friction law tau_f(qd), per joint (base class; use AtanFriction or CoulombViscousFriction).
A friction model is a parameter of the friction measures, never a constant.
)doc");
    friction.def_property_readonly("dof", &nm::FrictionModel::dof, "Number of joints the model has parameters for.");
    friction.def(
        "torque",
        [](const nm::FrictionModel& f, py::handle qd, std::optional<int> joint) {
            return friction_eval(f, qd, joint, false);
        },
        "qd"_a, "joint"_a = py::none(),
        "Friction torque in [Nm] at joint speeds qd in [rad/s] (same sign as qd).\n\n"
        "joint None: qd has dof entries along its last axis (shape (..., dof)), entry j uses joint j's law.\n"
        "joint j: qd has any shape and every entry uses joint j's law (a float for a scalar qd).");
    friction.def(
        "slope",
        [](const nm::FrictionModel& f, py::handle qd, std::optional<int> joint) {
            return friction_eval(f, qd, joint, true);
        },
        "qd"_a, "joint"_a = py::none(),
        "d torque / d qd in [Nm s/rad] at joint speeds qd in [rad/s]; shapes as for torque().");
    friction.def("describe", &nm::FrictionModel::describe, "One-line description with the parameters and units.");
    friction.def("__repr__", [](py::handle self) {
        return "<natmotion." + py::type::of(self).attr("__name__").cast<std::string>() + ": " +
               self.cast<const nm::FrictionModel&>().describe() + ">";
    });

    py::class_<nm::AtanFriction, nm::FrictionModel, std::shared_ptr<nm::AtanFriction>> atan(m, "AtanFriction", R"doc(
Smoothed Coulomb friction, docs/method.md eq. (23): tau = tau_max (2/pi) atan(beta qd), per joint.

Defaults: tau_max = 1.5 Nm, the nominal sliding torque of the LWR 4+ joint impedance (Petersen
et al. 2015), and beta = 100 s/rad, a choice (the paper gives none) made from physics: the law is
then within 7 % of Coulomb friction at 0.1 rad/s, the joint speed a 5 cm/s tool speed gives on a
0.5 m lever, and within 1 % above 0.64 rad/s. Small beta (<= 0.01 s/rad) gives a near-viscous
law with slope tau_max (2/pi) beta.

AtanFriction(dof, tau_max=1.5, beta=100.0): dof joints; tau_max [Nm] and beta [s/rad] are scalars
    or arrays of dof entries.
AtanFriction(tau_max, beta=100.0): per-joint arrays; dof is their length.
tau_max must be finite and >= 0, beta finite and > 0.
)doc");
    atan.attr("DEFAULT_TAU_MAX") = nm::AtanFriction::kDefaultTauMax;
    atan.attr("DEFAULT_BETA") = nm::AtanFriction::kDefaultBeta;
    atan.def(py::init([](int dof, py::object tau_max, py::object beta) {
                 nm::check_friction_dof(dof);  // before the scalars are broadcast to dof entries
                 return std::make_shared<nm::AtanFriction>(per_joint(tau_max, "tau_max", dof),
                                                           per_joint(beta, "beta", dof));
             }),
             "dof"_a, "tau_max"_a = nm::AtanFriction::kDefaultTauMax, "beta"_a = nm::AtanFriction::kDefaultBeta,
             "dof joints; tau_max [Nm] and beta [s/rad]: scalars or arrays of dof entries.");
    atan.def(py::init([](py::object tau_max, py::object beta) {
                 if (is_scalar(tau_max, "tau_max")) {
                     throw py::value_error("AtanFriction needs dof, or tau_max as an array of per-joint values");
                 }
                 const Vector t = per_joint(tau_max, "tau_max", -1);
                 return std::make_shared<nm::AtanFriction>(t, per_joint(beta, "beta", static_cast<int>(t.size())));
             }),
             "tau_max"_a, "beta"_a = nm::AtanFriction::kDefaultBeta,
             "Per-joint tau_max [Nm] (array); beta [s/rad]: scalar or array of the same length.");
    atan.def_property_readonly(
        "tau_max", [](const nm::AtanFriction& f) { return vector_out(f.tau_max()); },
        "Sliding torque per joint, in [Nm].");
    atan.def_property_readonly(
        "beta", [](const nm::AtanFriction& f) { return vector_out(f.beta()); },
        "Slope parameter per joint, in [s/rad].");

    py::class_<nm::CoulombViscousFriction, nm::FrictionModel, std::shared_ptr<nm::CoulombViscousFriction>> cv(
        m, "CoulombViscousFriction", R"doc(
Coulomb plus viscous friction: tau = coulomb * s(qd) + viscous * qd, per joint, with
s = tanh(qd / smoothing).

coulomb: Coulomb torque per joint, in [Nm] (finite, >= 0).
viscous: viscous coefficient per joint, in [Nm s/rad] (finite, >= 0).
    Either may be a scalar broadcast to the other's length, or to dof when dof is given.
smoothing: smoothing speed in [rad/s] (finite, >= 0); 0 gives the sign function, whose slope
    is taken as 0.
)doc");
    cv.def(py::init([](py::object coulomb, py::object viscous, double smoothing, std::optional<int> dof) {
               int n = dof ? nm::check_friction_dof(*dof) : -1;
               if (n < 0) {
                   const bool sc = is_scalar(coulomb, "coulomb"), sv = is_scalar(viscous, "viscous");
                   if (sc && sv) {
                       throw py::value_error(
                           "CoulombViscousFriction needs dof, or coulomb or viscous as an array of per-joint values");
                   }
                   n = static_cast<int>(sc ? per_joint(viscous, "viscous", -1).size()
                                           : per_joint(coulomb, "coulomb", -1).size());
               }
               return std::make_shared<nm::CoulombViscousFriction>(per_joint(coulomb, "coulomb", n),
                                                                   per_joint(viscous, "viscous", n), smoothing);
           }),
           "coulomb"_a, "viscous"_a, "smoothing"_a = 1e-3, py::kw_only(), "dof"_a = py::none(),
           "Per-joint coulomb [Nm] and viscous [Nm s/rad] (arrays, or scalars with dof), smoothing [rad/s].");
    cv.def_static(
        "from_robot",
        [](const Robot& r, double smoothing) {
            return std::make_shared<nm::CoulombViscousFriction>(r.model->urdf_friction, r.model->urdf_damping,
                                                                smoothing);
        },
        "robot"_a, "smoothing"_a = 1e-3,
        "The friction the robot's URDF states: coulomb = robot.urdf_friction, viscous = robot.urdf_damping.");
    cv.def_property_readonly(
        "coulomb", [](const nm::CoulombViscousFriction& f) { return vector_out(f.coulomb()); },
        "Coulomb torque per joint, in [Nm].");
    cv.def_property_readonly(
        "viscous", [](const nm::CoulombViscousFriction& f) { return vector_out(f.viscous()); },
        "Viscous coefficient per joint, in [Nm s/rad].");
    cv.def_property_readonly("smoothing", &nm::CoulombViscousFriction::smoothing,
                             "Smoothing speed of the Coulomb part, in [rad/s] (0: sign function).");
}

}  // namespace natmotion_python
