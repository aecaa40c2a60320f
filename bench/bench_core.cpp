// natmotion_bench: per-call latency of the core algorithms on the KUKA LWR 4+.
//
// Every entry times single calls, one std::chrono::steady_clock pair around each, on a fixed
// pre-drawn set of random configurations uniform within the joint limits (after a warm-up), and
// reports percentiles of the per-call times. Usage:
//   natmotion_bench [--calls N] [--warmup N] [--configs N] [--seed S] [--filter SUBSTRING]
//                   [--cpu K] [--urdf PATH] [--json PATH] [--list]
#include <sched.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include "natmotion/natmotion.hpp"

#include "bench_common.hpp"

using namespace natmotion;

namespace {

using bench::json_escape;
using bench::keep;
using bench::percentile;

struct Options {
    int calls = 20000;
    int warmup = 2000;
    int configs = 1024;
    unsigned seed = 12345;
    int cpu = -1;
    std::string filter;
    std::string urdf = std::string(NATMOTION_SOURCE_DIR) + "/models/kuka_lwr4plus.urdf";
    std::string json;
    bool list = false;
};

struct Result {
    std::string name;
    std::string description;
    int calls = 0;
    double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

class Runner {
public:
    explicit Runner(const Options& options) : options_(options), samples_(options.calls) {}

    //! Times `call(i)` once per sample; `setup(i)`, if any, runs untimed before each call.
    template <class Call>
    void run(const std::string& name, const std::string& description, Call&& call) {
        run(name, description, [](int) {}, std::forward<Call>(call));
    }

    template <class Setup, class Call>
    void run(const std::string& name, const std::string& description, Setup&& setup, Call&& call) {
        if (options_.list) {
            std::printf("%-40s %s\n", name.c_str(), description.c_str());
            return;
        }
        if (!options_.filter.empty() && name.find(options_.filter) == std::string::npos) return;
        using clock = std::chrono::steady_clock;
        for (int i = 0; i < options_.warmup; ++i) {
            setup(i);
            call(i);
        }
        for (int i = 0; i < options_.calls; ++i) {
            setup(i);
            asm volatile("" ::: "memory");
            const auto start = clock::now();
            asm volatile("" ::: "memory");
            call(i);
            asm volatile("" ::: "memory");
            const auto stop = clock::now();
            asm volatile("" ::: "memory");
            samples_[i] = std::chrono::duration<double, std::micro>(stop - start).count();
        }
        Result r;
        r.name = name;
        r.description = description;
        r.calls = options_.calls;
        double sum = 0.0;
        for (double s : samples_) sum += s;
        r.mean = sum / static_cast<double>(samples_.size());
        std::sort(samples_.begin(), samples_.end());
        r.p50 = percentile(samples_, 0.50);
        r.p99 = percentile(samples_, 0.99);
        r.p999 = percentile(samples_, 0.999);
        r.max = samples_.back();
        std::printf("%-40s %9.3f %9.3f %9.3f %10.3f %9.3f\n", r.name.c_str(), r.p50, r.p99, r.p999, r.max, r.mean);
        std::fflush(stdout);
        results_.push_back(r);
    }

    const std::vector<Result>& results() const { return results_; }

private:
    const Options& options_;
    std::vector<double> samples_;
    std::vector<Result> results_;
};

bool write_json(const std::string& path, const std::vector<Result>& results, const Options& options,
                const RobotModel& model) {
    std::ofstream out(path);
    if (!out) return false;
    out.setf(std::ios::fixed);
    out.precision(4);
    out << "{\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const Result& r = results[i];
        out << "  \"" << json_escape(r.name) << "\": {\"p50_us\": " << r.p50 << ", \"p99_us\": " << r.p99
            << ", \"p999_us\": " << r.p999 << ", \"max_us\": " << r.max << ", \"mean_us\": " << r.mean
            << ", \"calls\": " << r.calls << ", \"robot\": \"" << json_escape(model.robot_name)
            << "\", \"configurations\": " << options.configs << ", \"description\": \"" << json_escape(r.description)
            << "\"}" << (i + 1 < results.size() ? "," : "") << "\n";
    }
    out << "}\n";
    return static_cast<bool>(out);
}

Options parse(int argc, char** argv) {
    Options o;
    bench::OptionParser parser(
        "natmotion_bench",
        "usage: natmotion_bench [--calls N] [--warmup N] [--configs N] [--seed S] [--filter SUBSTRING]\n"
        "                       [--cpu K] [--urdf PATH] [--json PATH] [--list]\n"
        "Times single calls of the natmotion core on random configurations of the robot\n"
        "(default: the KUKA LWR 4+ of the source tree) and prints p50/p99/p99.9/max per call in us.\n");
    parser.integer("--calls", o.calls);
    parser.integer("--warmup", o.warmup);
    parser.integer("--configs", o.configs);
    parser.integer("--seed", o.seed);
    parser.integer("--cpu", o.cpu);
    parser.text("--filter", o.filter);
    parser.text("--urdf", o.urdf);
    parser.text("--json", o.json);
    parser.toggle("--list", o.list);
    parser.parse(argc, argv);
    parser.require(o.calls >= 1 && o.warmup >= 0 && o.configs >= 1,
                   "--calls and --configs must be >= 1, --warmup >= 0");
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    bench::pin_to_cpu("natmotion_bench", options.cpu);
    const std::shared_ptr<const RobotModel> model = bench::load_model("natmotion_bench", options.urdf);
    if (!model) return 1;
    const RobotModel& m = *model;
    const int n = m.dof();
    Data data(model);

    // Fixed, pre-drawn configurations (uniform within the joint limits) and joint speeds.
    std::mt19937 rng(options.seed);
    std::vector<Eigen::VectorXd> qs, qds;
    qs.reserve(options.configs);
    qds.reserve(options.configs);
    for (int c = 0; c < options.configs; ++c) {
        Eigen::VectorXd q(n), qd(n);
        for (int i = 0; i < n; ++i) {
            const double lo = std::isfinite(m.lower_limits[i]) ? m.lower_limits[i] : -M_PI;
            const double hi = std::isfinite(m.upper_limits[i]) ? m.upper_limits[i] : M_PI;
            q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
            qd[i] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
        }
        qs.push_back(q);
        qds.push_back(qd);
    }
    const int configs = options.configs;
    auto q_of = [&](int i) -> const Eigen::VectorXd& { return qs[i % configs]; };
    auto qd_of = [&](int i) -> const Eigen::VectorXd& { return qds[i % configs]; };

    // Measures: each term alone, and the combined 50/50 mass + friction measure normalised at the first pose.
    auto friction = std::make_shared<AtanFriction>(n, 1.5, 100.0);
    const Eigen::Vector3d u = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    struct Single {
        std::string key;
        std::string what;
        MeasureTerm term;
    };
    const std::vector<Single> singles = {
        {"c_mass", "-det(Lambda_v^-1), eq. (8)", MeasureTerm::mass()},
        {"c_inertia", "-det(Lambda_w^-1), eq. (8) on the angular block", MeasureTerm::inertia()},
        {"c_directional_mass", "u^T Lambda_v^-1 u (1/m_u), eqs. (10)-(12)", MeasureTerm::directional_mass(u, 1)},
        {"c_directional_mass_effective", "1/(u^T Lambda_v^-1 u) (m_u), eqs. (10)-(12)",
         MeasureTerm::directional_mass(u, -1)},
        {"c_directional_inertia", "u^T Lambda_w^-1 u, eqs. (10)-(12)", MeasureTerm::directional_inertia(u, 1)},
        {"c_friction_force", "sum_i ||Jv_bar^T tau_f(Jv_bar s e_i)||^2, eq. (15), atan friction",
         MeasureTerm::friction_force()},
        {"c_friction_torque", "sum_i ||Jw_bar^T tau_f(Jw_bar s e_i)||^2, eq. (16), atan friction",
         MeasureTerm::friction_torque()},
        {"c_directional_friction_force", "||Jv_bar^T tau_f(Jv_bar s u)||^2, eqs. (13)-(14)",
         MeasureTerm::directional_friction_force(u)},
        {"c_directional_friction_torque", "||Jw_bar^T tau_f(Jw_bar s u)||^2, eqs. (13)-(14)",
         MeasureTerm::directional_friction_torque(u)},
        {"c_joint_limits", "joint-limit barrier, margin 0.1", MeasureTerm::joint_limits()},
    };
    std::vector<Measure> measures;
    measures.reserve(singles.size());
    for (const Single& s : singles) measures.emplace_back(m, std::vector<MeasureTerm>{s.term}, friction);
    Measure combined(m, {MeasureTerm::mass(0.5), MeasureTerm::friction_force(MeasureTerm::kDefaultLinearSpeed, 0.5)},
                     friction);
    combined.normalize_at(m, data, qs[0]);

    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd probe = Eigen::VectorXd::Zero(n);
    // 14-evaluation (2 per joint) central difference of a measure, step h; no allocation.
    auto central_difference = [&](const Measure& measure, const Eigen::VectorXd& q) {
        constexpr double h = 1e-6;
        probe = q;
        for (int k = 0; k < n; ++k) {
            probe[k] = q[k] + h;
            const double plus = measure.value(m, data, probe);
            probe[k] = q[k] - h;
            const double minus = measure.value(m, data, probe);
            probe[k] = q[k];
            gradient[k] = (plus - minus) / (2.0 * h);
        }
        keep(gradient[0]);
    };

    if (!options.list) {
        std::printf("natmotion_bench: robot %s, %d dof, %d calls per entry after %d warm-up calls, %d configurations\n",
                    m.robot_name.c_str(), n, options.calls, options.warmup, configs);
        std::printf("%-40s %9s %9s %9s %10s %9s\n", "name", "p50 us", "p99 us", "p99.9 us", "max us", "mean us");
    }

    Runner bench(options);
    bench.run("timer_overhead", "empty call between the two steady_clock reads (floor of every figure)",
              [&](int i) { keep(static_cast<double>(i)); });

    // --- kinematics and dynamics -----------------------------------------------------------------
    bench.run("jacobian", "compute_kinematics: tool pose and 6 x n J (KDL ChainJntToJacSolver)",
              [&](int i) { compute_kinematics(m, data, q_of(i)); });
    // Reference solvers of the bench's own, so that the entries survive changes to Data.
    KDL::ChainJntToJacSolver kdl_jacobian_solver(m.chain);
    KDL::JntArray kdl_q(n);
    KDL::Jacobian kdl_jacobian(n);
    KDL::JntSpaceInertiaMatrix kdl_mass(n);
    bench.run("kdl_jnt_to_jac", "reference: KDL ChainJntToJacSolver::JntToJac alone", [&](int i) {
        kdl_q.data = q_of(i);
        kdl_jacobian_solver.JntToJac(kdl_q, kdl_jacobian);
    });
    bench.run("mass_matrix", "compute_mass_matrix: A(q) (KDL) + Cholesky + A^-1",
              [&](int i) { compute_mass_matrix(m, data, q_of(i)); });
    bench.run("kdl_jnt_to_mass", "reference: KDL ChainDynParam::JntToMass alone (data.dynamics_solver)", [&](int i) {
        kdl_q.data = q_of(i);
        data.dynamics_solver.JntToMass(kdl_q, kdl_mass);
    });
    bench.run("coriolis", "compute_coriolis: b(q, qd) (KDL ChainDynParam::JntToCoriolis)",
              [&](int i) { compute_coriolis(m, data, q_of(i), qd_of(i)); });
    bench.run("gravity", "compute_gravity: g(q) (KDL ChainDynParam::JntToGravity)",
              [&](int i) { compute_gravity(m, data, q_of(i)); });
    bench.run("bias_torque", "compute_bias_torque: b(q, qd) + g(q) in one KDL Newton-Euler pass",
              [&](int i) { compute_bias_torque(m, data, q_of(i), qd_of(i)); });
    bench.run(
        "jacobian_dot_qdot",
        "compute_jacobian_dot_qdot: dJ/dt qd of the tool point, after an untimed "
        "compute_kinematics at the same q",
        [&](int i) { compute_kinematics(m, data, q_of(i)); },
        [&](int i) { compute_jacobian_dot_qdot(m, data, qd_of(i)); });
    bench.run("lambda_v_inv",
              "Lambda_v^-1 = Jv A^-1 Jv^T end to end from the public API: compute_kinematics + "
              "compute_mass_matrix + one product",
              [&](int i) {
                  compute_kinematics(m, data, q_of(i));
                  compute_mass_matrix(m, data, q_of(i));
                  data.minv_jt.noalias() = data.mass_inverse * data.jacobian.transpose();
                  data.lambda_v_inv.noalias() = data.jacobian.topRows<3>() * data.minv_jt.leftCols<3>();
              });
    bench.run("operational_space",
              "compute_operational_space: J, A, A^-1, Lambda^-1 (v, w, 6x6), three spectral inverses, J_bar, N",
              [&](int i) { compute_operational_space(m, data, q_of(i)); });

    // --- derivatives -----------------------------------------------------------------------------
    bench.run("derivatives", "compute_derivatives: dA/dq_k and dJ/dq_k for all k",
              [&](int i) { compute_derivatives(m, data, q_of(i)); });
    bench.run(
        "operational_space_derivatives",
        "compute_operational_space_derivatives (linear + angular), after untimed operational space and "
        "derivatives at the same q",
        [&](int i) {
            compute_operational_space(m, data, q_of(i));
            compute_derivatives(m, data, q_of(i));
        },
        [&](int) { compute_operational_space_derivatives(data, true, true); });

    // --- measures --------------------------------------------------------------------------------
    for (std::size_t s = 0; s < singles.size(); ++s) {
        const Measure& measure = measures[s];
        bench.run("value_" + singles[s].key, "Measure::value, " + singles[s].what,
                  [&](int i) { keep(measure.value(m, data, q_of(i))); });
        bench.run("grad_" + singles[s].key + "_analytic", "Measure::value_and_gradient, " + singles[s].what,
                  [&](int i) { keep(measure.value_and_gradient(m, data, q_of(i), gradient)); });
    }
    const std::string combined_what =
        "0.5 c_mass/|c_mass(q0)| + 0.5 c_friction_force/|c_friction_force(q0)|, atan friction tau_max 1.5 Nm, "
        "beta 100 s/rad, s 5 cm/s";
    bench.run("value_combined", "Measure::value, " + combined_what,
              [&](int i) { keep(combined.value(m, data, q_of(i))); });
    bench.run("grad_combined_analytic", "Measure::value_and_gradient, " + combined_what,
              [&](int i) { keep(combined.value_and_gradient(m, data, q_of(i), gradient)); });
    bench.run("grad_c_mass_central_difference", "14 Measure::value calls (central difference, h 1e-6) of c_mass",
              [&](int i) { central_difference(measures[0], q_of(i)); });
    bench.run("grad_combined_central_difference",
              "14 Measure::value calls (central difference, h 1e-6) of the combined measure",
              [&](int i) { central_difference(combined, q_of(i)); });

    if (!options.json.empty() && !options.list) {
        if (!write_json(options.json, bench.results(), options, m)) {
            std::fprintf(stderr, "natmotion_bench: cannot write %s\n", options.json.c_str());
            return 1;
        }
        std::printf("wrote %s\n", options.json.c_str());
    }
    return 0;
}
