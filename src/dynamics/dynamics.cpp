#include "cdcr/dynamics/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "../kinematics/local_geometry.hpp"
#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr {
namespace {

// M = sum_k m_k J_G,k^T J_G,k + J_w,k^T I_k J_w,k (Eqs. 10-11). Columns j > k of module
// k's Jacobians vanish, so module k only touches the leading (k+1) x (k+1) block.
void massFromJacobians(const Robot& robot, Data& d) {
  const int n = d.nq;
  d.M.setZero();
  for (int k = 0; k < n; ++k) {
    const double m = robot.modules[k].mass;
    const Eigen::Matrix3Xd& JG = d.com_jacobian[k];
    const Eigen::Matrix3Xd& Jw = d.mid_angular_jacobian[k];
    for (int b = 0; b <= k; ++b) d.work_a.col(b).noalias() = d.inertia_world[k] * Jw.col(b);
    for (int a = 0; a <= k; ++a)
      for (int b = 0; b <= a; ++b) d.M(a, b) += m * JG.col(a).dot(JG.col(b)) + Jw.col(a).dot(d.work_a.col(b));
  }
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) d.M(a, b) = d.M(b, a);
}

// c = sum_k m_k J_G,k^T a_k,G + J_w,k^T (I_k alpha_k + omega_k x I_k omega_k), where a, alpha
// are the accelerations at qdd = 0, propagated base to tip. For a point x = p + R r(theta)
// of module k (p, R its base frame, with angular velocity w_b and bias accelerations
// alpha_b, a_b), ddx = a_b + alpha_b x rho + w_b x (w_b x rho) + 2 w_b x (R r' dtheta)
// + R r'' dtheta^2 with rho = x - p.
void coriolisFromKinematics(const Robot& robot, Data& d, Eigen::Ref<const Eigen::VectorXd> qd) {
  const int n = d.nq;
  d.c.setZero();
  Eigen::Vector3d wb = Eigen::Vector3d::Zero(), alb = Eigen::Vector3d::Zero(), ab = Eigen::Vector3d::Zero();
  auto pointBias = [&](const Eigen::Vector3d& rho, const Eigen::Vector3d& col, const Eigen::Vector3d& col_d, double rate) {
    return Eigen::Vector3d(ab + alb.cross(rho) + wb.cross(wb.cross(rho)) + 2.0 * rate * wb.cross(col) + (rate * rate) * col_d);
  };
  for (int k = 0; k < n; ++k) {
    const double m = robot.modules[k].mass, rate = qd[k];
    const Eigen::Vector3d& w = d.axis[k];
    const Eigen::Matrix3d& I = d.inertia_world[k];
    const Eigen::Vector3d aG = pointBias(d.com[k] - d.base_position[k], d.com_column[k], d.com_column_d[k], rate);
    const Eigen::Vector3d wm = wb + (0.5 * rate) * w;
    const Eigen::Vector3d alm = alb + wb.cross((0.5 * rate) * w);
    const Eigen::Vector3d torque = I * alm + wm.cross(I * wm);
    const Eigen::Matrix3Xd& JG = d.com_jacobian[k];
    const Eigen::Matrix3Xd& Jw = d.mid_angular_jacobian[k];
    for (int j = 0; j <= k; ++j) d.c[j] += m * JG.col(j).dot(aG) + Jw.col(j).dot(torque);
    // Propagate to the tip, the base of module k+1.
    ab = pointBias(d.tip_position[k] - d.base_position[k], d.tip_column[k], d.tip_column_d[k], rate);
    alb += wb.cross(rate * w);
    wb += rate * w;
  }
}

// K = dU/dq = -sum_k m_k J_G,k^T g + diag(E I_b / l) q (Eq. 12).
void potentialFromKinematics(const Robot& robot, Data& d, Eigen::Ref<const Eigen::VectorXd> q) {
  const int n = d.nq;
  for (int j = 0; j < n; ++j) {
    const Module& mod = robot.modules[j];
    d.K[j] = mod.bending_stiffness / mod.length * q[j];
  }
  for (int k = 0; k < n; ++k) {
    const double mg = robot.modules[k].mass;
    for (int j = 0; j <= k; ++j) d.K[j] -= mg * d.com_jacobian[k].col(j).dot(robot.gravity);
  }
}

// d^2 r_k,G / dq_i dq_j for i, j <= k (zero otherwise): w_min(i,j) x J_max(i,j) off the
// diagonal; on it, du_i/dtheta_i + w_i x (w_i x (r_k,G - r_i,tip)) for a proximal module i < k
// and d^2 r_G / dtheta_k^2 for the module itself. Needs computeJacobians.
Eigen::Vector3d comHessian(const Data& d, int k, int i, int j) {
  if (i != j) return d.axis[std::min(i, j)].cross(d.com_jacobian[k].col(std::max(i, j)));
  if (i < k) return d.tip_column_d[i] + d.axis[i].cross(d.axis[i].cross(d.com[k] - d.tip_position[i]));
  return d.com_column_d[k];
}

}  // namespace

const Eigen::MatrixXd& computeMassMatrix(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q) {
  computeJacobians(robot, data, q);
  massFromJacobians(robot, data);
  return data.M;
}

const Eigen::VectorXd& computeCoriolis(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd) {
  detail::checkSize("qd", qd.size(), robot.nq());
  computeJacobians(robot, data, q);
  coriolisFromKinematics(robot, data, qd);
  return data.c;
}

const Eigen::VectorXd& computePotentialForces(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q) {
  computeJacobians(robot, data, q);
  potentialFromKinematics(robot, data, q);
  return data.K;
}

void computeAll(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd) {
  detail::checkSize("qd", qd.size(), robot.nq());
  computeJacobians(robot, data, q);
  massFromJacobians(robot, data);
  coriolisFromKinematics(robot, data, qd);
  potentialFromKinematics(robot, data, q);
}

const Eigen::VectorXd& forwardDynamics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q) {
  detail::checkSize("Q", Q.size(), robot.nq());
  computeAll(robot, data, q, qd);
  data.tau = Q - data.c - data.K;
  for (int k = 0; k < data.nq; ++k) data.tau[k] -= robot.modules[k].damping * qd[k];
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success) {
    // Only reachable with non-finite states: report NaN so that the caller's divergence
    // check sees it, rather than throwing from the integrator's inner loop.
    data.qdd.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else {
    data.qdd = data.llt.solve(data.tau);
  }
  return data.qdd;
}

const Eigen::VectorXd& inverseDynamics(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                       Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> qdd) {
  detail::checkSize("qdd", qdd.size(), robot.nq());
  computeAll(robot, data, q, qd);
  data.tau.noalias() = data.M * qdd;
  data.tau += data.c + data.K;
  for (int k = 0; k < data.nq; ++k) data.tau[k] += robot.modules[k].damping * qd[k];
  return data.tau;
}

double kineticEnergy(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd) {
  detail::checkSize("qd", qd.size(), robot.nq());
  computeJacobians(robot, data, q);
  double T = 0.0;
  for (int k = 0; k < data.nq; ++k) {
    const Eigen::Vector3d v = data.com_jacobian[k] * qd;
    const Eigen::Vector3d w = data.mid_angular_jacobian[k] * qd;
    T += 0.5 * robot.modules[k].mass * v.squaredNorm() + 0.5 * w.dot(data.inertia_world[k] * w);
  }
  return T;
}

double potentialEnergy(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q) {
  forwardKinematics(robot, data, q);
  double U = 0.0;
  for (int k = 0; k < data.nq; ++k) {
    const Module& mod = robot.modules[k];
    U += -mod.mass * robot.gravity.dot(data.com[k]) + 0.5 * mod.bending_stiffness / mod.length * q[k] * q[k];
  }
  return U;
}

Eigen::VectorXd generalizedForce(const Robot& robot, Eigen::Ref<const Eigen::VectorXd> F) {
  robot.validate();
  if (F.size() != robot.ncables())
    throw std::invalid_argument(fmt::format("tensions: expected {} values (two per module), got {}", robot.ncables(), F.size()));
  for (Eigen::Index i = 0; i < F.size(); ++i)  // the check of cdcr eval --tensions, for every caller
    if (!(F[i] >= 0.0) || !std::isfinite(F[i]))
      throw InvalidParameter(fmt::format("tensions: cable {} has {} N, but cables can only pull (a finite tension >= 0)",
                                         cableName(static_cast<int>(i)), F[i]));
  return -cableLengthJacobian(robot).transpose() * F;
}

void computeMassMatrixDerivatives(const Robot& robot, Data& d, Eigen::Ref<const Eigen::VectorXd> q) {
  computeMassMatrix(robot, d, q);
  const int n = d.nq;
  for (auto& D : d.dM) D.setZero();
  Eigen::Matrix3Xd& H = d.work_a;   // dJ_G,k / dq_i, column by column
  Eigen::Matrix3Xd& A = d.work_b;   // dJ_w,k / dq_i
  Eigen::Matrix3Xd& WJ = d.work_c;  // I_k J_w,k
  for (int k = 0; k < n; ++k) {
    const double m = robot.modules[k].mass;
    const Eigen::Matrix3d& W = d.inertia_world[k];
    const Eigen::Matrix3Xd& JG = d.com_jacobian[k];
    const Eigen::Matrix3Xd& Jw = d.mid_angular_jacobian[k];
    for (int b = 0; b <= k; ++b) WJ.col(b).noalias() = W * Jw.col(b);
    for (int i = 0; i <= k; ++i) {
      for (int j = 0; j <= k; ++j) {
        H.col(j) = comHessian(d, k, i, j);
        // Rotating the axes of the modules distal to i: dw_j/dq_i = w_i x w_j for j > i.
        if (j > i)
          A.col(j) = d.axis[i].cross(Jw.col(j));
        else
          A.col(j).setZero();
      }
      // dI/dq_i = [W_i]x I - I [W_i]x with W_i = J_w,k column i.
      const Eigen::Vector3d Om = Jw.col(i);
      Eigen::MatrixXd& D = d.dM[i];
      for (int a = 0; a <= k; ++a) {
        const Eigen::Vector3d dWJa = Om.cross(WJ.col(a)) - W * Om.cross(Jw.col(a));
        for (int b = 0; b <= a; ++b)
          D(a, b) += m * (H.col(a).dot(JG.col(b)) + JG.col(a).dot(H.col(b))) + A.col(a).dot(WJ.col(b)) + WJ.col(a).dot(A.col(b)) +
                     Jw.col(b).dot(dWJa);
      }
    }
  }
  for (auto& D : d.dM)
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) D(a, b) = D(b, a);
}

const Eigen::MatrixXd& computeStiffnessMatrix(const Robot& robot, Data& d, Eigen::Ref<const Eigen::VectorXd> q) {
  computeJacobians(robot, d, q);
  const int n = d.nq;
  d.dK.setZero();
  for (int j = 0; j < n; ++j) d.dK(j, j) = robot.modules[j].bending_stiffness / robot.modules[j].length;
  for (int k = 0; k < n; ++k) {
    const double m = robot.modules[k].mass;
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= i; ++j) {
        const double h = -m * robot.gravity.dot(comHessian(d, k, i, j));
        d.dK(i, j) += h;
        if (j != i) d.dK(j, i) += h;
      }
  }
  return d.dK;
}

const Eigen::MatrixXd& computeCoriolisMatrix(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q,
                                             Eigen::Ref<const Eigen::VectorXd> qd) {
  detail::checkSize("qd", qd.size(), robot.nq());
  computeMassMatrixDerivatives(robot, data, q);
  const int n = data.nq;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double cij = 0.0;
      for (int l = 0; l < n; ++l) cij += 0.5 * (data.dM[l](i, j) + data.dM[j](i, l) - data.dM[i](j, l)) * qd[l];
      data.C(i, j) = cij;
    }
  return data.C;
}

StateSpaceForm stateSpace(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> S) {
  const int n = robot.nq();
  if (S.size() != 2 * n)
    throw std::invalid_argument(fmt::format("S: expected {} values (theta_k, dtheta_k per module), got {}", 2 * n, S.size()));
  Eigen::VectorXd q(n), qd(n);
  for (int k = 0; k < n; ++k) {
    q[k] = S[2 * k];
    qd[k] = S[2 * k + 1];
  }
  forwardDynamics(robot, data, q, qd, Eigen::VectorXd::Zero(n));
  StateSpaceForm ss;
  ss.f.resize(2 * n);
  ss.h = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  const Eigen::MatrixXd B = data.llt.solve(Eigen::MatrixXd(-cableLengthJacobian(robot).transpose()));
  for (int k = 0; k < n; ++k) {
    ss.f[2 * k] = qd[k];
    ss.f[2 * k + 1] = data.qdd[k];
    ss.h.row(2 * k + 1) = B.row(k);
  }
  return ss;
}

}  // namespace cdcr
