#include "conversions.hpp"

#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace natmotion_python {

// ------------------------------------------------------------------------------------------------
// Messages

std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

std::string shape_string(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) {
        s += (d ? ", " : "") + std::to_string(a.shape(d));
    }
    if (a.ndim() == 1) s += ",";
    return s + ")";
}

namespace {

//! "[i]" or "[i, j, ...]" for a flat index into a C-ordered array.
std::string index_string(py::ssize_t flat, const py::array& a) {
    std::vector<py::ssize_t> idx(static_cast<std::size_t>(a.ndim()));
    for (py::ssize_t d = a.ndim() - 1; d >= 0; --d) {
        idx[static_cast<std::size_t>(d)] = flat % a.shape(d);
        flat /= a.shape(d);
    }
    std::string s = "[";
    for (std::size_t d = 0; d < idx.size(); ++d) s += (d ? ", " : "") + std::to_string(idx[d]);
    return s + "]";
}

}  // namespace

std::string type_name(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")).cast<std::string>(); }

// ------------------------------------------------------------------------------------------------
// Input conversion

FloatArray float_array(py::handle obj, const std::string& name) {
    if (obj.is_none()) throw py::type_error(name + " must be an array of real numbers, got None");
    // Fast path: already a C-contiguous float64 array.
    if (py::array_t<double, py::array::c_style>::check_(obj)) return py::reinterpret_borrow<FloatArray>(obj);
    py::module_ np = py::module_::import("numpy");
    py::object arr;
    try {
        arr = np.attr("asarray")(obj);
    } catch (py::error_already_set& e) {
        const std::string text = name + " must be an array of real numbers: " + py::str(e.value()).cast<std::string>();
        if (e.matches(PyExc_ValueError)) throw py::value_error(text);
        throw py::type_error(text);
    }
    const std::string kind = arr.attr("dtype").attr("kind").cast<std::string>();
    if (kind == "O") {
        try {
            arr = arr.attr("astype")("float64");
        } catch (py::error_already_set& e) {
            throw py::type_error(name + " must be an array of real numbers: " + py::str(e.value()).cast<std::string>());
        }
    } else if (kind != "b" && kind != "i" && kind != "u" && kind != "f") {
        throw py::type_error(name + " must be an array of real numbers, got dtype " +
                             py::str(arr.attr("dtype")).cast<std::string>());
    }
    FloatArray out = FloatArray::ensure(arr);
    if (!out) throw py::type_error(name + " could not be converted to a float64 array");
    return out;
}

void check_finite(const FloatArray& a, const std::string& name) {
    const double* p = a.data();
    for (py::ssize_t i = 0; i < a.size(); ++i) {
        if (!std::isfinite(p[i])) {
            throw py::value_error(name + index_string(i, a) + " must be finite, got " + number(p[i]));
        }
    }
}

Vector to_vector(py::handle obj, const std::string& name, Eigen::Index expected) {
    const FloatArray a = float_array(obj, name);
    if (a.ndim() != 1) {
        throw py::value_error(name + " must be a 1-D array with " + std::to_string(expected) + " entries, got " +
                              (a.ndim() == 0 ? std::string("a scalar") : "shape " + shape_string(a)));
    }
    if (a.shape(0) != expected) {
        throw py::value_error(name + " must have " + std::to_string(expected) + " entries, got " +
                              std::to_string(a.shape(0)));
    }
    check_finite(a, name);
    return Eigen::Map<const Vector>(a.data(), expected);
}

Vector within_bound(Vector v, const std::string& name, double bound, const char* unit) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (std::abs(v[i]) > bound) {
            throw py::value_error(name + "[" + std::to_string(i) + "] = " + number(v[i]) + " is beyond the bound |" +
                                  name + "| <= " + number(bound) + " " + unit);
        }
    }
    return v;
}

double to_scalar(double v, const std::string& name) {
    if (!std::isfinite(v)) throw py::value_error(name + " must be finite, got " + number(v));
    return v;
}

KDL::Frame to_frame(py::handle obj, const std::string& name) {
    const FloatArray a = float_array(obj, name);
    if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
        throw py::value_error(name + " must be a 4x4 homogeneous transform, got " +
                              (a.ndim() == 0 ? std::string("a scalar") : "shape " + shape_string(a)));
    }
    check_finite(a, name);
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> t(a.data());
    const Eigen::RowVector4d bottom(0.0, 0.0, 0.0, 1.0);
    if ((t.row(3) - bottom).cwiseAbs().maxCoeff() > 1e-9) {
        throw py::value_error(name + " must have the bottom row [0, 0, 0, 1]");
    }
    const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
    const double error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (error > 1e-6) {
        throw py::value_error(
            name + " rotation (upper-left 3x3 block) must be orthonormal, max |R^T R - I| = " + number(error));
    }
    if (r.determinant() < 0.0) {
        throw py::value_error(name + " rotation (upper-left 3x3 block) must be a proper rotation (det +1), got det -1");
    }
    // Remove the residual (<= 1e-6) non-orthogonality: the nearest rotation, U V^T.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d m = svd.matrixU() * svd.matrixV().transpose();
    return KDL::Frame(KDL::Rotation(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)),
                      KDL::Vector(t(0, 3), t(1, 3), t(2, 3)));
}

bool is_scalar(py::handle obj, const std::string& name) { return float_array(obj, name).ndim() == 0; }

// ------------------------------------------------------------------------------------------------
// Output conversion

Eigen::Matrix4d frame_matrix(const KDL::Frame& f) {
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) t(i, j) = f.M(i, j);
        t(i, 3) = f.p[i];
    }
    return t;
}

}  // namespace natmotion_python
