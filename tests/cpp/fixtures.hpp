#pragma once
// Shared test fixtures: the LWR 4+ from the source tree, random configurations, finite differences.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "natmotion/natmotion.hpp"

namespace fixtures {

inline std::string lwr_path() { return std::string(NATMOTION_SOURCE_DIR) + "/models/kuka_lwr4plus.urdf"; }

inline std::shared_ptr<const natmotion::RobotModel> lwr() { return natmotion::load_urdf_file(lwr_path()); }

//! Whether terms hold a term of every kind of natmotion::kMeasureKinds (a test that lists kinds by
//! hand must not miss one added to the table).
inline bool covers_every_kind(const std::vector<natmotion::MeasureTerm>& terms) {
    for (const natmotion::MeasureKindTraits& k : natmotion::kMeasureKinds) {
        bool found = false;
        for (const natmotion::MeasureTerm& t : terms) found = found || t.kind == k.kind;
        if (!found) return false;
    }
    return true;
}

//! Uniform within the joint limits, shrunk by `margin` [rad] so finite differences stay inside.
inline Eigen::VectorXd random_configuration(const natmotion::RobotModel& m, std::mt19937& rng, double margin = 0.05) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
        std::uniform_real_distribution<double> u(m.lower_limits[i] + margin, m.upper_limits[i] - margin);
        q[i] = u(rng);
    }
    return q;
}

//! Sixth-order central difference of a scalar function along each coordinate.
template <class F>
Eigen::VectorXd central_difference(F&& f, const Eigen::VectorXd& q, double h = 1e-3) {
    Eigen::VectorXd g(q.size());
    for (int k = 0; k < q.size(); ++k) {
        auto at = [&](double s) {
            Eigen::VectorXd x = q;
            x[k] += s * h;
            return f(x);
        };
        g[k] = (45.0 * (at(1) - at(-1)) - 9.0 * (at(2) - at(-2)) + (at(3) - at(-3))) / (60.0 * h);
    }
    return g;
}

}  // namespace fixtures
