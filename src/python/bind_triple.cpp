// Binding of the triple module (triple points of three deforming surfaces): conversions only.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bindTriple(py::module_& m) {
  (void)m;  // filled by the triple module's binding
}
