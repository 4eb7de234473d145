// Inverse kinematics of the tip position and workspace sampling (docs/model.md, "Inverse kinematics, inverse dynamics").
//
// Problem: minimise 1/2 |W (p(theta) - p*)|^2 over the box |theta_k| <= b_k, with p the
// robot tip of the forward kinematics (Eqs. 1-4), W = diag(w_x, w_y, w_z) per-axis weights
// (a zero weight drops that axis: e.g. (1, 1, 0) asks for the tip's horizontal position and
// lets the height follow the reachable set). Method: Levenberg-Marquardt (damped least
// squares, Nocedal & Wright 2006, Sec. 10.3) with the analytic tip Jacobian, the damping
// scaled by diag(J^T J) (Marquardt), projected onto the box (a variable at its bound whose
// gradient pushes outwards is held there for the step).
//
// The 2-module robot has 2 angles for 3 coordinates: its reachable tip positions form a
// surface. A target off it gets the closest reachable point (a stationary point of the
// distance: J^T W^2 r = 0 on the free variables) and the distance, status NearestPoint.
// Local minima are avoided by restarting from a fixed set of starts inside the box when
// the warm start does not reach the target (deterministic: same input, same answer).
#pragma once

#include <Eigen/Core>
#include <string>

#include "cdcr/model/data.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

enum class IkStatus {
  Converged,     ///< |W (p - p*)| <= position_tolerance: the target is reached
  NearestPoint,  ///< the target is not reachable; theta is a stationary point of the distance
                 ///< (the best of all starts), `distance` > 0 is how far the target is
  NotConverged   ///< neither within max_iterations
};
/// "converged", "nearest_point", "not_converged".
std::string toString(IkStatus status);

struct IkOptions {
  Eigen::Vector3d weights{1.0, 1.0, 1.0};  ///< (w_x, w_y, w_z) >= 0, not all 0 [-]
  /// b_k: |theta_k| <= b_k [rad]; empty: the model's range 2 l_k / d_k (defaultJointLimits).
  Eigen::VectorXd limits;
  double position_tolerance = 1e-12;  ///< reached when |W r| <= this [m]
  /// stationary when |P J^T W^2 r| <= gradient_tolerance |W J|_F |W r| (the residual is
  /// orthogonal to the reachable set to this cosine; P projects out held variables) [-]
  double gradient_tolerance = 1e-10;
  int max_iterations = 200;  ///< per start
  /// Restart from a grid of starts when the warm start does not reach the target.
  bool multi_start = true;
  /// starts tried after the first: a grid of g^N points (g the largest odd number with
  /// g^N <= max_starts) if g >= 3, else max_starts points of a Halton sequence in the box
  int max_starts = 125;
  /// Throws std::invalid_argument naming the field (e.g. "ik.limits[1]").
  void validate(int nq) const;
};

struct IkResult {
  Eigen::VectorXd theta;                          ///< the answer [rad]
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< p(theta), the achieved tip [m]
  double distance = 0.0;                          ///< |W (p(theta) - p*)| [m]
  double gradient = 0.0;                          ///< |P J^T W^2 r| at the answer [m^2/rad]
  int iterations = 0;                             ///< over all starts
  int starts = 0;                                 ///< starts tried
  IkStatus status = IkStatus::NotConverged;
};

/// b_k = 2 l_k / d_k, where the inner cable's length reaches zero (docs/model.md).
Eigen::VectorXd defaultJointLimits(const Robot& robot);

/// The tip position p(q) and its Jacobian dp/dq (3 x N) [m/rad] into `J`, from the
/// kinematic fields of `data` (forwardKinematics is called). Allocates nothing.
Eigen::Vector3d tipJacobian(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<Eigen::Matrix3Xd> J);

/// Solves the IK for `target` [m] from the warm start `guess` [rad] (clamped into the box).
IkResult solveIk(const Robot& robot, Data& data, const Eigen::Vector3d& target, Eigen::Ref<const Eigen::VectorXd> guess,
                 const IkOptions& options = {});

/// A grid over the box |theta_k| <= limits_k with `per_module` points per module (>= 2):
/// theta (samples x N) [rad] and the tip of each (samples x 3) [m]. Module 1 varies slowest.
struct WorkspaceSample {
  Eigen::MatrixXd theta;
  Eigen::MatrixX3d tip;
};
WorkspaceSample sampleWorkspace(const Robot& robot, const Eigen::VectorXd& limits, int per_module);

}  // namespace cdcr
