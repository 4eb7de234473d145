#include "cdcr/trajectory/trajectory.hpp"

#include <fmt/format.h>

#include "cdcr/model/limits.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr {

JointTrajectory::JointTrajectory(std::vector<double> times, Eigen::MatrixXd theta, Eigen::MatrixXd dtheta, Eigen::MatrixXd ddtheta)
    : t_(std::move(times)), theta_(std::move(theta)), dtheta_(std::move(dtheta)), ddtheta_(std::move(ddtheta)) {
  const auto m = static_cast<Eigen::Index>(t_.size());
  if (m < 2) throw InvalidParameter("trajectory", fmt::format("needs at least 2 knots, got {}", m));
  if (theta_.rows() != m || dtheta_.rows() != m || ddtheta_.rows() != m || dtheta_.cols() != theta_.cols() ||
      ddtheta_.cols() != theta_.cols() || theta_.cols() < 1)
    throw InvalidParameter("trajectory", fmt::format("{} knots but {}x{}, {}x{}, {}x{} values", m, theta_.rows(), theta_.cols(),
                                                     dtheta_.rows(), dtheta_.cols(), ddtheta_.rows(), ddtheta_.cols()));
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!std::isfinite(t_[i]) || (i > 0 && !(t_[i] > t_[i - 1])))
      throw InvalidParameter("trajectory", fmt::format("knot times must be finite and strictly increasing, got t[{}] = {} after {}", i,
                                                       t_[i], i > 0 ? t_[i - 1] : 0.0));
  }
  if (!theta_.allFinite() || !dtheta_.allFinite() || !ddtheta_.allFinite())
    throw InvalidParameter("trajectory", "knot values must be finite");
}

void JointTrajectory::evaluate(double t, Eigen::Ref<Eigen::VectorXd> th, Eigen::Ref<Eigen::VectorXd> dth,
                               Eigen::Ref<Eigen::VectorXd> ddth) const {
  const auto last = static_cast<Eigen::Index>(t_.size()) - 1;
  if (!(t > t_.front())) {  // also NaN: hold the start
    th = theta_.row(0).transpose();
    dth.setZero();
    ddth.setZero();
    if (t == t_.front()) dth = dtheta_.row(0).transpose(), ddth = ddtheta_.row(0).transpose();
    return;
  }
  if (t >= t_.back()) {
    th = theta_.row(last).transpose();
    dth.setZero();
    ddth.setZero();
    if (t == t_.back()) dth = dtheta_.row(last).transpose(), ddth = ddtheta_.row(last).transpose();
    return;
  }
  const auto i = static_cast<Eigen::Index>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i], s = (t - t_[i]) / h;
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Quintic Hermite basis on [0, 1] (values, first and second derivatives in s).
  const double H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, H1 = s - 6 * s3 + 8 * s4 - 3 * s5, H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
               H3 = 10 * s3 - 15 * s4 + 6 * s5, H4 = -4 * s3 + 7 * s4 - 3 * s5, H5 = 0.5 * s3 - s4 + 0.5 * s5;
  const double D0 = -30 * s2 + 60 * s3 - 30 * s4, D1 = 1 - 18 * s2 + 32 * s3 - 15 * s4, D2 = s - 4.5 * s2 + 6 * s3 - 2.5 * s4,
               D4 = -12 * s2 + 28 * s3 - 15 * s4, D5 = 1.5 * s2 - 4 * s3 + 2.5 * s4;
  const double E0 = -60 * s + 180 * s2 - 120 * s3, E1 = -36 * s + 96 * s2 - 60 * s3, E2 = 1 - 9 * s + 18 * s2 - 10 * s3,
               E4 = -24 * s + 84 * s2 - 60 * s3, E5 = 3 * s - 12 * s2 + 10 * s3;
  for (Eigen::Index k = 0; k < theta_.cols(); ++k) {
    const double p0 = theta_(i, k), v0 = h * dtheta_(i, k), a0 = h * h * ddtheta_(i, k);
    const double p1 = theta_(i + 1, k), v1 = h * dtheta_(i + 1, k), a1 = h * h * ddtheta_(i + 1, k);
    th[k] = p0 * H0 + v0 * H1 + a0 * H2 + p1 * H3 + v1 * H4 + a1 * H5;
    dth[k] = ((p0 - p1) * D0 + v0 * D1 + a0 * D2 + v1 * D4 + a1 * D5) / h;
    ddth[k] = ((p0 - p1) * E0 + v0 * E1 + a0 * E2 + v1 * E4 + a1 * E5) / (h * h);
  }
}

JointTrajectory pointToPoint(const std::vector<double>& times, const Eigen::MatrixXd& waypoints) {
  if (static_cast<Eigen::Index>(times.size()) != waypoints.rows())
    throw InvalidParameter("trajectory.waypoints", fmt::format("{} times for {} waypoints", times.size(), waypoints.rows()));
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(waypoints.rows(), waypoints.cols());
  return JointTrajectory(times, waypoints, zero, zero);
}

namespace {

void accumulate(TrajectoryIkReport* report, const IkResult& r) {
  if (!report) return;
  ++report->points;
  report->max_distance = std::max(report->max_distance, r.distance);
  report->iterations += r.iterations;
  if (r.status == IkStatus::NearestPoint) ++report->nearest_points;
  if (r.status == IkStatus::NotConverged) ++report->not_converged;
}

}  // namespace

JointTrajectory pointToPointTask(const Robot& robot, const std::vector<double>& times, const Eigen::MatrixX3d& tips, const IkOptions& ik,
                                 TrajectoryIkReport* report) {
  const int n = robot.nq();
  Data data(robot);
  Eigen::MatrixXd q(tips.rows(), n);
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < tips.rows(); ++i) {
    IkOptions o = ik;
    o.multi_start = i == 0 && ik.multi_start;  // later waypoints stay on the branch of the first
    const IkResult r = solveIk(robot, data, tips.row(i).transpose(), guess, o);
    accumulate(report, r);
    if (r.status == IkStatus::NotConverged)
      throw InvalidParameter(fmt::format("trajectory.waypoints[{}]", i),
                             fmt::format("the IK did not converge for tip ({}, {}, {}) m", tips(i, 0), tips(i, 1), tips(i, 2)));
    q.row(i) = r.theta.transpose();
    guess = r.theta;
  }
  return pointToPoint(times, q);
}

void PathShape::validate() const {
  if (shape != "circle" && shape != "figure_eight" && shape != "spiral")
    throw InvalidParameter("trajectory.shape", fmt::format("expected circle, figure_eight or spiral, got '{}'", shape));
  if (!center.allFinite()) throw InvalidParameter("trajectory.center", "must be finite [m]");
  if (!std::isfinite(height)) throw InvalidParameter("trajectory.height", fmt::format("must be finite [m], got {}", height));
  if (!std::isfinite(radius) || !(radius > 0))
    throw InvalidParameter("trajectory.radius", fmt::format("must be a finite distance > 0 [m], got {}", radius));
  if (!std::isfinite(radius_start) || radius_start < 0)
    throw InvalidParameter("trajectory.radius_start", fmt::format("must be a finite distance >= 0 [m], got {}", radius_start));
  if (!std::isfinite(turns) || !(turns > 0))
    throw InvalidParameter("trajectory.turns", fmt::format("must be a finite number > 0, got {}", turns));
  if (!std::isfinite(phase)) throw InvalidParameter("trajectory.phase", fmt::format("must be finite [rad], got {}", phase));
  if (!std::isfinite(duration) || !(duration > 0))
    throw InvalidParameter("trajectory.duration", fmt::format("must be a finite time > 0 [s], got {}", duration));
  if (timing != "min_jerk" && timing != "linear")
    throw InvalidParameter("trajectory.timing", fmt::format("expected min_jerk or linear, got '{}'", timing));
}

TaskPath builtInPath(const PathShape& sh) {
  sh.validate();
  TaskPath path;
  path.duration = sh.duration;
  path.at = [sh](double t, Eigen::Vector3d& p, Eigen::Vector3d& dp, Eigen::Vector3d& ddp) {
    const double T = sh.duration, tau = std::clamp(t / T, 0.0, 1.0);
    double s = tau, ds = 1.0 / T, dds = 0.0;
    if (sh.timing == "min_jerk") {
      s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      ds = 30 * tau * tau * (1 - 2 * tau + tau * tau) / T;
      dds = 60 * tau * (1 - 3 * tau + 2 * tau * tau) / (T * T);
    }
    const double k = 2 * std::numbers::pi * sh.turns, u = k * s + sh.phase, cu = std::cos(u), su = std::sin(u);
    Eigen::Vector2d x, x1, x2;  // the curve and its derivatives in s
    if (sh.shape == "circle") {
      x = sh.radius * Eigen::Vector2d(cu, su);
      x1 = sh.radius * k * Eigen::Vector2d(-su, cu);
      x2 = -sh.radius * k * k * Eigen::Vector2d(cu, su);
    } else if (sh.shape == "figure_eight") {
      const double c2 = std::cos(2 * u), s2 = std::sin(2 * u);
      x = sh.radius * Eigen::Vector2d(su, 0.5 * s2);
      x1 = sh.radius * k * Eigen::Vector2d(cu, c2);
      x2 = -sh.radius * k * k * Eigen::Vector2d(su, 2 * s2);
    } else {  // spiral
      const double r = sh.radius_start + (sh.radius - sh.radius_start) * s, dr = sh.radius - sh.radius_start;
      x = r * Eigen::Vector2d(cu, su);
      x1 = dr * Eigen::Vector2d(cu, su) + r * k * Eigen::Vector2d(-su, cu);
      x2 = 2 * dr * k * Eigen::Vector2d(-su, cu) - r * k * k * Eigen::Vector2d(cu, su);
    }
    p << sh.center + x, sh.height;
    dp << x1 * ds, 0.0;
    ddp << x2 * ds * ds + x1 * dds, 0.0;
  };
  return path;
}

JointTrajectory followPath(const Robot& robot, const TaskPath& path, const IkOptions& ik, double knot_spacing, TrajectoryIkReport* report) {
  if (!std::isfinite(knot_spacing) || !(knot_spacing > 0))
    throw InvalidParameter("trajectory.knot_spacing", fmt::format("must be a finite time > 0 [s], got {}", knot_spacing));
  if (!std::isfinite(path.duration) || !(path.duration > 0) || !path.at)
    throw InvalidParameter("trajectory", "the path needs a duration > 0 [s]");
  const double T = path.duration;
  limits::require("trajectory.knot_spacing", std::ceil(T / knot_spacing * (1 - 1e-12)), limits::kPathKnots,
                  fmt::format("{} s over {} s: the number of IK knots", knot_spacing, T));
  const long m = std::max(1L, static_cast<long>(std::ceil(T / knot_spacing * (1 - 1e-12))));
  const int n = robot.nq();
  Data data(robot);
  std::vector<double> times(m + 1);
  Eigen::MatrixXd q(m + 1, n), qd(m + 1, n), qdd(m + 1, n);
  Eigen::Matrix3Xd J(3, n), Jp(3, n), Jm(3, n), dJ(3, n);
  const Eigen::Vector3d w2 = ik.weights.cwiseProduct(ik.weights);
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
  Eigen::Vector3d p, dp, ddp;
  for (long i = 0; i <= m; ++i) {
    const double t = i == m ? T : T * static_cast<double>(i) / static_cast<double>(m);
    times[i] = t;
    path.at(t, p, dp, ddp);
    IkOptions o = ik;
    o.multi_start = i == 0 && ik.multi_start;  // then follow the branch continuously
    const IkResult r = solveIk(robot, data, p, guess, o);
    accumulate(report, r);
    if (r.status == IkStatus::NotConverged)
      throw InvalidParameter("trajectory",
                             fmt::format("the IK did not converge at t = {} s (tip target ({}, {}, {}) m)", t, p.x(), p.y(), p.z()));
    guess = r.theta;
    // Rates from the time derivative of J^T W^2 (p(theta) - p*) = 0 (Gauss-Newton form).
    tipJacobian(robot, data, r.theta, J);
    const Eigen::MatrixXd A = J.transpose() * w2.asDiagonal() * J;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (lu.rank() < n || lu.rcond() < 1e-12)
      throw InvalidParameter("trajectory",
                             fmt::format("the task (ik.weights) does not determine the {} angles at t = {} s (J^T W^2 J is singular); "
                                         "give at least as many weighted tip axes as modules",
                                         n, t));
    const Eigen::VectorXd v = lu.solve(J.transpose() * w2.cwiseProduct(dp));
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    const double speed = v.norm();
    Eigen::Vector3d rhs3 = ddp;
    if (speed > 0) {
      const double eps = 1e-6 / speed;  // a 1e-6 rad step along theta-dot
      tipJacobian(robot, data, r.theta + eps * v, Jp);
      tipJacobian(robot, data, r.theta - eps * v, Jm);
      dJ = (Jp - Jm) / (2 * eps);
      rhs3 -= dJ * v;
      a = lu.solve(J.transpose() * w2.cwiseProduct(rhs3) - dJ.transpose() * w2.cwiseProduct(J * v - dp));
    } else {
      a = lu.solve(J.transpose() * w2.cwiseProduct(rhs3));
    }
    q.row(i) = r.theta.transpose();
    qd.row(i) = v.transpose();
    qdd.row(i) = a.transpose();
  }
  return JointTrajectory(times, q, qd, qdd);
}

}  // namespace cdcr
