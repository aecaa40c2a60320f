// Posture measures: MeasureTerm (the kinds of eqs. 8-18) and Measure.

#include <cmath>
#include <vector>

#include "natmotion/measures.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

// MeasureTerm factory argument checks (the Measure constructor checks again, against the model).
double check_weight(double w) { return to_scalar(w, "weight"); }
double check_speed(double s) {
    if (!(std::isfinite(s) && s > 0.0)) throw py::value_error("speed must be finite and > 0, got " + number(s));
    return s;
}
Eigen::Vector3d check_direction(py::handle u) {
    const Eigen::Vector3d v = to_vector(u, "u", 3);
    if (!(std::abs(v.norm() - 1.0) < 1e-9)) {
        throw py::value_error("u must be a unit vector, got norm " + number(v.norm()));
    }
    return v;
}
int check_exponent(int e) {
    if (e != 1 && e != -1) throw py::value_error("exponent must be +1 or -1, got " + std::to_string(e));
    return e;
}

std::string term_repr(const nm::MeasureTerm& t) {
    using Kind = nm::MeasureTerm::Kind;
    auto u = [&] {
        return "u=[" + number(t.direction[0]) + ", " + number(t.direction[1]) + ", " + number(t.direction[2]) + "], ";
    };
    std::string args;
    switch (t.kind) {
        case Kind::mass:
        case Kind::inertia: break;
        case Kind::directional_mass:
        case Kind::directional_inertia: args = u() + "exponent=" + std::to_string(t.exponent) + ", "; break;
        case Kind::friction_force:
        case Kind::friction_torque: args = "speed=" + number(t.speed) + ", "; break;
        case Kind::directional_friction_force:
        case Kind::directional_friction_torque: args = u() + "speed=" + number(t.speed) + ", "; break;
        case Kind::joint_limits: args = "margin=" + number(t.margin) + ", "; break;
    }
    std::string s = "MeasureTerm." + t.name() + "(" + args + "weight=" + number(t.weight) + ")";
    if (t.scale != 1.0) s += " / scale " + number(t.scale);
    return s;
}

std::vector<nm::MeasureTerm> term_list(py::handle terms) {
    std::vector<nm::MeasureTerm> out;
    if (py::isinstance<nm::MeasureTerm>(terms)) {
        out.push_back(terms.cast<nm::MeasureTerm>());
        return out;
    }
    if (!py::isinstance<py::iterable>(terms) || py::isinstance<py::str>(terms)) {
        throw py::type_error("terms must be a MeasureTerm or a sequence of MeasureTerm");
    }
    std::size_t i = 0;
    for (py::handle t : terms) {
        if (!py::isinstance<nm::MeasureTerm>(t)) {
            throw py::type_error("terms[" + std::to_string(i) + "] must be a MeasureTerm, got " +
                                 py::str(py::type::of(t).attr("__name__")).cast<std::string>());
        }
        out.push_back(t.cast<nm::MeasureTerm>());
        ++i;
    }
    return out;
}

}  // namespace

void bind_measures(py::module_& m) {
    py::class_<nm::MeasureTerm> term(m, "MeasureTerm", R"doc(
One term of a posture measure (docs/method.md eqs. 8-18); create it with a static factory. A Measure
sums weight * value / scale over its terms; every measure is to be minimised. Term values (SI):

  mass                 -det(Lambda_v^-1)                                  (8), [kg^-3]
  inertia              -det(Lambda_w^-1)                                  (8) on Lambda_w, [(kg m^2)^-3]
  directional_mass     (u^T Lambda_v^-1 u)^e: e = +1 inverse mass 1/m_u [1/kg], e = -1 mass m_u [kg]  (10)-(12)
  directional_inertia  (u^T Lambda_w^-1 u)^e                              (10)-(12)
  friction_force       sum_i ||Jv_bar^T tau_f(Jv_bar s e_i)||^2, s in [m/s]    (15), [N^2]
  friction_torque      sum_i ||Jw_bar^T tau_f(Jw_bar s e_i)||^2, s in [rad/s]  (16), [(Nm)^2]
  directional_friction_force   ||Jv_bar^T tau_f(Jv_bar s u)||^2           (13)-(14), [N^2]
  directional_friction_torque  ||Jw_bar^T tau_f(Jw_bar s u)||^2           (13)-(14), [(Nm)^2]
  joint_limits         sum_i ((m_i - d_i)/m_i)^3 over joints closer than m_i = margin * range_i to
                       a limit (dimensionless, twice continuously differentiable)

(9) is mass + inertia with weights; (11) is directional_mass(u, exponent=1, weight=-1); (17) is
friction_force + friction_torque; (18) any weighted sum (see Measure.normalize_at).
Directions u are unit 3-vectors in the base frame.
)doc");
    term.def_static(
        "mass", [](double weight) { return nm::MeasureTerm::mass(check_weight(weight)); }, "weight"_a = 1.0,
        "-det(Lambda_v^-1), eq. (8), in [kg^-3].");
    term.def_static(
        "inertia", [](double weight) { return nm::MeasureTerm::inertia(check_weight(weight)); }, "weight"_a = 1.0,
        "-det(Lambda_w^-1), eq. (8) on the rotational block, in [(kg m^2)^-3].");
    term.def_static(
        "directional_mass",
        [](py::handle u, int exponent, double weight) {
            return nm::MeasureTerm::directional_mass(check_direction(u), check_exponent(exponent),
                                                     check_weight(weight));
        },
        "u"_a, "exponent"_a = 1, "weight"_a = 1.0,
        "(u^T Lambda_v^-1 u)^exponent for the unit direction u: exponent +1 gives the inverse mass 1/m_u "
        "[1/kg], -1 the effective mass m_u [kg], eqs. (10)-(12).");
    term.def_static(
        "directional_inertia",
        [](py::handle u, int exponent, double weight) {
            return nm::MeasureTerm::directional_inertia(check_direction(u), check_exponent(exponent),
                                                        check_weight(weight));
        },
        "u"_a, "exponent"_a = 1, "weight"_a = 1.0,
        "(u^T Lambda_w^-1 u)^exponent for the unit axis u: +1 gives 1/I_u [1/(kg m^2)], -1 gives I_u [kg m^2].");
    term.def_static(
        "friction_force",
        [](double speed, double weight) {
            return nm::MeasureTerm::friction_force(check_speed(speed), check_weight(weight));
        },
        "speed"_a = nm::MeasureTerm::kDefaultLinearSpeed, "weight"_a = 1.0,
        "Friction force felt at the tool, eq. (15): sum over the base axes e_i of ||Jv_bar^T tau_f(Jv_bar speed "
        "e_i)||^2 in [N^2], for a potential tool speed in [m/s] (default 0.05, Petersen 2015).");
    term.def_static(
        "friction_torque",
        [](double speed, double weight) {
            return nm::MeasureTerm::friction_torque(check_speed(speed), check_weight(weight));
        },
        "speed"_a = nm::MeasureTerm::kDefaultAngularSpeed, "weight"_a = 1.0,
        "Friction torque felt at the tool, eq. (16): sum over the base axes of ||Jw_bar^T tau_f(Jw_bar speed "
        "e_i)||^2 in [(Nm)^2], for a potential angular speed in [rad/s] (default 0.05).");
    term.def_static(
        "directional_friction_force",
        [](py::handle u, double speed, double weight) {
            return nm::MeasureTerm::directional_friction_force(check_direction(u), check_speed(speed),
                                                               check_weight(weight));
        },
        "u"_a, "speed"_a = nm::MeasureTerm::kDefaultLinearSpeed, "weight"_a = 1.0,
        "||Jv_bar^T tau_f(Jv_bar speed u)||^2 in [N^2] for the unit direction u and speed in [m/s], "
        "eqs. (13)-(14).");
    term.def_static(
        "directional_friction_torque",
        [](py::handle u, double speed, double weight) {
            return nm::MeasureTerm::directional_friction_torque(check_direction(u), check_speed(speed),
                                                                check_weight(weight));
        },
        "u"_a, "speed"_a = nm::MeasureTerm::kDefaultAngularSpeed, "weight"_a = 1.0,
        "||Jw_bar^T tau_f(Jw_bar speed u)||^2 in [(Nm)^2] for the unit axis u and speed in [rad/s], "
        "eqs. (13)-(14).");
    term.def_static(
        "joint_limits",
        [](double margin, double weight) {
            if (!(margin > 0.0 && margin <= 0.5)) {
                throw py::value_error("margin must be in (0, 0.5], got " + number(margin));
            }
            return nm::MeasureTerm::joint_limits(margin, check_weight(weight));
        },
        "margin"_a = 0.1, "weight"_a = 1.0,
        "Joint-limit barrier: sum_i ((m_i - d_i)/m_i)^3 over joints whose distance d_i to a limit is below "
        "m_i = margin * (upper_i - lower_i); zero elsewhere; dimensionless. Joints without finite limits are "
        "skipped.");
    term.attr("DEFAULT_LINEAR_SPEED") = nm::MeasureTerm::kDefaultLinearSpeed;
    term.attr("DEFAULT_ANGULAR_SPEED") = nm::MeasureTerm::kDefaultAngularSpeed;
    term.attr("MAX_SPEED") = nm::kMaxSpeed;
    term.def_property_readonly("kind", &nm::MeasureTerm::name,
                               "The term's kind: 'mass', 'inertia', 'directional_mass', 'directional_inertia', "
                               "'friction_force', 'friction_torque', 'directional_friction_force', "
                               "'directional_friction_torque' or 'joint_limits'.");
    term.def_property_readonly("name", &nm::MeasureTerm::name, "Same as kind.");
    term.def_property_readonly("weight", [](const nm::MeasureTerm& t) { return t.weight; },
                               "Weight of the term in the measure.");
    term.def_property_readonly("scale", [](const nm::MeasureTerm& t) { return t.scale; },
                               "The term enters as weight * value / scale (1 unless set by Measure.normalize_at).");
    term.def_property_readonly("direction", [](const nm::MeasureTerm& t) { return vector_out(t.direction); },
                               "Unit direction u in the base frame (3,) (directional kinds; x otherwise).");
    term.def_property_readonly("exponent", [](const nm::MeasureTerm& t) { return t.exponent; },
                               "+1 or -1 (directional mass/inertia).");
    term.def_property_readonly("speed", [](const nm::MeasureTerm& t) { return t.speed; },
                               "Potential speed of the friction kinds, in [m/s] (force) or [rad/s] (torque).");
    term.def_property_readonly("margin", [](const nm::MeasureTerm& t) { return t.margin; },
                               "joint_limits: margin as a fraction of each joint's range.");
    term.def_property_readonly("uses_friction", &nm::MeasureTerm::uses_friction,
                               "True for the friction kinds (they need a FrictionModel).");
    term.def("__repr__", &term_repr);

    py::class_<PyMeasure> measure(m, "Measure", R"doc(
A posture measure c(q) = sum_t weight_t * value_t(q) / scale_t (docs/method.md eq. 18), to be
minimised, with its exact gradient dc/dq.

Measure(robot, terms, friction=None)
robot: the Robot the measure is evaluated on (kept alive by the measure; evaluations use and
    overwrite the robot's workspace).
terms: a MeasureTerm or a sequence of MeasureTerm (at least one).
friction: a FrictionModel with robot.dof joints; required when a friction term is present.
Raises ValueError for an empty or invalid term list or a missing or mis-sized friction model.
)doc");
    measure.def(py::init([](Robot& r, py::handle terms, std::shared_ptr<nm::FrictionModel> f) {
                    return std::make_unique<PyMeasure>(PyMeasure{&r, f, nm::Measure(*r.model, term_list(terms), f)});
                }),
                "robot"_a, "terms"_a, "friction"_a = py::none(), py::keep_alive<1, 2>(),
                "Measure(robot, terms, friction=None); see the class documentation.");
    measure.def(
        "value", [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            const double c = pm.measure.value(*pm.robot->model, *pm.robot->data, qv);
            pm.robot->require_invertible_mass_matrix(qv);
            return c;
        },
        "q"_a, "c(q), in the units of the terms divided by their scales.");
    measure.def(
        "value_and_gradient",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector g(pm.robot->dof());
            const double c = pm.measure.value_and_gradient(*pm.robot->model, *pm.robot->data, qv, g);
            pm.robot->require_invertible_mass_matrix(qv);
            return py::make_tuple(c, vector_out(g));
        },
        "q"_a, "(c(q), dc/dq) with the exact analytic gradient (n,) per [rad].");
    measure.def(
        "gradient",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector g(pm.robot->dof());
            pm.measure.value_and_gradient(*pm.robot->model, *pm.robot->data, qv, g);
            return vector_out(g);
        },
        "q"_a, "dc/dq (n,), the exact analytic gradient.");
    measure.def(
        "term_values",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector values(static_cast<Eigen::Index>(pm.measure.terms().size()));
            pm.measure.value(*pm.robot->model, *pm.robot->data, qv, values.data());
            return vector_out(values);
        },
        "q"_a, "The raw value of each term at q (unweighted, unscaled; SI units as in MeasureTerm).");
    measure.def(
        "normalize_at",
        [](PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            pm.measure.normalize_at(*pm.robot->model, *pm.robot->data, qv);
        },
        "q"_a,
        "Set every term's scale to |value_t(q)| (1 where that is zero or not finite; joint_limits keeps 1), so "
        "each normalised term starts at +-1 and the weights state relative importance at q.");
    measure.def_property_readonly(
        "terms",
        [](const PyMeasure& pm) {
            return std::vector<nm::MeasureTerm>(pm.measure.terms().begin(), pm.measure.terms().end());
        },
        "Copies of the terms, with their current scales.");
    measure.def_property_readonly("friction", [](const PyMeasure& pm) { return pm.friction; },
                                  "The FrictionModel, or None.");
    measure.def_property_readonly(
        "robot", [](const PyMeasure& pm) { return pm.robot; }, py::return_value_policy::reference,
        "The Robot the measure evaluates on.");
    measure.def("__repr__", [](const PyMeasure& pm) {
        std::string s = "<natmotion.Measure";
        for (std::size_t i = 0; i < pm.measure.terms().size(); ++i) {
            s += (i ? " + " : " ") + term_repr(pm.measure.terms()[i]);
        }
        return s + ">";
    });
}

}  // namespace natmotion_python
