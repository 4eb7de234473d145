// Robot description: Module, Robot, presets, robot files (include/cdcr/model, io/robot_yaml).
#include <fmt/format.h>
#include <pybind11/stl_bind.h>

#include <numbers>

#include "bindings.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr::python {

namespace {

std::string moduleRepr(const Module& mo) {
  return fmt::format("Module(length={}, plane_angle={}, mass={}, inertia={}, bending_stiffness={}, damping={}, cable_distance={})",
                     mo.length, mo.plane_angle, mo.mass, reprList(mo.inertia), mo.bending_stiffness, mo.damping, mo.cable_distance);
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Module>(m, "Module", "One constant-curvature module (SI units; every field's unit in its doc).")
      .def(py::init<>())
      .def_readwrite("length", &Module::length, CDCR_DOC_Module_length)
      .def_readwrite("plane_angle", &Module::plane_angle, CDCR_DOC_Module_plane_angle)
      .def_readwrite("mass", &Module::mass, CDCR_DOC_Module_mass)
      .def_property(
          "inertia", [](py::object self) { return memberView(self, self.cast<Module&>().inertia); },
          [](Module& mo, const Eigen::Vector3d& v) { mo.inertia = v; },
          CDCR_DOC_Module_inertia " (a writable view: module.inertia *= 1.1 edits the module)")
      .def_readwrite("bending_stiffness", &Module::bending_stiffness, CDCR_DOC_Module_bending_stiffness)
      .def_readwrite("damping", &Module::damping, CDCR_DOC_Module_damping)
      .def_readwrite("cable_distance", &Module::cable_distance, CDCR_DOC_Module_cable_distance)
      .def_readwrite("sheets", &Module::sheets, "the rigid sheets the backbone carries (SheetSpec, bound with the plant)")
      .def_readwrite("bending_stiffness_out", &Module::bending_stiffness_out, CDCR_DOC_Module_bending_stiffness_out)
      .def_readwrite("torsional_stiffness", &Module::torsional_stiffness, CDCR_DOC_Module_torsional_stiffness)
      .def_readwrite("friction_coefficient", &Module::friction_coefficient,
                     "cosserat: Coulomb coefficient of every cable in the holes of this module's sheets (capstan friction) [-]; 0: none")
      .def_property(
          "routes",
          [](const Module& mo) {
            py::dict d;
            for (const CableRoute& rt : mo.routes) {
              Eigen::MatrixX2d holes(static_cast<Eigen::Index>(rt.holes.size()), 2);
              for (std::size_t i = 0; i < rt.holes.size(); ++i) holes.row(static_cast<Eigen::Index>(i)) = rt.holes[i].transpose();
              d[py::str(cableName(rt.cable))] = holes;
            }
            return d;
          },
          [](Module& mo, const py::dict& d) {
            std::vector<CableRoute> routes;
            for (const auto& [key, value] : d) {
              const std::string name = py::str(key);
              CableRoute rt;
              rt.cable = cableIndexOf(name);
              if (rt.cable < 0) throw InvalidParameter(fmt::format("routes: expected a cable name <module>_<1|2>, got '{}'", name));
              const auto holes = value.cast<Eigen::MatrixX2d>();
              for (Eigen::Index i = 0; i < holes.rows(); ++i) rt.holes.emplace_back(holes(i, 0), holes(i, 1));
              routes.push_back(std::move(rt));
            }
            mo.routes = std::move(routes);
          },
          "cosserat: the holes of cables in this module's sheets, {cable name: (sheets.count x 2) array of [x, y]} in the "
          "backbone's frame [m] (a copy: assign a new dict to change it); checked with the robot")
      .def("__repr__", &moduleRepr);

  // A list of modules that edits the robot in place: robot.modules[1].mass = 0.03.
  py::bind_vector<std::vector<Module>>(m, "ModuleList",
                                       "The modules of a Robot, base to tip (edits act in place). Python counts from 0: "
                                       "modules[0] is module 1 of the files (robot.module(1)).")
      .def("__repr__", [](const std::vector<Module>& v) {
        std::string s = "ModuleList([";
        for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + moduleRepr(v[k]);
        return s + "])";
      });

  py::class_<Robot>(m, "Robot", CDCR_DOC_Robot)
      .def(py::init<>())
      .def_readwrite("name", &Robot::name, CDCR_DOC_Robot_name)
      .def_readwrite("modules", &Robot::modules, CDCR_DOC_Robot_modules)
      .def_property(
          "gravity", [](py::object self) { return memberView(self, self.cast<Robot&>().gravity); },
          [](Robot& r, const Eigen::Vector3d& g) { r.gravity = g; }, CDCR_DOC_Robot_gravity " (a writable view)")
      .def_readwrite("model", &Robot::model,
                     "the mechanics model (ModelSpec: type cc, pcc or cosserat, segments, mass_distribution, nodes)")
      .def_property_readonly("nq", &Robot::nq, CDCR_DOC_Robot_nq)
      .def_property_readonly("ncables", &Robot::ncables, CDCR_DOC_Robot_ncables)
      .def(
          "module",
          [](Robot& r, int k) -> Module& {
            const int n = static_cast<int>(r.modules.size());
            if (k < 1 || k > n)
              throw py::index_error(
                  fmt::format("module: k = {} outside 1..{} (counted from 1 as in the files and the "
                              "names theta<k>, F<k>_<j>; robot.modules[k - 1] is the same module)",
                              k, n));
            return r.modules[static_cast<std::size_t>(k - 1)];
          },
          py::return_value_policy::reference_internal, py::arg("k"),
          "Module k counted from 1, as in robot and scenario files and the column names theta<k> (robot.modules[k - "
          "1], edits act in place).")
      .def(
          "cable_index",
          [](const Robot& r, const std::string& name) {
            for (int i = 0; i < r.ncables(); ++i)
              if (cableName(i) == name) return i;
            throw py::value_error(fmt::format("cable_index: no cable named '{}' on this robot (names {} .. {})", name, cableName(0),
                                              cableName(r.ncables() - 1)));
          },
          py::arg("name"),
          "The 0-based index (into tensions arrays, static_sweep's cables) of the cable named as in the files: "
          "'<module>_<j>', e.g. '1_1'; the inverse of cable_name.")
      .def("validate", &Robot::validate, CDCR_DOC_Robot_validate " In Python: cdcr.InvalidParameter, a ValueError with the same message.")
      .def("to_yaml", &io::robotToYaml, CDCR_DOC_robotToYaml)
      .def(
          "copy", [](const Robot& r) { return Robot(r); }, "An independent copy.")
      .def("__repr__", [](const Robot& r) {
        std::string angles, lengths;
        for (std::size_t k = 0; k < r.modules.size(); ++k) {
          angles += fmt::format("{}{:g}", k ? ", " : "", r.modules[k].plane_angle * 180.0 / std::numbers::pi);
          lengths += fmt::format("{}{}", k ? ", " : "", r.modules[k].length);
        }
        return fmt::format("Robot('{}', {} modules (1..{}), lengths [{}] m, plane angles [{}] deg, model {})", r.name, r.modules.size(),
                           r.modules.size(), lengths, angles,
                           r.model.type == ModelType::pcc        ? "pcc"
                           : r.model.type == ModelType::cosserat ? "cosserat"
                                                                 : "cc");
      });

  m.def("cable_name", &cableName, py::arg("index"), CDCR_DOC_cableName);
  m.def("preset", &presets::byName, py::arg("name") = "dcm-cdcr", CDCR_DOC_byName);
  m.def("preset_names", &presets::names, CDCR_DOC_names);
  m.def("uniform_robot", &presets::uniform, py::arg("n"), py::arg("plane_angles"), CDCR_DOC_uniform);
  m.def("load_robot", &io::loadRobotFile, py::arg("path"), CDCR_DOC_loadRobotFile);
  m.def("parse_robot_yaml", &io::parseRobotYaml, py::arg("text"), py::arg("source") = "<string>", CDCR_DOC_parseRobotYaml);
}

}  // namespace cdcr::python
