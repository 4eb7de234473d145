// Entry point of the compiled extension cdcr._cdcr (see bindings.hpp). The tuning
// bindings are the separate extension cdcr._tuning (tuning_module.cpp), imported when first
// used, so that `import cdcr` does not load pagmo2 and TBB.
#include "bindings.hpp"
#include "cdcr/version.hpp"

PYBIND11_MODULE(_cdcr, m) {
  m.doc() =
      "cdcr._cdcr: compiled bindings of the cdcr C++ library (SI units throughout). "
      "Import the package `cdcr`, which re-exports these.";
  // InvalidParameter derives from std::invalid_argument: in Python a ValueError subclass,
  // with the library's message (field and value) unchanged.
  py::register_exception<cdcr::InvalidParameter>(m, "InvalidParameter", PyExc_ValueError);
  m.attr("__version__") = cdcr::kVersion;
  cdcr::python::bindModel(m);
  cdcr::python::bindKinematics(m);
  cdcr::python::bindDynamics(m);
  cdcr::python::bindSimulation(m);
  cdcr::python::bindControl(m);
  cdcr::python::bindStatics(m);
  cdcr::python::bindTrajectory(m);
  cdcr::python::bindPlant(m);
}
