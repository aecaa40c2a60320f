#pragma once
//! Joint friction models tau_f(qd), per joint. A model is a parameter of the measures and of the
//! simulation, never a constant.

#include <memory>
#include <string>

#include <Eigen/Core>

namespace natmotion {

//! The number of joints of a friction model: dof >= 1, else std::invalid_argument
//! "dof must be >= 1, got <dof>"; returns dof. The constructors below check it.
int check_friction_dof(int dof);

class FrictionModel {
public:
    virtual ~FrictionModel() = default;
    //! Number of joints the model has parameters for.
    virtual int dof() const = 0;
    //! Friction torque of joint `joint` at joint speed qd [rad/s], in [Nm] (opposes nothing: the sign is qd's).
    virtual double torque(int joint, double qd) const noexcept = 0;
    //! d torque / d qd of joint `joint` at qd, in [Nm s/rad].
    virtual double slope(int joint, double qd) const noexcept = 0;
    virtual std::string describe() const = 0;
};

//! Smoothed Coulomb friction, docs/method.md eq. (23): tau = tau_max (2/pi) atan(beta qd).
//! Defaults: tau_max = 1.5 Nm (the LWR 4+ joint impedance's nominal sliding torque, Petersen 2015)
//! and beta = 100 s/rad, chosen from physics: the law is then within 7 % of Coulomb friction at
//! 0.1 rad/s, the joint speed a 5 cm/s tool speed gives on a 0.5 m lever, and within 1 % above 0.64 rad/s.
class AtanFriction : public FrictionModel {
public:
    static constexpr double kDefaultTauMax = 1.5;  //!< in [Nm]
    static constexpr double kDefaultBeta = 100.0;  //!< in [s/rad]

    AtanFriction(int dof, double tau_max = kDefaultTauMax, double beta = kDefaultBeta);
    //! Per-joint parameters; throws std::invalid_argument on sizes or non-positive/non-finite values.
    AtanFriction(const Eigen::VectorXd& tau_max, const Eigen::VectorXd& beta);

    int dof() const override { return static_cast<int>(tau_max_.size()); }
    double torque(int joint, double qd) const noexcept override;
    double slope(int joint, double qd) const noexcept override;
    std::string describe() const override;
    const Eigen::VectorXd& tau_max() const { return tau_max_; }
    const Eigen::VectorXd& beta() const { return beta_; }

private:
    Eigen::VectorXd tau_max_;
    Eigen::VectorXd beta_;
};

//! Coulomb plus viscous friction: tau = coulomb * s(qd) + viscous * qd, with s = tanh(qd / smoothing)
//! (smoothing speed in [rad/s]; 0 gives the sign function, whose slope is taken as 0).
class CoulombViscousFriction : public FrictionModel {
public:
    CoulombViscousFriction(const Eigen::VectorXd& coulomb, const Eigen::VectorXd& viscous, double smoothing = 1e-3);

    int dof() const override { return static_cast<int>(coulomb_.size()); }
    double torque(int joint, double qd) const noexcept override;
    double slope(int joint, double qd) const noexcept override;
    std::string describe() const override;
    const Eigen::VectorXd& coulomb() const { return coulomb_; }
    const Eigen::VectorXd& viscous() const { return viscous_; }
    double smoothing() const { return smoothing_; }

private:
    Eigen::VectorXd coulomb_;
    Eigen::VectorXd viscous_;
    double smoothing_;
};

}  // namespace natmotion
