// Operational space of the LWR 4+: the identities of Lambda, J_bar and N on random configurations,
// the SpectralInverse on its own (exactness, damping, continuity, derivative), and the behaviour at
// and near the stretched-arm and wrist singularities.
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "check.hpp"
#include "fixtures.hpp"

using namespace natmotion;

namespace {

// The damping law restated from spectral_inverse.hpp (independently of the class):
// f(l) = 1/l for l >= e0, else l / (l^2 + e0^2 (1 - (l/e0)^2)^2).
double f_closed(double l, double e0) {
    l = std::max(l, 0.0);
    if (l >= e0) return 1.0 / l;
    const double r = l / e0;
    return l / (l * l + e0 * e0 * (1 - r * r) * (1 - r * r));
}

//! sup of f over l >= 0, by dense sampling of the closed form on [0, e0] (f = 1/l <= 1/e0 above).
double sup_f(double e0) {
    double best = 1.0 / e0;
    for (int i = 0; i <= 1000000; ++i) best = std::max(best, f_closed(e0 * i / 1e6, e0));
    return best;
}

//! V g(L) V^T for a symmetric matrix, with our own eigendecomposition.
template <class G>
Eigen::MatrixXd matrix_function(const Eigen::MatrixXd& m, G&& g) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
    Eigen::VectorXd values(m.rows());
    for (int i = 0; i < m.rows(); ++i) values[i] = g(eig.eigenvalues()[i]);
    return eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
}

//! Projector onto the eigenvectors of m whose eigenvalues are at least `above`.
Eigen::MatrixXd projector_above(const Eigen::MatrixXd& m, double above) {
    return matrix_function(m, [&](double l) { return l >= above ? 1.0 : 0.0; });
}

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

struct Worst {
    const char* name;
    double value = 0.0;  //!< worst residual / (factor norms * condition number)
    double raw = 0.0;    //!< worst residual / factor norms
};

template <int N>
Eigen::Matrix<double, N, N> random_rotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Matrix<double, N, N> a;
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) a(i, j) = n(rng);
    const Eigen::HouseholderQR<Eigen::Matrix<double, N, N>> qr(a);
    return qr.householderQ();
}

template <int N>
Eigen::Matrix<double, N, N> with_eigenvalues(const Eigen::Matrix<double, N, N>& v,
                                             const Eigen::Matrix<double, N, 1>& l) {
    Eigen::Matrix<double, N, N> m = v * l.asDiagonal() * v.transpose();
    return 0.5 * (m + m.transpose());
}

template <int N>
Eigen::Matrix<double, N, N> random_symmetric(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Matrix<double, N, N> a;
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) a(i, j) = n(rng);
    a = 0.5 * (a + a.transpose()).eval();
    return a / a.norm();
}

//! Worst relative error of SpectralInverse::derivative against a fourth-order central difference
//! of inverse(), over random symmetric directions, for matrices with eigenvalues drawn by `draw`.
template <int N, class Draw>
double derivative_error(double e0, std::mt19937& rng, Draw&& draw, int trials = 20) {
    double worst = 0.0;
    for (int t = 0; t < trials; ++t) {
        const Eigen::Matrix<double, N, 1> l = draw(rng);
        const Eigen::Matrix<double, N, N> m = with_eigenvalues<N>(random_rotation<N>(rng), l);
        const Eigen::Matrix<double, N, N> dm = random_symmetric<N>(rng);
        SpectralInverse<N> s(e0);
        s.compute(m);
        const Eigen::Matrix<double, N, N> analytic = s.derivative(dm);
        // Step small against the smallest eigenvalue and the distance of every eigenvalue to e0.
        double room = l.minCoeff();
        for (int i = 0; i < N; ++i) room = std::min(room, std::abs(l[i] - e0));
        const double h = 1e-2 * room;
        auto at = [&](double k) {
            SpectralInverse<N> p(e0);
            p.compute(m + k * h * dm);
            return Eigen::Matrix<double, N, N>(p.inverse());
        };
        const Eigen::Matrix<double, N, N> numeric = (8.0 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12.0 * h);
        worst = std::max(worst, (analytic - numeric).norm() / numeric.norm());
    }
    return worst;
}

//! Effective condition number of a block's Lambda^-1 for the rounding analysis: ||L|| / max(l_min, e0)
//! (eigenvalue errors eps ||L|| are magnified by 1/l above the threshold and by |h'| <~ 2/e0 below).
double effective_condition(const Eigen::MatrixXd& li, double e0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(li);
    return std::max(1.0, eig.eigenvalues().maxCoeff() / std::max(eig.eigenvalues().minCoeff(), e0));
}

//! Every identity of the operational space at one configuration, singular or not. With our own
//! Lambda^-1 = J A^-1 J^T (A^-1 by LU from KDL's A), the damping law f of each block (its own
//! threshold) and h(l) = l f(l) (= 1 above the threshold):
//!   J J_bar = h(Lambda^-1),  J_bar^T A J_bar = (l f^2)(Lambda^-1),  Lambda Lambda^-1 = h(Lambda^-1),
//!   J N = (I - h(Lambda^-1)) J,  N N - N = A^-1 J^T (f (h - 1))(Lambda^-1) J,  A^-1 N^T = N A^-1;
//! without damping these are the textbook J J_bar = I, J_bar^T A J_bar = Lambda, J N = 0, N N = N.
//! On the non-singular eigen-directions P (eigenvalue above the threshold): P (J J_bar - I) = 0, P J N = 0.
//! Residuals are relative to the norms of the factors and divided by the effective condition number.
struct Residuals {
    double jjbar = 0, jbar_a_jbar = 0, lambda_lambda_inv = 0, jn = 0, nn = 0, symmetric = 0;
    double projected = 0;   //!< P (J J_bar - I) and P J N
    double lambda_max = 0;  //!< largest eigenvalue of Lambda_v times its threshold
    bool finite = true;
    void merge(const Residuals& r) {
        jjbar = std::max(jjbar, r.jjbar);
        jbar_a_jbar = std::max(jbar_a_jbar, r.jbar_a_jbar);
        lambda_lambda_inv = std::max(lambda_lambda_inv, r.lambda_lambda_inv);
        jn = std::max(jn, r.jn);
        nn = std::max(nn, r.nn);
        symmetric = std::max(symmetric, r.symmetric);
        projected = std::max(projected, r.projected);
        lambda_max = std::max(lambda_max, r.lambda_max);
        finite = finite && r.finite;
    }
    double worst_identity() const { return std::max({jjbar, jbar_a_jbar, lambda_lambda_inv, jn, nn, symmetric}); }
};

Residuals residuals(const Data& d) {
    Residuals r;
    const Eigen::MatrixXd a = d.mass_matrix;
    const Eigen::MatrixXd a_inv = a.fullPivLu().inverse();
    const Eigen::MatrixXd j = d.jacobian;
    r.finite = finite(d.lambda_v.inverse()) && finite(d.lambda_w.inverse()) && finite(d.lambda.inverse()) &&
               finite(d.jv_bar) && finite(d.jw_bar) && finite(d.j_bar) && finite(d.nullspace);
    struct Block {
        Eigen::MatrixXd j, j_bar, lambda, lambda_inv;
        double e0;
    };
    const Block blocks[] = {
        {j.topRows(3), d.jv_bar, d.lambda_v.inverse(), d.lambda_v_inv, d.lambda_v.threshold()},
        {j.bottomRows(3), d.jw_bar, d.lambda_w.inverse(), d.lambda_w_inv, d.lambda_w.threshold()},
        {j, d.j_bar, d.lambda.inverse(), d.lambda_inv, d.lambda.threshold()},
    };
    for (const Block& b : blocks) {
        const double e0 = b.e0;
        const auto f = [&](double l) { return f_closed(l, e0); };
        const auto h = [&](double l) { return std::max(l, 0.0) * f_closed(l, e0); };
        const Eigen::MatrixXd li = b.j * a_inv * b.j.transpose();
        const int k = static_cast<int>(li.rows());
        const double kappa = effective_condition(li, e0);
        const Eigen::MatrixXd hl = matrix_function(li, h);
        const Eigen::MatrixXd jjb = b.j * b.j_bar;
        r.jjbar = std::max(r.jjbar, (jjb - hl).norm() / kappa);
        const Eigen::MatrixXd lf2 = matrix_function(li, [&](double x) { return std::max(x, 0.0) * f(x) * f(x); });
        r.jbar_a_jbar =
            std::max(r.jbar_a_jbar, (b.j_bar.transpose() * a * b.j_bar - lf2).norm() / (kappa * b.lambda.norm()));
        r.lambda_lambda_inv = std::max(r.lambda_lambda_inv, (b.lambda * b.lambda_inv - hl).norm() / kappa);
        const Eigen::MatrixXd p = projector_above(li, e0);
        r.projected = std::max(r.projected, (p * (jjb - Eigen::MatrixXd::Identity(k, k))).norm() / kappa);
        if (k == 6) {  // the null space belongs to the full task
            const Eigen::MatrixXd& n = d.nullspace;
            const double grow = 1.0 + j.norm() * d.j_bar.norm();
            const Eigen::MatrixXd jn = j * n;
            r.jn = std::max(r.jn, (jn - (Matrix6d::Identity() - hl) * j).norm() / (j.norm() * grow * kappa));
            r.projected = std::max(r.projected, (p * jn).norm() / (j.norm() * grow * kappa));
            const Eigen::MatrixXd kf = matrix_function(li, [&](double x) { return f(x) * (h(x) - 1.0); });
            r.nn = std::max(r.nn, (n * n - n - a_inv * j.transpose() * kf * j).norm() / (grow * grow * kappa));
            r.symmetric =
                std::max(r.symmetric, (a_inv * n.transpose() - n * a_inv).norm() / (a_inv.norm() * grow * kappa));
        }
    }
    r.lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(d.lambda_v.inverse()).eigenvalues().maxCoeff() *
                   d.lambda_v.threshold();
    return r;
}

}  // namespace

TEST_CASE("LWR 4+, 50 random configurations: Lambda, J_bar, N identities (none skipped)") {
    // Where no block is damped the textbook identities must hold to rounding (relative to the norms
    // of the factors, divided by the block's condition number). A configuration where some block is
    // damped (operational_space.hpp: "the identities hold only on the non-singular directions") is
    // not skipped: every configuration is also checked against the damping-consistent identities.
    auto model = fixtures::lwr();
    Data d(model);
    std::mt19937 rng(100);
    Worst w[] = {{"Jv Jv_bar = I3"},
                 {"Jw Jw_bar = I3"},
                 {"J J_bar = I6"},
                 {"Jv_bar^T A Jv_bar = Lambda_v"},
                 {"Jw_bar^T A Jw_bar = Lambda_w"},
                 {"J N = 0"},
                 {"N N = N"},
                 {"A^-1 N^T = N A^-1"},
                 {"Lambda_v Lambda_v^-1 = I"},
                 {"Lambda_w Lambda_w^-1 = I"},
                 {"Lambda Lambda^-1 = I"},
                 {"Lambda_v^-1 = Jv A^-1 Jv^T (ours)"},
                 {"J_bar = A^-1 J^T (J A^-1 J^T)^-1 (ours)"}};
    Residuals all;
    double min_eig_v = 1e300, min_eig_w = 1e300, min_eig = 1e300;
    int undamped = 0;
    double worst_cond = 0.0;
    std::string damped_list;
    const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
    for (int t = 0; t < 50; ++t) {
        const Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        compute_operational_space(*model, d, q);
        all.merge(residuals(d));
        min_eig_v = std::min(min_eig_v, d.lambda_v.eigenvalues().minCoeff());
        min_eig_w = std::min(min_eig_w, d.lambda_w.eigenvalues().minCoeff());
        min_eig = std::min(min_eig, d.lambda.eigenvalues().minCoeff());
        if (d.lambda_v.damped() || d.lambda_w.damped() || d.lambda.damped()) {
            damped_list += " #" + std::to_string(t) + (d.lambda_v.damped() ? "(v)" : "") +
                           (d.lambda_w.damped() ? "(w)" : "") + (d.lambda.damped() ? "(6x6)" : "");
            continue;
        }
        ++undamped;
        const Eigen::MatrixXd a = d.mass_matrix;
        const Eigen::MatrixXd a_inv = a.fullPivLu().inverse();
        const Eigen::MatrixXd j = d.jacobian, jv = j.topRows(3), jw = j.bottomRows(3);
        const Eigen::MatrixXd n = d.nullspace;
        const Eigen::Matrix3d lv = d.lambda_v.inverse(), lw = d.lambda_w.inverse();
        const Matrix6d l = d.lambda.inverse();
        const double kv = effective_condition(d.lambda_v_inv, 0.0), kw = effective_condition(d.lambda_w_inv, 0.0),
                     k6 = effective_condition(d.lambda_inv, 0.0);
        const double grow = 1.0 + j.norm() * d.j_bar.norm();
        // put(identity, residual, norm of the factors, condition number of the block)
        auto put = [&](int i, double r, double norms, double cond) {
            w[i].raw = std::max(w[i].raw, r / norms);
            w[i].value = std::max(w[i].value, r / (norms * cond));
        };
        put(0, (jv * d.jv_bar - i3).norm(), jv.norm() * d.jv_bar.norm(), kv);
        put(1, (jw * d.jw_bar - i3).norm(), jw.norm() * d.jw_bar.norm(), kw);
        put(2, (j * d.j_bar - Matrix6d::Identity()).norm(), j.norm() * d.j_bar.norm(), k6);
        put(3, (d.jv_bar.transpose() * a * d.jv_bar - lv).norm(), d.jv_bar.squaredNorm() * a.norm(), kv);
        put(4, (d.jw_bar.transpose() * a * d.jw_bar - lw).norm(), d.jw_bar.squaredNorm() * a.norm(), kw);
        put(5, (j * n).norm(), j.norm() * grow, k6);
        put(6, (n * n - n).norm(), grow * grow, k6);
        put(7, (a_inv * n.transpose() - n * a_inv).norm(), a_inv.norm() * grow, k6);
        put(8, (lv * d.lambda_v_inv - i3).norm(), lv.norm() * d.lambda_v_inv.norm(), 1.0);
        put(9, (lw * d.lambda_w_inv - i3).norm(), lw.norm() * d.lambda_w_inv.norm(), 1.0);
        put(10, (l * d.lambda_inv - Matrix6d::Identity()).norm(), l.norm() * d.lambda_inv.norm(), 1.0);
        const Eigen::Matrix3d ours_v = jv * a_inv * jv.transpose();
        put(11, (d.lambda_v_inv - ours_v).norm(), ours_v.norm(), 1.0);
        const Eigen::MatrixXd ours_bar = a_inv * j.transpose() * (j * a_inv * j.transpose()).inverse();
        put(12, (d.j_bar - ours_bar).norm(), ours_bar.norm(), k6);
        worst_cond = std::max(worst_cond, k6);
    }
    std::printf("  min eigenvalues: Lambda_v^-1 %.3e 1/kg, Lambda_w^-1 %.3e 1/(kg m^2), Lambda^-1 %.3e (mixed units)\n",
                min_eig_v, min_eig_w, min_eig);
    std::printf(
        "  thresholds: Lambda_v %.0e, Lambda_w %.0e, Lambda %.0e; %d of 50 configurations have a damped block:%s\n",
        d.lambda_v.threshold(), d.lambda_w.threshold(), d.lambda.threshold(), 50 - undamped,
        damped_list.empty() ? " none" : damped_list.c_str());
    std::printf("  textbook identities on the %d undamped configurations (largest cond(Lambda^-1) %.1e):\n", undamped,
                worst_cond);
    std::printf("    %-42s %-22s %s\n", "identity", "residual/factor norms", "  ... / condition number");
    for (const Worst& x : w) std::printf("    %-42s %.2e               %.2e\n", x.name, x.raw, x.value);
    std::printf("  damping-consistent identities on all 50 (residual / (factor norms * effective cond)):\n");
    std::printf(
        "    J J_bar = h(L^-1) %.1e  J_bar^T A J_bar = (l f^2)(L^-1) %.1e  Lambda Lambda^-1 = h %.1e\n"
        "    J N = (I-h) J %.1e  N N - N = A^-1 J^T (f(h-1)) J %.1e  A^-1 N^T = N A^-1 %.1e  "
        "non-singular directions %.1e\n",
        all.jjbar, all.jbar_a_jbar, all.lambda_lambda_inv, all.jn, all.nn, all.symmetric, all.projected);
    CHECK(undamped >= 45);
    for (const Worst& x : w) CHECK_MSG(x.value < 1e-13, x.name);
    CHECK(all.finite);
    CHECK(all.worst_identity() < 1e-12);
    CHECK(all.projected < 1e-12);
}

TEST_CASE("SpectralInverse: exact inverse above the threshold") {
    std::mt19937 rng(200);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double e0 = 1e-3;
    double worst3 = 0, worst6 = 0;
    for (int t = 0; t < 50; ++t) {
        Eigen::Vector3d l3;
        for (int i = 0; i < 3; ++i) l3[i] = e0 * std::pow(10.0, 0.01 + 4.0 * u(rng));  // e0 .. 1e4 e0
        const Eigen::Matrix3d v3 = random_rotation<3>(rng);
        const Eigen::Matrix3d m3 = with_eigenvalues<3>(v3, l3);
        SpectralInverse<3> s3(e0);
        s3.compute(m3);
        const Eigen::Matrix3d expected3 = v3 * l3.cwiseInverse().asDiagonal() * v3.transpose();
        const double cond3 = l3.maxCoeff() / l3.minCoeff();
        worst3 = std::max(worst3, (s3.inverse() - expected3).norm() / expected3.norm() / cond3);
        CHECK(!s3.damped());
        Eigen::Matrix<double, 6, 1> l6;
        for (int i = 0; i < 6; ++i) l6[i] = e0 * std::pow(10.0, 0.01 + 4.0 * u(rng));
        const Matrix6d v6 = random_rotation<6>(rng);
        SpectralInverse<6> s6(e0);
        s6.compute(with_eigenvalues<6>(v6, l6));
        const Matrix6d expected6 = v6 * l6.cwiseInverse().asDiagonal() * v6.transpose();
        worst6 =
            std::max(worst6, (s6.inverse() - expected6).norm() / expected6.norm() / (l6.maxCoeff() / l6.minCoeff()));
    }
    std::printf("  worst relative error / condition number: 3x3 %.1e  6x6 %.1e\n", worst3, worst6);
    CHECK(worst3 < 1e-14);
    CHECK(worst6 < 1e-14);
}

TEST_CASE("SpectralInverse: below the threshold finite, bounded, equal to the stated damping law") {
    std::mt19937 rng(201);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double e0 = 1e-3;
    const double bound = sup_f(e0);
    double worst = 0.0, largest = 0.0;
    for (int t = 0; t < 200; ++t) {
        Eigen::Vector3d l;
        for (int i = 0; i < 3; ++i) l[i] = (i == 0 ? e0 * u(rng) : (t % 2 ? e0 * u(rng) : 3.0 * e0 * u(rng)));
        const Eigen::Matrix3d v = random_rotation<3>(rng);
        SpectralInverse<3> s(e0);
        s.compute(with_eigenvalues<3>(v, l));
        CHECK(s.damped());
        CHECK(s.inverse().allFinite());
        Eigen::Vector3d f;
        for (int i = 0; i < 3; ++i) f[i] = f_closed(l[i], e0);
        const Eigen::Matrix3d expected = v * f.asDiagonal() * v.transpose();
        // Eigenvalue rounding (eps ||M||) is magnified by |f'| <= 1/e0^2.
        worst = std::max(worst, (s.inverse() - expected).norm() * e0);
        largest =
            std::max(largest, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.inverse()).eigenvalues().maxCoeff());
    }
    std::printf(
        "  worst |inverse - V f(L) V^T| * e0 = %.1e; largest eigenvalue of the inverse %.4f / e0 (sup f = %.4f / e0)\n",
        worst, largest * e0, bound * e0);
    CHECK(worst < 1e-10);
    CHECK(largest <= bound * (1 + 1e-9));
}

TEST_CASE("SpectralInverse: exactly singular input and zero matrix give finite, zero-in-the-null-space inverses") {
    const double e0 = 1e-3;
    std::mt19937 rng(202);
    for (int t = 0; t < 20; ++t) {
        const Eigen::Matrix3d v = random_rotation<3>(rng);
        const Eigen::Vector3d l(0.0, 0.4, 2.0);
        SpectralInverse<3> s(e0);
        s.compute(with_eigenvalues<3>(v, l));
        CHECK(s.inverse().allFinite());
        CHECK(s.damped());
        // f(0) = 0: the null direction is not inverted (eigenvalue rounding eps * 2 maps to eps * 2 / e0^2).
        CHECK((s.inverse() * v.col(0)).norm() < 1e-8);
        CHECK_NEAR((s.inverse() * v.col(1)).dot(v.col(1)), 1.0 / 0.4, 1e-9);
        CHECK_NEAR((s.inverse() * v.col(2)).dot(v.col(2)), 0.5, 1e-9);
    }
    SpectralInverse<3> zero(e0);
    zero.compute(Eigen::Matrix3d::Zero());
    CHECK(zero.inverse().allFinite());
    CHECK(zero.inverse().norm() == 0.0);
    // A slightly negative eigenvalue (rounding in J A^-1 J^T) is treated as zero.
    SpectralInverse<3> negative(e0);
    negative.compute(Eigen::Vector3d(-1e-14, 0.5, 1.0).asDiagonal().toDenseMatrix());
    CHECK(negative.inverse().allFinite());
    CHECK(std::abs(negative.inverse()(0, 0)) < 1e-9);
    SpectralInverse<6> zero6(e0);
    zero6.compute(Matrix6d::Zero());
    CHECK(zero6.inverse().allFinite() && zero6.inverse().norm() == 0.0);
    // derivative() at the exactly singular input is finite too.
    SpectralInverse<3> s(e0);
    s.compute(Eigen::Vector3d(0.0, 0.0, 1.0).asDiagonal().toDenseMatrix());
    CHECK(s.derivative(random_symmetric<3>(rng)).allFinite());
}

TEST_CASE("SpectralInverse: continuous with a continuous derivative at the threshold") {
    const double e0 = 1e-3;
    std::mt19937 rng(203);
    const Eigen::Matrix3d v = random_rotation<3>(rng);
    for (double delta : {1e-4, 1e-6, 1e-8}) {
        SpectralInverse<3> below(e0), above(e0), at(e0);
        below.compute(with_eigenvalues<3>(v, Eigen::Vector3d(e0 * (1 - delta), 0.3, 1.0)));
        above.compute(with_eigenvalues<3>(v, Eigen::Vector3d(e0 * (1 + delta), 0.3, 1.0)));
        at.compute(with_eigenvalues<3>(v, Eigen::Vector3d(e0, 0.3, 1.0)));
        // |f'| = 1/e0^2 on both sides: a jump of 2 delta e0 in l moves f by about 2 delta / e0.
        const double jump = (above.inverse() - below.inverse()).norm();
        CHECK_MSG(jump < 2.5 * delta / e0 + 1e-6, "delta " + std::to_string(delta) + ": jump " + std::to_string(jump));
        CHECK_NEAR(v.col(0).dot(at.inverse() * v.col(0)) * e0, 1.0, 1e-6);
        // The derivative along the eigenvector's own direction: f'(l) -> -1/e0^2 from both sides.
        const Eigen::Matrix3d dm = v.col(0) * v.col(0).transpose();
        const double d_below = v.col(0).dot(below.derivative(dm) * v.col(0)) * e0 * e0;
        const double d_above = v.col(0).dot(above.derivative(dm) * v.col(0)) * e0 * e0;
        CHECK_NEAR(d_below, -1.0, 10 * delta + 1e-6);
        CHECK_NEAR(d_above, -1.0, 10 * delta + 1e-6);
    }
}

TEST_CASE("SpectralInverse::derivative vs central differences of inverse(), above and below the threshold") {
    const double e0 = 1e-3;
    std::mt19937 rng(204);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto above3 = [&](std::mt19937& r) {
        return Eigen::Vector3d(e0 * (2 + 100 * u(r)), e0 * (2 + 500 * u(r)), 0.5 + u(r));
    };
    auto below3 = [&](std::mt19937& r) {
        return Eigen::Vector3d(e0 * (0.05 + 0.9 * u(r)), e0 * (0.05 + 0.9 * u(r)), e0 * (0.05 + 0.9 * u(r)));
    };
    auto mixed3 = [&](std::mt19937& r) {
        return Eigen::Vector3d(e0 * (0.05 + 0.9 * u(r)), e0 * (1.1 + 3 * u(r)), u(r) + 0.1);
    };
    // Repeated eigenvalues exercise the divided difference's f' branch.
    auto repeated_below = [&](std::mt19937& r) {
        const double l = e0 * (0.1 + 0.8 * u(r));
        return Eigen::Vector3d(l, l, 0.7);
    };
    auto repeated_above = [&](std::mt19937& r) {
        const double l = 0.1 + u(r);
        return Eigen::Vector3d(l, l, e0 * 0.5);
    };
    auto mixed6 = [&](std::mt19937& r) {
        Eigen::Matrix<double, 6, 1> l;
        l << e0 * (0.05 + 0.9 * u(r)), e0 * (0.05 + 0.9 * u(r)), e0 * (1.2 + 5 * u(r)), 0.1 + u(r), 1 + u(r), 3 + u(r);
        return l;
    };
    const double errors[] = {derivative_error<3>(e0, rng, above3),         derivative_error<3>(e0, rng, below3),
                             derivative_error<3>(e0, rng, mixed3),         derivative_error<3>(e0, rng, repeated_below),
                             derivative_error<3>(e0, rng, repeated_above), derivative_error<6>(e0, rng, mixed6)};
    const char* names[] = {"3x3 all above",      "3x3 all below",      "3x3 mixed",
                           "3x3 repeated below", "3x3 repeated above", "6x6 mixed"};
    for (int i = 0; i < 6; ++i) {
        std::printf("  %-20s worst relative error %.1e\n", names[i], errors[i]);
        CHECK_MSG(errors[i] < 1e-7, names[i]);
    }
}

TEST_CASE("LWR 4+ singularities: q = 0, q = t q_random (t -> 0), wrist q6 = 0: finite, bounded, identities") {
    auto model = fixtures::lwr();
    Data d(model);
    const double bound = sup_f(1.0);  // sup f * e0, independent of e0
    std::mt19937 rng(300);
    Residuals stretched, approach, wrist;
    compute_operational_space(*model, d, Eigen::VectorXd::Zero(7));
    stretched.merge(residuals(d));
    // q = 0 is singular: the flange can only move along x (Jv has rank 1), so two eigenvalues of
    // Lambda_v^-1 are zero, and Lambda_v is damped there; so is the full Lambda (J has rank 3).
    CHECK(d.lambda_v.damped());
    CHECK(d.lambda.damped());
    CHECK(d.lambda_v.eigenvalues()[0] < 1e-12 && d.lambda_v.eigenvalues()[1] < 1e-12);
    CHECK(d.lambda_v.eigenvalues()[2] > 0.01);
    for (int r = 0; r < 5; ++r) {
        const Eigen::VectorXd qr = fixtures::random_configuration(*model, rng);
        for (double t : {1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 3e-3, 1e-3, 1e-4, 1e-6, 1e-8, 0.0}) {
            compute_operational_space(*model, d, t * qr);
            approach.merge(residuals(d));
        }
    }
    for (int r = 0; r < 10; ++r) {
        Eigen::VectorXd q = fixtures::random_configuration(*model, rng);
        for (double q6 : {0.0, 1e-9, 1e-4, 1e-2}) {
            q[5] = q6;
            compute_operational_space(*model, d, q);
            wrist.merge(residuals(d));
        }
    }
    for (auto [name, rep] : {std::pair<const char*, Residuals*>{"q = 0", &stretched},
                             {"q = t q_random", &approach},
                             {"wrist q6 = 0", &wrist}}) {
        std::printf(
            "  %-15s J J_bar %.1e  J_bar^T A J_bar %.1e  Lambda Lambda^-1 %.1e  J N %.1e  N N %.1e  "
            "A^-1 N^T %.1e  non-singular directions %.1e  max eig Lambda_v = %.4f / e0  finite %s\n",
            name, rep->jjbar, rep->jbar_a_jbar, rep->lambda_lambda_inv, rep->jn, rep->nn, rep->symmetric,
            rep->projected, rep->lambda_max, rep->finite ? "yes" : "NO");
        CHECK(rep->finite);
        CHECK(rep->worst_identity() < 1e-12);
        CHECK(rep->projected < 1e-12);
        CHECK(rep->lambda_max <= bound * (1 + 1e-9));
    }
}

TEST_CASE("LWR 4+ singularities: every measure and its gradient finite, derivatives finite") {
    auto model = fixtures::lwr();
    Data d(model);
    auto friction = std::make_shared<AtanFriction>(model->dof());
    const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();  // the stretched arm's blocked direction
    const std::vector<MeasureTerm> terms = {
        MeasureTerm::mass(),
        MeasureTerm::inertia(),
        MeasureTerm::directional_mass(u, 1),
        MeasureTerm::directional_mass(u, -1),
        MeasureTerm::directional_inertia(Eigen::Vector3d::UnitZ(), 1),
        MeasureTerm::directional_inertia(Eigen::Vector3d::UnitX(), -1),
        MeasureTerm::friction_force(),
        MeasureTerm::friction_torque(),
        MeasureTerm::directional_friction_force(u),
        MeasureTerm::directional_friction_torque(Eigen::Vector3d::UnitX()),
        MeasureTerm::joint_limits(),
    };
    CHECK(fixtures::covers_every_kind(terms));
    std::mt19937 rng(301);
    std::vector<Eigen::VectorXd> configurations = {Eigen::VectorXd::Zero(7)};
    const Eigen::VectorXd qr = fixtures::random_configuration(*model, rng);
    for (double t : {1e-2, 1e-4, 1e-8}) configurations.push_back(t * qr);
    Eigen::VectorXd wrist = qr;
    wrist[5] = 0.0;
    configurations.push_back(wrist);
    int bad = 0;
    for (const Eigen::VectorXd& q : configurations) {
        for (const MeasureTerm& term : terms) {
            const Measure measure(*model, {term}, friction);
            Eigen::VectorXd g(7);
            const double v = measure.value_and_gradient(*model, d, q, g);
            const double v2 = measure.value(*model, d, q);
            if (!std::isfinite(v) || !g.allFinite() || !std::isfinite(v2)) {
                ++bad;
                std::printf("  not finite: %s at |q| = %.1e: value %g\n", term.name().c_str(), q.norm(), v);
            }
        }
        compute_operational_space(*model, d, q);
        compute_derivatives(*model, d, q);
        compute_operational_space_derivatives(d);
        for (int k = 0; k < 7; ++k) {
            if (!d.dmass_dq[k].allFinite() || !d.djacobian_dq[k].allFinite() || !d.dlambda_v_inv_dq[k].allFinite() ||
                !d.dlambda_w_inv_dq[k].allFinite() || !d.djv_bar_dq[k].allFinite() || !d.djw_bar_dq[k].allFinite())
                ++bad;
        }
    }
    CHECK(bad == 0);
}

TEST_CASE("documented bound: the damped inverse never exceeds 1.0664/e0, on its own and on the LWR 4+") {
    // spectral_inverse.hpp and operational_space.hpp state: largest value 1.0664/e0 at l = 0.876 e0.
    // The closed form f(l) = l / (l^2 + e0^2 (1 - (l/e0)^2)^2) has that supremum (sup_f, found numerically).
    const double e0 = 1e-3;
    const double peak = sup_f(e0) * e0;
    SpectralInverse<3> s(e0);
    s.compute(Eigen::Vector3d(0.876 * e0, 0.5, 1.0).asDiagonal().toDenseMatrix());
    const double at_peak = s.inverse()(0, 0) * e0;
    std::printf("  sup f = %.4f / e0 (closed form); SpectralInverse at l = 0.876 e0: %.4f / e0\n", peak, at_peak);
    CHECK_NEAR(peak, 1.0664, 1e-4);
    CHECK(at_peak <= peak * (1.0 + 1e-12));
    CHECK_NEAR(at_peak, peak, 1e-4);

    // On the LWR 4+: approach q = 0 along t q_r and find, by bisection on t, the configuration where the
    // smallest eigenvalue of Lambda_v^-1 is 0.876 e0; there Lambda_v's largest eigenvalue is at the bound.
    auto model = fixtures::lwr();
    Data d(model);
    std::mt19937 rng(400);
    const Eigen::VectorXd qr = fixtures::random_configuration(*model, rng);
    auto smallest = [&](double t) {
        compute_operational_space(*model, d, t * qr);
        return d.lambda_v.eigenvalues().minCoeff();
    };
    double lo = 0.0, hi = 1.0;
    CHECK(smallest(hi) > 0.876 * e0);
    for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (smallest(mid) > 0.876 * e0 ? hi : lo) = mid;
    }
    smallest(hi);
    const double lambda_max = d.lambda_v.inverse().eigenvalues().real().maxCoeff() * e0;
    std::printf("  LWR at t = %.6g: min eig Lambda_v^-1 = %.4f e0, max eig Lambda_v = %.4f / threshold\n", hi,
                d.lambda_v.eigenvalues().minCoeff() / e0, lambda_max);
    CHECK(lambda_max <= peak * (1.0 + 1e-9));
    CHECK(lambda_max > 1.0);  // the damped range does go above the undamped 1/e0, as documented
}

TEST_MAIN()
