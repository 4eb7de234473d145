// Entry point of the compiled extension cdcr._cdcr (see bindings.hpp). The tuning
// bindings are the separate extension cdcr._tuning (tuning_module.cpp), imported when first
// used, so that `import cdcr` does not load pagmo2 and TBB.
#include "bindings.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/version.hpp"

PYBIND11_MODULE(_cdcr, m) {
  m.doc() =
      "cdcr._cdcr: compiled bindings of the cdcr C++ library (SI units throughout). "
      "Import the package `cdcr`, which re-exports these.";
  // InvalidParameter derives from std::invalid_argument: in Python a ValueError subclass,
  // with the library's message (field and value) unchanged.
  py::register_exception<cdcr::InvalidParameter>(m, "InvalidParameter", PyExc_ValueError);
  m.attr("__version__") = cdcr::kVersion;
  m.def(
      "build_info",
      [] {
        const cdcr::io::BuildInfo b = cdcr::io::buildInfo();
        py::dict d;
        d["version"] = b.version;
        d["revision"] = b.revision;
        d["dirty"] = b.dirty;
        d["compiler"] = b.compiler;
        d["build_type"] = b.build_type;
        return d;
      },
      "How this cdcr was built: version, revision (the git commit, 'unknown' outside a checkout), dirty, compiler, "
      "build_type (as provenance.json's cdcr and build keys).");
  cdcr::python::bindModel(m);
  cdcr::python::bindKinematics(m);
  cdcr::python::bindDynamics(m);
  cdcr::python::bindSimulation(m);
  cdcr::python::bindControl(m);
  cdcr::python::bindStatics(m);
  cdcr::python::bindTrajectory(m);
  cdcr::python::bindPlant(m);
  cdcr::python::bindCampaign(m);
}
