#include "cdcr/control/allocation.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr {

void AllocationOptions::validate() const {
  if (!std::isfinite(pretension) || pretension < 0)
    throw InvalidParameter("allocation.pretension", fmt::format("must be a finite tension >= 0 [N], got {}", pretension));
  if (!(max_tension > pretension))
    throw InvalidParameter("allocation.max_tension", fmt::format("must exceed the pretension {} N, got {}", pretension, max_tension));
}

int nonNegativeLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const Eigen::Index m = A.rows(), n = A.cols();
  x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol =
      10 * std::numeric_limits<double>::epsilon() * A.cwiseAbs().maxCoeff() * std::max(m, n) * std::max(1.0, b.cwiseAbs().maxCoeff());
  Eigen::VectorXd w = A.transpose() * (b - A * x);
  int iterations = 0;
  auto solvePassive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j)
      if (passive[j]) cols.push_back(j);
    Eigen::MatrixXd Ap(m, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) Ap.col(static_cast<Eigen::Index>(c)) = A.col(cols[c]);
    const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
    z = Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < cols.size(); ++c) z[cols[c]] = zp[static_cast<Eigen::Index>(c)];
  };
  while (iterations < 3 * n + 10) {
    Eigen::Index t = -1;
    double best = tol;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[j] && w[j] > best) best = w[j], t = j;
    if (t < 0) break;  // Kuhn-Tucker conditions hold
    passive[t] = true;
    while (true) {
      ++iterations;
      Eigen::VectorXd z;
      solvePassive(z);
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j] && z[j] <= 0) feasible = false;
      if (feasible) {
        x = z;
        break;
      }
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j] && z[j] <= 0) alpha = std::min(alpha, x[j] / (x[j] - z[j]));
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j] && x[j] <= tol) {
          passive[j] = false;
          x[j] = 0;
        }
      if (iterations > 3 * n + 10) break;
    }
    w = A.transpose() * (b - A * x);
  }
  return iterations;
}

TensionAllocator::TensionAllocator(const Robot& robot, const AllocationOptions& options) : opt_(options) {
  robot.validate();
  opt_.validate();
  const int n = robot.nq();
  B_ = -cableLengthJacobian(robot).transpose();
  half_d_.resize(n);
  for (int k = 0; k < n; ++k) half_d_[k] = 0.5 * robot.modules[k].cable_distance;
  decoupled_ = true;
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < 2 * n; ++c)
      if (c / 2 != j && B_(j, c) != 0.0) decoupled_ = false;
    if (!(B_(j, 2 * j) * B_(j, 2 * j + 1) < 0)) decoupled_ = false;
  }
  pretension_force_ = B_ * Eigen::VectorXd::Constant(2 * n, opt_.pretension);
  tau_.resize(n);
  r_.resize(n);
  g_.resize(2 * n);
}

bool TensionAllocator::allocate(const Eigen::VectorXd& u, Eigen::Ref<Eigen::VectorXd> F) {
  const Eigen::Index n = half_d_.size();
  if (u.size() != n) throw std::invalid_argument(fmt::format("allocate: expected {} commands, got {}", n, u.size()));
  if (decoupled_) {
    // F_k,1 - F_k,2 = u_k with the slack cable at the pretension: exact, no allocation.
    bool saturated = false;
    for (Eigen::Index k = 0; k < n; ++k) {
      double f1 = opt_.pretension + std::max(u[k], 0.0), f2 = opt_.pretension + std::max(-u[k], 0.0);
      if (f1 > opt_.max_tension) f1 = opt_.max_tension, saturated = true;
      if (f2 > opt_.max_tension) f2 = opt_.max_tension, saturated = true;
      F[2 * k] = f1;
      F[2 * k + 1] = f2;
    }
    return saturated;
  }
  tau_ = half_d_.cwiseProduct(u);
  return allocateForce(tau_, F);
}

bool TensionAllocator::allocateForce(const Eigen::VectorXd& tau, Eigen::Ref<Eigen::VectorXd> F) {
  const Eigen::Index n = half_d_.size();
  if (tau.size() != n) throw std::invalid_argument(fmt::format("allocate: expected {} forces, got {}", n, tau.size()));
  // G = F - p >= 0 with B G = tau - B p.
  r_ = tau - pretension_force_;
  if (decoupled_) {
    // Each row of B has its two non-zero entries (opposite signs) in the module's own pair:
    // the NNLS solution is the cable whose coefficient has the sign of r_k, the other at 0.
    // Closed form, exact residual 0, no allocation (the NNLS below allocates: its passive
    // set changes size from one iteration to the next).
    bool saturated = false;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double b1 = B_(k, 2 * k), b2 = B_(k, 2 * k + 1), r = r_[k];
      double g1 = 0.0, g2 = 0.0;
      if (r != 0.0) (r * b1 > 0 ? g1 : g2) = r / (r * b1 > 0 ? b1 : b2);
      double f1 = opt_.pretension + g1, f2 = opt_.pretension + g2;
      if (f1 > opt_.max_tension) f1 = opt_.max_tension, saturated = true;
      if (f2 > opt_.max_tension) f2 = opt_.max_tension, saturated = true;
      F[2 * k] = f1;
      F[2 * k + 1] = f2;
    }
    return saturated;
  }
  Eigen::VectorXd G;
  nonNegativeLeastSquares(B_, r_, G);
  bool saturated = (B_ * G - r_).norm() > 1e-9 * std::max(1.0, r_.norm());
  for (Eigen::Index c = 0; c < 2 * n; ++c) {
    double f = opt_.pretension + G[c];
    if (f > opt_.max_tension) f = opt_.max_tension, saturated = true;
    F[c] = f;
  }
  return saturated;
}

}  // namespace cdcr
