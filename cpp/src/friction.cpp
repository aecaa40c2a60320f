#include "natmotion/algorithm/friction.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "validation.hpp"

namespace natmotion {
namespace {

constexpr double kTwoOverPi = 0.63661977236758134308;

void check(const Eigen::VectorXd& values, const char* name, bool allow_zero) {
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        const double v = values[i];
        if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
            throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) + "] must be " +
                                        (allow_zero ? "finite and >= 0" : "finite and > 0") + ", got " +
                                        std::to_string(v));
        }
    }
}

std::string list(const Eigen::VectorXd& v) {
    std::ostringstream s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
    return s.str();
}

}  // namespace

int check_friction_dof(int dof) {
    validation::at_least("dof", dof, 1);
    return dof;
}

AtanFriction::AtanFriction(int dof, double tau_max, double beta)
    : AtanFriction(Eigen::VectorXd::Constant(check_friction_dof(dof), tau_max),
                   Eigen::VectorXd::Constant(check_friction_dof(dof), beta)) {}

AtanFriction::AtanFriction(const Eigen::VectorXd& tau_max, const Eigen::VectorXd& beta)
    : tau_max_(tau_max), beta_(beta) {
    check_friction_dof(static_cast<int>(tau_max.size()));
    if (tau_max.size() != beta.size()) throw std::invalid_argument("tau_max and beta must have the same size");
    check(tau_max_, "tau_max", true);
    check(beta_, "beta", false);
}

double AtanFriction::torque(int joint, double qd) const noexcept {
    return tau_max_[joint] * kTwoOverPi * std::atan(beta_[joint] * qd);
}

double AtanFriction::slope(int joint, double qd) const noexcept {
    const double bq = beta_[joint] * qd;
    return tau_max_[joint] * kTwoOverPi * beta_[joint] / (1.0 + bq * bq);
}

std::string AtanFriction::describe() const {
    return "atan friction tau_max=[" + list(tau_max_) + "] Nm, beta=[" + list(beta_) + "] s/rad";
}

CoulombViscousFriction::CoulombViscousFriction(const Eigen::VectorXd& coulomb, const Eigen::VectorXd& viscous,
                                               double smoothing)
    : coulomb_(coulomb), viscous_(viscous), smoothing_(smoothing) {
    check_friction_dof(static_cast<int>(coulomb.size()));
    if (coulomb.size() != viscous.size()) throw std::invalid_argument("coulomb and viscous must have the same size");
    check(coulomb_, "coulomb", true);
    check(viscous_, "viscous", true);
    if (!std::isfinite(smoothing) || smoothing < 0.0) throw std::invalid_argument("smoothing must be finite and >= 0");
}

double CoulombViscousFriction::torque(int joint, double qd) const noexcept {
    const double s = smoothing_ > 0.0 ? std::tanh(qd / smoothing_) : (qd > 0.0 ? 1.0 : (qd < 0.0 ? -1.0 : 0.0));
    return coulomb_[joint] * s + viscous_[joint] * qd;
}

double CoulombViscousFriction::slope(int joint, double qd) const noexcept {
    double ds = 0.0;
    if (smoothing_ > 0.0) {
        const double t = std::tanh(qd / smoothing_);
        ds = (1.0 - t * t) / smoothing_;
    }
    return coulomb_[joint] * ds + viscous_[joint];
}

std::string CoulombViscousFriction::describe() const {
    return "Coulomb+viscous friction coulomb=[" + list(coulomb_) + "] Nm, viscous=[" + list(viscous_) +
           "] Nm s/rad, smoothing=" + std::to_string(smoothing_) + " rad/s";
}

}  // namespace natmotion
