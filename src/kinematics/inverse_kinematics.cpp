#include "cdcr/kinematics/inverse_kinematics.hpp"

#include <fmt/format.h>

#include "cdcr/model/limits.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr {

std::string toString(IkStatus s) {
  switch (s) {
    case IkStatus::Converged: return "converged";
    case IkStatus::NearestPoint: return "nearest_point";
    case IkStatus::NotConverged: return "not_converged";
  }
  return "?";
}

void IkOptions::validate(int nq) const {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(weights[a]) || weights[a] < 0)
      throw InvalidParameter(fmt::format("ik.weights[{}]", a), fmt::format("must be a finite number >= 0, got {}", weights[a]));
  if (!(weights.maxCoeff() > 0)) throw InvalidParameter("ik.weights", "at least one weight must be > 0, got all 0");
  if (limits.size() != 0) {
    if (limits.size() != nq)
      throw InvalidParameter("ik.limits", fmt::format("expected {} values (one per module), got {}", nq, limits.size()));
    for (int k = 0; k < nq; ++k)
      if (!std::isfinite(limits[k]) || !(limits[k] > 0))
        throw InvalidParameter(fmt::format("ik.limits[{}]", k), fmt::format("must be a finite angle > 0 [rad], got {}", limits[k]));
  }
  if (!std::isfinite(position_tolerance) || !(position_tolerance > 0))
    throw InvalidParameter("ik.tolerance", fmt::format("must be a finite distance > 0 [m], got {}", position_tolerance));
  if (!std::isfinite(gradient_tolerance) || !(gradient_tolerance > 0))
    throw InvalidParameter("ik.gradient_tolerance", fmt::format("must be a finite number > 0, got {}", gradient_tolerance));
  if (max_iterations < 1) throw InvalidParameter("ik.max_iterations", fmt::format("must be >= 1, got {}", max_iterations));
  if (max_starts < 1) throw InvalidParameter("ik.max_starts", fmt::format("must be >= 1, got {}", max_starts));
  // Work per target: max_starts x max_iterations Gauss-Newton steps (and a path has up to limits::kPathKnots targets).
  limits::require("ik.max_iterations", max_iterations, limits::kIkIterations, "the iteration budget");
  limits::require("ik.max_starts", max_starts, limits::kIkStarts, "the number of starts");
}

Eigen::VectorXd defaultJointLimits(const Robot& robot) {
  Eigen::VectorXd b(robot.nq());
  for (int k = 0; k < robot.nq(); ++k) b[k] = 2.0 * robot.modules[k].length / robot.modules[k].cable_distance;
  return b;
}

Eigen::Vector3d tipJacobian(const Robot& robot, Data& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<Eigen::Matrix3Xd> J) {
  forwardKinematics(robot, data, q);
  const int n = robot.nq();
  if (J.cols() != n) throw std::invalid_argument(fmt::format("tipJacobian: J has {} columns, expected {}", J.cols(), n));
  Eigen::Vector3d p = data.tip_position[n - 1];
  // A point carried by the last module moves with module j as with a joint of twist
  // (w_j, u_j) at module j's tip (as the centre-of-mass Jacobians, kinematics.cpp).
  for (int j = 0; j + 1 < n; ++j) J.col(j) = data.tip_column[j] + data.axis[j].cross(p - data.tip_position[j]);
  J.col(n - 1) = data.tip_column[n - 1];
  return p;
}

namespace {

// One damped-least-squares descent from one start.
struct Descent {
  const Robot& robot;
  Data& data;
  const Eigen::Vector3d& target;
  const IkOptions& o;
  const Eigen::VectorXd& b;
  Eigen::Matrix3Xd J;
  Eigen::VectorXd q, g;
  Eigen::Vector3d p, r;
  Eigen::Matrix3Xd Jw;
  int n;

  Descent(const Robot& rb, Data& d, const Eigen::Vector3d& t, const IkOptions& opt, const Eigen::VectorXd& bounds)
      : robot(rb), data(d), target(t), o(opt), b(bounds), J(3, rb.nq()), q(rb.nq()), g(rb.nq()), Jw(3, rb.nq()), n(rb.nq()) {}

  double evaluate(const Eigen::VectorXd& x) {
    p = tipJacobian(robot, data, x, J);
    r = o.weights.cwiseProduct(p - target);
    Jw = o.weights.asDiagonal() * J;
    return 0.5 * r.squaredNorm();
  }
  // Variables at a bound whose descent direction -g points outwards are held.
  bool held(int k) const { return (q[k] >= b[k] && g[k] < 0) || (q[k] <= -b[k] && g[k] > 0); }
  double projectedGradient() const {
    double s = 0;
    for (int k = 0; k < n; ++k)
      if (!held(k)) s += g[k] * g[k];
    return std::sqrt(s);
  }
  // |gg| over the variables not held at the current q, g.
  double heldNorm(const Eigen::VectorXd& gg) const {
    double s = 0;
    for (int k = 0; k < n; ++k)
      if (!held(k)) s += gg[k] * gg[k];
    return std::sqrt(s);
  }
  bool stationary() const { return projectedGradient() <= o.gradient_tolerance * Jw.norm() * r.norm(); }

  IkResult run(const Eigen::VectorXd& start) {
    q = start.cwiseMax(-b).cwiseMin(b);
    double cost = evaluate(q);
    double mu = 1e-3;
    int it = 0;
    Eigen::MatrixXd A(n, n);
    Eigen::VectorXd rhs(n), step(n), trial(n);
    for (; it < o.max_iterations; ++it) {
      g.noalias() = Jw.transpose() * r;
      if (r.norm() <= o.position_tolerance || stationary()) break;
      A.noalias() = Jw.transpose() * Jw;
      const double floor = 1e-9 * std::max(A.diagonal().maxCoeff(), 1e-300);
      bool accepted = false;
      while (mu < 1e16) {
        Eigen::MatrixXd H = A;
        for (int k = 0; k < n; ++k) H(k, k) += mu * std::max(A(k, k), floor);
        rhs = -g;
        for (int k = 0; k < n; ++k)
          if (held(k)) {
            H.row(k).setZero();
            H.col(k).setZero();
            H(k, k) = 1.0;
            rhs[k] = 0.0;
          }
        step = H.ldlt().solve(rhs);
        trial = (q + step).cwiseMax(-b).cwiseMin(b);
        const Eigen::Vector3d p0 = p, r0 = r;
        const Eigen::Matrix3Xd J0 = Jw;
        const double g0 = projectedGradient();
        // Round-off of the cost near a non-zero minimum: |r| eps (|p| + |p*|) per component.
        const double noise = 8 * std::numeric_limits<double>::epsilon() * r.norm() * (p.norm() + target.norm()) + 1e-300;
        const double c = evaluate(trial);
        // Accept a decrease; at the round-off floor of the cost (a far target) accept a step
        // that does not raise the cost beyond its noise and lowers the gradient, so the
        // stationarity test can still be met.
        if (c < cost || (c <= cost + noise && heldNorm(Jw.transpose() * r) < g0)) {
          q = trial;
          cost = c;
          mu = std::max(mu / 3.0, 1e-15);
          accepted = true;
          break;
        }
        p = p0, r = r0, Jw = J0;  // restore the state at q
        mu *= 4.0;
      }
      if (!accepted) break;  // no decrease at any damping: at the minimum to round-off
    }
    // Refresh at q (the last evaluation was at q after an accepted step or a restore).
    evaluate(q);
    g.noalias() = Jw.transpose() * r;
    IkResult res;
    res.theta = q;
    res.tip = p;
    res.distance = r.norm();
    res.gradient = projectedGradient();
    res.iterations = it;
    res.starts = 1;
    res.status = res.distance <= o.position_tolerance ? IkStatus::Converged
                 : stationary()                       ? IkStatus::NearestPoint
                                                      : IkStatus::NotConverged;
    return res;
  }
};

// Lower rank is better: converged, then stationary, then anything.
int rank(IkStatus s) { return s == IkStatus::Converged ? 0 : s == IkStatus::NearestPoint ? 1 : 2; }

}  // namespace

IkResult solveIk(const Robot& robot, Data& data, const Eigen::Vector3d& target, Eigen::Ref<const Eigen::VectorXd> guess,
                 const IkOptions& options) {
  const int n = robot.nq();
  options.validate(n);
  if (guess.size() != n) throw std::invalid_argument(fmt::format("ik: guess has {} values, expected {}", guess.size(), n));
  if (!target.allFinite() || !guess.allFinite()) throw std::invalid_argument("ik: target and guess must be finite");
  const Eigen::VectorXd b = options.limits.size() ? options.limits : defaultJointLimits(robot);
  Descent d(robot, data, target, options, b);
  IkResult best = d.run(guess);
  if (best.status == IkStatus::Converged || !options.multi_start) return best;
  // The starts: a grid of g^N points (g odd >= 3) when it fits in max_starts, else the first
  // max_starts points of a Halton sequence over the box (low discrepancy, deterministic).
  int g = 1;
  while (std::pow(g + 2, n) <= options.max_starts) g += 2;
  const bool grid = g >= 3;
  long total = options.max_starts;
  if (grid) {
    total = 1;
    for (int k = 0; k < n; ++k) total *= g;
  }
  static constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29,  31,  37,  41,  43,  47,  53,
                                    59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  int iterations = best.iterations, starts = 1;
  Eigen::VectorXd start(n);
  for (long s = 0; s < total; ++s) {
    if (grid) {
      long idx = s;
      for (int k = n - 1; k >= 0; --k) {
        const long i = idx % g;
        idx /= g;
        start[k] = b[k] * static_cast<double>(2 * i - (g - 1)) / g;
      }
    } else {
      for (int k = 0; k < n; ++k) {                       // radical inverse of s + 1 in base p_k
        const int base = kPrimes[k % 32] + (k / 32) * 2;  // beyond 32 modules: a shifted base (still deterministic)
        double f = 1.0, u = 0.0;
        for (long i = s + 1; i > 0; i /= base) {
          f /= base;
          u += f * static_cast<double>(i % base);
        }
        start[k] = b[k] * (2.0 * u - 1.0);
      }
    }
    IkResult r = d.run(start);
    iterations += r.iterations;
    ++starts;
    if (rank(r.status) < rank(best.status) || (rank(r.status) == rank(best.status) && r.distance < best.distance)) best = r;
    if (best.status == IkStatus::Converged) break;
  }
  best.iterations = iterations;
  best.starts = starts;
  return best;
}

WorkspaceSample sampleWorkspace(const Robot& robot, const Eigen::VectorXd& limits, int per_module) {
  const int n = robot.nq();
  if (per_module < 2) throw InvalidParameter("workspace.samples", fmt::format("must be >= 2 per module, got {}", per_module));
  if (limits.size() != n) throw InvalidParameter("workspace", fmt::format("expected {} limits, got {}", n, limits.size()));
  double total = std::pow(static_cast<double>(per_module), n);
  limits::require("workspace.samples", total, limits::kWorkspacePoints,
                  fmt::format("{} per module, for {} modules: the number of grid points", per_module, n));
  WorkspaceSample w;
  const auto rows = static_cast<Eigen::Index>(total);
  w.theta.resize(rows, n);
  w.tip.resize(rows, 3);
  Data data(robot);
  Eigen::VectorXd q(n);
  for (Eigen::Index s = 0; s < rows; ++s) {
    Eigen::Index idx = s;
    for (int k = n - 1; k >= 0; --k) {
      const Eigen::Index i = idx % per_module;
      idx /= per_module;
      q[k] = -limits[k] + 2.0 * limits[k] * static_cast<double>(i) / (per_module - 1);
    }
    forwardKinematics(robot, data, q);
    w.theta.row(s) = q.transpose();
    w.tip.row(s) = data.tip_position[n - 1].transpose();
  }
  return w;
}

}  // namespace cdcr
