#include "cdcr/model/data.hpp"

#include <limits>

namespace cdcr {

namespace {
// Every algorithm builds its Data from the robot first: validating here guards every entry
// point (a robot edited after construction into mass -1 or length 0 is refused with the
// field's name, instead of giving NaN), and bounds the N^3 memory below (limits::kModules).
int validated(const Robot& robot) {
  robot.validate();
  return robot.nq();
}
}  // namespace

Data::Data(const Robot& robot) : nq(validated(robot)), llt(robot.nq()) {
  const int n = nq;
  base_position.assign(n, Eigen::Vector3d::Zero());
  base_rotation.assign(n, Eigen::Matrix3d::Identity());
  tip_position = base_position;
  tip_rotation = base_rotation;
  mid_rotation = base_rotation;
  com = base_position;
  axis = base_position;
  tip_column = base_position;
  tip_column_d = base_position;
  com_column = base_position;
  com_column_d = base_position;
  inertia_world.assign(n, Eigen::Matrix3d::Zero());
  com_jacobian.assign(n, Eigen::Matrix3Xd::Zero(3, n));
  mid_angular_jacobian.assign(n, Eigen::Matrix3Xd::Zero(3, n));
  M = Eigen::MatrixXd::Zero(n, n);
  // Factor something once so that every member of the LLT is initialised: copying a Data
  // (one per thread) then never reads indeterminate state.
  llt.compute(Eigen::MatrixXd::Identity(n, n));
  c = Eigen::VectorXd::Zero(n);
  K = Eigen::VectorXd::Zero(n);
  tau = Eigen::VectorXd::Zero(n);
  qdd = Eigen::VectorXd::Zero(n);
  dM.assign(n, Eigen::MatrixXd::Zero(n, n));
  C = Eigen::MatrixXd::Zero(n, n);
  dK = C;
  plane_angle.assign(n, std::numeric_limits<double>::quiet_NaN());  // NaN != anything: computed on first use
  plane_sin.assign(n, 0.0);
  plane_cos.assign(n, 1.0);
  work_a = Eigen::Matrix3Xd::Zero(3, n);
  work_b = work_a;
  work_c = work_a;
}

}  // namespace cdcr
