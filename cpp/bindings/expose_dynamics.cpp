// Kinematics, dynamics and the operational space of a Robot at q (OperationalSpace).

#include "natmotion/algorithm/derivatives.hpp"
#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/algorithm/operational_space.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

namespace {

//! A copy of the operational-space quantities at one q.
struct OperationalSpace {
    Vector q;
    Eigen::Matrix4d tool_pose;
    Eigen::MatrixXd jacobian, mass_matrix;
    Eigen::Matrix3d lambda_v_inv, lambda_w_inv, lambda_v, lambda_w;
    nm::Matrix6d lambda_inv, lambda;
    Eigen::MatrixXd jv_bar, jw_bar, j_bar, nullspace;
    bool damped_v = false, damped_w = false, damped = false;
};

void copy_operational_space(const nm::Data& d, const Vector& q, OperationalSpace& os) {
    os.q = q;
    os.tool_pose = frame_matrix(d.tool_pose);
    os.jacobian = d.jacobian;
    os.mass_matrix = d.mass_matrix;
    os.lambda_v_inv = d.lambda_v_inv;
    os.lambda_w_inv = d.lambda_w_inv;
    os.lambda_v = d.lambda_v.inverse();
    os.lambda_w = d.lambda_w.inverse();
    os.lambda_inv = d.lambda_inv;
    os.lambda = d.lambda.inverse();
    os.jv_bar = d.jv_bar;
    os.jw_bar = d.jw_bar;
    os.j_bar = d.j_bar;
    os.nullspace = d.nullspace;
    os.damped_v = d.lambda_v.damped();
    os.damped_w = d.lambda_w.damped();
    os.damped = d.lambda.damped();
}

OperationalSpace operational_space(const Robot& r, py::handle q_obj) {
    const Vector q = r.q(q_obj);
    const Robot::Workspace w(r);
    OperationalSpace os;
    {
        py::gil_scoped_release release;  // touches no Python object: threads evaluate in parallel
        nm::compute_operational_space(*r.model, *w, q);
        copy_operational_space(*w, q, os);
    }
    w.require_invertible_mass_matrix(q);
    return os;
}

//! The partial derivatives d(.)/dq_k at q picked from the workspace by `field`, as an array [k, i, j].
template <class Field>
py::array_t<double> derivatives(const Robot& r, py::handle q_obj, Field field) {
    const Vector q = r.q(q_obj);
    const Robot::Workspace w(r);
    {
        py::gil_scoped_release release;
        nm::compute_derivatives(*r.model, *w, q);
    }
    const auto& slices = field(*w);
    const auto n = static_cast<py::ssize_t>(slices.size());
    const py::ssize_t rows = n ? slices[0].rows() : 0, cols = n ? slices[0].cols() : 0;
    py::array_t<double> out({n, rows, cols});
    auto o = out.mutable_unchecked<3>();
    for (py::ssize_t k = 0; k < n; ++k) {
        for (py::ssize_t i = 0; i < rows; ++i) {
            for (py::ssize_t j = 0; j < cols; ++j) o(k, i, j) = slices[k](i, j);
        }
    }
    return out;
}

}  // namespace

void bind_dynamics(py::module_& m, py::class_<Robot>& robot) {
    py::class_<OperationalSpace> os_class(m, "OperationalSpace", R"doc(
Operational-space quantities of the tool point at one configuration q (docs/method.md eqs. 2-5), as
returned by Robot.operational_space(q). Each attribute returns a fresh copy.

Lambda^-1 = J A^-1 J^T is always exact. Lambda = (Lambda^-1)^-1 is computed eigenvalue by
eigenvalue and damped below a threshold (Robot.block_singular_threshold, default 1e-3 in SI units,
for Lambda_v and Lambda_w; Robot.full_singular_threshold, default 1e-6, for the full 6x6 Lambda),
so Lambda, the dynamically consistent inverses and the null-space projector stay finite at
singularities; there J J_bar = I and J N = 0 hold only on the non-singular directions (see the
damped flags).
)doc");
    auto os_prop = [&os_class](const char* name, auto getter, const char* doc) {
        os_class.def_property_readonly(name, getter, doc);
    };
    os_prop("q", [](const OperationalSpace& o) { return vector_out(o.q); }, "Configuration q, in [rad] (n,).");
    os_prop(
        "tool_pose", [](const OperationalSpace& o) { return matrix_out(o.tool_pose); },
        "Tool frame in the base frame, 4x4 homogeneous transform (position in [m]).");
    os_prop(
        "jacobian", [](const OperationalSpace& o) { return matrix_out(o.jacobian); },
        "J = [Jv; Jw] of the tool point in the base frame (6, n); Jv in [m/rad], Jw in [1].");
    os_prop(
        "mass_matrix", [](const OperationalSpace& o) { return matrix_out(o.mass_matrix); },
        "Joint-space mass matrix A(q) (n, n), in [kg m^2].");
    os_prop(
        "lambda_v_inv", [](const OperationalSpace& o) { return matrix_out(o.lambda_v_inv); },
        "Lambda_v^-1 = Jv A^-1 Jv^T (3, 3), in [1/kg].");
    os_prop(
        "lambda_w_inv", [](const OperationalSpace& o) { return matrix_out(o.lambda_w_inv); },
        "Lambda_w^-1 = Jw A^-1 Jw^T (3, 3), in [1/(kg m^2)].");
    os_prop(
        "lambda_v", [](const OperationalSpace& o) { return matrix_out(o.lambda_v); },
        "Tool mass matrix Lambda_v (3, 3), in [kg] (singularity-damped inverse of lambda_v_inv).");
    os_prop(
        "lambda_w", [](const OperationalSpace& o) { return matrix_out(o.lambda_w); },
        "Tool rotational inertia Lambda_w (3, 3), in [kg m^2] (singularity-damped).");
    os_prop(
        "lambda_inv", [](const OperationalSpace& o) { return matrix_out(o.lambda_inv); },
        "Full Lambda^-1 = J A^-1 J^T (6, 6), linear block first.");
    os_prop(
        "lambda_", [](const OperationalSpace& o) { return matrix_out(o.lambda); },
        "Full 6x6 operational-space inertia Lambda (singularity-damped inverse of lambda_inv).");
    os_prop(
        "jv_bar", [](const OperationalSpace& o) { return matrix_out(o.jv_bar); },
        "Dynamically consistent inverse Jv_bar = A^-1 Jv^T Lambda_v (n, 3), in [rad/m].");
    os_prop(
        "jw_bar", [](const OperationalSpace& o) { return matrix_out(o.jw_bar); },
        "Dynamically consistent inverse Jw_bar = A^-1 Jw^T Lambda_w (n, 3).");
    os_prop(
        "j_bar", [](const OperationalSpace& o) { return matrix_out(o.j_bar); },
        "Dynamically consistent inverse of the full task J_bar = A^-1 J^T Lambda (n, 6).");
    os_prop(
        "nullspace", [](const OperationalSpace& o) { return matrix_out(o.nullspace); },
        "Dynamically consistent null-space projector N = I - J_bar J (n, n).");
    os_prop(
        "damped_v", [](const OperationalSpace& o) { return o.damped_v; },
        "True when Lambda_v is damped (an eigenvalue of lambda_v_inv is below the singular threshold).");
    os_prop("damped_w", [](const OperationalSpace& o) { return o.damped_w; }, "True when Lambda_w is damped.");
    os_prop(
        "damped", [](const OperationalSpace& o) { return o.damped; },
        "True when the full Lambda is damped (the configuration is at or near a singularity).");
    os_class.def(
        "as_dict",
        [](const OperationalSpace& o) {
            py::dict d;
            d["q"] = vector_out(o.q);
            d["tool_pose"] = matrix_out(o.tool_pose);
            d["jacobian"] = matrix_out(o.jacobian);
            d["mass_matrix"] = matrix_out(o.mass_matrix);
            d["lambda_v_inv"] = matrix_out(o.lambda_v_inv);
            d["lambda_w_inv"] = matrix_out(o.lambda_w_inv);
            d["lambda_v"] = matrix_out(o.lambda_v);
            d["lambda_w"] = matrix_out(o.lambda_w);
            d["lambda_inv"] = matrix_out(o.lambda_inv);
            d["lambda_"] = matrix_out(o.lambda);
            d["jv_bar"] = matrix_out(o.jv_bar);
            d["jw_bar"] = matrix_out(o.jw_bar);
            d["j_bar"] = matrix_out(o.j_bar);
            d["nullspace"] = matrix_out(o.nullspace);
            return d;
        },
        "All arrays as a dict keyed by attribute name.");
    os_class.def("__repr__", [](const OperationalSpace& o) {
        return "<natmotion.OperationalSpace n=" + std::to_string(o.q.size()) + (o.damped ? " damped" : "") + ">";
    });

    robot.def(
        "forward_kinematics",
        [](const Robot& r, py::handle q) {
            const Robot::Workspace w(r);
            nm::compute_kinematics(*r.model, *w, r.q(q));
            return matrix_out(frame_matrix(w->tool_pose));
        },
        "q"_a, "Tool frame in the base frame at q: 4x4 homogeneous transform (position in [m]).");
    robot.def(
        "body_positions",
        [](const Robot& r, py::handle q) {
            const Robot::Workspace w(r);
            nm::compute_kinematics(*r.model, *w, r.q(q));
            const int n = r.model->chain_dof();  // every chain body, coupled mimic joints' too
            Eigen::MatrixXd p(n + 2, 3);
            p.row(0).setZero();
            for (int i = 0; i < n; ++i) {
                const KDL::Vector& v = w->body_frames[i].p;
                p.row(i + 1) << v.x(), v.y(), v.z();
            }
            p.row(n + 1) << w->tool_pose.p.x(), w->tool_pose.p.y(), w->tool_pose.p.z();
            return matrix_out(p);
        },
        "q"_a,
        "Base origin, the origin of each moving body's frame and the tool point at q, (len(chain_joint_names) + 2, 3) "
        "in [m] (for stick drawings).");
    robot.def(
        "jacobian",
        [](const Robot& r, py::handle q) {
            const Robot::Workspace w(r);
            nm::compute_kinematics(*r.model, *w, r.q(q));
            return matrix_out(w->jacobian);
        },
        "q"_a,
        "Geometric Jacobian J = [Jv; Jw] of the tool point at q (6, n), linear rows first, in the base frame: "
        "[v; w] = J qd with v in [m/s], w in [rad/s].");
    robot.def(
        "mass_matrix",
        [](const Robot& r, py::handle q) {
            const Robot::Workspace w(r);
            nm::compute_mass_matrix(*r.model, *w, r.q(q));
            return matrix_out(w->mass_matrix);
        },
        "q"_a, "Joint-space mass matrix A(q) (n, n), in [kg m^2] for revolute joints.");
    robot.def(
        "coriolis",
        [](const Robot& r, py::handle q, py::handle qd) {
            const Vector qv = r.q(q);
            const Vector qdv = r.qd(qd);
            const Robot::Workspace w(r);
            nm::compute_coriolis(*r.model, *w, qv, qdv);
            return vector_out(w->coriolis);
        },
        "q"_a, "qd"_a, "Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd (n,), in [Nm]; qd in [rad/s].");
    robot.def(
        "gravity_torque",
        [](const Robot& r, py::handle q) {
            const Robot::Workspace w(r);
            nm::compute_gravity(*r.model, *w, r.q(q));
            return vector_out(w->gravity_torque);
        },
        "q"_a, "Gravity torques g(q) (n,), in [Nm]: the torques that hold the arm still against gravity.");
    robot.def(
        "forward_dynamics",
        [](const Robot& r, py::handle q, py::handle qd, py::handle tau) {
            const Vector qv = r.q(q);
            const Vector qdv = r.qd(qd);
            const Vector tauv = to_vector(tau, "tau", r.dof());
            const Robot::Workspace w(r);
            nm::compute_forward_dynamics(*r.model, *w, qv, qdv, tauv);
            if (!w->forward_dynamics_valid) {
                throw py::value_error("forward dynamics not defined at this state (A(q) not positive definite)");
            }
            return vector_out(w->qdd);
        },
        "q"_a, "qd"_a, "tau"_a,
        "Joint accelerations qdd = A(q)^-1 (tau - b(q, qd) - g(q)) of the frictionless arm (n,), in [rad/s^2], by "
        "the articulated-body algorithm (A with the drives' armature_scale x armature); tau in [Nm].");
    robot.def("operational_space", &operational_space, "q"_a,
              "Every operational-space quantity of the tool point at q (docs/method.md eqs. 2-5), as an "
              "OperationalSpace. Releases the GIL while it computes (threads may share the Robot).");
    robot.def(
        "mass_matrix_derivatives",
        [](const Robot& r, py::handle q) {
            return derivatives(r, q, [](const nm::Data& d) -> const auto& { return d.dmass_dq; });
        },
        "q"_a,
        "Analytic partial derivatives of A(q): array (n, n, n) with [k] = dA/dq_k, in [kg m^2/rad]. Releases the "
        "GIL while it computes.");
    robot.def(
        "jacobian_derivatives",
        [](const Robot& r, py::handle q) {
            return derivatives(r, q, [](const nm::Data& d) -> const auto& { return d.djacobian_dq; });
        },
        "q"_a,
        "Analytic partial derivatives of the tool Jacobian: array (n, 6, n) with [k] = dJ/dq_k. Releases the GIL "
        "while it computes.");
}

}  // namespace natmotion_python
