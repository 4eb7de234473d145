// Entry point of the compiled extension cdcr._cdcr (see bindings.hpp).
#include "bindings.hpp"
#include "cdcr/version.hpp"

#include <cmath>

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
  cdcr::python::bindTuning(m);
  cdcr::python::bindTrajectory(m);
  cdcr::python::bindPlant(m);
}

namespace cdcr::python {

py::dict tableToDict(const Table& table) {
  py::dict d;
  const Eigen::Index n = table.values.rows();
  for (std::size_t j = 0; j < table.names.size(); ++j) {
    py::array_t<double> a(n);
    auto w = a.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < n; ++i) w(i) = table.values(i, static_cast<Eigen::Index>(j));
    d[py::str(table.names[j])] = a;
  }
  return d;
}

void checkFinite(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& v) {
  for (Eigen::Index j = 0; j < v.cols(); ++j)
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      if (!std::isfinite(v(i, j)))
        throw std::invalid_argument(std::string(what) + ": must be finite, got " + std::to_string(v(i, j)) + " at index " +
                                    std::to_string(v.cols() == 1 ? i : i * v.cols() + j));
}

void checkSize(const char* what, Eigen::Index size, Eigen::Index n) {
  if (size != n)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                                std::to_string(size));
}

}  // namespace cdcr::python
