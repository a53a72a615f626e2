// The extension module garrt._garrt: the C++ library under the pure-Python package garrt
// (python/garrt/), which gives it its scikit-learn-style face.

#include "common.hpp"
#include "garrt/error.hpp"

namespace garrt::python {
namespace {

void translate_exceptions(py::module_& m) {
  static py::exception<NumericalError> numerical(m, "NumericalError", PyExc_ArithmeticError);
  numerical.attr("__doc__") =
      "A computation that failed in floating point for valid input (garrt::NumericalError): a density that is not "
      "log-concave where adaptive rejection needs it, a slice that does not shrink. An ArithmeticError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetObject(PyExc_ValueError, decoded(e.what()).ptr());
    } catch (const ParseError& e) {
      PyErr_SetObject(PyExc_ValueError, decoded(e.what()).ptr());
    } catch (const IoError& e) {
      PyErr_SetObject(PyExc_OSError, decoded(e.what()).ptr());
    } catch (const NumericalError& e) {
      PyErr_SetObject(numerical.ptr(), decoded(e.what()).ptr());
    }
  });
}

}  // namespace
}  // namespace garrt::python

PYBIND11_MODULE(_garrt, m) {
  using namespace garrt::python;
  m.doc() = "GARRT's C++ library (the garrt package wraps it)";
  translate_exceptions(m);
  bind_density(m);
  bind_fit(m);
  bind_planning(m);
  bind_motion(m);
}
