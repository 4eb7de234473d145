#include "cdcr/kinematics/kinematics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "cdcr/kinematics/arc_functions.hpp"
#include "local_geometry.hpp"

namespace cdcr {

namespace detail {

void checkSize(const char* what, Eigen::Index got, int expected) {
  if (got != expected) throw std::invalid_argument(fmt::format("{}: expected {} values (one per module), got {}", what, expected, got));
}

ModuleGeometry moduleGeometry(const Module& mod, double theta) { return moduleGeometry(mod, theta, planeSinCos(mod.plane_angle)); }

ModuleGeometry moduleGeometry(const Module& mod, double theta, PlaneSinCos plane) {
  ModuleGeometry g;
  const double sphi = plane.s, cphi = plane.c;
  g.axis = Eigen::Vector3d(-sphi, cphi, 0.0);  // Rz(phi) * y
  // One sincos of the half angle gives both the mid-point and the tip rotation.
  const double sh = std::sin(0.5 * theta), ch = std::cos(0.5 * theta);
  const double s = 2.0 * sh * ch, c = 1.0 - 2.0 * sh * sh;
  g.tip_rotation = axisRotation(g.axis, s, c);
  g.mid_rotation = axisRotation(g.axis, sh, ch);
  const arc::ArcFunctions a = arc::arcFunctions(theta, s, c);
  const double l = mod.length;
  auto inPlane = [&](double radial, double axial) { return Eigen::Vector3d(l * radial * cphi, l * radial * sphi, l * axial); };
  g.tip = inPlane(a.f1.v, a.f0.v);  // Eqs. (3)-(4) at s = l
  g.tip_d1 = inPlane(a.f1.d1, a.f0.d1);
  g.tip_d2 = inPlane(a.f1.d2, a.f0.d2);
  g.com = inPlane(a.g1.v, a.g2.v);  // Eq. (8): (1/l) int_0^l r_lcl ds
  g.com_d1 = inPlane(a.g1.d1, a.g2.d1);
  g.com_d2 = inPlane(a.g1.d2, a.g2.d2);
  return g;
}

}  // namespace detail

void forwardKinematics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q) {
  // Every algorithm passes through here: one check that the workspace fits the robot.
  if (data.nq != robot.nq())
    throw std::invalid_argument(fmt::format("data: built for {} modules, used with a robot of {}", data.nq, robot.nq()));
  detail::checkSize("q", q.size(), robot.nq());
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int k = 0; k < robot.nq(); ++k) {
    const Module& mod = robot.modules[k];
    if (!(data.plane_angle[k] == mod.plane_angle)) {  // the robot's plane changed since last time
      const detail::PlaneSinCos sc = detail::planeSinCos(mod.plane_angle);
      data.plane_angle[k] = mod.plane_angle;
      data.plane_sin[k] = sc.s;
      data.plane_cos[k] = sc.c;
    }
    const detail::ModuleGeometry g = detail::moduleGeometry(mod, q[k], {data.plane_sin[k], data.plane_cos[k]});
    data.base_position[k] = p;
    data.base_rotation[k] = R;
    data.axis[k].noalias() = R * g.axis;
    data.com[k].noalias() = p + R * g.com;
    data.com_column[k].noalias() = R * g.com_d1;
    data.com_column_d[k].noalias() = R * g.com_d2;
    data.tip_column[k].noalias() = R * g.tip_d1;
    data.tip_column_d[k].noalias() = R * g.tip_d2;
    data.mid_rotation[k].noalias() = R * g.mid_rotation;
    const Eigen::Matrix3d& Rm = data.mid_rotation[k];
    data.inertia_world[k].noalias() = Rm * mod.inertia.asDiagonal() * Rm.transpose();
    p += R * g.tip;
    R = R * g.tip_rotation;
    data.tip_position[k] = p;
    data.tip_rotation[k] = R;
  }
}

void computeJacobians(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q) {
  forwardKinematics(robot, data, q);
  const int n = robot.nq();
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix3Xd& JG = data.com_jacobian[k];
    Eigen::Matrix3Xd& Jw = data.mid_angular_jacobian[k];
    // A point carried by module k moves with every proximal module j < k as with a
    // joint of twist (w_j, u_j) at module j's tip: d x / d theta_j = u_j + w_j x (x - r_j,tip).
    for (int j = 0; j < k; ++j) {
      JG.col(j) = data.tip_column[j] + data.axis[j].cross(data.com[k] - data.tip_position[j]);
      Jw.col(j) = data.axis[j];
    }
    JG.col(k) = data.com_column[k];
    Jw.col(k) = 0.5 * data.axis[k];  // the mid-point frame turns by theta_k / 2
    for (int j = k + 1; j < n; ++j) {
      JG.col(j).setZero();
      Jw.col(j).setZero();
    }
  }
}

Pose backbonePose(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q, int k, double s) {
  detail::checkSize("q", q.size(), robot.nq());
  if (k < 0 || k >= robot.nq()) throw std::out_of_range(fmt::format("module index {} out of range [0, {})", k, robot.nq()));
  const Module& mod = robot.modules[k];
  if (!(s >= 0.0 && s <= mod.length))
    throw std::out_of_range(fmt::format("arc length s = {} m outside [0, {}] of module {}", s, mod.length, k));
  Pose pose;
  for (int j = 0; j < k; ++j) {
    const detail::ModuleGeometry g = detail::moduleGeometry(robot.modules[j], q[j]);
    pose.position += pose.rotation * g.tip;
    pose.rotation = pose.rotation * g.tip_rotation;
  }
  const detail::ArcPoint a = detail::arcPoint(mod, q[k], s);
  pose.position += pose.rotation * a.position;
  pose.rotation = pose.rotation * a.rotation;
  return pose;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> backboneJacobian(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q, int k, double s) {
  const Pose pose = backbonePose(robot, q, k, s);  // validates the arguments
  const int n = robot.nq();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int j = 0; j < k; ++j) {
    const detail::ModuleGeometry g = detail::moduleGeometry(robot.modules[j], q[j]);
    const Eigen::Vector3d w = R * g.axis;
    p += R * g.tip;
    J.block<3, 1>(0, j) = R * g.tip_d1 + w.cross(pose.position - p);
    J.block<3, 1>(3, j) = w;
    R = R * g.tip_rotation;
  }
  const detail::ArcPoint a = detail::arcPoint(robot.modules[k], q[k], s);
  J.block<3, 1>(0, k) = R * a.position_d1;
  J.block<3, 1>(3, k) = (s / robot.modules[k].length) * (R * a.axis);
  return J;
}

Pose tipPose(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q) {
  if (robot.nq() == 0) throw std::invalid_argument("tipPose: the robot has no modules");
  return backbonePose(robot, q, robot.nq() - 1, robot.modules.back().length);
}

Eigen::MatrixXd cableLengthJacobian(const Robot& robot) {
  const int n = robot.nq();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2 * n, n);
  for (int k = 0; k < n; ++k) {
    const double half = 0.5 * robot.modules[k].cable_distance;
    for (int j = 0; j <= k; ++j) {
      const double proj = half * detail::planeSinCos(robot.modules[k].plane_angle - robot.modules[j].plane_angle).c;
      J(2 * k, j) = -proj;     // cable (k,1): inner side when theta_j bends towards it
      J(2 * k + 1, j) = proj;  // cable (k,2): opposite side
    }
  }
  return J;
}

Eigen::VectorXd cableLengths(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q) {
  detail::checkSize("q", q.size(), robot.nq());
  const int n = robot.nq();
  Eigen::VectorXd L = cableLengthJacobian(robot) * q;
  for (int k = 0; k < n; ++k) {
    double rest = 0.0;
    for (int j = 0; j <= k; ++j) rest += robot.modules[j].length;
    L[2 * k] += rest;
    L[2 * k + 1] += rest;
  }
  return L;
}

}  // namespace cdcr
