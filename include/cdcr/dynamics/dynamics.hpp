// Euler-Lagrange dynamics of an N-module constant-curvature robot, paper Eqs. (9)-(16),
// derived from the Lagrangian L = T - U rather than copied from Appendix B:
//
//   T = 1/2 sum_k [ m_k |v_k,G|^2 + omega_k,mid^T I_k omega_k,mid ]          (Eqs. 10-11)
//   U = - sum_k m_k g^T r_k,G + sum_k E I_b,k / (2 l_k) theta_k^2            (Eq. 12, sign: docs/errata.md, 3)
//   M(q) qdd + c(q, qd) + K(q) + D qd = Q                                    (Eqs. 9, 14)
//
// with v_k,G = J_G,k qd and omega_k,mid = J_w,k qd (kinematics.hpp), so that
//   M = sum_k m_k J_G,k^T J_G,k + J_w,k^T I_k J_w,k,   K = dU/dq,   D = diag(c_k),
// and c = C(q, qd) qd with C built from the Christoffel symbols of M,
//   C_ij = sum_l 1/2 (dM_ij/dq_l + dM_il/dq_j - dM_jl/dq_i) dq_l.
// Because T is the kinetic energy of rigid bodies whose velocities are exactly J qd, the
// same vector c equals sum_k m_k J_G,k^T a_k,G + J_w,k^T (I_k alpha_k + omega_k x I_k omega_k),
// with a, alpha the accelerations at qdd = 0 (Kane's form). computeCoriolis uses that
// O(N^2) recursion; computeCoriolisMatrix builds C from the analytic dM/dq (O(N^4), for
// analysis and passivity checks); a test proves the two agree.
//
// Q is the generalized force of the cable tensions, Q = -(dL/dq)^T F (virtual work),
// which for the paper's crossed planes is its Eq. (13): Q_k = (d/2)(F_k,1 - F_k,2).
// The paper's friction term -C_fr sum dtheta_i^2 is not dissipative and is replaced by
// viscous structural damping -c_k dtheta_k (docs/errata.md, 8).
#pragma once

#include <Eigen/Core>

#include "cdcr/model/data.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

/// M(q) into data.M (symmetric positive definite). Also fills the Jacobians.
const Eigen::MatrixXd& computeMassMatrix(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// c(q, qd) into data.c (the O(N^2) recursion). Also fills the kinematics and Jacobians.
const Eigen::VectorXd& computeCoriolis(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd);

/// K(q) = dU/dq into data.K: gravity and elasticity.
const Eigen::VectorXd& computePotentialForces(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// M, c and K together (one kinematics pass) into data.M, data.c, data.K.
void computeAll(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd);

/// qdd = M^-1 (Q - c - K - D qd) into data.qdd, with Q the generalized forces [N m].
const Eigen::VectorXd& forwardDynamics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q);

/// Inverse dynamics: the generalized force Q = M(q) qdd + c(q, qd) + K(q) + D qd [N m] that
/// produces the acceleration qdd (Eq. 14 solved for Q; D = diag(c_k), the viscous damping)
/// into data.tau (also data.M, data.c, data.K). forwardDynamics(q, qd, Q) returns qdd again.
const Eigen::VectorXd& inverseDynamics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> qdd);

/// Kinetic energy T(q, qd), Eq. (10) [J].
double kineticEnergy(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd);

/// Potential energy U(q), Eq. (12) with the upright sign (docs/errata.md, 3), zero at the base
/// for gravity and at theta = 0 for elasticity [J].
double potentialEnergy(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// Generalized force of cable tensions F (2N values, ordered as cableLengths) [N]:
/// Q = -(dL/dq)^T F [N m]. Throws InvalidParameter for a negative or non-finite tension.
Eigen::VectorXd generalizedForce(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> F);

/// dM/dq_i for every i into data.dM (analytic, from the second derivatives of the
/// kinematics). Also fills the Jacobians and data.M.
void computeMassMatrixDerivatives(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// dK/dq (the Hessian of U: the tangent stiffness, symmetric) into data.dK.
const Eigen::MatrixXd& computeStiffnessMatrix(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q);

/// The Christoffel matrix C(q, qd) into data.C (and data.dM, data.M). dM/dt - 2C is
/// skew-symmetric and C qd = c.
const Eigen::MatrixXd& computeCoriolisMatrix(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                             Eigen::Ref<const Eigen::VectorXd> qd);

/// State-space form of Eqs. (15)-(16): with the state S = (theta_1, dtheta_1, ...,
/// theta_N, dtheta_N) (interleaved as in Eq. 16) and the input u = cable tensions F [N],
///   dS/dt = f(S) + h(S) u,
/// f = (dtheta_k, [M^-1 (-c - K - D qd)]_k)_k and h = (0, [M^-1 (-dL/dq)^T]_k)_k.
struct StateSpaceForm {
  Eigen::VectorXd f;  ///< drift, 2N
  Eigen::MatrixXd h;  ///< input matrix, 2N x 2N
};
StateSpaceForm stateSpace(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> S);

}  // namespace cdcr
