// The plant interface (include/cdcr/plant/plant.hpp): any model's mechanics and outputs, and
// the model choice on a Robot (ModelSpec, SheetSpec).
#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr::python {

void bindPlant(py::module_& m) {
  py::enum_<ModelType>(m, "ModelType",
                       "The mechanics model: cc (the paper's, one arc per module), pcc (n arcs per module) or cosserat (a "
                       "Kirchhoff rod with the strip's three stiffnesses: statics by shooting, dynamics by the strain rod of n "
                       "segments per module).")
      .value("cc", ModelType::cc)
      .value("pcc", ModelType::pcc)
      .value("cosserat", ModelType::cosserat);
  py::enum_<MassDistribution>(m, "MassDistribution", "How the pcc model distributes a module's mass along its arc.")
      .value("automatic", MassDistribution::automatic)
      .value("uniform", MassDistribution::uniform)
      .value("sheets", MassDistribution::sheets);
  py::class_<ModelSpec>(m, "ModelSpec", "The model choice and its resolution (robot.model).")
      .def(py::init<>())
      .def_readwrite("type", &ModelSpec::type, "cc, pcc or cosserat")
      .def_readwrite("segments", &ModelSpec::segments, "pcc, and the cosserat model's strain rod: sub-segments per module, >= 1 [-]")
      .def_readwrite("mass_distribution", &ModelSpec::mass_distribution, "pcc and strain rod: uniform, sheets or automatic")
      .def_readwrite("nodes", &ModelSpec::nodes, CDCR_DOC_ModelSpec_nodes)
      .def("__repr__", [](const ModelSpec& s) {
        const char* type = s.type == ModelType::pcc ? "pcc" : s.type == ModelType::cosserat ? "cosserat" : "cc";
        return std::string("ModelSpec(type=") + type + ", segments=" + std::to_string(s.segments) + ", nodes=" + std::to_string(s.nodes) +
               ")";
      });
  py::class_<SheetSpec>(m, "SheetSpec", "The rigid sheets a module's backbone carries (module.sheets).")
      .def(py::init<>())
      .def_readwrite("count", &SheetSpec::count, "number of sheets (0: none described) [-]")
      .def_readwrite("mass", &SheetSpec::mass, "mass of one sheet [kg]")
      .def_property(
          "inertia", [](py::object self) { return memberView(self, self.cast<SheetSpec&>().inertia); },
          [](SheetSpec& sh, const Eigen::Vector3d& v) { sh.inertia = v; },
          "principal inertia (I_x, I_y, I_z) of one sheet about its centre [kg m^2] (a writable view)")
      .def_readwrite("positions", &SheetSpec::positions, "arc positions from the module's base [m]; empty: evenly spaced");

  py::class_<Plant>(m, "Plant",
                    "A robot's mechanics under its model (make_plant). Coordinates q are the model's own (N for cc, "
                    "N n for pcc, 3 N n for the cosserat model's strain rod: out-of-plane bending, in-plane bending and "
                    "twist per segment); module angles theta = A q; cable tensions F act as Q = B F.")
      .def_property_readonly("nq", &Plant::nq, "number of coordinates q")
      .def_property_readonly("nmodules", &Plant::nmodules, "number of modules N")
      .def_property_readonly("model_name", &Plant::modelName, "cc, pcc or cosserat")
      .def_property_readonly("robot", &Plant::robot, "the robot (a copy)")
      .def_property_readonly("input_matrix", &Plant::inputMatrix, "B = -(dL/dq)^T (nq x 2N) [m/rad]")
      .def_property_readonly("angle_matrix", &Plant::angleMatrix, "A (N x nq): theta = A q")
      .def("module_of", &Plant::moduleOf, py::arg("i"), "the module (0-based) coordinate i belongs to")
      .def(
          "deformation_of", [](const Plant& p, int i) { return std::string(deformationName(p.deformationOf(i))); }, py::arg("i"),
          "what coordinate i deforms: 'in-plane', 'out-of-plane' or 'torsion' (the last two: the cosserat model)")
      .def(
          "module_angles",
          [](const Plant& p, const Eigen::VectorXd& q) {
            Eigen::VectorXd t(p.nmodules());
            p.moduleAngles(q, t);
            return t;
          },
          py::arg("q"), "theta_k of every module [rad]")
      .def("coordinates_of", &Plant::coordinatesOf, py::arg("theta"),
           "the coordinates of the pose in which every module is one arc of angle theta_k [rad]")
      .def(
          "module_ends",
          [](Plant& p, const Eigen::VectorXd& q) {
            std::vector<Eigen::Vector3d> e;
            p.moduleEnds(q, e);
            return e;
          },
          py::arg("q"), "end point of every module [m]")
      .def("tip_position", &Plant::tipPosition, py::arg("q"), "the robot's tip [m]")
      .def(
          "backbone_points",
          [](Plant& p, const Eigen::VectorXd& q, int k, const std::vector<double>& s) {
            if (q.size() != p.nq()) throw InvalidParameter("q: expected " + std::to_string(p.nq()) + " values");
            if (k < 0 || k >= p.nmodules()) throw InvalidParameter("k: module index outside 0.." + std::to_string(p.nmodules() - 1));
            std::vector<Eigen::Vector3d> P;
            std::vector<Eigen::Matrix3d> R;
            p.backbonePoints(q, k, s, P, R);
            py::array_t<double> pos({static_cast<py::ssize_t>(s.size()), py::ssize_t{3}});
            py::array_t<double> rot({static_cast<py::ssize_t>(s.size()), py::ssize_t{3}, py::ssize_t{3}});
            auto Pa = pos.mutable_unchecked<2>();
            auto Ra = rot.mutable_unchecked<3>();
            for (std::size_t i = 0; i < s.size(); ++i)
              for (int a = 0; a < 3; ++a) {
                Pa(i, a) = P[i][a];
                for (int b = 0; b < 3; ++b) Ra(i, a, b) = R[i](a, b);
              }
            return py::make_tuple(pos, rot);
          },
          py::arg("q"), py::arg("k"), py::arg("s"),
          "The backbone frames at arc lengths s (M values) [m] of module k (0-based): (positions (M, 3) [m], "
          "rotations (M, 3, 3)).")
      .def(
          "forward_dynamics",
          [](Plant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& Q) {
            return Eigen::VectorXd(p.forwardDynamics(q, qd, Q));
          },
          py::arg("q"), py::arg("qd"), py::arg("Q"), "qdd = M^-1 (Q - c - K - D qd) [rad/s^2]")
      .def(
          "mass_matrix", [](Plant& p, const Eigen::VectorXd& q) { return Eigen::MatrixXd(p.massMatrix(q)); }, py::arg("q"),
          "M(q) (nq x nq)")
      .def(
          "potential_forces",
          [](Plant& p, const Eigen::VectorXd& q, const Eigen::Vector3d& f) { return Eigen::VectorXd(p.potentialForces(q, f)); },
          py::arg("q"), py::arg("tip_force") = Eigen::Vector3d::Zero(), "K(q) = dU/dq with a dead load f [N] at the tip")
      .def(
          "stiffness_matrix",
          [](Plant& p, const Eigen::VectorXd& q, const Eigen::Vector3d& f) { return Eigen::MatrixXd(p.stiffnessMatrix(q, f)); },
          py::arg("q"), py::arg("tip_force") = Eigen::Vector3d::Zero(), "dK/dq with the same tip load (symmetric)")
      .def(
          "cable_lengths",
          [](const Plant& p, const Eigen::VectorXd& q) {
            Eigen::VectorXd L(p.ncables());
            p.cableLengths(q, L);
            return L;
          },
          py::arg("q"), "cable lengths (2N) [m]")
      .def("kinetic_energy", &Plant::kineticEnergy, py::arg("q"), py::arg("qd"), "T [J]")
      .def("potential_energy", &Plant::potentialEnergy, py::arg("q"), "U [J]");
  m.def("make_plant", &makePlant, py::arg("robot"), "The plant of robot.model (validates the robot).");

  py::class_<HoldingTorques>(m, "HoldingTorques", "The module torques that hold a robot at rest at given module angles.")
      .def_readonly("tau", &HoldingTorques::tau, "module torques [N m]")
      .def_readonly("q", &HoldingTorques::q, "the equilibrium in the model's coordinates [rad]")
      .def_readonly("residual", &HoldingTorques::residual, "max residual of the KKT system")
      .def_readonly("iterations", &HoldingTorques::iterations, "Newton iterations")
      .def_readonly("converged", &HoldingTorques::converged, "whether it converged");
  m.def(
      "holding_torques", [](Plant& p, const Eigen::VectorXd& theta) { return holdingTorques(p, theta); }, py::arg("plant"),
      py::arg("theta"),
      "The torques tau with K(q) = A^T tau at the least-energy pose with module angles A q = theta "
      "(the closed loops' static feedforward).");
}

}  // namespace cdcr::python
