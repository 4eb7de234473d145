// The Python module `_cdcr`: one bind_*.cpp per library folder, each a thin layer that
// converts arguments, calls the library and converts results (no physics here).
// Adding a part (tuning, trajectories, ...) = a new bind_<part>.cpp with a
// `void bind<Part>(py::module_&)`, declared below and called from module.cpp.
//
// Docstrings: CDCR_DOC_<Name> / CDCR_DOC_<Struct>_<field> are generated from the headers'
// doc comments (python/gen_docstrings.py); only what exists in Python alone (argument
// shapes, return types) is written here.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"
#include "cdcr/simulation/simulate.hpp"
#include "cdcr_docstrings.hpp"

namespace py = pybind11;

PYBIND11_MAKE_OPAQUE(std::vector<cdcr::Module>);

namespace cdcr::python {

void bindModel(py::module_& m);
void bindKinematics(py::module_& m);
void bindDynamics(py::module_& m);
void bindSimulation(py::module_& m);
void bindControl(py::module_& m);
void bindStatics(py::module_& m);
void bindTuning(py::module_& m);
void bindTrajectory(py::module_& m);
void bindPlant(py::module_& m);
void bindCampaign(py::module_& m);

/// A Table (named columns on the output grid) as a dict name -> 1-D float64 array, in the
/// column order of the CSV files the CLI writes.
py::dict tableToDict(const Table& table);

/// Throws std::invalid_argument (Python: ValueError) naming `what` if an entry of v is not
/// finite (the check the CLI makes of every number it reads).
void checkFinite(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& v);

/// Throws std::invalid_argument (Python: ValueError) naming `what` if v.size() != n.
void checkSize(const char* what, Eigen::Index size, Eigen::Index n);

/// A writable numpy view of a fixed-size vector member of `owner` (which it keeps alive):
/// `module.inertia *= 1.1` and `module.inertia[2] = 1e-6` edit the member in place.
py::array_t<double> memberView(py::handle owner, Eigen::Vector3d& member);

/// "[a, b, ...]" with each number as Python's repr prints it (shortest round trip).
std::string reprList(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace cdcr::python
