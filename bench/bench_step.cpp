// natmotion_bench_step: latency of the 1 ms real-time step (RealtimeStep::step, Fig. 7) on the KUKA
// LWR 4+, against a Dormand-Prince step of the arm's dynamics alone, and where the step's time goes.
//
// The step runs the default active strategy exactly as tests/cpp/test_step.cpp builds it: Measure
// 0.5 c_mass + 0.5 c_friction_force(5 cm/s) (AtanFriction defaults) normalised at q0, plus
// joint_limits(0.1, 1.0); SentisGains defaults; NullSpaceController::two_task; Simulation (DP5,
// 1 ms); RealtimeStep. Start q0 = (0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1); the measured tool pose
// circles 5 cm around the start pose at 0.2 Hz in the base x-y plane (orientation held), so the
// tool moves (peak 6.3 cm/s) and the posture keeps working. Each sample is one call between two
// std::chrono::steady_clock reads; warm-up iterations (same trajectory) come first. The entries of
// one group run interleaved (one call of each per iteration), so that all of them see the same
// machine conditions and their ratios hold even when the machine's speed drifts.
//
// Entries (figures in us per call), first group (--steps iterations):
//   step_active_zoh          RealtimeStep::step, GradientTiming::zero_order_hold (the default)
//   step_active_every_stage  the same with GradientTiming::every_stage (gradient at all 6 stages)
//   step_active_zoh_hold     the default step holding the start pose (compare: step_python)
//   step_dynamics_only       one 1 ms DP5 step of the unactuated arm's dynamics alone, from the state
//                            step_active_zoh starts from: per stage compute_mass_matrix +
//                            compute_bias_torque + a fixed-size 7x7 LLT solve, through Boost.Odeint
//                            explicit_generic_rk with the 6-stage DP5 tableau of cpp/src/simulation.cpp
//                            (not runge_kutta_dopri5), the system passed with std::ref
//   step_dynamics_only_kdl   the same with KDL's ChainDynParam::JntToMass instead of natmotion's
//                            CRBA (the "plain KDL" reference: 24 us median, 50 us p99)
// second group (--calls iterations): step_split_step (the default step again, the reference) and
// step_split_* (its parts, each timed alone at the state that step started from); see
// bench/README.md.
//
// Usage: natmotion_bench_step [--steps N] [--warmup N] [--calls N] [--cpu K] [--urdf PATH] [--json PATH]
//                             [--filter SUBSTRING]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <sched.h>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <boost/array.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include "natmotion/natmotion.hpp"

#include "bench_common.hpp"

using namespace natmotion;
namespace odeint = boost::numeric::odeint;

namespace {

using bench::json_escape;
using bench::keep;
using bench::percentile;

constexpr double kDt = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Goals (bench/README.md): default step p50 < 40 us, p99.9 < 80 us, p50 within 2x of
// step_dynamics_only; the paper's budget: worst case under 0.8 ms, taken as p99 < 800 us.
constexpr double kGoalP50 = 40.0;
constexpr double kGoalP999 = 80.0;
constexpr double kGoalRatio = 2.0;
constexpr double kBudgetP99 = 800.0;

struct Options {
    long steps = 100000;
    long warmup = 2000;
    long calls = 20000;
    int cpu = -1;
    std::string urdf = std::string(NATMOTION_SOURCE_DIR) + "/models/kuka_lwr4plus.urdf";
    std::string json;
    // Run only the entries whose name contains it (step_active_zoh always runs: the others start from its state).
    std::string filter;
};

struct Result {
    std::string name;
    std::string description;
    long calls = 0;
    double p50 = kNaN, p99 = kNaN, p999 = kNaN, max = kNaN, mean = kNaN;
    bool derived = false;     // p50 / mean from other entries (no per-call samples of its own)
    double per_step = 0.0;    // split entries: how many times the part runs in one step
    double share = kNaN;      // split entries: per_step * p50 / p50 of step_split_step, in %
    long rejected = -1;       // step entries: steps that did not return StepStatus::ok
};

void summarize(std::vector<double>& samples, Result& r) {
    double sum = 0.0;
    for (double s : samples) sum += s;
    r.calls = static_cast<long>(samples.size());
    r.mean = sum / static_cast<double>(samples.size());
    std::sort(samples.begin(), samples.end());
    r.p50 = percentile(samples, 0.50);
    r.p99 = percentile(samples, 0.99);
    r.p999 = percentile(samples, 0.999);
    r.max = samples.back();
}

using Clock = std::chrono::steady_clock;

//! One timed entry of an interleaved run: setup and after run untimed around each timed call.
struct Part {
    std::string name, description;
    std::function<void()> setup, call, after;
    std::vector<double> samples;
};

void add_part(std::vector<Part>& parts, std::string name, std::string description, std::function<void()> setup,
              std::function<void()> call, std::function<void()> after = [] {}) {
    parts.push_back({std::move(name), std::move(description), std::move(setup), std::move(call), std::move(after), {}});
}

//! Runs every part once per iteration, in order, for `warmup` untimed then `calls` timed iterations;
//! next() runs after each iteration (it advances the trajectory). Interleaving gives every part the same
//! machine conditions: on a shared 2-CPU virtual machine the speed drifts by 20 % over seconds.
std::vector<Result> run_interleaved(std::vector<Part>& parts, long warmup, long calls, const std::function<void()>& next) {
    for (auto& p : parts) p.samples.assign(static_cast<std::size_t>(calls), 0.0);
    for (long i = -warmup; i < calls; ++i) {
        for (auto& p : parts) {
            p.setup();
            asm volatile("" ::: "memory");
            const auto start = Clock::now();
            asm volatile("" ::: "memory");
            p.call();
            asm volatile("" ::: "memory");
            const auto stop = Clock::now();
            asm volatile("" ::: "memory");
            if (i >= 0) p.samples[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::micro>(stop - start).count();
            p.after();
        }
        next();
    }
    std::vector<Result> results;
    for (auto& p : parts) {
        Result r;
        r.name = p.name;
        r.description = p.description;
        summarize(p.samples, r);
        results.push_back(r);
    }
    return results;
}

// --- the rig of tests/cpp/test_step.cpp ------------------------------------------------------------

struct Rig {
    std::shared_ptr<ActiveStrategy> strategy;
    std::shared_ptr<NullSpaceController> controller;
    std::shared_ptr<Simulation> simulation;
    std::unique_ptr<RealtimeStep> step;
};

Rig make_rig(const std::shared_ptr<const RobotModel>& model, const Eigen::VectorXd& q0, GradientTiming timing) {
    Rig rig;
    Data data(model);
    Measure measure(*model,
                    {MeasureTerm::mass(0.5), MeasureTerm::friction_force(0.05, 0.5), MeasureTerm::joint_limits(0.1, 1.0)},
                    std::make_shared<AtanFriction>(model->dof()));
    measure.normalize_at(*model, data, q0);
    rig.strategy = std::make_shared<ActiveStrategy>(model, measure, SentisGains{}, timing);
    rig.controller = NullSpaceController::two_task(model, rig.strategy);
    rig.simulation = std::make_shared<Simulation>(model, rig.controller);
    rig.step = std::make_unique<RealtimeStep>(rig.simulation);
    rig.step->reset(q0);
    return rig;
}

//! The measured tool pose of step k: a 5 cm circle at 0.2 Hz around the start pose (as natmotion_realtime_loop).
struct Trajectory {
    KDL::Frame home;
    Eigen::Vector4d quaternion;  // w, x, y, z (held)

    KDL::Rotation rotation;      // the rotation RealtimeStep rebuilds from the quaternion

    explicit Trajectory(const KDL::Frame& h) : home(h) {
        double x, y, z, w;
        home.M.GetQuaternion(x, y, z, w);
        quaternion << w, x, y, z;
        const Eigen::Vector4d u = quaternion / quaternion.norm();
        rotation = KDL::Rotation::Quaternion(u[1], u[2], u[3], u[0]);
    }
    Eigen::Vector3d position(long k) const {
        const double phase = 2.0 * M_PI * 0.2 * kDt * static_cast<double>(k);
        return {home.p.x() + 0.05 * (std::cos(phase) - 1.0), home.p.y() + 0.05 * std::sin(phase), home.p.z()};
    }
    KDL::Frame frame(long k) const {
        const Eigen::Vector3d p = position(k);
        return KDL::Frame(rotation, KDL::Vector(p[0], p[1], p[2]));
    }
};

// --- the dynamics alone ----------------------------------------------------------------------------

//! The 6-stage Dormand-Prince 5 tableau of cpp/src/simulation.cpp (fifth-order weights, b7 = 0).
using Dp5 = odeint::explicit_generic_rk<6, 5, Eigen::VectorXd, double, Eigen::VectorXd, double,
                                        odeint::vector_space_algebra>;
Dp5 make_dp5() {
    const boost::array<double, 1> a1 = {{1.0 / 5.0}};
    const boost::array<double, 2> a2 = {{3.0 / 40.0, 9.0 / 40.0}};
    const boost::array<double, 3> a3 = {{44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0}};
    const boost::array<double, 4> a4 = {{19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0}};
    const boost::array<double, 5> a5 = {{9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0}};
    const boost::array<double, 6> b = {{35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}};
    const boost::array<double, 6> c = {{0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0}};
    const Dp5::coef_a_type a = boost::fusion::make_vector(a1, a2, a3, a4, a5);
    return Dp5(a, b, c);
}

//! dx/dt = [qd; A^-1 (0 - b - g)] of the unactuated, frictionless arm: A (natmotion CRBA, or KDL's
//! JntToMass), b + g in one Newton-Euler pass, a fixed-size LLT solve (N = 7; Dynamic for other arms).
template <int N>
class ArmDynamics {
public:
    using Matrix = Eigen::Matrix<double, N, N>;
    using Vector = Eigen::Matrix<double, N, 1>;

    ArmDynamics(std::shared_ptr<const RobotModel> model, bool kdl_mass)
        : model_(model), data_(model), n_(model->dof()), kdl_mass_(kdl_mass), a_(n_, n_), llt_(n_), rhs_(n_),
          kdl_q_(n_), kdl_a_(n_) {}

    void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dxdt, double) noexcept {
        const auto q = x.head(n_);
        const auto qd = x.tail(n_);
        if (kdl_mass_) {
            kdl_q_.data = q;
            data_.dynamics_solver.JntToMass(kdl_q_, kdl_a_);
            a_ = kdl_a_.data;
        } else {
            compute_mass_matrix(*model_, data_, q);
            a_ = data_.mass_matrix;
        }
        compute_bias_torque(*model_, data_, q, qd);
        llt_.compute(a_);
        rhs_ = -data_.bias_torque;
        llt_.solveInPlace(rhs_);
        dxdt.head(n_) = qd;
        dxdt.tail(n_) = rhs_;
    }

private:
    std::shared_ptr<const RobotModel> model_;
    Data data_;
    int n_;
    bool kdl_mass_;
    Matrix a_;
    Eigen::LLT<Matrix> llt_;
    Vector rhs_;
    KDL::JntArray kdl_q_;
    KDL::JntSpaceInertiaMatrix kdl_a_;
};

//! A system that does nothing (out of line, like Simulation::operator()): the stepper's own cost.
struct TrivialSystem {
    __attribute__((noinline)) void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dxdt, double) noexcept {
        dxdt.setZero();
        keep(x[0]);
    }
};

// --- a replica of the parts of RealtimeStep::step around the simulation (cpp/src/step.cpp) ---------

struct StepReplica {
    StepReplica(std::shared_ptr<const RobotModel> m) : model(m), data(m), lambda(6, kFullSingularThreshold), n(m->dof()) {
        j_bar = Eigen::MatrixXd::Zero(n, 6);
        correction = Eigen::VectorXd::Zero(n);
    }
    //! RealtimeStep::tool_task_space: J and J_bar = A^-1 J^T Lambda at q.
    void tool_task_space(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
        compute_kinematics(*model, data, q);
        compute_mass_matrix(*model, data, q);
        data.minv_jt.noalias() = data.mass_inverse.lazyProduct(data.jacobian.transpose());
        data.lambda_inv.noalias() = data.jacobian.lazyProduct(data.minv_jt);
        lambda.compute(data.lambda_inv);
        j_bar.noalias() = data.minv_jt.lazyProduct(lambda.inverse());
    }
    //! The pose check at the head of each projection iteration: kinematics and the 6-D pose error.
    double pose_check(const Eigen::Ref<const Eigen::VectorXd>& q, const KDL::Frame& pose) noexcept {
        compute_kinematics(*model, data, q);
        error = pose_error(data.tool_pose, pose);
        return std::max(error.head<3>().norm(), error.tail<3>().norm());
    }
    //! The velocity setting before the integration: qd += J_bar (xd_EE - J qd).
    void set_velocity(Eigen::VectorXd& state, const Eigen::Matrix<double, 6, 1>& twist) noexcept {
        tool_task_space(state.head(n));
        error = twist - data.jacobian * state.tail(n);
        state.tail(n).noalias() += j_bar * error;
    }
    //! RealtimeStep::project with the default StepOptions; returns the Newton steps taken.
    int project(Eigen::VectorXd& state, const KDL::Frame& pose) noexcept {
        const StepOptions options;
        for (int iteration = 0;; ++iteration) {
            if (pose_check(state.head(n), pose) < options.projection_tolerance) return iteration;
            if (iteration == options.projection_iterations) return iteration;
            tool_task_space(state.head(n));
            correction.noalias() = j_bar * error;
            state.head(n) += correction;
        }
    }

    std::shared_ptr<const RobotModel> model;
    Data data;
    DampedInverse lambda;
    int n;
    Eigen::MatrixXd j_bar;
    Eigen::VectorXd correction;
    Eigen::Matrix<double, 6, 1> error;
};

// --- output ---------------------------------------------------------------------------------------

std::string json_number(double x) {
    if (!std::isfinite(x)) return "null";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.4f", x);
    return buffer;
}

bool write_json(const std::string& path, const std::vector<Result>& results, const RobotModel& model) {
    std::ofstream out(path);
    if (!out) return false;
    out << "{\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const Result& r = results[i];
        out << "  \"" << json_escape(r.name) << "\": {\"p50_us\": " << json_number(r.p50)
            << ", \"p99_us\": " << json_number(r.p99) << ", \"p999_us\": " << json_number(r.p999)
            << ", \"max_us\": " << json_number(r.max) << ", \"mean_us\": " << json_number(r.mean)
            << ", \"calls\": " << r.calls << ", \"robot\": \"" << json_escape(model.robot_name) << "\"";
        if (r.derived) out << ", \"derived\": true";
        if (r.per_step > 0.0) out << ", \"per_step\": " << json_number(r.per_step);
        if (std::isfinite(r.share)) out << ", \"share_pct\": " << json_number(r.share);
        if (r.rejected >= 0) out << ", \"rejected\": " << r.rejected;
        out << ", \"description\": \"" << json_escape(r.description) << "\"}" << (i + 1 < results.size() ? "," : "")
            << "\n";
    }
    out << "}\n";
    return static_cast<bool>(out);
}

void print_row(const Result& r) {
    auto cell = [](double x) {
        char buffer[32];
        if (std::isfinite(x)) std::snprintf(buffer, sizeof buffer, "%10.2f", x);
        else std::snprintf(buffer, sizeof buffer, "%10s", "-");
        return std::string(buffer);
    };
    std::printf("%-34s%s%s%s%s%s\n", r.name.c_str(), cell(r.p50).c_str(), cell(r.p99).c_str(), cell(r.p999).c_str(),
                cell(r.max).c_str(), cell(r.mean).c_str());
    std::fflush(stdout);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "natmotion_bench_step: %s needs a value\n", arg.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (arg == "--steps") o.steps = bench::parse_long("natmotion_bench_step", "--steps", value());
        else if (arg == "--warmup") o.warmup = bench::parse_long("natmotion_bench_step", "--warmup", value());
        else if (arg == "--calls") o.calls = bench::parse_long("natmotion_bench_step", "--calls", value());
        else if (arg == "--cpu") o.cpu = static_cast<int>(bench::parse_long("natmotion_bench_step", "--cpu", value()));
        else if (arg == "--urdf") o.urdf = value();
        else if (arg == "--json") o.json = value();
        else if (arg == "--filter") o.filter = value();
        else if (arg == "-h" || arg == "--help") {
            std::printf(
                "usage: natmotion_bench_step [--steps N] [--warmup N] [--calls N] [--cpu K] [--urdf PATH] [--json PATH]\n"
                "                            [--filter SUBSTRING]\n"
                "Latency of RealtimeStep::step (default active strategy, tool circling 5 cm at 0.2 Hz from\n"
                "q0 = 0.3,-0.6,0.2,1.2,-0.4,0.8,0.1) and of a DP5 step of the dynamics alone, p50/p99/p99.9/max\n"
                "in us over --steps steps (default 100000) after --warmup steps (default 2000); then the cost\n"
                "split of the default step: the step and each of its parts timed --calls times (default 20000),\n"
                "interleaved, the parts at the state the step started from. --cpu K pins the process to one\n"
                "core. --filter runs only the entries whose name contains SUBSTRING (step_active_zoh always runs).\n");
            std::exit(0);
        } else {
            std::fprintf(stderr, "natmotion_bench_step: unknown argument '%s' (try --help)\n", arg.c_str());
            std::exit(2);
        }
    }
    if (o.steps < 1 || o.warmup < 0 || o.calls < 1) {
        std::fprintf(stderr, "natmotion_bench_step: --steps and --calls must be >= 1, --warmup >= 0\n");
        std::exit(2);
    }
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    bench::pin_to_cpu("natmotion_bench_step", options.cpu);
    const std::shared_ptr<const RobotModel> model = bench::load_model("natmotion_bench_step", options.urdf);
    if (!model) return 1;
    const RobotModel& m = *model;
    const int n = m.dof();
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
    const double start[] = {0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1};
    for (int i = 0; i < n && i < 7; ++i) q0[i] = std::clamp(start[i], m.lower_limits[i], m.upper_limits[i]);
    Data data(model);
    compute_kinematics(m, data, q0);
    const Trajectory trajectory(data.tool_pose);

    const long steps = options.steps;
    const long calls = options.calls;
    std::vector<Result> results;
    std::printf("natmotion_bench_step: robot %s, %d dof, %ld steps per entry after %ld warm-up steps, "
                "split parts %ld calls each\n",
                m.robot_name.c_str(), n, steps, options.warmup, calls);
    std::printf("%-34s%10s%10s%10s%10s%10s\n", "name", "p50 us", "p99 us", "p99.9 us", "max us", "mean us");

    auto wanted = [&](const std::string& name) {
        return options.filter.empty() || name.find(options.filter) != std::string::npos;
    };

    // --- the real-time step and the dynamics alone, interleaved ---------------------------------------
    const std::string rig_what =
        "RealtimeStep::step, active strategy 0.5 c_mass + 0.5 c_friction_force normalised at q0 + joint_limits(0.1), "
        "SentisGains defaults, two_task controller, DP5 1 ms; tool circling 5 cm at 0.2 Hz";
    const std::string dynamics_what =
        "one 1 ms DP5 step (odeint explicit_generic_rk, 6-stage tableau of simulation.cpp, std::ref system) of the "
        "unactuated arm alone from the default step's state, per stage ";
    const std::string solve_what = n == 7 ? " + 7x7 LLT solve" : " + LLT solve";
    Rig zoh = make_rig(model, q0, GradientTiming::zero_order_hold);
    Rig every = make_rig(model, q0, GradientTiming::every_stage);
    Rig hold = make_rig(model, q0, GradientTiming::zero_order_hold);
    const Eigen::Vector3d hold_position = trajectory.position(0);
    std::unique_ptr<ArmDynamics<7>> crba7, kdl7;
    std::unique_ptr<ArmDynamics<Eigen::Dynamic>> crba, kdl;
    if (n == 7) {
        crba7 = std::make_unique<ArmDynamics<7>>(model, false);
        kdl7 = std::make_unique<ArmDynamics<7>>(model, true);
    } else {
        crba = std::make_unique<ArmDynamics<Eigen::Dynamic>>(model, false);
        kdl = std::make_unique<ArmDynamics<Eigen::Dynamic>>(model, true);
    }
    Dp5 dynamics_stepper = make_dp5(), kdl_stepper = make_dp5();
    Eigen::VectorXd zoh_start = zoh.simulation->state(), x_dynamics = zoh_start, x_kdl = zoh_start;
    dynamics_stepper.adjust_size(x_dynamics);
    kdl_stepper.adjust_size(x_kdl);
    long k = 0;  // trajectory index of this iteration's step
    long rejected_zoh = 0, rejected_every = 0, rejected_hold = 0;
    {
        std::vector<Part> parts;
        add_part(
            parts, "step_active_zoh", rig_what + ", gradient zero-order hold (default)",
            [&] { zoh_start = zoh.simulation->state(); },
            [&] {
                if (zoh.step->step(trajectory.position(k), trajectory.quaternion) != StepStatus::ok) ++rejected_zoh;
            });
        if (wanted("step_active_every_stage")) {
            add_part(parts, "step_active_every_stage", rig_what + ", gradient at every stage", [] {}, [&] {
                if (every.step->step(trajectory.position(k), trajectory.quaternion) != StepStatus::ok) ++rejected_every;
            });
        }
        if (wanted("step_active_zoh_hold")) {
            add_part(parts, "step_active_zoh_hold",
                     "the default step (zero-order hold) holding the start pose instead of circling (as "
                     "test_bench_step_python.py's step_python does)",
                     [] {}, [&] {
                         if (hold.step->step(hold_position, trajectory.quaternion) != StepStatus::ok) ++rejected_hold;
                     });
        }
        auto dynamics_part = [&](const std::string& name, const std::string& what, Dp5& stepper, Eigen::VectorXd& x,
                                 auto* system) {
            if (!wanted(name) || system == nullptr) return;
            add_part(
                parts, name, dynamics_what + what + solve_what, [&x, &zoh_start] { x = zoh_start; },
                [&stepper, &x, system] { stepper.do_step(std::ref(*system), x, 0.0, kDt); }, [&x] { keep(x[0]); });
        };
        const std::string crba_what = "compute_mass_matrix + compute_bias_torque";
        const std::string kdl_what = "KDL JntToMass + compute_bias_torque";
        if (n == 7) {
            dynamics_part("step_dynamics_only", crba_what, dynamics_stepper, x_dynamics, crba7.get());
            dynamics_part("step_dynamics_only_kdl", kdl_what, kdl_stepper, x_kdl, kdl7.get());
        } else {
            dynamics_part("step_dynamics_only", crba_what, dynamics_stepper, x_dynamics, crba.get());
            dynamics_part("step_dynamics_only_kdl", kdl_what, kdl_stepper, x_kdl, kdl.get());
        }
        for (Result& r : run_interleaved(parts, options.warmup, steps, [&] { ++k; })) {
            if (r.name == "step_active_zoh") r.rejected = rejected_zoh;
            if (r.name == "step_active_every_stage") r.rejected = rejected_every;
            if (r.name == "step_active_zoh_hold") r.rejected = rejected_hold;
            print_row(r);
            results.push_back(r);
        }
    }
    if (rejected_zoh + rejected_every + rejected_hold > 0) {
        std::fprintf(stderr, "natmotion_bench_step: steps rejected: %ld (zoh), %ld (every stage), %ld (hold)\n",
                     rejected_zoh, rejected_every, rejected_hold);
    }
    const Result step_zoh = results[0];
    Result dynamics_only;
    for (const Result& r : results) {
        if (r.name == "step_dynamics_only") dynamics_only = r;
    }

    // --- the cost split of the default step -----------------------------------------------------------
    // Interleaved: sample i times one step of a fresh default rig (step_split_step, the reference of the
    // shares) and then each part once at the state that step started from, so that every part sees the
    // same machine conditions (on a shared 2-CPU machine the speed drifts by 20 % over seconds).
    if (wanted("step_split_")) {
        std::printf("-- cost split of the default step: its parts timed alone, interleaved with the step\n");
        Rig split_rig = make_rig(model, q0, GradientTiming::zero_order_hold);
        Simulation& simulation = *zoh.simulation;  // idle now: the parts run on the zoh rig's objects
        NullSpaceController& controller = *zoh.controller;
        StepReplica replica(model);
        TrivialSystem trivial;
        Dp5 stepper = make_dp5();
        Eigen::VectorXd x(2 * n), dxdt(2 * n), q(n), qd(n), start_state(2 * n);
        stepper.adjust_size(x);
        long j = 0;  // trajectory index of the split rig's next step
        long rejected = 0, projection_steps = 0, replica_mismatch = 0;
        std::vector<Part> parts;
        auto part = [&](std::string name, std::string description, std::function<void()> setup,
                        std::function<void()> call, std::function<void()> after = [] {}) {
            add_part(parts, std::move(name), std::move(description), std::move(setup), std::move(call), std::move(after));
        };
        auto load_state = [&] {
            q = start_state.head(n);
            qd = start_state.tail(n);
        };
        part(
            "step_split_step", "RealtimeStep::step of the default rig, timed in the split's interleaved loop "
            "(the reference of the shares)",
            [&] { start_state = split_rig.simulation->state(); },
            [&] {
                if (split_rig.step->step(trajectory.position(j), trajectory.quaternion) != StepStatus::ok) ++rejected;
            });
        // Simulation::step from the state RealtimeStep hands it (the start state with the velocity setting
        // applied); afterwards the projection is replayed (untimed) to count its Newton steps and to check
        // the replica against the real step.
        part(
            "step_split_simulation_step",
            "Simulation::step: ActiveStrategy::begin_step (ZOH gradient) + 6 right-hand sides + the DP5 stepper",
            [&] {
                simulation.state() = start_state;
                const Eigen::Matrix<double, 6, 1> twist =
                    pose_error(trajectory.frame(j - 1), trajectory.frame(j)) / kDt;
                replica.set_velocity(simulation.state(), twist);
            },
            [&] { simulation.step(); },
            [&] {
                projection_steps += replica.project(simulation.state(), trajectory.frame(j));
                if ((simulation.state() - split_rig.simulation->state()).cwiseAbs().maxCoeff() > 1e-9) {
                    ++replica_mismatch;
                }
            });
        part("step_split_measure_gradient",
             "ActiveStrategy::begin_step, zero-order hold: Measure::value_and_gradient of the 3-term measure at q",
             load_state, [&] { zoh.strategy->begin_step(q, qd); });
        part("step_split_rhs", "Simulation::operator(): one right-hand side (controller compute + torque + A^-1 torque)",
             [&] { x = start_state; }, [&] { simulation(x, dxdt, 0.0); }, [&] { keep(dxdt[n]); });
        part("step_split_controller_compute",
             "NullSpaceController::compute at (q, qd): the controller's dynamics + the two-task recursion", load_state,
             [&] { controller.compute(data, q, qd); }, [&] { keep(controller.torque()[0]); });
        part("step_split_controller_dynamics",
             "the controller's dynamics per stage: compute_kinematics + compute_mass_matrix + compute_bias_torque + "
             "compute_jacobian_dot_qdot",
             load_state,
             [&] {
                 compute_kinematics(m, data, q);
                 compute_mass_matrix(m, data, q);
                 compute_bias_torque(m, data, q, qd);
                 compute_jacobian_dot_qdot(m, data, qd);
             },
             [&] { keep(data.bias_torque[0] + data.jdot_qdot[0]); });
        part("step_split_odeint_overhead",
             "the DP5 explicit_generic_rk do_step with a system that does nothing (14 states)", [&] { x = start_state; },
             [&] { stepper.do_step(std::ref(trivial), x, 0.0, kDt); }, [&] { keep(x[0]); });
        part("step_split_tool_task_space",
             "RealtimeStep's tool_task_space (replica): compute_kinematics + compute_mass_matrix + J A^-1 J^T + 6x6 "
             "DampedInverse + J_bar",
             load_state, [&] { replica.tool_task_space(q); }, [&] { keep(replica.j_bar(0, 0)); });
        part("step_split_pose_check", "one projection pose check (replica): compute_kinematics + pose_error",
             load_state, [&] { keep(replica.pose_check(q, trajectory.frame(j))); });

        const long warmup = std::min(options.warmup, 2000L);
        std::vector<Result> timed = run_interleaved(parts, warmup, calls, [&] { ++j; });
        Result& step_ref = timed[0];
        Result& simulation_step = timed[1];
        Result& gradient = timed[2];
        Result& rhs = timed[3];
        Result& compute = timed[4];
        Result& dynamics = timed[5];
        Result& odeint_overhead = timed[6];
        Result& task_space = timed[7];
        Result& pose_check = timed[8];
        step_ref.rejected = rejected;
        const long replayed = calls + warmup;
        const double newton_steps = static_cast<double>(projection_steps) / static_cast<double>(replayed);

        auto derived = [](const std::string& name, const std::string& description, double p50, double mean) {
            Result r;
            r.name = name;
            r.description = description;
            r.derived = true;
            r.p50 = p50;
            r.mean = mean;
            return r;
        };
        // rhs - compute (torque, J^T w, A^-1 torque: about 700 instructions, 0.1 us, by callgrind) is below the
        // noise of two separate timings, so the recursion is taken as rhs - dynamics and includes it.
        Result recursion = derived("step_split_controller_recursion",
                                   "derived: rhs - controller_dynamics, per stage: the two-task recursion (J_bar, "
                                   "Lambda, N, task forces) and the right-hand side's torque and A^-1 torque",
                                   rhs.p50 - dynamics.p50, rhs.mean - dynamics.mean);
        // RealtimeStep around the simulation: the velocity setting (tool_task_space + two products) and the
        // projection (newton_steps x (pose check + tool_task_space) + the final pose check).
        Result realtime = derived("step_split_realtime_projection",
                                  "derived: RealtimeStep around Simulation::step: velocity setting + projection, "
                                  "(1 + Newton steps) x (tool_task_space + pose_check)",
                                  (1.0 + newton_steps) * (task_space.p50 + pose_check.p50),
                                  (1.0 + newton_steps) * (task_space.mean + pose_check.mean));
        step_ref.per_step = 1.0;
        simulation_step.per_step = 1.0;
        gradient.per_step = 1.0;
        rhs.per_step = 6.0;
        compute.per_step = 6.0;
        dynamics.per_step = 6.0;
        recursion.per_step = 6.0;
        odeint_overhead.per_step = 1.0;
        task_space.per_step = 1.0 + newton_steps;
        pose_check.per_step = 1.0 + newton_steps;
        realtime.per_step = 1.0;
        double attributed = 0.0, attributed_mean = 0.0;
        for (const Result* r : {&gradient, &dynamics, &recursion, &odeint_overhead, &realtime}) {
            attributed += r->per_step * r->p50;
            attributed_mean += r->per_step * r->mean;
        }
        Result rest = derived("step_split_unattributed",
                              "derived: step_split_step - the parts (state copies, input and limit checks, cache "
                              "misses between the parts; negative: the parts cost more alone than inside the step)",
                              step_ref.p50 - attributed, step_ref.mean - attributed_mean);
        rest.per_step = 1.0;
        std::vector<Result> split = timed;
        split.insert(split.begin() + 6, recursion);
        split.push_back(realtime);
        split.push_back(rest);
        for (Result& r : split) {
            r.share = 100.0 * r.per_step * r.p50 / step_ref.p50;
            print_row(r);
            results.push_back(r);
        }
        if (rejected > 0) std::fprintf(stderr, "natmotion_bench_step: split rig: %ld steps rejected\n", rejected);

        std::printf("\ncost split of the default step (step_split_step p50 %.2f us; part p50 x calls per step):\n",
                    step_ref.p50);
        std::printf("  %-58s%8s%10s%8s\n", "part", "x/step", "us/step", "%");
        auto split_row = [&](const char* label, const Result& r) {
            std::printf("  %-58s%8.2f%10.2f%7.1f%%\n", label, r.per_step, r.per_step * r.p50,
                        100.0 * r.per_step * r.p50 / step_ref.p50);
        };
        split_row("measure gradient (ActiveStrategy::begin_step, ZOH)", gradient);
        split_row("controller dynamics (kinematics, A, b + g, dJ/dt qd)", dynamics);
        split_row("controller recursion + rhs glue (rhs - dynamics)", recursion);
        split_row("odeint DP5 stepper alone", odeint_overhead);
        split_row("RealtimeStep velocity setting + projection", realtime);
        split_row("unattributed (step - the parts)", rest);
        std::printf("  projection: %.2f Newton steps per step on average (the replica agrees with the real step on "
                    "%ld of %ld steps)\n",
                    newton_steps, replayed - replica_mismatch, replayed);
        std::printf("  check: Simulation::step %.2f us vs gradient + 6 rhs + stepper %.2f us; "
                    "step - Simulation::step = %.2f us (RealtimeStep's own part)\n",
                    simulation_step.p50, gradient.p50 + 6.0 * rhs.p50 + odeint_overhead.p50,
                    step_ref.p50 - simulation_step.p50);
    }  // the split

    const double ratio = step_zoh.p50 / dynamics_only.p50;
    auto verdict = [](bool ok) { return ok ? "met" : "MISSED"; };
    std::printf("\ngoals for step_active_zoh:\n");
    std::printf("  p50 %.2f us < %g us: %s\n", step_zoh.p50, kGoalP50, verdict(step_zoh.p50 < kGoalP50));
    std::printf("  p99.9 %.2f us < %g us: %s\n", step_zoh.p999, kGoalP999, verdict(step_zoh.p999 < kGoalP999));
    if (std::isfinite(ratio)) {
        std::printf("  p50 / step_dynamics_only p50 = %.2f / %.2f = x%.2f < x%g: %s\n", step_zoh.p50, dynamics_only.p50,
                    ratio, kGoalRatio, verdict(ratio < kGoalRatio));
    }
    std::printf("  paper budget: p99 %.2f us < %g us: %s\n", step_zoh.p99, kBudgetP99, verdict(step_zoh.p99 < kBudgetP99));

    if (!options.json.empty()) {
        if (!write_json(options.json, results, m)) {
            std::fprintf(stderr, "natmotion_bench_step: cannot write %s\n", options.json.c_str());
            return 1;
        }
        std::printf("wrote %s\n", options.json.c_str());
    }
    return 0;
}
