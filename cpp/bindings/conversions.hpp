// Conversions between Python objects and the core's types, and the argument checks the binding files
// share (the conventions are stated in module.cpp).
#pragma once

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every file: type casters must be the same in all of them
#include <Eigen/Core>
#include <kdl/frames.hpp>

#include "natmotion/model/model.hpp"

namespace natmotion_python {

namespace py = pybind11;
namespace nm = natmotion;

using Vector = Eigen::VectorXd;
using FloatArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ------------------------------------------------------------------------------------------------
// Messages

std::string number(double v);
std::string shape_string(const py::array& a);
std::string type_name(py::handle obj);

// ------------------------------------------------------------------------------------------------
// Input conversion

//! Any array-like of real numbers -> C-ordered float64 array (no size check yet).
FloatArray float_array(py::handle obj, const std::string& name);
void check_finite(const FloatArray& a, const std::string& name);
//! A 1-D vector of exactly `expected` finite entries.
Vector to_vector(py::handle obj, const std::string& name, Eigen::Index expected);
//! Every entry of v within [-bound, bound] (ValueError naming the entry and the bound).
Vector within_bound(Vector v, const std::string& name, double bound, const char* unit);
//! A finite real scalar.
double to_scalar(double v, const std::string& name);
//! A 4 x 4 homogeneous transform: finite, bottom row [0 0 0 1], proper orthonormal rotation.
KDL::Frame to_frame(py::handle obj, const std::string& name);
bool is_scalar(py::handle obj, const std::string& name);

//! obj as a reference to the bound class T; TypeError naming the argument otherwise.
template <class T>
T& object_arg(py::handle obj, const std::string& name, const char* expected) {
    if (obj.is_none() || !py::isinstance<T>(obj)) {
        throw py::type_error(name + " must be " + expected + ", got " + type_name(obj));
    }
    return obj.cast<T&>();
}

//! obj as a shared_ptr to the bound class T (None -> nullptr when none_ok); TypeError otherwise.
template <class T>
std::shared_ptr<T> shared_arg(py::handle obj, const std::string& name, const char* expected, bool none_ok = false) {
    if (obj.is_none() && none_ok) return nullptr;
    if (obj.is_none() || !py::isinstance<T>(obj)) {
        throw py::type_error(name + " must be " + expected + (none_ok ? " or None" : "") + ", got " + type_name(obj));
    }
    return obj.cast<std::shared_ptr<T>>();
}

// ------------------------------------------------------------------------------------------------
// Output conversion (fresh C-ordered float64 arrays)

template <class Derived>
py::array_t<double> matrix_out(const Eigen::MatrixBase<Derived>& m) {
    py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
    auto r = out.template mutable_unchecked<2>();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
        for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
    }
    return out;
}

template <class Derived>
py::array_t<double> vector_out(const Eigen::MatrixBase<Derived>& v) {
    py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
    auto r = out.template mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < v.size(); ++i) r(i) = v(i);
    return out;
}

Eigen::Matrix4d frame_matrix(const KDL::Frame& f);

// ------------------------------------------------------------------------------------------------
// Option fields

//! A field of an options struct S that has a validate(): the setter assigns on a copy and keeps it only
//! when S::validate() accepts it (ValueError naming the field, the value and the bound otherwise).
template <class S, class T>
void validated_field(py::class_<S>& c, const char* name, T S::* field, const char* doc) {
    c.def_property(
        name, [field](const S& s) { return s.*field; },
        [field](S& s, T v) {
            S changed = s;
            changed.*field = v;
            changed.validate();
            s = changed;
        },
        doc);
}

}  // namespace natmotion_python
