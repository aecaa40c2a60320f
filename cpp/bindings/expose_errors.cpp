// The exceptions of natmotion._core: ModelError (a ValueError), FileNotFoundError.

#include "natmotion/model.hpp"

#include "bindings.hpp"

namespace natmotion_python {

using namespace pybind11::literals;

void bind_errors(py::module_& m) {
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
