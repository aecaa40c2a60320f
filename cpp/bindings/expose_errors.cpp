// The exceptions of natmotion._core. The core validates its arguments and options at setup time and
// throws std::invalid_argument naming the field, the value and the bound; what the core checks, the
// bindings do not check again but pass the core's message on: std::invalid_argument is ValueError,
// ModelError (a std::invalid_argument) its subclass natmotion.ModelError, FileNotFoundError Python's.

#include <stdexcept>

#include "natmotion/model/model.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

void bind_errors(py::module_& m) {
    // Registered first, so tried last (after the more specific ModelError and FileNotFoundError).
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const std::invalid_argument& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    auto& model_error = py::register_exception<nm::ModelError>(m, "ModelError", PyExc_ValueError);
    model_error.attr("__doc__") =
        "A problem with a robot description or with the options used to load it (malformed URDF, unknown or "
        "ambiguous links, ...). A subclass of ValueError.";
    // Registered after ModelError, so tried first: a missing file is Python's FileNotFoundError.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const nm::FileNotFoundError& e) {
            PyErr_SetString(PyExc_FileNotFoundError, e.what());
        }
    });
}

}  // namespace natmotion_python
