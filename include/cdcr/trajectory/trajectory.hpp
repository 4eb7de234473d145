// Reference trajectories for tracking: joint space or task space, each
// giving theta_d, dtheta_d, ddtheta_d consistently.
//
// One representation serves all: a JointTrajectory is C^2, a quintic Hermite polynomial
// per module between knots t_0 < ... < t_m where theta, dtheta and ddtheta are given; its
// rates are the exact derivatives of its angles, so the three never disagree.
//
//  - Point-to-point (pointToPoint): rest-to-rest through waypoints, dtheta = ddtheta = 0 at
//    every waypoint, so each segment is the minimum-jerk profile
//      theta(t) = theta_i + (theta_i+1 - theta_i)(10 s^3 - 15 s^4 + 6 s^5),  s = (t - t_i)/(t_i+1 - t_i)
//    (Flash & Hogan 1985). Tip waypoints are first mapped to angles by the IK.
//  - Task-space paths (followPath): a tip path p*(t) is solved by the IK on a fine knot grid
//    (warm-started from the previous knot; the first knot from every start), and the rates at
//    each knot come from the stationarity condition J^T W^2 (p(theta) - p*) = 0 of the IK
//    differentiated in time (Gauss-Newton: the residual's curvature term dropped, exact on
//    reachable paths):
//      A dtheta  = J^T W^2 dp*,                                     A = J^T W^2 J
//      A ddtheta = J^T W^2 (ddp* - dJ dtheta) - dJ^T W^2 (J dtheta - dp*)
//    with dJ = dJ/dt by a central difference of the analytic Jacobian along dtheta. The
//    quintic Hermite through these knots then matches the IK to O(h^6).
//  - Built-in paths (circle, figure-eight, spiral) lie in a horizontal plane; with the default
//    IK weights (1, 1, 0) the IK matches the tip's horizontal position and the height follows
//    the reachable surface, so the path is the vertical projection of the curve onto the
//    2-module robot's workspace. Timing along the curve: minimum-jerk (rest to rest) or linear.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

class JointTrajectory {
 public:
  JointTrajectory() = default;
  /// Knots `times` [s] strictly increasing (>= 2), and at each knot (rows) the angles [rad],
  /// rates [rad/s] and accelerations [rad/s^2] of the N modules (columns). Throws
  /// std::invalid_argument for sizes that disagree, non-increasing times or non-finite values.
  JointTrajectory(std::vector<double> times, Eigen::MatrixXd theta, Eigen::MatrixXd dtheta, Eigen::MatrixXd ddtheta);

  int nq() const { return static_cast<int>(theta_.cols()); }
  double startTime() const { return t_.front(); }
  double endTime() const { return t_.back(); }
  const std::vector<double>& times() const { return t_; }
  const Eigen::MatrixXd& knotTheta() const { return theta_; }
  const Eigen::MatrixXd& knotRate() const { return dtheta_; }
  const Eigen::MatrixXd& knotAcceleration() const { return ddtheta_; }

  /// theta_d(t), dtheta_d(t), ddtheta_d(t). Before the first knot and after the last the
  /// end angles are held with zero rates. Allocates nothing.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> theta, Eigen::Ref<Eigen::VectorXd> dtheta, Eigen::Ref<Eigen::VectorXd> ddtheta) const;

 private:
  std::vector<double> t_;
  Eigen::MatrixXd theta_, dtheta_, ddtheta_;
};

/// Rest-to-rest minimum-jerk point-to-point motion through `waypoints` (rows, N columns)
/// [rad] reached at `times` [s] (strictly increasing, one per row, >= 2 rows).
JointTrajectory pointToPoint(const std::vector<double>& times, const Eigen::MatrixXd& waypoints);

/// How the IK went along a trajectory.
struct TrajectoryIkReport {
  int points = 0;           ///< IK solves (waypoints or knots)
  double max_distance = 0;  ///< max |W (p(theta) - p*)| over them [m]
  int nearest_points = 0;   ///< targets that were not reachable (the nearest point was used)
  int not_converged = 0;    ///< solves that failed (the trajectory is then not built)
  long iterations = 0;      ///< LM iterations in total
};

/// pointToPoint through the IK answers of tip waypoints `tips` (rows x 3) [m]; the first
/// waypoint is solved from zero with multi-start, each next one warm-started from the last.
/// Throws std::invalid_argument naming the waypoint if an IK solve does not converge.
JointTrajectory pointToPointTask(const Robot& robot, const std::vector<double>& times, const Eigen::MatrixX3d& tips, const IkOptions& ik,
                                 TrajectoryIkReport* report = nullptr);

/// A tip path p*(t) with its first two time derivatives [m, m/s, m/s^2], for t in [0, duration].
struct TaskPath {
  double duration = 0.0;  ///< [s]
  std::function<void(double t, Eigen::Vector3d& p, Eigen::Vector3d& dp, Eigen::Vector3d& ddp)> at;
};

/// A built-in horizontal curve at height `height` [m] about `center` (x, y) [m]. With u = 2 pi
/// turns sigma + phase and sigma in [0, 1] the path parameter:
///   circle        p = c + radius (cos u, sin u)
///   figure_eight  p = c + radius (sin u, sin u cos u)            (Gerono's lemniscate)
///   spiral        p = c + r(sigma) (cos u, sin u),  r = radius_start + (radius - radius_start) sigma
/// sigma(t): minimum-jerk 10 tau^3 - 15 tau^4 + 6 tau^5 (starts and stops at rest) or linear
/// tau, tau = t / duration.
struct PathShape {
  std::string shape = "circle";      ///< circle, figure_eight, spiral
  Eigen::Vector2d center{0.0, 0.0};  ///< [m]
  double height = 0.0;               ///< z of the curve [m] (ignored with IK weight w_z = 0)
  double radius = 0.02;              ///< [m], > 0
  double radius_start = 0.0;         ///< spiral: radius at the start [m], >= 0
  double turns = 1.0;                ///< revolutions (figure_eight: loops), > 0
  double phase = 0.0;                ///< [rad]
  double duration = 4.0;             ///< time to traverse [s], > 0
  std::string timing = "min_jerk";   ///< min_jerk or linear
  /// Throws std::invalid_argument naming the field as "trajectory.<field>".
  void validate() const;
};
TaskPath builtInPath(const PathShape& shape);

/// The joint trajectory that follows `path` through the IK on knots spaced at most
/// `knot_spacing` [s] apart (the last knot at path.duration exactly). Throws
/// std::invalid_argument if a knot's IK does not converge or if the weighted task does not
/// determine the angles (J^T W^2 J singular: fewer task axes than modules).
JointTrajectory followPath(const Robot& robot, const TaskPath& path, const IkOptions& ik, double knot_spacing,
                           TrajectoryIkReport* report = nullptr);

}  // namespace cdcr
