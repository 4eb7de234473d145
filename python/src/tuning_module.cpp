// Entry point of the compiled extension cdcr._tuning: controller tuning (bind_tuning.cpp),
// the one part of the package on pagmo2 and TBB. The package imports it when cdcr.tune or
// cdcr.evaluate_candidate is first called (python/cdcr/__init__.py).
#include "bindings.hpp"
#include "cdcr/io/tuning_yaml.hpp"

PYBIND11_MODULE(_tuning, m) {
  m.doc() = "cdcr._tuning: compiled bindings of the cdcr tuning component. Use cdcr.tune and cdcr.evaluate_candidate.";
  // The library's InvalidParameter raises the package's cdcr.InvalidParameter here too.
  static py::handle invalid = py::object(py::module_::import("cdcr._cdcr").attr("InvalidParameter")).release();
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cdcr::InvalidParameter& e) {
      PyErr_SetString(invalid.ptr(), e.what());
    }
  });
  cdcr::python::bindTuning(m);
  // Campaigns whose base is a tuning file (cdcr.campaign): the same bindings as
  // cdcr._cdcr._campaign, in this module's copy of the library, with the tuning part installed.
  cdcr::io::enableTuningCampaigns();
  cdcr::python::bindCampaign(m);
}
