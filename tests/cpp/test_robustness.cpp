// Hostile and careless input: the malformed-URDF corpus (tests/corpus/urdf, each file's first line
// states the error it must give), generated pathological files (deep nesting, a 1000-joint chain),
// the valid constructs the loader must model (coinciding limits, floating and planar joints off the
// chain), a singular mass matrix at run time, the resync clamp of the step, and one model shared by
// threads (each with its own Data), compared bit for bit with a single-threaded reference.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string lwr_text() { return read_text(fixtures::lwr_path()); }

//! The LWR with `extra` inserted before </robot>.
std::string lwr_with(const std::string& extra) {
    std::string text = lwr_text();
    text.insert(text.rfind("</robot>"), extra);
    return text;
}

bool same_frame(const KDL::Frame& a, const KDL::Frame& b) {
    return std::equal(a.M.data, a.M.data + 9, b.M.data) && std::equal(a.p.data, a.p.data + 3, b.p.data);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("corpus: every malformed URDF gives a ModelError with the stated message") {
    const std::string dir = std::string(NATMOTION_SOURCE_DIR) + "/tests/corpus/urdf";
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string text = read_text(entry.path().string());
        const std::string marker = "expected error: ";
        const std::size_t at = text.find(marker);
        CHECK_MSG(at != std::string::npos, entry.path().string());
        if (at == std::string::npos) continue;
        const std::string expected = text.substr(at + marker.size(), text.find(" -->", at) - at - marker.size());
        const auto start = std::chrono::steady_clock::now();
        CHECK_THROWS_WITH(load_urdf_string(text), ModelError, expected);
        CHECK_MSG(seconds_since(start) < 5.0, entry.path().filename().string() + " took too long");
        ++files;
    }
    CHECK(files >= 30);
}

TEST_CASE("corpus: strict=false accepts the three inertia cases real files need, nothing else") {
    const std::string dir = std::string(NATMOTION_SOURCE_DIR) + "/tests/corpus/urdf/";
    ModelOptions lenient;
    lenient.strict = false;
    CHECK(load_urdf_string(read_text(dir + "inertia_triangle.urdf"), lenient)->dof() == 7);
    CHECK(load_urdf_string(read_text(dir + "massless_with_inertia.urdf"), lenient)->dof() == 7);
    CHECK(load_urdf_string(read_text(dir + "inertia_not_psd.urdf"), lenient)->dof() == 7);
    CHECK_THROWS_WITH(load_urdf_string(read_text(dir + "mass_negative.urdf"), lenient), ModelError, "below 0");
    CHECK_THROWS_WITH(load_urdf_string(read_text(dir + "inertia_huge.urdf"), lenient), ModelError, "bound");
    CHECK_THROWS_WITH(load_urdf_string(read_text(dir + "mass_nan.urdf"), lenient), ModelError, "lwr_link_3");
}

TEST_CASE("generated: XML nested 40,000 deep is refused before the recursive parser sees it") {
    std::string deep = "<robot name=\"deep\">";
    for (int i = 0; i < 40000; ++i) deep += "<a>";
    for (int i = 0; i < 40000; ++i) deep += "</a>";
    deep += "</robot>";
    CHECK_THROWS_WITH(load_urdf_string(deep), ModelError, "nested deeper than 256");
    // Comments, CDATA, self-closing elements and '>' inside attribute values do not count as nesting.
    std::string flat = lwr_with(
        "<!-- <a><b><c> --><![CDATA[<x><y>]]><link name=\"extra\" note=\"a>b\"/>"
        "<joint name=\"extra_joint\" type=\"fixed\"><parent link=\"lwr_link_7\"/>"
        "<child link=\"extra\"/></joint>");
    for (int i = 0; i < 1000; ++i) flat.insert(flat.rfind("</robot>"), "<!-- <open> -->");
    CHECK(load_urdf_string(flat, ModelOptions{"", "lwr_link_7"})->dof() == 7);
}

TEST_CASE("generated: a 1000-joint chain is refused at once, naming the bound") {
    std::string text = "<robot name=\"long\"><link name=\"l0\"/>";
    for (int i = 1; i <= 1000; ++i) {
        const std::string k = std::to_string(i), p = std::to_string(i - 1);
        text += "<link name=\"l" + k +
                "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" "
                "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link><joint name=\"j" +
                k + "\" type=\"revolute\"><parent link=\"l" + p + "\"/><child link=\"l" + k +
                "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/>"
                "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
    }
    text += "</robot>";
    const auto start = std::chrono::steady_clock::now();
    CHECK_THROWS_WITH(load_urdf_string(text), ModelError, "1000 movable joints, more than the bound 64");
    CHECK(seconds_since(start) < 10.0);
}

TEST_CASE("valid: a joint with lower == upper is locked at that position") {
    std::string text = lwr_text();
    const std::string limit =
        "<limit lower=\"-2.0944\" upper=\"2.0944\" velocity=\"2.23402\" effort=\"100\"/>";  // lwr_a3
    text.replace(text.find(limit), limit.size(),
                 "<limit lower=\"0.7\" upper=\"0.7\" velocity=\"2.23402\" effort=\"100\"/>");
    const auto pinned = load_urdf_string(text);
    CHECK(pinned->dof() == 6);
    CHECK(std::find(pinned->joint_names.begin(), pinned->joint_names.end(), "lwr_a3") == pinned->joint_names.end());
    // Same as locking lwr_a3 at 0.7 by name.
    ModelOptions named;
    named.locked_positions["lwr_a3"] = 0.7;
    const auto locked = load_urdf_file(fixtures::lwr_path(), named);
    Data a(pinned), b(locked);
    const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.3, -0.5, 0.2, 0.4, -0.6, 0.1).finished();
    compute_kinematics(*pinned, a, q);
    compute_kinematics(*locked, b, q);
    CHECK((a.jacobian - b.jacobian).norm() < 1e-15);
    CHECK((a.tool_pose.p - b.tool_pose.p).Norm() < 1e-15);
}

TEST_CASE("valid: floating and planar joints off the chain are locked at their neutral pose") {
    const std::string object =
        "<link name=\"held\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"0.5\"/><inertia ixx=\"1e-3\" "
        "iyy=\"1e-3\" "
        "izz=\"1e-3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
        "<joint name=\"grip\" type=\"floating\"><parent link=\"lwr_link_7\"/><child link=\"held\"/>"
        "<origin xyz=\"0 0 0.02\"/></joint>"
        "<link name=\"cart\"/><joint name=\"table\" type=\"planar\"><parent link=\"lwr_link_0\"/><child link=\"cart\"/>"
        "<axis xyz=\"0 0 1\"/></joint>";
    ModelOptions o;
    o.tip = "lwr_link_7";
    const auto with_object = load_urdf_string(lwr_with(object), o);
    // The same body attached by a fixed joint at the joint origin.
    const std::string fixed =
        "<link name=\"held\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"0.5\"/><inertia "
        "ixx=\"1e-3\" iyy=\"1e-3\" izz=\"1e-3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
        "<joint name=\"grip\" type=\"fixed\"><parent link=\"lwr_link_7\"/><child link=\"held\"/>"
        "<origin xyz=\"0 0 0.02\"/></joint>";
    const auto with_fixed = load_urdf_string(lwr_with(fixed), o);
    CHECK(with_object->dof() == 7);
    CHECK(std::abs(with_object->moving_mass - with_fixed->moving_mass) < 1e-15);
    Data a(with_object), b(with_fixed);
    const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, -0.5, 0.2, 1.1, -0.6, 0.4, 0.1).finished();
    compute_mass_matrix(*with_object, a, q);
    compute_mass_matrix(*with_fixed, b, q);
    CHECK((a.mass_matrix - b.mass_matrix).norm() < 1e-15);
    ModelOptions give_position = o;
    give_position.locked_positions["grip"] = 0.1;
    CHECK_THROWS_WITH(load_urdf_string(lwr_with(object), give_position), ModelError, "'grip' is floating or planar");
}

TEST_CASE("runtime: a mass matrix that is singular at q gives a flag and finite results, never NaN") {
    // One revolute joint carrying a point mass on its own axis: mass > 0 passes the load check,
    // but A = 0 at every q.
    const std::string urdf =
        "<robot name=\"on_axis\"><link name=\"base\"/><link name=\"rotor\"><inertial><mass value=\"1\"/>"
        "<inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
        "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"rotor\"/><axis xyz=\"0 0 1\"/>"
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>";
    const auto model = load_urdf_string(urdf);
    Data data(model);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.2);
    compute_operational_space(*model, data, q);
    CHECK(!data.mass_matrix_invertible);
    CHECK(data.mass_inverse.allFinite());
    CHECK(data.lambda_inv.allFinite());
    CHECK(data.j_bar.allFinite());
    CHECK(data.nullspace.allFinite());
    // The LWR stays invertible.
    const auto lwr = fixtures::lwr();
    Data d(lwr);
    compute_mass_matrix(*lwr, d, Eigen::VectorXd::Zero(7));
    CHECK(d.mass_matrix_invertible);
}

TEST_CASE("step: a resync from a measured q inside limit_tolerance but beyond a limit starts q_D within the limits") {
    const auto model = fixtures::lwr();
    Data data(model);
    auto strategy = std::make_shared<DampedStrategy>(100.0, 0.7);
    auto simulation = std::make_shared<Simulation>(model, NullSpaceController::two_task(model, strategy));
    RealtimeStep step(simulation);
    Eigen::VectorXd measured = (Eigen::VectorXd(7) << 0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1).finished();
    measured[1] = model->lower_limits[1] - 5e-7;  // inside the default limit_tolerance
    compute_kinematics(*model, data, measured);
    double x, y, z, w;
    data.tool_pose.M.GetQuaternion(x, y, z, w);
    const Eigen::Vector3d position(data.tool_pose.p.x(), data.tool_pose.p.y(), data.tool_pose.p.z());
    const Eigen::Vector4d quaternion(w, x, y, z);
    const StepStatus status = step.step(position, quaternion, measured.data());
    CHECK(status == StepStatus::ok || status == StepStatus::joint_limit_reached);
    for (int i = 0; i < 7; ++i) {
        CHECK(step.q_desired()[i] >= model->lower_limits[i]);
        CHECK(step.q_desired()[i] <= model->upper_limits[i]);
    }
    // Holding the pose for a while keeps q_D within the limits.
    for (int k = 0; k < 200; ++k) step.step(position, quaternion);
    for (int i = 0; i < 7; ++i) CHECK(step.q_desired()[i] >= model->lower_limits[i]);
}

TEST_CASE("threads: one model shared by 4 threads, each with its own Data, gives bit-identical results") {
    const auto model = fixtures::lwr();
    std::mt19937 rng(11);
    constexpr int kConfigurations = 64;
    std::vector<Eigen::VectorXd> qs, qds;
    for (int i = 0; i < kConfigurations; ++i) {
        qs.push_back(fixtures::random_configuration(*model, rng));
        qds.push_back(fixtures::random_configuration(*model, rng));
    }
    // Reference, single-threaded: tool pose, A, Coriolis (KDL's ChainDynParam), bias (KDL's RNE).
    struct Result {
        KDL::Frame pose;
        Eigen::MatrixXd mass;
        Eigen::VectorXd coriolis, bias;
    };
    auto evaluate = [&](Data& d, int i) {
        compute_kinematics(*model, d, qs[i]);
        compute_mass_matrix(*model, d, qs[i]);
        compute_coriolis(*model, d, qs[i], qds[i]);
        compute_bias_torque(*model, d, qs[i], qds[i]);
        return Result{d.tool_pose, d.mass_matrix, d.coriolis, d.bias_torque};
    };
    std::vector<Result> reference;
    {
        Data d(model);
        for (int i = 0; i < kConfigurations; ++i) reference.push_back(evaluate(d, i));
    }
    constexpr int kRounds = 20000;
    std::atomic<long> wrong{0}, evaluations{0};
    auto worker = [&](int seed) {
        Data d(model);
        auto elbow = std::make_shared<ElbowUpStrategy>(model);
        Eigen::VectorXd force(7);
        for (int round = 0; round < kRounds; ++round) {
            const int i = (round * 7 + seed * 13) % kConfigurations;
            const Result r = evaluate(d, i);
            elbow->posture_force(d, qs[i], qds[i], force);
            const Result& e = reference[i];
            const bool same =
                same_frame(r.pose, e.pose) && r.mass == e.mass && r.coriolis == e.coriolis && r.bias == e.bias;
            if (!same) ++wrong;
            ++evaluations;
        }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) threads.emplace_back(worker, t);
    for (auto& t : threads) t.join();
    std::printf("  threads: %ld evaluations, %ld differ from the single-threaded reference\n", evaluations.load(),
                wrong.load());
    CHECK(evaluations == 4L * kRounds);
    CHECK(wrong == 0);
}

TEST_MAIN()
