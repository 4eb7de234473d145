// Kinematics (include/cdcr/kinematics): frames along the backbone, tip, cables.
#include "bindings.hpp"
#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr::python {
namespace {

void checkQ(const Robot& robot, const Eigen::VectorXd& q) {
  robot.validate();  // a robot edited after construction
  checkSize("q", q.size(), robot.nq());
  checkFinite("q", q);
}

void checkModule(const Robot& robot, int k) {
  if (k < 0 || k >= robot.nq())
    throw std::invalid_argument("k: module index " + std::to_string(k) + " outside 0.." + std::to_string(robot.nq() - 1));
}

}  // namespace

void bindKinematics(py::module_& m) {
  m.def(
      "tip_pose",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkQ(robot, q);
        const Pose p = tipPose(robot, q);
        return py::make_tuple(Eigen::Vector3d(p.position), Eigen::Matrix3d(p.rotation));
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_tipPose "\n\nReturns (position (3,) [m], rotation (3, 3)).");
  m.def(
      "backbone_pose",
      [](const Robot& robot, const Eigen::VectorXd& q, int k, double s) {
        checkQ(robot, q);
        checkModule(robot, k);
        const Pose p = backbonePose(robot, q, k, s);
        return py::make_tuple(Eigen::Vector3d(p.position), Eigen::Matrix3d(p.rotation));
      },
      py::arg("robot"), py::arg("q"), py::arg("k"), py::arg("s"),
      CDCR_DOC_backbonePose "\n\nReturns (position (3,) [m], rotation (3, 3)).");
  m.def(
      "backbone_points",
      [](const Robot& robot, const Eigen::VectorXd& q, int k, const std::vector<double>& s) {
        checkQ(robot, q);
        checkModule(robot, k);
        py::array_t<double> pos({static_cast<py::ssize_t>(s.size()), py::ssize_t{3}});
        py::array_t<double> rot({static_cast<py::ssize_t>(s.size()), py::ssize_t{3}, py::ssize_t{3}});
        auto P = pos.mutable_unchecked<2>();
        auto R = rot.mutable_unchecked<3>();
        for (std::size_t i = 0; i < s.size(); ++i) {
          const Pose p = backbonePose(robot, q, k, s[i]);
          for (int a = 0; a < 3; ++a) {
            P(i, a) = p.position[a];
            for (int b = 0; b < 3; ++b) R(i, a, b) = p.rotation(a, b);
          }
        }
        return py::make_tuple(pos, rot);
      },
      py::arg("robot"), py::arg("q"), py::arg("k"), py::arg("s"),
      CDCR_DOC_backbonePose
      "\n\nVectorised over the arc lengths s (M values) [m]: returns (positions (M, 3) [m], "
      "rotations (M, 3, 3)).");
  m.def(
      "backbone_jacobian",
      [](const Robot& robot, const Eigen::VectorXd& q, int k, double s) {
        checkQ(robot, q);
        checkModule(robot, k);
        return Eigen::MatrixXd(backboneJacobian(robot, q, k, s));
      },
      py::arg("robot"), py::arg("q"), py::arg("k"), py::arg("s"), CDCR_DOC_backboneJacobian);
  m.def(
      "module_tips",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkQ(robot, q);
        Data data(robot);
        forwardKinematics(robot, data, q);
        Eigen::MatrixXd tips(robot.nq(), 3), com(robot.nq(), 3);
        for (int k = 0; k < robot.nq(); ++k) {
          tips.row(k) = data.tip_position[k].transpose();
          com.row(k) = data.com[k].transpose();
        }
        return py::make_tuple(tips, com);
      },
      py::arg("robot"), py::arg("q"),
      "forwardKinematics: returns (tips (N, 3): Data.tip_position, " CDCR_DOC_Data_tip_position
      "; coms (N, 3): Data.com, " CDCR_DOC_Data_com ").");
  m.def(
      "cable_lengths",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkQ(robot, q);
        return Eigen::VectorXd(cableLengths(robot, q));
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_cableLengths);
  m.def("cable_length_jacobian", &cableLengthJacobian, py::arg("robot"), CDCR_DOC_cableLengthJacobian);
}

}  // namespace cdcr::python
