#include "natmotion/algorithm/measures.hpp"

#include <cmath>
#include <stdexcept>

#include "natmotion/algorithm/derivatives.hpp"
#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/algorithm/operational_space.hpp"
#include "validation.hpp"

namespace natmotion {
namespace {

using MatrixN3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using Kind = MeasureTerm::Kind;

//! Adjugate of a 3 x 3 matrix: its rows are the cross products of M's columns, so d det(M) = tr(adj(M) dM).
Eigen::Matrix3d adjugate(const Eigen::Matrix3d& m) {
    Eigen::Matrix3d adj;
    adj.row(0) = m.col(1).cross(m.col(2)).transpose();
    adj.row(1) = m.col(2).cross(m.col(0)).transpose();
    adj.row(2) = m.col(0).cross(m.col(1)).transpose();
    return adj;
}

//! Derivatives of one 3-row block (offset 0: linear, 3: angular) of the operational space.
void block_derivatives(Data& d, int offset, const SpectralInverse<3>& lambda, std::vector<Eigen::Matrix3d>& dlambda_inv,
                       std::vector<MatrixN3>& dj_bar) noexcept {
    const auto x = d.minv_jt.middleCols<3>(offset);    // A^-1 J_b^T
    const auto jb = d.jacobian.middleRows<3>(offset);  // J_b
    for (int k = 0; k < d.n; ++k) {
        const auto djb = d.djacobian_dq[k].middleRows<3>(offset);
        // dX = A^-1 (dJ_b^T - dA X), kept in dj_bar[k] until dJ_bar replaces it.
        d.scratch_n3.noalias() = djb.transpose();
        d.scratch_n3.noalias() -= d.dmass_dq[k].lazyProduct(x);
        MatrixN3& dx = dj_bar[k];
        dx.noalias() = d.mass_inverse.lazyProduct(d.scratch_n3);
        Eigen::Matrix3d dl;
        dl.noalias() = djb * x;
        dl.noalias() += jb * dx;
        dl = 0.5 * (dl + dl.transpose()).eval();
        dlambda_inv[k] = dl;
        const Eigen::Matrix3d dlambda = lambda.derivative(dl);
        // dJ_bar = dX Lambda + X dLambda
        d.scratch_n3.noalias() = dx * lambda.inverse();
        d.scratch_n3.noalias() += x * dlambda;
        dj_bar[k] = d.scratch_n3;
    }
}

//! Reverse mode through one block (offset 0: linear, 3: angular): from the adjoints of the terms,
//! g_lambda_inv = dc/d Lambda_b^-1 and g_j_bar = dc/d J_bar_b, adds this block's share of dc/dA to
//! d.adjoint_mass and writes dc/dJ_b to rows offset..offset+2 of d.adjoint_jacobian. It transposes
//! block_derivatives, once for all k:
//!   J_bar = X Lambda:    <G_J, dX Lambda + X dLambda> = <G_J Lambda, dX> + <D(sym(X^T G_J)), dLambda^-1>,
//!                        D the Daleckii-Krein derivative of the spectral inverse, self-adjoint under <,>;
//!   Lambda^-1 = J_b X:   <G, sym(dJ_b X + J_b dX)> = <G X^T, dJ_b> + <J_b^T G, dX>, G symmetric;
//!   X = A^-1 J_b^T:      <G_X, A^-1 (dJ_b^T - dA X)> = <Y^T, dJ_b> - <Y X^T, dA>, Y = A^-T G_X.
void pull_back_block(Data& d, int offset, const SpectralInverse<3>& lambda, const Eigen::Matrix3d& g_lambda_inv,
                     const MatrixN3& g_j_bar) noexcept {
    const auto x = d.minv_jt.middleCols<3>(offset);    // A^-1 J_b^T
    const auto jb = d.jacobian.middleRows<3>(offset);  // J_b
    Eigen::Matrix3d through_lambda;
    through_lambda.noalias() = x.transpose() * g_j_bar;
    through_lambda = 0.5 * (through_lambda + through_lambda.transpose()).eval();
    Eigen::Matrix3d g = g_lambda_inv + lambda.derivative(through_lambda);
    g = 0.5 * (g + g.transpose()).eval();
    d.scratch_n3.noalias() = g_j_bar * lambda.inverse();  // dc/dX
    d.scratch_n3.noalias() += jb.transpose() * g;
    d.adjoint_x.noalias() = d.mass_inverse.transpose().lazyProduct(d.scratch_n3);
    auto t = d.adjoint_jacobian.middleRows<3>(offset);
    t.noalias() = g * x.transpose();
    t += d.adjoint_x.transpose();
    d.adjoint_mass.noalias() -= d.adjoint_x.lazyProduct(x.transpose());
}

//! Friction felt at the tool for potential velocities s * u (u = each axis when direction is null);
//! adds factor * d value/d J_bar to g_j_bar when given.
double friction_term(const FrictionModel& friction, Data& d, const MatrixN3& j_bar, double speed,
                     const Eigen::Vector3d* direction, double factor, MatrixN3* g_j_bar) noexcept {
    double value = 0.0;
    const int count = direction ? 1 : 3;
    for (int a = 0; a < count; ++a) {
        const Eigen::Vector3d u = direction ? *direction : Eigen::Vector3d::Unit(a);
        d.scratch_qd.noalias() = speed * (j_bar * u);
        for (int i = 0; i < d.n; ++i) {
            d.scratch_tau[i] = friction.torque(i, d.scratch_qd[i]);
            d.scratch_slope[i] = friction.slope(i, d.scratch_qd[i]);
        }
        const Eigen::Vector3d force = j_bar.transpose() * d.scratch_tau;
        value += force.squaredNorm();
        if (!g_j_bar) continue;
        // F = J_bar^T tau(s J_bar u): d|F|^2 = 2 <tau F^T + s (slope o J_bar F) u^T, dJ_bar>.
        d.scratch_dqd.noalias() = j_bar * force;
        d.scratch_dqd.array() *= d.scratch_slope.array();
        g_j_bar->noalias() += d.scratch_tau * ((2.0 * factor) * force).transpose();
        g_j_bar->noalias() += d.scratch_dqd * ((2.0 * factor * speed) * u).transpose();
    }
    return value;
}

//! -det(Lambda^-1); adds factor * d value/d Lambda^-1 = -factor adj(Lambda^-1)^T to g_lambda_inv when given.
double determinant_term(const Eigen::Matrix3d& lambda_inv, double factor, Eigen::Matrix3d* g_lambda_inv) noexcept {
    if (g_lambda_inv) *g_lambda_inv -= factor * adjugate(lambda_inv).transpose();
    return -lambda_inv.determinant();
}

//! (u^T Lambda^-1 u)^e; adds factor * d value/d Lambda^-1 to g_lambda_inv when given.
double directional_term(const Eigen::Matrix3d& lambda_inv, const Eigen::Vector3d& u, int exponent, double factor,
                        Eigen::Matrix3d* g_lambda_inv) noexcept {
    constexpr double kFloor = 1e-12;  // keeps 1/m_u finite at an exact singularity
    const double inverse_mass = std::max(u.dot(lambda_inv * u), kFloor);
    const double slope = exponent > 0 ? 1.0 : -1.0 / (inverse_mass * inverse_mass);
    if (g_lambda_inv) g_lambda_inv->noalias() += (factor * slope) * u * u.transpose();
    return exponent > 0 ? inverse_mass : 1.0 / inverse_mass;
}

//! The joint-limit barrier; adds factor * d value/dq to gradient when given.
double joint_limit_term(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q, double margin,
                        double factor, double* gradient) noexcept {
    double value = 0.0;
    for (int i = 0; i < model.dof(); ++i) {
        const double lo = model.lower_limits[i], hi = model.upper_limits[i];
        if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
        const double width = margin * (hi - lo);
        // Distance into the lower and the upper margin (> 0 inside); d(inside)/dq_i = -1 and +1.
        const double inside[2] = {width - (q[i] - lo), width - (hi - q[i])};
        const double sign[2] = {-1.0, 1.0};
        for (int side = 0; side < 2; ++side) {
            if (inside[side] <= 0.0) continue;
            const double r = inside[side] / width;
            value += r * r * r;
            if (gradient) gradient[i] += factor * sign[side] * 3.0 * r * r / width;
        }
    }
    return value;
}

}  // namespace

void MeasureTerm::validate() const {
    namespace v = validation;
    const MeasureKindTraits& k = traits(kind);
    if (!std::isfinite(weight)) v::fail("weight", "finite", v::number(weight));
    v::positive("scale", scale);
    if (k.direction && !(std::abs(direction.norm() - 1.0) < kUnitDirectionTolerance)) {
        v::fail("direction u", "a unit vector",
                "norm " + v::number(direction.norm()) + " (|u| must be 1 within " + v::number(kUnitDirectionTolerance) +
                    ")");
    }
    if (k.exponent && exponent != 1 && exponent != -1) v::fail("exponent", "+1 or -1", std::to_string(exponent));
    if (k.speed.used) v::positive_at_most("speed", speed, k.speed.upper, k.speed.unit);
    if (k.margin.used) v::in_half_open("margin", margin, k.margin.lower, k.margin.upper, k.margin.unit);
}

MeasureTerm MeasureTerm::of_kind(Kind kind, double weight) {
    const MeasureKindTraits& k = traits(kind);
    MeasureTerm t;
    t.kind = kind;
    t.weight = weight;
    if (k.speed.used) t.speed = k.speed.default_value;
    if (k.margin.used) t.margin = k.margin.default_value;
    return t;
}
MeasureTerm MeasureTerm::mass(double weight) { return of_kind(Kind::mass, weight); }
MeasureTerm MeasureTerm::inertia(double weight) { return of_kind(Kind::inertia, weight); }
MeasureTerm MeasureTerm::directional_mass(const Eigen::Vector3d& u, int exponent, double weight) {
    MeasureTerm t = of_kind(Kind::directional_mass, weight);
    t.direction = u;
    t.exponent = exponent;
    return t;
}
MeasureTerm MeasureTerm::directional_inertia(const Eigen::Vector3d& u, int exponent, double weight) {
    MeasureTerm t = of_kind(Kind::directional_inertia, weight);
    t.direction = u;
    t.exponent = exponent;
    return t;
}
MeasureTerm MeasureTerm::friction_force(double speed, double weight) {
    MeasureTerm t = of_kind(Kind::friction_force, weight);
    t.speed = speed;
    return t;
}
MeasureTerm MeasureTerm::friction_torque(double speed, double weight) {
    MeasureTerm t = of_kind(Kind::friction_torque, weight);
    t.speed = speed;
    return t;
}
MeasureTerm MeasureTerm::directional_friction_force(const Eigen::Vector3d& u, double speed, double weight) {
    MeasureTerm t = of_kind(Kind::directional_friction_force, weight);
    t.direction = u;
    t.speed = speed;
    return t;
}
MeasureTerm MeasureTerm::directional_friction_torque(const Eigen::Vector3d& u, double speed, double weight) {
    MeasureTerm t = of_kind(Kind::directional_friction_torque, weight);
    t.direction = u;
    t.speed = speed;
    return t;
}
MeasureTerm MeasureTerm::joint_limits(double margin, double weight) {
    MeasureTerm t = of_kind(Kind::joint_limits, weight);
    t.margin = margin;
    return t;
}

bool MeasureTerm::uses_friction() const { return traits(kind).uses_friction(); }
bool MeasureTerm::uses_linear_block() const { return traits(kind).block == MeasureBlock::linear; }
bool MeasureTerm::uses_angular_block() const { return traits(kind).block == MeasureBlock::angular; }
std::string MeasureTerm::name() const { return traits(kind).name; }

void compute_operational_space_derivatives(Data& data, bool linear, bool angular) noexcept {
    if (linear) block_derivatives(data, 0, data.lambda_v, data.dlambda_v_inv_dq, data.djv_bar_dq);
    if (angular) block_derivatives(data, 3, data.lambda_w, data.dlambda_w_inv_dq, data.djw_bar_dq);
}

Measure::Measure(const RobotModel& model, std::vector<MeasureTerm> terms, std::shared_ptr<const FrictionModel> friction)
    : terms_(std::move(terms)), friction_(std::move(friction)) {
    if (terms_.empty()) throw std::invalid_argument("a measure needs at least one term");
    for (std::size_t i = 0; i < terms_.size(); ++i) {
        try {
            terms_[i].validate();
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("measure term " + std::to_string(i) + " (" + terms_[i].name() +
                                        "): " + e.what());
        }
        needs_linear_ = needs_linear_ || terms_[i].uses_linear_block();
        needs_angular_ = needs_angular_ || terms_[i].uses_angular_block();
        if (terms_[i].uses_friction()) {
            if (!friction_) throw std::invalid_argument("measure term " + terms_[i].name() + " needs a friction model");
            if (friction_->dof() != model.dof()) {
                throw std::invalid_argument("friction model has " + std::to_string(friction_->dof()) +
                                            " joints, the robot " + std::to_string(model.dof()));
            }
        }
    }
}

double Measure::evaluate(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         Eigen::VectorXd* gradient, double* term_values) const noexcept {
    compute_mass_matrix(model, data, q);  // and the kinematics, unless data holds both at q already
    compute_operational_blocks(data, needs_linear_, needs_angular_, false);
    // Reverse mode: the terms add their adjoints dc/d Lambda_b^-1 and dc/d J_bar_b (weighted), which
    // pull_back_block turns into dc/dA and dc/dJ once; then dc/dq_k = <dA/dq_k, dc/dA> + <dJ/dq_k, dc/dJ>.
    if (gradient) {
        gradient->setZero();
        data.adjoint_lambda_v_inv.setZero();
        data.adjoint_lambda_w_inv.setZero();
        data.adjoint_jv_bar.setZero();
        data.adjoint_jw_bar.setZero();
    }
    double total = 0.0;
    for (std::size_t t = 0; t < terms_.size(); ++t) {
        const MeasureTerm& term = terms_[t];
        const MeasureKindTraits& kind = traits(term.kind);
        const bool linear = kind.block == MeasureBlock::linear;
        const Eigen::Matrix3d& lambda_inv = linear ? data.lambda_v_inv : data.lambda_w_inv;
        const MatrixN3& j_bar = linear ? data.jv_bar : data.jw_bar;
        Eigen::Matrix3d* g_lambda_inv = nullptr;
        MatrixN3* g_j_bar = nullptr;
        double* g = nullptr;
        if (gradient) {
            g_lambda_inv = linear ? &data.adjoint_lambda_v_inv : &data.adjoint_lambda_w_inv;
            g_j_bar = linear ? &data.adjoint_jv_bar : &data.adjoint_jw_bar;
            g = gradient->data();
        }
        const double factor = term.weight / term.scale;
        double value = 0.0;
        switch (kind.form) {
            case MeasureForm::determinant: value = determinant_term(lambda_inv, factor, g_lambda_inv); break;
            case MeasureForm::directional:
                value = directional_term(lambda_inv, term.direction, term.exponent, factor, g_lambda_inv);
                break;
            case MeasureForm::friction:
                value = friction_term(*friction_, data, j_bar, term.speed, nullptr, factor, g_j_bar);
                break;
            case MeasureForm::directional_friction:
                value = friction_term(*friction_, data, j_bar, term.speed, &term.direction, factor, g_j_bar);
                break;
            case MeasureForm::joint_limits: value = joint_limit_term(model, q, term.margin, factor, g); break;
        }
        if (term_values) term_values[t] = value;
        total += factor * value;
    }
    if (gradient && (needs_linear_ || needs_angular_)) {
        compute_derivatives(model, data, q);
        data.adjoint_mass.setZero();
        data.adjoint_jacobian.setZero();
        if (needs_linear_) pull_back_block(data, 0, data.lambda_v, data.adjoint_lambda_v_inv, data.adjoint_jv_bar);
        if (needs_angular_) pull_back_block(data, 3, data.lambda_w, data.adjoint_lambda_w_inv, data.adjoint_jw_bar);
        for (int k = 0; k < data.n; ++k) {
            (*gradient)[k] += data.dmass_dq[k].cwiseProduct(data.adjoint_mass).sum() +
                              data.djacobian_dq[k].cwiseProduct(data.adjoint_jacobian).sum();
        }
    }
    return total;
}

double Measure::value(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                      double* term_values) const noexcept {
    return evaluate(model, data, q, nullptr, term_values);
}

double Measure::value_and_gradient(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   Eigen::Ref<Eigen::VectorXd> gradient, double* term_values) const noexcept {
    double total = evaluate(model, data, q, &data.measure_gradient, term_values);
    gradient = data.measure_gradient;
    return total;
}

void Measure::normalize_at(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
    std::vector<double> values(terms_.size());
    value(model, data, q, values.data());
    for (std::size_t t = 0; t < terms_.size(); ++t) {
        if (traits(terms_[t].kind).form == MeasureForm::joint_limits) continue;
        const double magnitude = std::abs(values[t]);
        terms_[t].scale = (magnitude > 0.0 && std::isfinite(magnitude)) ? magnitude : 1.0;
    }
}

}  // namespace natmotion
