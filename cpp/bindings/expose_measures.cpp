// Posture measures: MeasureTerm (the kinds of eqs. 8-18) and Measure.

#include <string>
#include <vector>

#include "natmotion/algorithm/measures.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

//! "u=[...], exponent=1, " and so on: the parameters the kind uses (kMeasureKinds).
std::string term_arguments(const nm::MeasureTerm& t) {
    const nm::MeasureKindTraits& k = nm::traits(t.kind);
    std::string args;
    if (k.direction) {
        args += "u=[" + number(t.direction[0]) + ", " + number(t.direction[1]) + ", " + number(t.direction[2]) + "], ";
    }
    if (k.exponent) args += "exponent=" + std::to_string(t.exponent) + ", ";
    if (k.speed.used) args += "speed=" + number(t.speed) + ", ";
    if (k.margin.used) args += "margin=" + number(t.margin) + ", ";
    return args;
}

std::string term_repr(const nm::MeasureTerm& t) {
    std::string s = "MeasureTerm." + t.name() + "(" + term_arguments(t) + "weight=" + number(t.weight) + ")";
    if (t.scale != 1.0) s += " / scale " + number(t.scale);
    return s;
}

//! A term of `kind` with the given parameters, checked by the core (MeasureTerm::validate: ValueError
//! naming the field, value and bound).
nm::MeasureTerm make_term(nm::MeasureTerm::Kind kind, double weight, const Eigen::Vector3d* u = nullptr,
                          int exponent = 1, double speed = 0.0, double margin = 0.0) {
    const nm::MeasureKindTraits& k = nm::traits(kind);
    nm::MeasureTerm t = nm::MeasureTerm::of_kind(kind, weight);
    if (u) t.direction = *u;
    t.exponent = exponent;
    if (k.speed.used) t.speed = speed;
    if (k.margin.used) t.margin = margin;
    t.validate();
    return t;
}

std::string parameter_doc(const char* name, const nm::MeasureParameter& p) {
    return std::string(name) + " in (" + number(p.lower) + ", " + number(p.upper) + "] " + p.unit + ", default " +
           number(p.default_value);
}

//! The factory's docstring: the value, its equation and unit, and the parameters with their bounds.
std::string factory_doc(const nm::MeasureKindTraits& k) {
    std::string doc = std::string(k.value) + (*k.equation ? std::string(", eq. ") + k.equation : std::string()) +
                      ", in [" + k.value_unit + "].";
    if (k.direction) doc += " u: unit direction in the base frame.";
    if (k.exponent) doc += " exponent: +1 or -1.";
    if (k.speed.used) doc += " " + parameter_doc("speed s", k.speed) + ".";
    if (k.margin.used) doc += " " + parameter_doc("margin", k.margin) + ".";
    return doc;
}

//! MeasureTerm.<kind>(...) for every entry of kMeasureKinds, with the arguments the kind uses.
void def_factories(py::class_<nm::MeasureTerm>& term) {
    for (const nm::MeasureKindTraits& k : nm::kMeasureKinds) {
        const nm::MeasureTerm::Kind kind = k.kind;
        const std::string doc = factory_doc(k);
        if (k.direction && k.exponent) {
            term.def_static(
                k.name,
                [kind](py::handle u, int exponent, double weight) {
                    const Eigen::Vector3d v = to_vector(u, "u", 3);
                    return make_term(kind, weight, &v, exponent);
                },
                "u"_a, "exponent"_a = 1, "weight"_a = 1.0, doc.c_str());
        } else if (k.direction && k.speed.used) {
            term.def_static(
                k.name,
                [kind](py::handle u, double speed, double weight) {
                    const Eigen::Vector3d v = to_vector(u, "u", 3);
                    return make_term(kind, weight, &v, 1, speed);
                },
                "u"_a, "speed"_a = k.speed.default_value, "weight"_a = 1.0, doc.c_str());
        } else if (k.speed.used) {
            term.def_static(
                k.name, [kind](double speed, double weight) { return make_term(kind, weight, nullptr, 1, speed); },
                "speed"_a = k.speed.default_value, "weight"_a = 1.0, doc.c_str());
        } else if (k.margin.used) {
            term.def_static(
                k.name,
                [kind](double margin, double weight) { return make_term(kind, weight, nullptr, 1, 0.0, margin); },
                "margin"_a = k.margin.default_value, "weight"_a = 1.0, doc.c_str());
        } else {
            term.def_static(
                k.name, [kind](double weight) { return make_term(kind, weight); }, "weight"_a = 1.0, doc.c_str());
        }
    }
}

py::dict parameter_dict(const nm::MeasureParameter& p) {
    return py::dict("default"_a = p.default_value, "lower"_a = p.lower, "upper"_a = p.upper, "unit"_a = p.unit);
}

//! MeasureTerm.KINDS: kMeasureKinds as a tuple of dicts, in Kind order.
py::tuple kind_descriptions() {
    py::list kinds;
    for (const nm::MeasureKindTraits& k : nm::kMeasureKinds) {
        py::dict parameters;
        if (k.direction) parameters["u"] = py::dict("tolerance"_a = nm::kUnitDirectionTolerance, "unit"_a = "1");
        if (k.exponent) parameters["exponent"] = py::dict("default"_a = 1, "values"_a = py::make_tuple(1, -1));
        if (k.speed.used) parameters["speed"] = parameter_dict(k.speed);
        if (k.margin.used) parameters["margin"] = parameter_dict(k.margin);
        const char* block = k.block == nm::MeasureBlock::linear    ? "linear"
                            : k.block == nm::MeasureBlock::angular ? "angular"
                                                                   : nullptr;
        kinds.append(py::dict("name"_a = k.name, "value"_a = k.value, "equation"_a = k.equation,
                              "value_unit"_a = k.value_unit,
                              "block"_a = block ? py::object(py::str(block)) : py::none(),
                              "uses_friction"_a = k.uses_friction(), "parameters"_a = parameters));
    }
    return py::tuple(kinds);
}

//! The class docstring's list of kinds, from kMeasureKinds.
std::string kinds_doc() {
    std::string doc;
    for (const nm::MeasureKindTraits& k : nm::kMeasureKinds) {
        doc += "  " + std::string(k.name) + ": " + k.value +
               (*k.equation ? std::string(" ") + k.equation : std::string()) + ", [" + k.value_unit + "]\n";
    }
    return doc;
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

//! c(q) and dc/dq without the GIL, on a copy of the measure (normalize_at may change the Measure meanwhile).
double value_and_gradient(const PyMeasure& pm, nm::Data& data, const Vector& q, Vector& gradient) {
    const nm::Measure measure = pm.measure;
    py::gil_scoped_release release;
    return measure.value_and_gradient(*pm.robot->model, data, q, gradient);
}

}  // namespace

void bind_measures(py::module_& m) {
    static const std::string term_doc =
        "One term of a posture measure (docs/method.md eqs. 8-18); create it with a static factory. A Measure\n"
        "sums weight * value / scale over its terms; every measure is to be minimised. Term values (SI):\n\n" +
        kinds_doc() +
        "\n(9) is mass + inertia with weights; (11) is directional_mass(u, exponent=1, weight=-1); (17) is\n"
        "friction_force + friction_torque; (18) any weighted sum (see Measure.normalize_at). Directions u are\n"
        "unit 3-vectors in the base frame. MeasureTerm.KINDS describes every kind: its parameters and their bounds.\n";
    py::class_<nm::MeasureTerm> term(m, "MeasureTerm", term_doc.c_str());
    def_factories(term);
    term.attr("KINDS") = kind_descriptions();
    term.attr("DEFAULT_LINEAR_SPEED") = nm::MeasureTerm::kDefaultLinearSpeed;
    term.attr("DEFAULT_ANGULAR_SPEED") = nm::MeasureTerm::kDefaultAngularSpeed;
    term.attr("MAX_SPEED") = nm::kMaxSpeed;
    term.def_property_readonly("kind", &nm::MeasureTerm::name,
                               "The term's kind: the name of its entry in MeasureTerm.KINDS.");
    term.def_property_readonly("name", &nm::MeasureTerm::name, "Same as kind.");
    term.def_property_readonly(
        "weight", [](const nm::MeasureTerm& t) { return t.weight; }, "Weight of the term in the measure.");
    term.def_property_readonly(
        "scale", [](const nm::MeasureTerm& t) { return t.scale; },
        "The term enters as weight * value / scale (1 unless set by Measure.normalize_at).");
    term.def_property_readonly(
        "direction", [](const nm::MeasureTerm& t) { return vector_out(t.direction); },
        "Unit direction u in the base frame (3,) (directional kinds; x otherwise).");
    term.def_property_readonly(
        "exponent", [](const nm::MeasureTerm& t) { return t.exponent; }, "+1 or -1 (directional mass/inertia).");
    term.def_property_readonly(
        "speed", [](const nm::MeasureTerm& t) { return t.speed; },
        "Potential speed of the friction kinds, in [m/s] (force) or [rad/s] (torque).");
    term.def_property_readonly(
        "margin", [](const nm::MeasureTerm& t) { return t.margin; },
        "joint_limits: margin as a fraction of each joint's range.");
    term.def_property_readonly("uses_friction", &nm::MeasureTerm::uses_friction,
                               "True for the friction kinds (they need a FrictionModel).");
    term.def("__repr__", &term_repr);

    py::class_<PyMeasure> measure(m, "Measure", R"doc(
A posture measure c(q) = sum_t weight_t * value_t(q) / scale_t (docs/method.md eq. 18), to be
minimised, with its exact gradient dc/dq.

Measure(robot, terms, friction=None)
robot: the Robot the measure is evaluated on (kept alive by the measure; each evaluation uses a
    workspace of the robot's, see Robot).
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
        "value",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            const Robot::Workspace w(*pm.robot);
            const double c = pm.measure.value(*pm.robot->model, *w, qv);
            w.require_invertible_mass_matrix(qv);
            return c;
        },
        "q"_a, "c(q), in the units of the terms divided by their scales.");
    measure.def(
        "value_and_gradient",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector g(pm.robot->dof());
            const Robot::Workspace w(*pm.robot);
            const double c = value_and_gradient(pm, *w, qv, g);
            w.require_invertible_mass_matrix(qv);
            return py::make_tuple(c, vector_out(g));
        },
        "q"_a, "(c(q), dc/dq) with the exact analytic gradient (n,) per [rad]. Releases the GIL while it computes.");
    measure.def(
        "gradient",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector g(pm.robot->dof());
            const Robot::Workspace w(*pm.robot);
            value_and_gradient(pm, *w, qv, g);
            return vector_out(g);
        },
        "q"_a, "dc/dq (n,), the exact analytic gradient. Releases the GIL while it computes.");
    measure.def(
        "term_values",
        [](const PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            Vector values(static_cast<Eigen::Index>(pm.measure.terms().size()));
            const Robot::Workspace w(*pm.robot);
            pm.measure.value(*pm.robot->model, *w, qv, values.data());
            return vector_out(values);
        },
        "q"_a, "The raw value of each term at q (unweighted, unscaled; SI units as in MeasureTerm).");
    measure.def(
        "normalize_at",
        [](PyMeasure& pm, py::handle q) {
            const Vector qv = pm.robot->q(q);
            const Robot::Workspace w(*pm.robot);
            pm.measure.normalize_at(*pm.robot->model, *w, qv);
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
    measure.def_property_readonly(
        "friction", [](const PyMeasure& pm) { return pm.friction; }, "The FrictionModel, or None.");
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
