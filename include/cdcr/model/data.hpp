// Workspace for the algorithms: every quantity they compute and all their scratch memory.
//
// Built once from a Robot (`Data data(robot);`) and then reused: no algorithm allocates
// after construction. One Data per thread; any number of Data may share one Robot.
// Fields are filled by the algorithm named in their comment and are valid until the next
// call of an algorithm that overwrites them. Index k is the 0-based module, all vectors
// are in the base frame, all quantities in SI.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr {

struct Data {
  /// Validates `robot` (Robot::validate: throws InvalidParameter naming the field) and sizes
  /// every member for it.
  explicit Data(const Robot& robot);

  int nq = 0;  ///< number of modules N

  // --- forwardKinematics -------------------------------------------------------------
  std::vector<Eigen::Vector3d> base_position;  ///< origin of module k's base frame (s = 0) [m]
  std::vector<Eigen::Matrix3d> base_rotation;  ///< orientation of module k's base frame [-]
  std::vector<Eigen::Vector3d> tip_position;   ///< r_k at s = l_k, Eq. (1) [m]
  std::vector<Eigen::Matrix3d> tip_rotation;   ///< R_k at s = l_k, Eq. (2) [-]
  std::vector<Eigen::Matrix3d> mid_rotation;   ///< R_k,mid at s = l_k/2, used in Eq. (11) [-]
  std::vector<Eigen::Vector3d> com;            ///< r_k,G, centre of mass of the movable part, Eq. (8) [m]
  std::vector<Eigen::Vector3d> axis;           ///< w_k: unit bending axis of module k (angular velocity
                                               ///< of its tip frame per unit dtheta_k) [-]
  std::vector<Eigen::Vector3d> tip_column;     ///< u_k = d r_k,tip / d theta_k, module k's base fixed [m/rad]
  std::vector<Eigen::Vector3d> tip_column_d;   ///< d u_k / d theta_k [m/rad^2]
  std::vector<Eigen::Vector3d> com_column;     ///< d r_k,G / d theta_k, module k's base fixed [m/rad]
  std::vector<Eigen::Vector3d> com_column_d;   ///< d^2 r_k,G / d theta_k^2 [m/rad^2]
  std::vector<Eigen::Matrix3d> inertia_world;  ///< I_k = R_k,mid diag(I) R_k,mid^T, Eq. (11) [kg m^2]

  // --- computeJacobians -------------------------------------------------------------
  std::vector<Eigen::Matrix3Xd> com_jacobian;          ///< J_G,k = d r_k,G / dq, 3 x N [m/rad]
  std::vector<Eigen::Matrix3Xd> mid_angular_jacobian;  ///< J_w,k: omega_k,mid = J_w,k dq/dt, Eqs. (6)-(7), 3 x N [-]

  // --- dynamics ------------------------------------------------------------------------
  Eigen::MatrixXd M;                ///< M(q), Eq. (14), N x N [kg m^2/rad^2]
  Eigen::VectorXd c;                ///< c(q, qd) = C(q, qd) qd, Coriolis and centripetal terms [N m]
  Eigen::VectorXd K;                ///< K(q) = dU/dq, gravity + elasticity [N m]
  Eigen::VectorXd tau;              ///< scratch: Q - c - K - D qd [N m]
  Eigen::VectorXd qdd;              ///< forwardDynamics result [rad/s^2]
  Eigen::LLT<Eigen::MatrixXd> llt;  ///< Cholesky factor of M (forwardDynamics)

  // --- computeMassMatrixDerivatives / computeCoriolisMatrix (analysis, O(N^4)) --------
  std::vector<Eigen::MatrixXd> dM;  ///< dM/dq_i, i = 0..N-1, each N x N [kg m^2/rad^3]
  Eigen::MatrixXd dK;               ///< computeStiffnessMatrix: dK/dq = d^2U/dq^2, N x N [N m/rad]
  Eigen::MatrixXd C;                ///< Christoffel matrix C(q, qd): c = C qd, N x N [kg m^2/(rad s)]

  // --- cache of the bending-plane trigonometry (refreshed when a plane angle changes) ---
  std::vector<double> plane_angle;  ///< phi_k the cache was computed for [rad]
  std::vector<double> plane_sin, plane_cos;

  // --- scratch (no meaning between calls) -------------------------------------------
  Eigen::Matrix3Xd work_a, work_b, work_c;  ///< 3 x N
};

}  // namespace cdcr
