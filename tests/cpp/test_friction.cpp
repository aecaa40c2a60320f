// Friction models against their formulas and finite differences, parameter validation, and the
// validation of Measure terms; the joint-limit barrier against its closed form.
#include <limits>

#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

//! Fourth-order central difference of torque(joint, .) at qd.
double slope_fd(const FrictionModel& f, int joint, double qd, double h) {
    return (8.0 * (f.torque(joint, qd + h) - f.torque(joint, qd - h)) -
            (f.torque(joint, qd + 2 * h) - f.torque(joint, qd - 2 * h))) /
           (12.0 * h);
}

}  // namespace

TEST_CASE("AtanFriction: torque and slope vs tau_max (2/pi) atan(beta qd) and a finite difference") {
    const AtanFriction f(7);  // defaults
    CHECK(f.dof() == 7);
    CHECK(AtanFriction::kDefaultTauMax == 1.5);
    CHECK(AtanFriction::kDefaultBeta == 100.0);
    CHECK(f.tau_max().size() == 7 && f.tau_max().maxCoeff() == 1.5 && f.tau_max().minCoeff() == 1.5);
    CHECK(f.beta().maxCoeff() == 100.0 && f.beta().minCoeff() == 100.0);
    double worst_torque = 0.0, worst_slope = 0.0, worst_fd = 0.0;
    for (double beta : {0.01, 1.0, 10.0, 100.0}) {
        const AtanFriction g(3, 1.5, beta);
        for (double qd : {-2.0, -0.3, -0.01, -1e-5, 0.0, 1e-5, 0.01, 0.05, 0.3, 2.0}) {
            for (int j = 0; j < 3; ++j) {
                const double expected = 1.5 * 2.0 / M_PI * std::atan(beta * qd);
                const double expected_slope = 1.5 * 2.0 / M_PI * beta / (1.0 + beta * beta * qd * qd);
                worst_torque = std::max(worst_torque, std::abs(g.torque(j, qd) - expected));
                worst_slope = std::max(worst_slope, std::abs(g.slope(j, qd) - expected_slope) / expected_slope);
                const double h = 1e-3 / beta;  // resolve the 1/beta width of the transition
                worst_fd = std::max(worst_fd, std::abs(g.slope(j, qd) - slope_fd(g, j, qd, h)) / expected_slope);
            }
        }
    }
    std::printf("  worst |torque - formula| %.1e Nm, slope relative %.1e, slope vs finite difference %.1e\n",
                worst_torque, worst_slope, worst_fd);
    CHECK(worst_torque < 1e-15);
    CHECK(worst_slope < 1e-15);
    CHECK(worst_fd < 1e-8);
    // Odd, zero at rest, the stated slope at zero: tau_max (2/pi) beta.
    CHECK(f.torque(0, 0.0) == 0.0);
    CHECK_NEAR(f.torque(2, -0.37), -f.torque(2, 0.37), 1e-16);
    CHECK_NEAR(f.slope(0, 0.0), 1.5 * 2.0 / M_PI * 100.0, 1e-12);
    // The header's claims about the default beta = 100 s/rad: within 7 % of Coulomb at 0.1 rad/s and
    // within 1 % above 0.64 rad/s.
    CHECK(std::abs(f.torque(0, 0.1) - 1.5) / 1.5 < 0.07);
    CHECK(std::abs(f.torque(0, 0.64) - 1.5) / 1.5 < 0.01);
    CHECK(std::abs(f.torque(0, 0.5) - 1.5) / 1.5 > 0.01);  // and not much earlier
}

TEST_CASE("AtanFriction: beta -> large approaches tau_max sign(qd), with the atan tail bound") {
    // pi/2 - atan(x) < 1/x for x > 0, so |tau - tau_max sign(qd)| < tau_max (2/pi) / (beta |qd|).
    for (double beta : {1e2, 1e4, 1e6, 1e9}) {
        const AtanFriction f(1, 2.0, beta);
        for (double qd : {-1.0, -0.01, 1e-3, 0.2, 5.0}) {
            const double sign = qd > 0 ? 1.0 : -1.0;
            const double gap = std::abs(f.torque(0, qd) - 2.0 * sign);
            CHECK_MSG(gap <= 2.0 * (2.0 / M_PI) / (beta * std::abs(qd)) * (1 + 1e-9) + 1e-15,
                      "beta " + std::to_string(beta) + ", qd " + std::to_string(qd));
            CHECK(std::abs(f.torque(0, qd)) < 2.0);  // never beyond tau_max
        }
        CHECK(f.torque(0, 0.0) == 0.0);
    }
    const AtanFriction steep(1, 1.5, 1e9);
    CHECK_NEAR(steep.torque(0, 0.05), 1.5, 1e-7);
    CHECK_NEAR(steep.torque(0, -0.05), -1.5, 1e-7);
    CHECK(steep.slope(0, 0.05) < 1e-5);  // flat away from zero
}

TEST_CASE("AtanFriction: per-joint parameters") {
    Eigen::VectorXd tau_max(4), beta(4);
    tau_max << 1.5, 0.0, 3.0, 0.25;  // a joint without friction is allowed
    beta << 100.0, 5.0, 0.5, 1e3;
    const AtanFriction f(tau_max, beta);
    CHECK(f.dof() == 4);
    CHECK(f.tau_max() == tau_max);
    CHECK(f.beta() == beta);
    for (int j = 0; j < 4; ++j) {
        for (double qd : {-0.4, 0.02, 0.7}) {
            CHECK_NEAR(f.torque(j, qd), tau_max[j] * 2.0 / M_PI * std::atan(beta[j] * qd), 1e-15);
            CHECK_NEAR(f.slope(j, qd), tau_max[j] * 2.0 / M_PI * beta[j] / (1 + beta[j] * beta[j] * qd * qd), 1e-12);
        }
    }
    CHECK(f.torque(1, 0.3) == 0.0);
    CHECK(f.describe().find("atan") != std::string::npos);
    CHECK(f.describe().find("0.25") != std::string::npos);
}

TEST_CASE("CoulombViscousFriction: torque and slope, smoothing > 0 and = 0") {
    Eigen::VectorXd c(3), v(3);
    c << 1.5, 0.8, 0.0;
    v << 0.2, 0.0, 0.5;
    const CoulombViscousFriction smooth(c, v, 0.01);
    CHECK(smooth.dof() == 3);
    CHECK(smooth.smoothing() == 0.01);
    double worst_fd = 0.0;
    for (int j = 0; j < 3; ++j) {
        for (double qd : {-1.0, -0.02, -0.001, 0.0, 0.004, 0.03, 2.0}) {
            const double t = std::tanh(qd / 0.01);
            CHECK_NEAR(smooth.torque(j, qd), c[j] * t + v[j] * qd, 1e-15);
            const double slope = c[j] * (1 - t * t) / 0.01 + v[j];
            CHECK_NEAR(smooth.slope(j, qd), slope, 1e-12 * (1 + slope));
            worst_fd = std::max(worst_fd, std::abs(smooth.slope(j, qd) - slope_fd(smooth, j, qd, 1e-5)) / (1 + slope));
        }
    }
    std::printf("  smoothed Coulomb+viscous: slope vs finite difference %.1e\n", worst_fd);
    CHECK(worst_fd < 1e-8);
    // smoothing = 0: the sign function (slope taken as 0) plus the viscous part.
    const CoulombViscousFriction sharp(c, v, 0.0);
    CHECK(sharp.torque(0, 0.3) == 1.5 + 0.2 * 0.3);
    CHECK(sharp.torque(0, -0.3) == -1.5 - 0.2 * 0.3);
    CHECK(sharp.torque(0, 0.0) == 0.0);
    CHECK(sharp.torque(1, 1e-12) == 0.8);
    CHECK(sharp.slope(0, 0.3) == 0.2);
    CHECK(sharp.slope(0, 0.0) == 0.2);
    CHECK(sharp.slope(1, -2.0) == 0.0);
    // Default smoothing is 1e-3 rad/s.
    const CoulombViscousFriction by_default(c, v);
    CHECK(by_default.smoothing() == 1e-3);
    CHECK(by_default.describe().find("viscous") != std::string::npos);
}

TEST_CASE("friction parameters: negative, NaN, infinite, zero beta and size mismatches throw std::invalid_argument") {
    Eigen::VectorXd ok = Eigen::VectorXd::Constant(3, 1.0);
    auto with = [&](int i, double x) {
        Eigen::VectorXd v = ok;
        v[i] = x;
        return v;
    };
    CHECK_THROWS_WITH(AtanFriction(with(1, -1.0), ok), std::invalid_argument, "tau_max[1]");
    CHECK_THROWS_WITH(AtanFriction(with(2, kNaN), ok), std::invalid_argument, "tau_max[2]");
    CHECK_THROWS_WITH(AtanFriction(with(0, kInf), ok), std::invalid_argument, "tau_max[0]");
    CHECK_THROWS_WITH(AtanFriction(ok, with(0, 0.0)), std::invalid_argument, "beta[0]");
    CHECK_THROWS_WITH(AtanFriction(ok, with(1, -3.0)), std::invalid_argument, "beta[1]");
    CHECK_THROWS_WITH(AtanFriction(ok, with(2, kNaN)), std::invalid_argument, "beta[2]");
    CHECK_THROWS_WITH(AtanFriction(ok, Eigen::VectorXd::Ones(4)), std::invalid_argument, "size");
    CHECK_THROWS_WITH(AtanFriction(7, -1.5), std::invalid_argument, "tau_max");
    CHECK_THROWS_WITH(AtanFriction(7, 1.5, 0.0), std::invalid_argument, "beta");
    CHECK_THROWS_WITH(AtanFriction(7, 1.5, kNaN), std::invalid_argument, "beta");
    CHECK_THROWS_WITH(CoulombViscousFriction(with(0, -0.1), ok), std::invalid_argument, "coulomb[0]");
    CHECK_THROWS_WITH(CoulombViscousFriction(ok, with(2, kNaN)), std::invalid_argument, "viscous[2]");
    CHECK_THROWS_WITH(CoulombViscousFriction(ok, Eigen::VectorXd::Ones(2)), std::invalid_argument, "size");
    CHECK_THROWS_WITH(CoulombViscousFriction(ok, ok, -1e-3), std::invalid_argument, "smoothing");
    CHECK_THROWS_WITH(CoulombViscousFriction(ok, ok, kNaN), std::invalid_argument, "smoothing");
    CHECK_THROWS_WITH(CoulombViscousFriction(ok, ok, kInf), std::invalid_argument, "smoothing");
    // Zero is a valid Coulomb or viscous coefficient.
    const CoulombViscousFriction zero(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
    CHECK(zero.torque(1, 0.5) == 0.0);
}

TEST_CASE("Measure construction errors name the bad field") {
    const auto model = fixtures::lwr();
    const auto friction = std::make_shared<AtanFriction>(7);
    const auto friction6 = std::make_shared<AtanFriction>(6);
    using T = MeasureTerm;
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    auto make = [&](std::vector<MeasureTerm> terms, std::shared_ptr<const FrictionModel> f = nullptr) {
        return Measure(*model, std::move(terms), std::move(f));
    };
    CHECK_THROWS_WITH(make({}), std::invalid_argument, "term");
    // Friction terms need a friction model with the robot's joint count.
    for (const MeasureTerm& t : {T::friction_force(), T::friction_torque(), T::directional_friction_force(x),
                                 T::directional_friction_torque(x)}) {
        CHECK_THROWS_WITH(make({T::mass(), t}), std::invalid_argument, "friction model");
        CHECK_THROWS_WITH(make({t}, friction6), std::invalid_argument, "6");
    }
    // Without friction terms, no friction model is needed (and a mismatched one is not looked at).
    make({T::mass(), T::inertia(), T::joint_limits()});
    // Directions must be unit vectors.
    CHECK_THROWS_WITH(make({T::directional_mass(Eigen::Vector3d(1, 1, 0))}), std::invalid_argument, "direction");
    CHECK_THROWS_WITH(make({T::directional_inertia(Eigen::Vector3d::Zero())}), std::invalid_argument, "direction");
    CHECK_THROWS_WITH(make({T::directional_friction_force(2.0 * x)}, friction), std::invalid_argument, "direction");
    CHECK_THROWS_WITH(make({T::directional_friction_torque(Eigen::Vector3d(kNaN, 0, 0))}, friction),
                      std::invalid_argument, "direction");
    make({T::directional_mass(Eigen::Vector3d(1, 1, 1).normalized())});  // unit: fine
    // Exponent +1 or -1 only.
    for (int e : {0, 2, -2}) {
        CHECK_THROWS_WITH(make({T::directional_mass(x, e)}), std::invalid_argument, "exponent");
        CHECK_THROWS_WITH(make({T::directional_inertia(x, e)}), std::invalid_argument, "exponent");
    }
    // Potential speeds finite and positive.
    for (double s : {0.0, -0.05, kNaN, kInf}) {
        CHECK_THROWS_WITH(make({T::friction_force(s)}, friction), std::invalid_argument, "speed");
        CHECK_THROWS_WITH(make({T::directional_friction_torque(x, s)}, friction), std::invalid_argument, "speed");
    }
    // Joint-limit margins in (0, 0.5].
    for (double m : {0.0, -0.1, 0.51, kNaN}) {
        CHECK_THROWS_WITH(make({T::joint_limits(m)}), std::invalid_argument, "margin");
    }
    make({T::joint_limits(0.5)});
    // Weights finite, scales finite and positive; the message names the term's index and kind.
    CHECK_THROWS_WITH(make({T::mass(kNaN)}), std::invalid_argument, "weight");
    MeasureTerm scaled = T::inertia();
    scaled.scale = 0.0;
    CHECK_THROWS_WITH(make({T::mass(), scaled}), std::invalid_argument, "term 1 (inertia)");
    scaled.scale = kInf;
    CHECK_THROWS_WITH(make({scaled}), std::invalid_argument, "scale");
}

TEST_CASE("joint_limits term: zero in the interior, ((m - d)/m)^3 within the margin, gradient by hand") {
    const auto model = fixtures::lwr();
    Data data(model);
    const double margin = 0.1;
    const Measure limits(*model, {MeasureTerm::joint_limits(margin)});
    const Eigen::VectorXd centre = 0.5 * (model->lower_limits + model->upper_limits);
    Eigen::VectorXd g(7);
    CHECK(limits.value_and_gradient(*model, data, centre, g) == 0.0);
    CHECK(g.norm() == 0.0);
    // Anywhere with every joint farther than the margin from its limits: zero.
    std::mt19937 rng(5);
    for (int t = 0; t < 20; ++t) {
        Eigen::VectorXd q(7);
        for (int i = 0; i < 7; ++i) {
            const double range = model->upper_limits[i] - model->lower_limits[i];
            std::uniform_real_distribution<double> u(model->lower_limits[i] + 0.11 * range,
                                                     model->upper_limits[i] - 0.11 * range);
            q[i] = u(rng);
        }
        CHECK(limits.value(*model, data, q) == 0.0);
    }
    // Joint 3 (index 2) at a quarter of the margin from its upper limit, joint 6 (index 5) at half the
    // margin above its lower limit: r = 0.75 and 0.5, value 0.75^3 + 0.5^3.
    Eigen::VectorXd q = centre;
    const double w2 = margin * (model->upper_limits[2] - model->lower_limits[2]);
    const double w5 = margin * (model->upper_limits[5] - model->lower_limits[5]);
    q[2] = model->upper_limits[2] - 0.25 * w2;
    q[5] = model->lower_limits[5] + 0.5 * w5;
    const double value = limits.value_and_gradient(*model, data, q, g);
    CHECK_NEAR(value, 0.75 * 0.75 * 0.75 + 0.125, 1e-12);
    CHECK(value > 0.0);
    // d/dq of r^3 with r = (m - d)/m: +3 r^2 / m towards the upper limit, -3 r^2 / m towards the lower.
    CHECK_NEAR(g[2], 3 * 0.75 * 0.75 / w2, 1e-10);
    CHECK_NEAR(g[5], -3 * 0.25 / w5, 1e-10);
    for (int i : {0, 1, 3, 4, 6}) CHECK(g[i] == 0.0);
    // Growing towards the limit, and at the limit itself exactly 1 per joint.
    q[2] = model->upper_limits[2];
    q[5] = model->lower_limits[5];
    CHECK_NEAR(limits.value(*model, data, q), 2.0, 1e-12);
    // Weighted and unaffected by normalize_at (joint_limits keeps scale 1).
    Measure weighted(*model, {MeasureTerm::joint_limits(margin, 3.0)});
    weighted.normalize_at(*model, data, q);
    CHECK(weighted.terms()[0].scale == 1.0);
    CHECK_NEAR(weighted.value(*model, data, q), 6.0, 1e-12);
    // Continuous joints (infinite limits) never contribute.
    const char* urdf = R"(<robot name="c"><link name="a"/><link name="b"><inertial><mass value="1"/>
      <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)";
    const auto wheel = load_urdf_string(urdf);
    Data wd(wheel);
    const Measure wl(*wheel, {MeasureTerm::joint_limits()});
    CHECK(wl.value(*wheel, wd, Eigen::VectorXd::Constant(1, 1e6)) == 0.0);
}

// Last in the file: in a build with Eigen assertions on, a negative size aborts instead of throwing.
TEST_CASE("friction: a negative joint count throws std::invalid_argument") {
    // AtanFriction(int dof, ...) with dof < 0 is an invalid parameter like the others; the header
    // promises std::invalid_argument for bad sizes and values.
    CHECK_THROWS_AS(AtanFriction(-1), std::invalid_argument);
    CHECK_THROWS_AS(AtanFriction(-7, 1.5, 100.0), std::invalid_argument);
}

TEST_MAIN()
