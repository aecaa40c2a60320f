// Closed forms on planar arms: a 2R arm in the x-z plane under gravity -z (textbook mass matrix,
// Coriolis and gravity terms) and a 3R arm in the x-y plane; forward kinematics, Jacobian, A(q),
// b(q, qd), g(q), Lambda_v^-1, Lambda_v, J_bar, and measures with gradients checked against central
// differences of the closed forms (never against natmotion's own output).
#include "check.hpp"
#include "fixtures.hpp"
#include "reference.hpp"

using namespace natmotion;

namespace {

// --- 2R in the x-z plane ------------------------------------------------------------------------
// Both joints rotate about -y, so q measures the angle from +x towards +z. Links are rods along x:
// link i has mass m_i, length l_i, centre of mass at lc_i, inertia I_i about the rotation (y) axis
// through its centre of mass. izz differs from iyy and ixz is nonzero on purpose: neither may enter
// (ixx is chosen so that the principal moments satisfy the triangle inequality the loader checks).
constexpr double m1 = 2.0, l1 = 0.5, lc1 = 0.2, I1 = 0.05;
constexpr double m2 = 1.2, l2 = 0.4, lc2 = 0.15, I2 = 0.03;
constexpr double g0 = 9.81;

const char* kPlanar2R = R"(<?xml version="1.0"?>
<robot name="planar_2r">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.0"/>
      <inertia ixx="0.02" iyy="0.05" izz="0.06" ixy="0" ixz="0.002" iyz="0"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.2"/>
      <inertia ixx="0.01" iyy="0.03" izz="0.035" ixy="0" ixz="-0.001" iyz="0"/></inertial>
  </link>
  <link name="ee"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-3.2" upper="3.2" effort="50" velocity="3"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-3.2" upper="3.2" effort="50" velocity="3"/>
  </joint>
  <joint name="ee_joint" type="fixed">
    <parent link="link2"/><child link="ee"/><origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
</robot>
)";

Eigen::Matrix2d mass_2r(double q2) {
    const double c2 = std::cos(q2);
    Eigen::Matrix2d a;
    a(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2;
    a(0, 1) = a(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    a(1, 1) = m2 * lc2 * lc2 + I2;
    return a;
}

Eigen::Vector2d coriolis_2r(double q2, double qd1, double qd2) {
    const double h = -m2 * l1 * lc2 * std::sin(q2);
    return Eigen::Vector2d(h * (2 * qd1 * qd2 + qd2 * qd2), -h * qd1 * qd1);
}

Eigen::Vector2d gravity_2r(double q1, double q2) {
    const double c1 = std::cos(q1), c12 = std::cos(q1 + q2);
    return Eigen::Vector2d(g0 * ((m1 * lc1 + m2 * l1) * c1 + m2 * lc2 * c12), g0 * m2 * lc2 * c12);
}

//! Planar Jacobian of the end point: rows x and z.
Eigen::Matrix2d jp_2r(double q1, double q2) {
    const double s1 = std::sin(q1), c1 = std::cos(q1), s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2);
    Eigen::Matrix2d j;
    j << -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12;
    return j;
}

//! A^-1 by the 2 x 2 adjugate formula.
Eigen::Matrix2d inverse_2x2(const Eigen::Matrix2d& a) {
    Eigen::Matrix2d inv;
    inv << a(1, 1), -a(0, 1), -a(1, 0), a(0, 0);
    return inv / (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0));
}

//! The x-z block of Lambda_v^-1 = Jp A^-1 Jp^T.
Eigen::Matrix2d lambda_v_inv_2r(double q1, double q2) {
    const Eigen::Matrix2d j = jp_2r(q1, q2);
    return j * inverse_2x2(mass_2r(q2)) * j.transpose();
}

double atan_friction(double tau_max, double beta, double qd) { return tau_max * (2.0 / M_PI) * std::atan(beta * qd); }

//! friction_force closed form: with a square planar Jacobian, Jv_bar = Jp^-1 (x, z columns) and the
//! y column is zero, so c_f = sum over x, z of ||Jp^-T tau_f(s Jp^-1 e)||^2.
double friction_force_2r(double q1, double q2, double s, double tau_max, double beta) {
    const Eigen::Matrix2d jinv = inverse_2x2(jp_2r(q1, q2));
    double c = 0.0;
    for (int a = 0; a < 2; ++a) {
        const Eigen::Vector2d qd = s * jinv.col(a);
        const Eigen::Vector2d tau(atan_friction(tau_max, beta, qd[0]), atan_friction(tau_max, beta, qd[1]));
        c += (jinv.transpose() * tau).squaredNorm();
    }
    return c;
}

//! friction_torque closed form: Jw = -[1 1] in row y, so Jw_bar's y column is w = -A^-1 1 / (1^T A^-1 1)
//! and c_tau = (w . tau_f(s w))^2.
double friction_torque_2r(double q2, double s, double tau_max, double beta) {
    const Eigen::Vector2d ainv1 = inverse_2x2(mass_2r(q2)) * Eigen::Vector2d::Ones();
    const Eigen::Vector2d w = -ainv1 / ainv1.sum();
    const Eigen::Vector2d tau(atan_friction(tau_max, beta, s * w[0]), atan_friction(tau_max, beta, s * w[1]));
    const double f = w.dot(tau);
    return f * f;
}

template <class F>
Eigen::VectorXd fd(F&& f, const Eigen::VectorXd& q) {
    return fixtures::central_difference(f, q, 1e-3);
}

// --- 3R in the x-y plane ------------------------------------------------------------------------
const double m3r[3] = {1.5, 1.0, 0.5}, l3r[3] = {0.4, 0.3, 0.2}, lc3r[3] = {0.2, 0.15, 0.1},
             i3r[3] = {0.02, 0.01, 0.004};

const char* kPlanar3R = R"(<?xml version="1.0"?>
<robot name="planar_3r">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.2 0 0"/><mass value="1.5"/>
    <inertia ixx="0.003" iyy="0.021" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.15 0 0"/><mass value="1.0"/>
    <inertia ixx="0.002" iyy="0.012" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="c"><inertial><origin xyz="0.1 0 0"/><mass value="0.5"/>
    <inertia ixx="0.001" iyy="0.005" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="ja" type="continuous"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="jb" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="jc" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="jtip" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0.2 0 0"/></joint>
</robot>
)";

//! d p_ci / d q_j for the 3R arm (zero for j > i): sum_{k=j}^{i-1} l_k t_k + lc_i t_i, t_k = (-sin th_k, cos th_k).
Eigen::Vector2d com_column_3r(const Eigen::Vector3d& q, int i, int j) {
    if (j > i) return Eigen::Vector2d::Zero();
    double th[3];
    th[0] = q[0];
    th[1] = q[0] + q[1];
    th[2] = q[0] + q[1] + q[2];
    Eigen::Vector2d v = lc3r[i] * Eigen::Vector2d(-std::sin(th[i]), std::cos(th[i]));
    for (int k = j; k < i; ++k) v += l3r[k] * Eigen::Vector2d(-std::sin(th[k]), std::cos(th[k]));
    return v;
}

Eigen::Matrix3d mass_3r(const Eigen::Vector3d& q) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
            for (int i = std::max(j, k); i < 3; ++i)
                a(j, k) += m3r[i] * com_column_3r(q, i, j).dot(com_column_3r(q, i, k)) + i3r[i];
    return a;
}

//! End-point Jacobian rows x, y.
Eigen::Matrix<double, 2, 3> jp_3r(const Eigen::Vector3d& q) {
    Eigen::Matrix<double, 2, 3> j = Eigen::Matrix<double, 2, 3>::Zero();
    double th = 0.0, thk[3];
    for (int k = 0; k < 3; ++k) thk[k] = (th += q[k]);
    for (int c = 0; c < 3; ++c)
        for (int k = c; k < 3; ++k) {
            j(0, c) -= l3r[k] * std::sin(thk[k]);
            j(1, c) += l3r[k] * std::cos(thk[k]);
        }
    return j;
}

Eigen::VectorXd random_q(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> u(-M_PI, M_PI);
    Eigen::VectorXd q(n);
    for (;;) {
        for (int i = 0; i < n; ++i) q[i] = u(rng);
        bool regular = true;  // away from the stretched/folded singularities
        for (int i = 1; i < n; ++i) regular = regular && std::abs(std::sin(q[i])) > 0.3;
        if (regular) return q;
    }
}

}  // namespace

TEST_CASE("2R x-z plane: forward kinematics and Jacobian vs closed form") {
    const auto model = load_urdf_string(kPlanar2R);
    CHECK(model->dof() == 2);
    CHECK(model->tip_link == "ee");
    Data d(model);
    std::mt19937 rng(1);
    double worst = 0.0;
    for (int t = 0; t < 20; ++t) {
        const Eigen::VectorXd q = random_q(rng, 2);
        compute_kinematics(*model, d, q);
        const double phi = q[0] + q[1];
        const Eigen::Vector3d p(l1 * std::cos(q[0]) + l2 * std::cos(phi), 0.0,
                                l1 * std::sin(q[0]) + l2 * std::sin(phi));
        Eigen::Matrix3d r;  // rotation by phi about -y
        r << std::cos(phi), 0, -std::sin(phi), 0, 1, 0, std::sin(phi), 0, std::cos(phi);
        for (int i = 0; i < 3; ++i) {
            worst = std::max(worst, std::abs(d.tool_pose.p[i] - p[i]));
            for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(d.tool_pose.M(i, j) - r(i, j)));
        }
        Matrix6Xd jac = Matrix6Xd::Zero(6, 2);
        jac.block<1, 2>(0, 0) = jp_2r(q[0], q[1]).row(0);
        jac.block<1, 2>(2, 0) = jp_2r(q[0], q[1]).row(1);
        jac(4, 0) = jac(4, 1) = -1.0;
        worst = std::max(worst, (d.jacobian - jac).cwiseAbs().maxCoeff());
    }
    std::printf("  worst |FK|, |J| error %.1e\n", worst);
    CHECK(worst < 1e-14);
}

TEST_CASE("2R x-z plane: A(q), b(q, qd), g(q) vs the textbook closed forms") {
    const auto model = load_urdf_string(kPlanar2R);
    Data d(model);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    double worst_a = 0, worst_b = 0, worst_g = 0;
    for (int t = 0; t < 50; ++t) {
        const Eigen::VectorXd q = Eigen::Vector2d(u(rng), u(rng));
        const Eigen::VectorXd qd = Eigen::Vector2d(u(rng), u(rng));
        compute_mass_matrix(*model, d, q);
        compute_coriolis(*model, d, q, qd);
        compute_gravity(*model, d, q);
        worst_a = std::max(worst_a, (d.mass_matrix - mass_2r(q[1])).cwiseAbs().maxCoeff());
        worst_b = std::max(worst_b, (d.coriolis - coriolis_2r(q[1], qd[0], qd[1])).cwiseAbs().maxCoeff());
        worst_g = std::max(worst_g, (d.gravity_torque - gravity_2r(q[0], q[1])).cwiseAbs().maxCoeff());
        // A^-1 from the factorisation matches the adjugate formula.
        worst_a = std::max(worst_a, (d.mass_inverse - inverse_2x2(mass_2r(q[1]))).cwiseAbs().maxCoeff() * 1e-2);
    }
    std::printf("  worst |A| %.1e  |b| %.1e  |g| %.1e\n", worst_a, worst_b, worst_g);
    CHECK(worst_a < 1e-14);
    CHECK(worst_b < 1e-13);
    CHECK(worst_g < 1e-13);
    // Horizontal arm at rest: the full weight moment; hanging straight down: none.
    compute_gravity(*model, d, Eigen::Vector2d(0.0, 0.0));
    CHECK_NEAR(d.gravity_torque[0], g0 * (m1 * lc1 + m2 * (l1 + lc2)), 1e-13);
    compute_gravity(*model, d, Eigen::Vector2d(-M_PI / 2, 0.0));
    CHECK(d.gravity_torque.cwiseAbs().maxCoeff() < 1e-14);
    // Zero gravity option: no gravity torque anywhere.
    ModelOptions o;
    o.gravity.setZero();
    const auto weightless = load_urdf_string(kPlanar2R, o);
    Data dw(weightless);
    compute_gravity(*weightless, dw, Eigen::Vector2d(0.3, -1.1));
    CHECK(dw.gravity_torque.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("2R x-z plane: Lambda_v^-1, Lambda_v, Lambda_w^-1 and Jv_bar vs J A^-1 J^T by hand") {
    const auto model = load_urdf_string(kPlanar2R);
    Data d(model);
    std::mt19937 rng(3);
    double worst_inv = 0, worst_lambda = 0, worst_bar = 0, worst_w = 0;
    for (int t = 0; t < 50; ++t) {
        const Eigen::VectorXd q = random_q(rng, 2);
        compute_operational_space(*model, d, q);
        const Eigen::Matrix2d li = lambda_v_inv_2r(q[0], q[1]);
        Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();  // the out-of-plane y row and column vanish
        expected(0, 0) = li(0, 0);
        expected(0, 2) = expected(2, 0) = li(0, 1);
        expected(2, 2) = li(1, 1);
        worst_inv = std::max(worst_inv, (d.lambda_v_inv - expected).norm() / expected.norm());
        // Lambda_v: the inverse of the in-plane block, Jp^-T A Jp^-1; zero (damped) out of plane.
        const Eigen::Matrix2d jinv = inverse_2x2(jp_2r(q[0], q[1]));
        const Eigen::Matrix2d lambda = jinv.transpose() * mass_2r(q[1]) * jinv;
        Eigen::Matrix3d expected_lambda = Eigen::Matrix3d::Zero();
        expected_lambda(0, 0) = lambda(0, 0);
        expected_lambda(0, 2) = expected_lambda(2, 0) = lambda(0, 1);
        expected_lambda(2, 2) = lambda(1, 1);
        // Rounding bound of the eigenvalue-based damped inverse: eigenvalues carry an absolute error of
        // about eps ||Lambda_v^-1||, magnified by |f'| <= 1/e0^2 (the exactly zero out-of-plane
        // eigenvalue comes out as ~1e-16 and maps to ~1e-16/e0^2), plus eps * cond for the in-plane inverse.
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(li);
        const double cond = eig.eigenvalues()[1] / eig.eigenvalues()[0];
        const double e0 = d.lambda_v.threshold();
        const double bound = 2.2e-16 * (li.norm() / (e0 * e0) + cond * expected_lambda.norm());
        worst_lambda = std::max(worst_lambda, (d.lambda_v.inverse() - expected_lambda).norm() / bound);
        // Square planar Jacobian: the dynamically consistent inverse is the plain inverse.
        Eigen::Matrix<double, 2, 3> expected_bar = Eigen::Matrix<double, 2, 3>::Zero();
        expected_bar.col(0) = jinv.col(0);
        expected_bar.col(2) = jinv.col(1);
        worst_bar = std::max(worst_bar, (d.jv_bar - expected_bar).norm() / jinv.norm());
        const double w = inverse_2x2(mass_2r(q[1])).sum();  // [1 1] A^-1 [1 1]^T
        Eigen::Matrix3d expected_w = Eigen::Matrix3d::Zero();
        expected_w(1, 1) = w;
        worst_w = std::max(worst_w, (d.lambda_w_inv - expected_w).norm() / w);
    }
    std::printf("  worst relative: Lambda_v^-1 %.1e  Lambda_v (/rounding bound) %.1e  Jv_bar %.1e  Lambda_w^-1 %.1e\n",
                worst_inv, worst_lambda, worst_bar, worst_w);
    CHECK(worst_inv < 1e-13);
    CHECK(worst_lambda < 10.0);
    CHECK(worst_bar < 1e-11);
    CHECK(worst_w < 1e-13);
    // At the stretched singularity q2 = 0 the in-plane block is singular too: no NaN, no blow-up.
    compute_operational_space(*model, d, Eigen::Vector2d(0.4, 0.0));
    CHECK(d.lambda_v.inverse().allFinite() && d.jv_bar.allFinite() && d.nullspace.allFinite());
    CHECK(d.lambda_v.inverse().norm() < 2.0 / d.lambda_v.threshold());
}

TEST_CASE("2R x-z plane: measures and gradients vs closed forms and their central differences") {
    const auto model = load_urdf_string(kPlanar2R);
    Data d(model);
    const double tau_max = 1.5, beta = 3.0, s = 0.05;
    auto friction = std::make_shared<AtanFriction>(2, tau_max, beta);
    const double a = 0.7;
    const Eigen::Vector3d u(std::cos(a), 0.0, std::sin(a));
    auto inverse_mass = [&](const Eigen::VectorXd& q) {
        const Eigen::Vector2d up(u.x(), u.z());
        return up.dot(lambda_v_inv_2r(q[0], q[1]) * up);
    };
    struct Case {
        MeasureTerm term;
        std::function<double(const Eigen::VectorXd&)> closed_form;
    };
    const std::vector<Case> cases = {
        {MeasureTerm::directional_mass(u, 1), inverse_mass},
        {MeasureTerm::directional_mass(u, -1), [&](const Eigen::VectorXd& q) { return 1.0 / inverse_mass(q); }},
        {MeasureTerm::directional_mass(u, 1, -2.5), [&](const Eigen::VectorXd& q) { return -2.5 * inverse_mass(q); }},
        {MeasureTerm::directional_inertia(Eigen::Vector3d::UnitY(), 1),
         [&](const Eigen::VectorXd& q) { return inverse_2x2(mass_2r(q[1])).sum(); }},
        {MeasureTerm::directional_inertia(-Eigen::Vector3d::UnitY(), -1),
         [&](const Eigen::VectorXd& q) { return 1.0 / inverse_2x2(mass_2r(q[1])).sum(); }},
        // Planar: Lambda_v^-1 has rank 2, so det = 0 everywhere (and so does its gradient).
        {MeasureTerm::mass(), [&](const Eigen::VectorXd&) { return 0.0; }},
        {MeasureTerm::friction_force(s),
         [&](const Eigen::VectorXd& q) { return friction_force_2r(q[0], q[1], s, tau_max, beta); }},
        {MeasureTerm::directional_friction_force(Eigen::Vector3d::UnitX(), s),
         [&](const Eigen::VectorXd& q) {
             const Eigen::Matrix2d jinv = inverse_2x2(jp_2r(q[0], q[1]));
             const Eigen::Vector2d qd = s * jinv.col(0);
             const Eigen::Vector2d tau(atan_friction(tau_max, beta, qd[0]), atan_friction(tau_max, beta, qd[1]));
             return (jinv.transpose() * tau).squaredNorm();
         }},
        {MeasureTerm::friction_torque(s),
         [&](const Eigen::VectorXd& q) { return friction_torque_2r(q[1], s, tau_max, beta); }},
    };
    std::mt19937 rng(4);
    for (const Case& c : cases) {
        const Measure measure(*model, {c.term}, friction);
        double worst_value = 0.0, worst_gradient = 0.0;
        for (int t = 0; t < 20; ++t) {
            const Eigen::VectorXd q = random_q(rng, 2);
            Eigen::VectorXd gradient(2);
            const double value = measure.value_and_gradient(*model, d, q, gradient);
            const double expected = c.closed_form(q);
            const Eigen::VectorXd expected_gradient = fd(c.closed_form, q);
            if (expected == 0.0) {  // the det of the planar arm: absolute, |c| < 1e-15, |grad| < 1e-12
                worst_value = std::max(worst_value, std::abs(value) * 1e5);
                worst_gradient = std::max(worst_gradient, gradient.norm() * 1e6);
            } else {
                worst_value = std::max(worst_value, std::abs(value - expected) / std::abs(expected));
                worst_gradient =
                    std::max(worst_gradient, (gradient - expected_gradient).norm() / expected_gradient.norm());
            }
        }
        std::printf("  %-28s w=%+.1f  worst relative: value %.1e  gradient %.1e\n", c.term.name().c_str(),
                    c.term.weight, worst_value, worst_gradient);
        CHECK(worst_value < 1e-10);
        CHECK(worst_gradient < 1e-6);
    }
}

TEST_CASE("3R x-y plane: FK, J, A, b (Christoffel symbols of the closed-form A), g = 0 with gravity along the axes") {
    const auto model = load_urdf_string(kPlanar3R);
    CHECK(model->dof() == 3);
    CHECK(std::isinf(model->upper_limits[0]));
    Data d(model);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    double worst_x = 0, worst_j = 0, worst_a = 0, worst_b = 0, worst_g = 0;
    for (int t = 0; t < 30; ++t) {
        const Eigen::Vector3d q(u(rng), u(rng), u(rng));
        const Eigen::Vector3d qd(u(rng), u(rng), u(rng));
        compute_kinematics(*model, d, q);
        compute_mass_matrix(*model, d, q);
        compute_coriolis(*model, d, q, qd);
        compute_gravity(*model, d, q);  // default gravity -z: along every joint axis
        double th = 0.0, x = 0.0, y = 0.0;
        for (int k = 0; k < 3; ++k) {
            th += q[k];
            x += l3r[k] * std::cos(th);
            y += l3r[k] * std::sin(th);
        }
        const Eigen::Matrix3d r = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        worst_x = std::max(
            worst_x, std::abs(d.tool_pose.p.x() - x) + std::abs(d.tool_pose.p.y() - y) + std::abs(d.tool_pose.p.z()));
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) worst_x = std::max(worst_x, std::abs(d.tool_pose.M(i, j) - r(i, j)));
        Matrix6Xd jac = Matrix6Xd::Zero(6, 3);
        jac.topRows<2>() = jp_3r(q);
        jac.row(5).setOnes();
        worst_j = std::max(worst_j, (d.jacobian - jac).cwiseAbs().maxCoeff());
        const Eigen::Matrix3d a = mass_3r(q);
        worst_a = std::max(worst_a, (d.mass_matrix - a).cwiseAbs().maxCoeff());
        const Eigen::VectorXd b =
            reference::coriolis_from_mass([](const Eigen::VectorXd& x) { return Eigen::MatrixXd(mass_3r(x)); }, q, qd);
        worst_b = std::max(worst_b, (d.coriolis - b).cwiseAbs().maxCoeff());
        worst_g = std::max(worst_g, d.gravity_torque.cwiseAbs().maxCoeff());
    }
    std::printf("  worst |FK| %.1e  |J| %.1e  |A| %.1e  |b| %.1e  |g| %.1e\n", worst_x, worst_j, worst_a, worst_b,
                worst_g);
    CHECK(worst_x < 1e-14);
    CHECK(worst_j < 1e-14);
    CHECK(worst_a < 1e-14);
    CHECK(worst_b < 1e-9);
    CHECK(worst_g < 1e-14);
}

TEST_CASE("3R x-y plane under in-plane gravity -y: g(q) = g sum_i m_i d y_ci / d q_j") {
    ModelOptions o;
    o.gravity = Eigen::Vector3d(0.0, -g0, 0.0);
    const auto model = load_urdf_string(kPlanar3R, o);
    Data d(model);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    double worst = 0.0;
    for (int t = 0; t < 30; ++t) {
        const Eigen::Vector3d q(u(rng), u(rng), u(rng));
        compute_gravity(*model, d, q);
        Eigen::Vector3d g = Eigen::Vector3d::Zero();
        for (int j = 0; j < 3; ++j)
            for (int i = j; i < 3; ++i) g[j] += g0 * m3r[i] * com_column_3r(q, i, j).y();
        worst = std::max(worst, (d.gravity_torque - g).cwiseAbs().maxCoeff());
    }
    std::printf("  worst |g| error %.1e\n", worst);
    CHECK(worst < 1e-13);
}

TEST_CASE("3R x-y plane: Lambda_v^-1 block, Lambda_w^-1 and their measures vs closed forms") {
    const auto model = load_urdf_string(kPlanar3R);
    Data d(model);
    const Eigen::Vector3d u = Eigen::Vector3d(0.6, -0.8, 0.0);
    auto inverse_mass = [&](const Eigen::VectorXd& q) {
        const Eigen::Matrix<double, 2, 3> j = jp_3r(q);
        const Eigen::Vector2d up = u.head<2>();
        return up.dot(j * mass_3r(q).inverse() * j.transpose() * up);
    };
    auto inverse_inertia = [&](const Eigen::VectorXd& q) { return mass_3r(q).inverse().sum(); };  // 1^T A^-1 1
    const Measure dm(*model, {MeasureTerm::directional_mass(u, -1)});
    const Measure di(*model, {MeasureTerm::directional_inertia(Eigen::Vector3d::UnitZ(), 1)});
    const Measure det_w(*model, {MeasureTerm::inertia()});
    std::mt19937 rng(7);
    double worst_block = 0, worst_dm = 0, worst_dm_g = 0, worst_di = 0, worst_di_g = 0, worst_det = 0;
    for (int t = 0; t < 20; ++t) {
        const Eigen::VectorXd q = random_q(rng, 3);
        compute_operational_space(*model, d, q);
        const Eigen::Matrix<double, 2, 3> j = jp_3r(q);
        const Eigen::Matrix2d block = j * mass_3r(q).inverse() * j.transpose();
        worst_block = std::max(worst_block, (d.lambda_v_inv.topLeftCorner<2, 2>() - block).norm() / block.norm() +
                                                d.lambda_v_inv.row(2).norm() + d.lambda_v_inv.col(2).norm());
        Eigen::VectorXd g(3);
        double v = dm.value_and_gradient(*model, d, q, g);
        worst_dm = std::max(worst_dm, std::abs(v - 1.0 / inverse_mass(q)) * inverse_mass(q));
        Eigen::VectorXd e = fd([&](const Eigen::VectorXd& x) { return 1.0 / inverse_mass(x); }, q);
        worst_dm_g = std::max(worst_dm_g, (g - e).norm() / e.norm());
        v = di.value_and_gradient(*model, d, q, g);
        worst_di = std::max(worst_di, std::abs(v - inverse_inertia(q)) / inverse_inertia(q));
        e = fd(inverse_inertia, q);
        worst_di_g = std::max(worst_di_g, (g - e).norm() / e.norm());
        v = det_w.value_and_gradient(*model, d, q, g);  // Lambda_w^-1 has rank 1 for a planar arm
        worst_det = std::max(worst_det, std::abs(v) + g.norm());
    }
    std::printf("  worst: Lambda_v^-1 block %.1e  1/m_u %.1e (grad %.1e)  1/I_z %.1e (grad %.1e)  det %.1e\n",
                worst_block, worst_dm, worst_dm_g, worst_di, worst_di_g, worst_det);
    CHECK(worst_block < 1e-13);
    CHECK(worst_dm < 1e-12);
    CHECK(worst_dm_g < 1e-6);
    CHECK(worst_di < 1e-12);
    CHECK(worst_di_g < 1e-6);
    CHECK(worst_det < 1e-12);
}

TEST_MAIN()
