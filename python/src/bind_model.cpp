// Robot description: Module, Robot, presets, robot files (include/cdcr/model, io/robot_yaml).
#include <pybind11/stl_bind.h>

#include "bindings.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr::python {

void bindModel(py::module_& m) {
  py::class_<Module>(m, "Module", "One constant-curvature module (SI units; every field's unit in its doc).")
      .def(py::init<>())
      .def_readwrite("length", &Module::length, CDCR_DOC_Module_length)
      .def_readwrite("plane_angle", &Module::plane_angle, CDCR_DOC_Module_plane_angle)
      .def_readwrite("mass", &Module::mass, CDCR_DOC_Module_mass)
      .def_readwrite("inertia", &Module::inertia, CDCR_DOC_Module_inertia)
      .def_readwrite("bending_stiffness", &Module::bending_stiffness, CDCR_DOC_Module_bending_stiffness)
      .def_readwrite("damping", &Module::damping, CDCR_DOC_Module_damping)
      .def_readwrite("cable_distance", &Module::cable_distance, CDCR_DOC_Module_cable_distance)
      .def_readwrite("sheets", &Module::sheets, "the rigid sheets the backbone carries (SheetSpec, bound with the plant)")
      .def("__repr__", [](const Module& mo) {
        return "Module(length=" + std::to_string(mo.length) + ", plane_angle=" + std::to_string(mo.plane_angle) +
               ", mass=" + std::to_string(mo.mass) + ")";
      });

  // A list of modules that edits the robot in place: robot.modules[1].mass = 0.03.
  py::bind_vector<std::vector<Module>>(m, "ModuleList", "The modules of a Robot, base to tip (edits act in place).");

  py::class_<Robot>(m, "Robot", CDCR_DOC_Robot)
      .def(py::init<>())
      .def_readwrite("name", &Robot::name, CDCR_DOC_Robot_name)
      .def_readwrite("modules", &Robot::modules, CDCR_DOC_Robot_modules)
      .def_readwrite("gravity", &Robot::gravity, CDCR_DOC_Robot_gravity)
      .def_readwrite("model", &Robot::model, "the mechanics model (ModelSpec: type cc or pcc, segments, mass_distribution)")
      .def_property_readonly("nq", &Robot::nq, CDCR_DOC_Robot_nq)
      .def_property_readonly("ncables", &Robot::ncables, CDCR_DOC_Robot_ncables)
      .def("validate", &Robot::validate,
           CDCR_DOC_Robot_validate " In Python: cdcr.InvalidParameter, a ValueError with the same message.")
      .def("to_yaml", &io::robotToYaml, CDCR_DOC_robotToYaml)
      .def("copy", [](const Robot& r) { return Robot(r); }, "An independent copy.")
      .def("__repr__", [](const Robot& r) { return "Robot('" + r.name + "', " + std::to_string(r.nq()) + " modules)"; });

  m.def("cable_name", &cableName, py::arg("index"), CDCR_DOC_cableName);
  m.def("preset", &presets::byName, py::arg("name") = "dcm-cdcr", CDCR_DOC_byName);
  m.def("preset_names", &presets::names, CDCR_DOC_names);
  m.def("uniform_robot", &presets::uniform, py::arg("n"), py::arg("plane_angles"), CDCR_DOC_uniform);
  m.def("load_robot", &io::loadRobotFile, py::arg("path"), CDCR_DOC_loadRobotFile);
  m.def("parse_robot_yaml", &io::parseRobotYaml, py::arg("text"), py::arg("source") = "<string>", CDCR_DOC_parseRobotYaml);
}

}  // namespace cdcr::python
