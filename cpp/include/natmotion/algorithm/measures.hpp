#pragma once
//! The posture measures of docs/method.md, eqs. (8)-(18), plus a joint-limit barrier, and their exact
//! gradients with respect to q, in reverse mode: the terms' adjoints dc/d Lambda_b^-1 and dc/d J_bar_b
//! are summed and pulled back once through J_bar = X Lambda, Lambda^-1 = J_b X and X = A^-1 J_b^T to
//! dc/dA and dc/dJ, then dc/dq_k = <dA/dq_k, dc/dA> + <dJ/dq_k, dc/dJ> (Frobenius products, dA/dq_k
//! and dJ/dq_k from derivatives.hpp). compute_operational_space_derivatives is the forward-mode
//! counterpart (every d Lambda_b^-1/dq_k and d J_bar_b/dq_k), kept as a public reference.
//!
//! A Measure is a weighted sum of terms, c = sum_t weight_t * value_t / scale_t. Every measure is
//! to be minimised. Term values (SI units):
//!   mass                 -det(Lambda_v^-1)                                   (8), [kg^-3]
//!   inertia              -det(Lambda_w^-1)                                   (8) on Lambda_w, [(kg m^2)^-3]
//!   directional_mass     (u^T Lambda_v^-1 u)^e, e = +1 inverse mass 1/m_u, e = -1 mass m_u (10)-(12)
//!   directional_inertia  (u^T Lambda_w^-1 u)^e                               (10)-(12)
//!   friction_force       sum_i ||Jv_bar^T tau_f(Jv_bar s e_i)||^2, s in [m/s] (15), [N^2]
//!   friction_torque      sum_i ||Jw_bar^T tau_f(Jw_bar s e_i)||^2, s in [rad/s] (16), [(Nm)^2]
//!   directional_friction_force  ||Jv_bar^T tau_f(Jv_bar s u)||^2             (13)-(14)
//!   directional_friction_torque ||Jw_bar^T tau_f(Jw_bar s u)||^2             (13)-(14)
//!   joint_limits         sum_i ((m_i - d_i)/m_i)^3 over joints whose distance d_i to a limit is
//!                        below the margin m_i = margin * range_i; zero elsewhere (dimensionless,
//!                        twice continuously differentiable)
//! (9) is mass + inertia with weights w_v, w_w; (11) is directional_mass with weight -1, e = +1;
//! (17) is friction_force + friction_torque; (18) is any weighted sum. Normalisation for (18):
//! normalize_at(q0) sets every term's scale to |value_t(q0)|, so each normalised term starts at
//! +-1 and the weights are the relative importance at the start pose (joint_limits keeps scale 1).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "natmotion/algorithm/friction.hpp"
#include "natmotion/model/data.hpp"
#include "natmotion/model/model.hpp"

namespace natmotion {

struct MeasureTerm {
    //! One entry of kMeasureKinds per kind, in this order.
    enum class Kind {
        mass,
        inertia,
        directional_mass,
        directional_inertia,
        friction_force,
        friction_torque,
        directional_friction_force,
        directional_friction_torque,
        joint_limits,
    };
    Kind kind = Kind::mass;
    double weight = 1.0;
    double scale = 1.0;                                    //!< the term enters as weight * value / scale
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  //!< unit direction u (directional kinds)
    int exponent = 1;                                      //!< directional mass/inertia: +1 or -1
    double speed = 0.05;                                   //!< potential speed, [m/s] or [rad/s] (friction kinds)
    double margin = 0.1;                                   //!< joint_limits: fraction of each range

    static constexpr double kDefaultLinearSpeed = 0.05;   //!< in [m/s], Petersen 2015
    static constexpr double kDefaultAngularSpeed = 0.05;  //!< in [rad/s]
    static constexpr double kDefaultMargin = 0.1;         //!< joint_limits, fraction of each joint's range

    //! A term of any kind with that kind's default parameters (kMeasureKinds).
    static MeasureTerm of_kind(Kind kind, double weight = 1.0);
    static MeasureTerm mass(double weight = 1.0);
    static MeasureTerm inertia(double weight = 1.0);
    static MeasureTerm directional_mass(const Eigen::Vector3d& u, int exponent = 1, double weight = 1.0);
    static MeasureTerm directional_inertia(const Eigen::Vector3d& u, int exponent = 1, double weight = 1.0);
    static MeasureTerm friction_force(double speed = kDefaultLinearSpeed, double weight = 1.0);
    static MeasureTerm friction_torque(double speed = kDefaultAngularSpeed, double weight = 1.0);
    static MeasureTerm directional_friction_force(const Eigen::Vector3d& u, double speed = kDefaultLinearSpeed,
                                                  double weight = 1.0);
    static MeasureTerm directional_friction_torque(const Eigen::Vector3d& u, double speed = kDefaultAngularSpeed,
                                                   double weight = 1.0);
    static MeasureTerm joint_limits(double margin = kDefaultMargin, double weight = 1.0);

    bool uses_friction() const;
    bool uses_linear_block() const;
    bool uses_angular_block() const;
    std::string name() const;
    //! Throws std::invalid_argument naming the field, its value and its bound (kMeasureKinds) when a
    //! parameter this kind uses is out of bounds (setup time; Measure's constructor calls it).
    void validate() const;
};

//! Which operational-space block (docs/method.md eq. 6) a term reads.
enum class MeasureBlock { none, linear, angular };
//! How a term's value is formed from its block.
enum class MeasureForm {
    determinant,           //!< -det(Lambda^-1) of the block, (8)
    directional,           //!< (u^T Lambda^-1 u)^e, (10)-(12)
    friction,              //!< friction felt at the tool for potential speeds s e_i, (15)-(16)
    directional_friction,  //!< the same for one direction u, (13)-(14)
    joint_limits,          //!< the barrier of the joint limits (no block)
};

//! Bounds of one parameter of a kind: lower < value <= upper, in unit (used: the kind reads it).
struct MeasureParameter {
    bool used = false;
    double default_value = 0.0;
    double lower = 0.0;  //!< exclusive
    double upper = 0.0;  //!< inclusive
    const char* unit = "";
};

//! Everything that depends on a term's kind, in one place: the factories, name(), the uses_* flags,
//! validate() and Measure's evaluation read it; the Python bindings expose it (natmotion.MEASURE_KINDS).
struct MeasureKindTraits {
    MeasureTerm::Kind kind;
    const char* name;
    const char* value;       //!< the term's value in words and symbols
    const char* equation;    //!< in docs/method.md ("" for the joint-limit barrier of this project)
    const char* value_unit;  //!< unit of the raw term value
    MeasureForm form;
    MeasureBlock block;
    bool direction;           //!< reads a unit direction u (|u| = 1 within kUnitDirectionTolerance), [1]
    bool exponent;            //!< reads an exponent e in {+1, -1}
    MeasureParameter speed;   //!< potential speed s of the friction forms
    MeasureParameter margin;  //!< joint_limits: the barrier's width as a fraction of each joint's range
    constexpr bool uses_friction() const {
        return form == MeasureForm::friction || form == MeasureForm::directional_friction;
    }
};

//! How far |u| of a directional term may be from 1.
constexpr double kUnitDirectionTolerance = 1e-9;

namespace measure_kinds_detail {
constexpr MeasureParameter none{};
constexpr MeasureParameter linear_speed{true, MeasureTerm::kDefaultLinearSpeed, 0.0, kMaxSpeed, "m/s"};
constexpr MeasureParameter angular_speed{true, MeasureTerm::kDefaultAngularSpeed, 0.0, kMaxSpeed, "rad/s"};
// At most half of the range: the two margins of a joint then never overlap.
constexpr MeasureParameter margin{true, MeasureTerm::kDefaultMargin, 0.0, 0.5, "(fraction of the joint's range)"};
}  // namespace measure_kinds_detail

inline constexpr MeasureKindTraits kMeasureKinds[] = {
    {MeasureTerm::Kind::mass, "mass", "-det(Lambda_v^-1)", "(8)", "kg^-3", MeasureForm::determinant,
     MeasureBlock::linear, false, false, measure_kinds_detail::none, measure_kinds_detail::none},
    {MeasureTerm::Kind::inertia, "inertia", "-det(Lambda_w^-1)", "(8)", "(kg m^2)^-3", MeasureForm::determinant,
     MeasureBlock::angular, false, false, measure_kinds_detail::none, measure_kinds_detail::none},
    {MeasureTerm::Kind::directional_mass, "directional_mass",
     "(u^T Lambda_v^-1 u)^e: e = +1 the inverse mass 1/m_u, e = -1 the effective mass m_u along u", "(10)-(12)",
     "1/kg or kg", MeasureForm::directional, MeasureBlock::linear, true, true, measure_kinds_detail::none,
     measure_kinds_detail::none},
    {MeasureTerm::Kind::directional_inertia, "directional_inertia",
     "(u^T Lambda_w^-1 u)^e: e = +1 the inverse inertia 1/I_u, e = -1 the inertia I_u about u", "(10)-(12)",
     "1/(kg m^2) or kg m^2", MeasureForm::directional, MeasureBlock::angular, true, true, measure_kinds_detail::none,
     measure_kinds_detail::none},
    {MeasureTerm::Kind::friction_force, "friction_force",
     "friction force felt at the tool, sum over the base axes e_i of ||Jv_bar^T tau_f(Jv_bar s e_i)||^2", "(15)", "N^2",
     MeasureForm::friction, MeasureBlock::linear, false, false, measure_kinds_detail::linear_speed,
     measure_kinds_detail::none},
    {MeasureTerm::Kind::friction_torque, "friction_torque",
     "friction torque felt at the tool, sum over the base axes e_i of ||Jw_bar^T tau_f(Jw_bar s e_i)||^2", "(16)",
     "(Nm)^2", MeasureForm::friction, MeasureBlock::angular, false, false, measure_kinds_detail::angular_speed,
     measure_kinds_detail::none},
    {MeasureTerm::Kind::directional_friction_force, "directional_friction_force", "||Jv_bar^T tau_f(Jv_bar s u)||^2",
     "(13)-(14)", "N^2", MeasureForm::directional_friction, MeasureBlock::linear, true, false,
     measure_kinds_detail::linear_speed, measure_kinds_detail::none},
    {MeasureTerm::Kind::directional_friction_torque, "directional_friction_torque", "||Jw_bar^T tau_f(Jw_bar s u)||^2",
     "(13)-(14)", "(Nm)^2", MeasureForm::directional_friction, MeasureBlock::angular, true, false,
     measure_kinds_detail::angular_speed, measure_kinds_detail::none},
    {MeasureTerm::Kind::joint_limits, "joint_limits",
     "joint-limit barrier, sum_i ((m_i - d_i)/m_i)^3 over the joints whose distance d_i to a limit is below "
     "m_i = margin * (upper_i - lower_i), zero elsewhere (twice continuously differentiable; joints without "
     "finite limits skipped)",
     "", "1", MeasureForm::joint_limits, MeasureBlock::none, false, false, measure_kinds_detail::none,
     measure_kinds_detail::margin},
};
inline constexpr int kMeasureKindCount = static_cast<int>(sizeof kMeasureKinds / sizeof kMeasureKinds[0]);

//! The traits of a kind.
constexpr const MeasureKindTraits& traits(MeasureTerm::Kind kind) { return kMeasureKinds[static_cast<int>(kind)]; }

namespace measure_kinds_detail {
constexpr bool indexed_by_kind() {
    for (int i = 0; i < kMeasureKindCount; ++i) {
        if (static_cast<int>(kMeasureKinds[i].kind) != i) return false;
    }
    return static_cast<int>(MeasureTerm::Kind::joint_limits) == kMeasureKindCount - 1;
}
}  // namespace measure_kinds_detail
static_assert(measure_kinds_detail::indexed_by_kind(), "kMeasureKinds: one entry per MeasureTerm::Kind, in enum order");

class Measure {
public:
    //! Validates the terms against the model (throws std::invalid_argument naming the bad field).
    //! friction is required when a friction term is present and must have model.dof() joints.
    Measure(const RobotModel& model, std::vector<MeasureTerm> terms,
            std::shared_ptr<const FrictionModel> friction = nullptr);

    //! c(q). Leaves in data the kinematics, A and the operational-space blocks the terms use
    //! (compute_operational_blocks), at q. term_values, if given, receives each
    //! term's raw value (terms().size() entries).
    double value(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                 double* term_values = nullptr) const noexcept;

    //! c(q) and its gradient dc/dq (model.dof() entries), in reverse mode (see the top of this file);
    //! also leaves dA/dq_k and dJ/dq_k (compute_derivatives) in data unless no term uses a block.
    //! Real-time safe.
    double value_and_gradient(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                              Eigen::Ref<Eigen::VectorXd> gradient, double* term_values = nullptr) const noexcept;

    //! Set each term's scale to |value_t(q)| (1 where that is zero or not finite; joint_limits keeps 1).
    void normalize_at(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

    const std::vector<MeasureTerm>& terms() const { return terms_; }
    const std::shared_ptr<const FrictionModel>& friction() const { return friction_; }

private:
    double evaluate(const RobotModel& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                    Eigen::VectorXd* gradient, double* term_values) const noexcept;

    std::vector<MeasureTerm> terms_;
    std::shared_ptr<const FrictionModel> friction_;
    bool needs_linear_ = false;
    bool needs_angular_ = false;
};

//! Forward mode: d Lambda_v^-1/dq_k, d Jv_bar/dq_k (and the angular block) for every k -> data.dlambda_*_dq,
//! data.dj*_bar_dq. Needs compute_operational_space and compute_derivatives at the same q. Measure does
//! not use it (its reverse mode never forms these); it serves callers that need the derivatives themselves.
void compute_operational_space_derivatives(Data& data, bool linear = true, bool angular = true) noexcept;

}  // namespace natmotion
