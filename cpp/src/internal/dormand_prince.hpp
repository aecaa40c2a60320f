#pragma once
//! Internal (not installed): the one Dormand-Prince 5 tableau of the library, shared by
//! cpp/src/simulation.cpp and the benchmarks (bench/bench_step.cpp) so that both integrate alike.
//! The six stages and the fifth-order weights of DP5(4) (b7 = 0): a fixed step has no use for the
//! embedded error estimate or the seventh, first-same-as-last stage. Boost.Odeint is header-only.

#include <boost/array.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include <Eigen/Core>

namespace natmotion::internal {

//! Odeint's generic explicit Runge-Kutta stepper on an Eigen state of any size.
using DormandPrince5 =
    boost::numeric::odeint::explicit_generic_rk<6, 5, Eigen::VectorXd, double, Eigen::VectorXd, double,
                                                boost::numeric::odeint::vector_space_algebra>;

//! A stepper with the DP5 tableau; call adjust_size(state) before the first (real-time) step.
inline DormandPrince5 make_dormand_prince5() {
    const boost::array<double, 1> a1 = {{1.0 / 5.0}};
    const boost::array<double, 2> a2 = {{3.0 / 40.0, 9.0 / 40.0}};
    const boost::array<double, 3> a3 = {{44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0}};
    const boost::array<double, 4> a4 = {{19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0}};
    const boost::array<double, 5> a5 = {
        {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0}};
    const boost::array<double, 6> b = {
        {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}};
    const boost::array<double, 6> c = {{0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0}};
    const DormandPrince5::coef_a_type a = boost::fusion::make_vector(a1, a2, a3, a4, a5);
    return DormandPrince5(a, b, c);
}

}  // namespace natmotion::internal
