// Binding of the trace module (curves on surfaces by ODEs): conversions only.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bindTrace(py::module_& m) {
  (void)m;  // filled by the trace module's binding
}
