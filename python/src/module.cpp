// The extension module posegeo._posegeo; the package posegeo re-exports it.
#include "bindings.hpp"

PYBIND11_MODULE(_posegeo, m) {
  using namespace posegeo::python;
  // Docstrings start with a numpy-style signature line of their own; the types
  // are in _posegeo.pyi.
  py::options options;
  options.disable_function_signatures();
  m.doc() = "posegeo: spatial measures between human poses (compiled part; use the `posegeo` package).";
  m.attr("__version__") = POSEGEO_VERSION;
  // numpy is needed by every array argument; fail at import, not at first use.
  py::module_::import("numpy");
  init_errors(m);
  init_skeleton(m);
  init_kinematics(m);
  init_io(m);
  init_measures(m);
  init_learn(m);
  init_data(m);
  init_load(m);
  init_view(m);
  init_search(m);
}
