// Measure::value_and_gradient (reverse mode: the terms' adjoints pulled back once through J_bar,
// Lambda^-1 and A^-1 J^T) against a forward-mode contraction of compute_operational_space_derivatives
// (d Lambda_b^-1/dq_k and d J_bar_b/dq_k for every k), term by term, written here.
#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

using MatrixN3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;

//! d det(M) along dM by multilinearity in the columns (exact, no inverse or adjugate).
double determinant_derivative(const Eigen::Matrix3d& m, const Eigen::Matrix3d& dm) {
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) {
        Eigen::Matrix3d r = m;
        r.col(c) = dm.col(c);
        sum += r.determinant();
    }
    return sum;
}

//! Forward mode: d value_t/dq of one term (unweighted). d holds compute_operational_space,
//! compute_derivatives and compute_operational_space_derivatives at q.
Eigen::VectorXd forward_gradient(const RobotModel& model, const Data& d, const MeasureTerm& term,
                                 const FrictionModel& friction, const Eigen::VectorXd& q) {
    const int n = model.dof();
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    const MeasureKindTraits& kind = traits(term.kind);
    const bool linear = kind.block == MeasureBlock::linear;
    const Eigen::Matrix3d& lambda_inv = linear ? d.lambda_v_inv : d.lambda_w_inv;
    const std::vector<Eigen::Matrix3d>& dlambda_inv = linear ? d.dlambda_v_inv_dq : d.dlambda_w_inv_dq;
    const MatrixN3& j_bar = linear ? d.jv_bar : d.jw_bar;
    const std::vector<MatrixN3>& dj_bar = linear ? d.djv_bar_dq : d.djw_bar_dq;
    switch (kind.form) {
        case MeasureForm::determinant:
            for (int k = 0; k < n; ++k) g[k] = -determinant_derivative(lambda_inv, dlambda_inv[k]);
            break;
        case MeasureForm::directional: {
            const Eigen::Vector3d& u = term.direction;
            const double m_inv = std::max(u.dot(lambda_inv * u), 1e-12);
            for (int k = 0; k < n; ++k) {
                const double dm_inv = u.dot(dlambda_inv[k] * u);
                g[k] = term.exponent > 0 ? dm_inv : -dm_inv / (m_inv * m_inv);
            }
            break;
        }
        case MeasureForm::friction:
        case MeasureForm::directional_friction: {
            const int count = kind.form == MeasureForm::friction ? 3 : 1;
            for (int a = 0; a < count; ++a) {
                const Eigen::Vector3d u = count == 1 ? term.direction : Eigen::Vector3d::Unit(a);
                const Eigen::VectorXd qd = term.speed * (j_bar * u);
                Eigen::VectorXd tau(n), slope(n);
                for (int i = 0; i < n; ++i) {
                    tau[i] = friction.torque(i, qd[i]);
                    slope[i] = friction.slope(i, qd[i]);
                }
                const Eigen::Vector3d force = j_bar.transpose() * tau;
                for (int k = 0; k < n; ++k) {
                    const Eigen::VectorXd dqd = term.speed * (dj_bar[k] * u);
                    const Eigen::Vector3d dforce =
                        dj_bar[k].transpose() * tau + j_bar.transpose() * slope.cwiseProduct(dqd);
                    g[k] += 2.0 * force.dot(dforce);
                }
            }
            break;
        }
        case MeasureForm::joint_limits:
            // sum over the margins of ((m - d)/m)^3, d the distance to the limit: 3 r^2/m per unit of depth.
            for (int i = 0; i < n; ++i) {
                const double width = term.margin * (model.upper_limits[i] - model.lower_limits[i]);
                const double below = (width - (q[i] - model.lower_limits[i])) / width;
                const double above = (width - (model.upper_limits[i] - q[i])) / width;
                if (below > 0.0) g[i] -= 3.0 * below * below / width;
                if (above > 0.0) g[i] += 3.0 * above * above / width;
            }
            break;
    }
    return g;
}

//! Forward mode for the whole measure: sum_t weight_t / scale_t * d value_t/dq.
Eigen::VectorXd forward_gradient(const RobotModel& model, Data& d, const Measure& measure, const Eigen::VectorXd& q) {
    compute_operational_space(model, d, q);
    compute_derivatives(model, d, q);
    compute_operational_space_derivatives(d, true, true);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(model.dof());
    for (const MeasureTerm& term : measure.terms()) {
        g += term.weight / term.scale * forward_gradient(model, d, term, *measure.friction(), q);
    }
    return g;
}

//! Configurations: uniform within the limits, then stretched-arm poses (q2 = q4 = q6 = 0, q4 also
//! slightly bent) where Lambda_v is damped. Counts the damped ones in *damped.
std::vector<Eigen::VectorXd> configurations(const RobotModel& model, Data& data, std::mt19937& rng, int random,
                                            int* damped) {
    std::vector<Eigen::VectorXd> qs;
    for (int i = 0; i < random; ++i) qs.push_back(fixtures::random_configuration(model, rng, 0.0));
    for (double bend : {0.0, 1e-6, 1e-4, 1e-3, 1e-2, -3e-2}) {
        Eigen::VectorXd q = fixtures::random_configuration(model, rng, 0.0);
        q[1] = 0.0;
        q[3] = bend;
        q[5] = 0.0;
        qs.push_back(q);
    }
    *damped = 0;
    for (const Eigen::VectorXd& q : qs) {
        compute_operational_space(model, data, q);
        *damped += data.lambda_v.damped() ? 1 : 0;
    }
    return qs;
}

//! |g - g_ref| / max(1, |g_ref|), worst over the configurations.
double worst_difference(const RobotModel& model, Data& data, Data& reference, const Measure& measure,
                        const std::vector<Eigen::VectorXd>& qs) {
    double worst = 0.0;
    Eigen::VectorXd g(model.dof());
    for (const Eigen::VectorXd& q : qs) {
        measure.value_and_gradient(model, data, q, g);
        const Eigen::VectorXd g_ref = forward_gradient(model, reference, measure, q);
        const double difference = (g - g_ref).norm() / std::max(1.0, g_ref.norm());
        worst = std::max(worst, std::isfinite(difference) ? difference : INFINITY);
    }
    return worst;
}

void check_every_kind_alone_and_combined(const std::shared_ptr<const RobotModel>& model, unsigned seed,
                                         int least_damped) {
    Data data(model), reference(model);
    auto friction = std::make_shared<AtanFriction>(model->dof(), 1.5, 100.0);
    std::mt19937 rng(seed);
    int damped = 0;
    const std::vector<Eigen::VectorXd> qs = configurations(*model, data, rng, 200, &damped);
    std::printf("  %zu configurations, Lambda_v damped at %d\n", qs.size(), damped);
    CHECK(damped >= least_damped);
    const std::vector<MeasureTerm> terms = fixtures::every_kind();
    CHECK(fixtures::covers_every_kind(terms));
    for (const MeasureTerm& term : terms) {
        const double worst = worst_difference(*model, data, reference, Measure(*model, {term}, friction), qs);
        std::printf("  %-28s e %+d  worst |g - g_forward| / max(1, |g_forward|) %.2e\n", term.name().c_str(),
                    term.exponent, worst);
        CHECK(worst <= 1e-10);
    }
    // The step's measure, and every kind at once with mixed-sign weights, normalised at a start pose.
    const Measure step(*model,
                       {MeasureTerm::mass(0.5), MeasureTerm::friction_force(0.05, 0.5), MeasureTerm::joint_limits(0.1)},
                       friction);
    std::vector<MeasureTerm> weighted = terms;
    std::uniform_real_distribution<double> weight(-2.0, 2.0);
    for (MeasureTerm& t : weighted) t.weight = weight(rng);
    Measure all(*model, weighted, friction);
    all.normalize_at(*model, data, qs[0]);
    for (const Measure* measure : {&step, static_cast<const Measure*>(&all)}) {
        const double worst = worst_difference(*model, data, reference, *measure, qs);
        std::printf("  combined, %zu terms                worst %.2e\n", measure->terms().size(), worst);
        CHECK(worst <= 1e-10);
    }
}

}  // namespace

TEST_CASE("reverse-mode measure gradient equals the forward-mode contraction: LWR 4+, every kind and combined") {
    check_every_kind_alone_and_combined(fixtures::lwr(), 11, 2);
}

TEST_CASE("reverse-mode measure gradient equals the forward-mode contraction: LWR 4+ with a coupled mimic joint") {
    const auto model = fixtures::lwr_with_mimic();
    CHECK(model->coupled);
    check_every_kind_alone_and_combined(model, 12, 0);
}

TEST_MAIN()
