// The drives' reflected inertia (RobotModel::armature): read from the URDF's transmissions as rotor
// inertia x ratio^2, or given in ModelOptions; included in A and in the articulated-body algorithm as
// armature_scale x B. Checked against closed forms (a one-joint pendulum, a mimic follower's m^2 B_f),
// against A^-1 (tau - b - g) on the LWR 4+ with its shipped transmissions, and the errors at load. The native
// hands-on plant carries drives of its own (HandsOnOptions::plant_armature) apart from the controller's model.
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

//! A transmission in the ROS format with Drake's rotor inertia; `extra` goes into the actuator.
std::string transmission(const std::string& name, const std::string& joint, const std::string& rotor_inertia,
                         const std::string& extra = "") {
    return "<transmission name=\"" + name + "\"><type>transmission_interface/SimpleTransmission</type><joint name=\"" +
           joint + "\"><hardwareInterface>EffortJointInterface</hardwareInterface></joint><actuator name=\"" + name +
           "_motor\">" + extra + "<drake:rotor_inertia value=\"" + rotor_inertia + "\"/></actuator></transmission>";
}

//! One revolute joint about z carrying a 2 kg body 0.3 m off the axis, Izz 0.01 kg m^2 about its CoM:
//! A = 0.01 + 2 x 0.3^2 = 0.19 kg m^2 at every q, gravity along the axis (no gravity torque).
std::string pendulum(const std::string& transmissions) {
    return R"(<robot name="pendulum" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
    <inertia ixx="0.004" iyy="0.008" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
)" + transmissions +
           "</robot>";
}

constexpr double kPendulumLinkInertia = 0.01 + 2.0 * 0.3 * 0.3;

double pendulum_mass(const std::shared_ptr<const RobotModel>& model, double q) {
    Data data(model);
    compute_mass_matrix(*model, data, Eigen::VectorXd::Constant(1, q));
    return data.mass_matrix(0, 0);
}

double pendulum_acceleration(const std::shared_ptr<const RobotModel>& model, double tau) {
    Data data(model);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.4), zero = Eigen::VectorXd::Zero(1);
    compute_forward_dynamics(*model, data, q, zero, Eigen::VectorXd::Constant(1, tau));
    return data.qdd[0];
}

//! The URDF text without its <transmission> elements.
std::string without_transmissions(std::string urdf) {
    for (std::size_t at = urdf.find("<transmission "); at != std::string::npos; at = urdf.find("<transmission ", at)) {
        const std::string end = "</transmission>";
        urdf.erase(at, urdf.find(end, at) + end.size() - at);
    }
    return urdf;
}

ModelOptions scaled(double scale) {
    ModelOptions options;
    options.armature_scale = scale;
    return options;
}

}  // namespace

TEST_CASE("pendulum: B = rotor inertia x mechanicalReduction^2, A = I_link + s B, qdd = tau / (I_link + s B)") {
    // rotor 3e-5 kg m^2 behind a 160:1 gear: B = 3e-5 x 25600 = 0.768 kg m^2.
    const std::string urdf = pendulum(transmission("t", "j", "3e-5", "<mechanicalReduction>160</mechanicalReduction>"));
    const double b = 3e-5 * 160.0 * 160.0;
    for (double s : {0.0, 0.3, 1.0}) {
        const auto model = load_urdf_string(urdf, scaled(s));
        CHECK_NEAR(model->armature[0], b, 1e-15);
        CHECK_NEAR(model->armature_scale, s, 0.0);
        CHECK_NEAR(pendulum_mass(model, 0.7), kPendulumLinkInertia + s * b, 1e-14);
        CHECK_NEAR(pendulum_acceleration(model, 2.5), 2.5 / (kPendulumLinkInertia + s * b), 1e-13);
    }
    // Drake's own element for the ratio gives the same; neither: ratio 1.
    const auto drake =
        load_urdf_string(pendulum(transmission("t", "j", "3e-5", "<drake:gear_ratio value=\"-160\"/>")), scaled(1.0));
    CHECK_NEAR(drake->armature[0], b, 1e-15);
    CHECK_NEAR(load_urdf_string(pendulum(transmission("t", "j", "0.25")), scaled(1.0))->armature[0], 0.25, 0.0);
    // No transmission, or one without a rotor inertia (ros_control's alone): no drive inertia.
    CHECK_NEAR(load_urdf_string(pendulum(""), scaled(1.0))->armature[0], 0.0, 0.0);
    const std::string ros_only =
        "<transmission name=\"t\"><joint name=\"j\"/><actuator name=\"m\"><mechanicalReduction>100"
        "</mechanicalReduction></actuator></transmission>";
    CHECK_NEAR(load_urdf_string(pendulum(ros_only), scaled(1.0))->armature[0], 0.0, 0.0);
}

TEST_CASE("ModelOptions::armature replaces the transmissions' values; the default scale is the felt one") {
    const std::string urdf = pendulum(transmission("t", "j", "0.5"));
    ModelOptions options = scaled(1.0);
    options.armature = {1.25};
    const auto model = load_urdf_string(urdf, options);
    CHECK_NEAR(model->armature[0], 1.25, 0.0);
    CHECK_NEAR(pendulum_mass(model, 0.1), kPendulumLinkInertia + 1.25, 1e-14);
    const auto felt = load_urdf_string(urdf);
    CHECK_NEAR(felt->armature_scale, kFeltArmatureScale, 0.0);
    CHECK_NEAR(pendulum_mass(felt, 0.1), kPendulumLinkInertia + kFeltArmatureScale * 0.5, 1e-14);
}

TEST_CASE("mimic follower: its drive adds m^2 B_f to its leader's diagonal (A = G^T (A_chain + B_chain) G)") {
    // fixtures' LWR with a follower q_f = -0.5 q_E1 + 0.1 on the chain, its own transmissions replaced by
    // two: E1 (2e-4 kg m^2 x 100^2 = 2 kg m^2) and the follower (0.08 kg m^2).
    std::string urdf = without_transmissions(fixtures::lwr_with_mimic_urdf());
    urdf.insert(urdf.rfind("</robot>"),
                transmission("te1", "lwr_e1", "2e-4", "<mechanicalReduction>100</mechanicalReduction>") +
                    transmission("tf", "lwr_a3_mimic", "0.08"));
    const auto physical = load_urdf_string(urdf, scaled(1.0));
    const auto links = load_urdf_string(urdf, scaled(0.0));
    CHECK(physical->coupled);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(7);
    expected[2] = 2.0 + 0.5 * 0.5 * 0.08;  // lwr_e1, the third coordinate
    CHECK(physical->joint_names[2] == "lwr_e1");
    CHECK((physical->armature - expected).norm() < 1e-15);
    CHECK((links->armature - expected).norm() < 1e-15);  // the physical value, whatever the scale
    Data with(physical), without(links);
    std::mt19937 rng(3);
    for (int trial = 0; trial < 5; ++trial) {
        const Eigen::VectorXd q = fixtures::random_configuration(*physical, rng);
        compute_mass_matrix(*physical, with, q);
        compute_mass_matrix(*links, without, q);
        const Eigen::MatrixXd difference = with.mass_matrix - without.mass_matrix;
        CHECK((difference - Eigen::MatrixXd(expected.asDiagonal())).norm() < 1e-12);
    }
}

TEST_CASE("LWR 4+: the shipped transmissions give the published reflected inertias; ABA = A^-1 (tau - b - g)") {
    const double published[] = {2.01, 2.01, 2.01, 1.92, 0.776, 0.391, 0.399};  // docs/robot-model.md 6
    for (double s : {1.0, 0.3}) {
        const auto model = load_urdf_file(fixtures::lwr_path(), scaled(s));
        for (int i = 0; i < 7; ++i) CHECK_NEAR(model->armature[i], published[i], 1e-12);
        Data data(model);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        for (int trial = 0; trial < 20; ++trial) {
            const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
            Eigen::VectorXd qd(7), tau(7);
            for (int i = 0; i < 7; ++i) {
                qd[i] = unit(rng);
                tau[i] = 20.0 * unit(rng);
            }
            compute_forward_dynamics(*model, data, q, qd, tau);
            CHECK(data.forward_dynamics_valid);
            const Eigen::VectorXd aba = data.qdd;
            compute_mass_matrix(*model, data, q);
            compute_bias_torque(*model, data, q, qd);
            const Eigen::VectorXd reference = data.mass_inverse * (tau - data.bias_torque);
            CHECK((aba - reference).norm() <= 1e-10 * reference.norm());
        }
    }
}

namespace {

//! The configuration of docs/robot-model.md 6.1, in [rad].
Eigen::VectorXd arm_posture() {
    Eigen::VectorXd q(7);
    q << 0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1;
    return q;
}

//! The tool's path when the hand pulls it 5 cm off for 0.3 s with the robot compensating b + g only (the paper's law
//! with K = 0 and zeta = 0: a torque that does not depend on the drives), the plant's drives given or not.
Eigen::MatrixXd pulled_tool_path(const std::shared_ptr<const RobotModel>& model,
                                 const Eigen::VectorXd& plant_armature) {
    HandsOnOptions options;
    options.robot_law.law = TorqueLaw::paper;
    options.plant_armature = plant_armature;
    options.record_every = 50;
    const Eigen::VectorXd q0 = arm_posture();
    HandsOnSimulation sim(model, nullptr, nullptr, q0, NullSpaceImpedance{0.0, 0.0, 100.0}, HandImpedance{}, options);
    sim.reset(q0);
    Data data(model);
    compute_kinematics(*model, data, q0);
    const Eigen::Vector3d start(data.tool_pose.p.x(), data.tool_pose.p.y(), data.tool_pose.p.z());
    const Eigen::Vector3d normal(data.tool_pose.M(0, 2), data.tool_pose.M(1, 2), data.tool_pose.M(2, 2));
    const int periods = 300;
    const Eigen::MatrixXd hand = (start + Eigen::Vector3d(0.05, 0.0, 0.0)).transpose().replicate(periods, 1);
    return sim.run(hand, Eigen::MatrixXd::Zero(periods, 3), normal).samples.middleCols(1, 3);
}

}  // namespace

TEST_CASE("hands-on plant: drives of its own (plant_armature) are the same plant as a model that includes them") {
    const auto physical = load_urdf_file(fixtures::lwr_path(), scaled(1.0));
    const auto links = load_urdf_file(fixtures::lwr_path(), scaled(0.0));
    const Eigen::MatrixXd reference = pulled_tool_path(physical, Eigen::VectorXd());
    const Eigen::MatrixXd given = pulled_tool_path(links, physical->armature);
    CHECK((given - reference).cwiseAbs().maxCoeff() <= 1e-9);
    // without them the arm is lighter and the hand pulls the tool further: the comparison can fail
    const Eigen::MatrixXd lighter = pulled_tool_path(links, Eigen::VectorXd());
    const double start_gap = (reference.bottomRows<1>() - reference.topRows<1>()).norm();
    CHECK((lighter.bottomRows<1>() - lighter.topRows<1>()).norm() > 1.2 * start_gap);
    HandsOnOptions options;
    const auto construct = [&] {
        HandsOnSimulation sim(links, nullptr, nullptr, arm_posture(), NullSpaceImpedance{}, HandImpedance{}, options);
    };
    options.plant_armature = Eigen::VectorXd::Ones(6);
    CHECK_THROWS_WITH(construct(), std::invalid_argument, "plant_armature must have 7 entries, got 6");
    options.plant_armature = Eigen::VectorXd::Ones(7);
    options.plant_armature[3] = -1.0;
    CHECK_THROWS_WITH(construct(), std::invalid_argument,
                      "HandsOnOptions.plant_armature[3] must be finite in [0, 100000], got -1 kg m^2");
    options.plant_armature[3] = 2.0 * kMaxInertia;  // the model's own armature bound
    CHECK_THROWS_WITH(construct(), std::invalid_argument,
                      "HandsOnOptions.plant_armature[3] must be finite in [0, 100000], got 200000 kg m^2");
}

TEST_CASE("errors: malformed transmissions and armature options are refused, naming the element") {
    const auto refuses = [](const std::string& transmissions, const std::string& needle) {
        CHECK_THROWS_WITH(load_urdf_string(pendulum(transmissions)), ModelError, needle);
    };
    refuses(transmission("neg", "j", "-1e-4"),
            "transmission 'neg' actuator 'neg_motor': drake:rotor_inertia value -0.0001 is below 0");
    refuses(transmission("nan", "j", "nan"),
            "transmission 'nan' actuator 'nan_motor': drake:rotor_inertia value is not a finite number");
    refuses(transmission("txt", "j", "abc"), "drake:rotor_inertia value is not a finite number ('abc')");
    refuses(transmission("inf", "j", "1", "<mechanicalReduction>inf</mechanicalReduction>"),
            "transmission 'inf' actuator 'inf_motor': mechanicalReduction is not a finite number");
    refuses(transmission("ghost", "no_such_joint", "1e-4"),
            "transmission 'ghost': joint 'no_such_joint' is not a joint of the URDF");
    refuses(transmission("first", "j", "1e-4") + transmission("second", "j", "2e-4"),
            "transmission 'second': joint 'j' has a rotor inertia in transmission 'first' already");
    refuses(transmission("both", "j", "1e-4",
                         "<mechanicalReduction>100</mechanicalReduction><drake:gear_ratio value=\"50\"/>"),
            "mechanicalReduction 100 and drake:gear_ratio 50 differ");
    refuses(transmission("huge", "j", "1e3", "<mechanicalReduction>1e4</mechanicalReduction>"), "above the bound");
    const std::string two_joints =
        "<transmission name=\"diff\"><joint name=\"j\"/><joint name=\"j\"/><actuator name=\"m\">"
        "<drake:rotor_inertia value=\"1e-4\"/></actuator></transmission>";
    refuses(two_joints, "transmission 'diff': a drake:rotor_inertia needs a simple transmission");

    const std::string urdf = pendulum("");
    ModelOptions options;
    options.armature = {0.1, 0.2};
    CHECK_THROWS_WITH(load_urdf_string(urdf, options), ModelError,
                      "ModelOptions.armature has 2 entries, the model has 1");
    options.armature = {-0.1};
    CHECK_THROWS_WITH(load_urdf_string(urdf, options), ModelError,
                      "ModelOptions.armature[0] must be finite in [0, 100000], got -0.1");
    options.armature = {std::numeric_limits<double>::quiet_NaN()};
    CHECK_THROWS_WITH(load_urdf_string(urdf, options), ModelError, "ModelOptions.armature[0]");
    options = {};
    options.armature_scale = 1.5;
    CHECK_THROWS_WITH(load_urdf_string(urdf, options), ModelError,
                      "ModelOptions.armature_scale must be in [0, 1], got 1.5");
    options.armature_scale = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(load_urdf_string(urdf, options), ModelError, "ModelOptions.armature_scale");
}

TEST_MAIN()
