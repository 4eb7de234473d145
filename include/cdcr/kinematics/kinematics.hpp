// Constant-curvature kinematics of an N-module robot: paper Eqs. (1)-(8), generalised to
// any number of modules and bending planes (docs/conventions.md, "Frames and bending planes"),
// exact at zero bending.
//
// Module k's local shape, in its base frame (the tip frame of module k-1):
//   r_k,lcl(s) = s Rz(phi_k) [ f1(a), 0, f0(a) ]^T,   a = theta_k s / l_k      (Eqs. 3-4)
//   R_k,lcl(s) = Rz(phi_k) Ry(a) Rz(-phi_k)                                     (Eq. 2)
// with f0 = sin a / a, f1 = (1 - cos a)/a (arc_functions.hpp); the chain is
//   r_k(s) = r_{k-1} + R_{k-1} r_k,lcl(s),  R_k(s) = R_{k-1} R_k,lcl(s)      (Eqs. 1-2)
// and the centre of mass of the movable part, Eq. (8), is
//   r_k,G = r_{k-1} + R_{k-1} l_k Rz(phi_k) [ g1(theta_k), 0, g2(theta_k) ]^T.
#pragma once

#include <Eigen/Core>

#include "cdcr/model/data.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

/// A rigid-body pose: position [m] and orientation [-] in the base frame.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// Fills the kinematic fields of `data` (frames, centres of mass, bending axes, inertia
/// tensors in the base frame). Throws std::invalid_argument if q.size() != robot.nq().
void forwardKinematics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// forwardKinematics, then the centre-of-mass Jacobians J_G,k and the mid-point
/// angular-velocity Jacobians J_w,k (Eqs. 5-7) of every module.
void computeJacobians(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// Frame at arc length s in [0, l_k] [m] of module k (0-based): r_k(s), R_k(s), Eqs. (1)-(2).
Pose backbonePose(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q, int k, double s);

/// Jacobian of the frame at arc length s of module k: rows 0-2 d r_k(s)/dq [m/rad],
/// rows 3-5 the angular-velocity Jacobian [-] (omega = J_w dq/dt, Eqs. 6-7); 6 x N.
Eigen::Matrix<double, 6, Eigen::Dynamic> backboneJacobian(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q, int k, double s);

/// Pose of the robot's tip (module N at s = l_N).
Pose tipPose(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q);

/// Cable lengths L [m] of all 2N cables, ordered (1,1), (1,2), (2,1), ... Under constant
/// curvature a cable at offset delta from the backbone along module j's bending direction
/// has length l_j - delta theta_j inside module j; cable (k, 1) sits at +d_k/2 along
/// Rz(phi_k) x (it shortens when theta_k > 0), cable (k, 2) at -d_k/2, and both run
/// through modules 1..k, so L_(k,i) = sum_{j<=k} [ l_j -/+ (d_k/2) cos(phi_k - phi_j) theta_j ].
Eigen::VectorXd cableLengths(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> q);

/// dL/dq, 2N x N [m/rad]. Constant under constant curvature (independent of q).
Eigen::MatrixXd cableLengthJacobian(const Robot& robot);

}  // namespace cdcr
