#include "cdcr/statics/equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"

namespace cdcr {

Equilibrium solveEquilibrium(const Robot& robot, Data& data, const Eigen::VectorXd& Q, const Eigen::VectorXd& guess,
                             const EquilibriumOptions& opt) {
  const int n = robot.nq();
  if (Q.size() != n || guess.size() != n)
    throw std::invalid_argument(fmt::format("solveEquilibrium: expected {} values for Q and the guess", n));
  Equilibrium eq;
  eq.q = guess;
  const double tol = opt.tolerance * std::max(1.0, Q.cwiseAbs().maxCoeff());
  auto residual = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return computePotentialForces(robot, data, q) - Q; };
  Eigen::VectorXd r = residual(eq.q);
  for (eq.iterations = 0; eq.iterations < opt.max_iterations; ++eq.iterations) {
    eq.residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(eq.residual)) break;
    if (eq.residual <= tol) {
      eq.converged = true;
      break;
    }
    const Eigen::MatrixXd J = computeStiffnessMatrix(robot, data, eq.q);
    Eigen::LLT<Eigen::MatrixXd> llt(J);
    Eigen::VectorXd step;
    if (llt.info() == Eigen::Success) {
      step = -llt.solve(r);
    } else {
      // Not positive definite (past a buckling point): a Levenberg step on J^T J, which
      // always descends on |r|^2.
      const double mu = 1e-6 * (J.transpose() * J).trace() / n + 1e-300;
      step = -(J.transpose() * J + mu * Eigen::MatrixXd::Identity(n, n)).ldlt().solve(J.transpose() * r);
    }
    // Backtracking (Armijo) line search on phi = |r|^2 / 2.
    const double phi0 = 0.5 * r.squaredNorm();
    double alpha = 1.0;
    Eigen::VectorXd q_new, r_new;
    for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
      q_new = eq.q + alpha * step;
      r_new = residual(q_new);
      if (0.5 * r_new.squaredNorm() <= (1.0 - 1e-4 * alpha) * phi0) break;
    }
    if (!(0.5 * r_new.squaredNorm() < phi0)) break;  // no descent: stagnated
    eq.q = q_new;
    r = r_new;
  }
  eq.residual = r.cwiseAbs().maxCoeff();
  eq.converged = std::isfinite(eq.residual) && eq.residual <= tol;
  if (eq.converged) eq.stable = Eigen::LLT<Eigen::MatrixXd>(computeStiffnessMatrix(robot, data, eq.q)).info() == Eigen::Success;
  return eq;
}

std::vector<SweepPoint> staticSweep(const Robot& robot, const std::vector<int>& cables, const std::vector<double>& tensions,
                                    const EquilibriumOptions& opt) {
  robot.validate();
  const int n = robot.nq();
  for (int c : cables)
    if (c < 0 || c >= robot.ncables())
      throw InvalidParameter("cables", fmt::format("index {} outside 0..{}", c, robot.ncables() - 1));
  Data data(robot);
  std::vector<SweepPoint> out;
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
  for (double T : tensions) {
    if (!std::isfinite(T) || T < 0) throw InvalidParameter("tension", fmt::format("must be finite and >= 0 [N], got {}", T));
    Eigen::VectorXd F = Eigen::VectorXd::Zero(robot.ncables());
    for (int c : cables) F[c] = T;
    const Eigen::VectorXd Q = generalizedForce(robot, F);
    SweepPoint p;
    p.tension = T;
    p.equilibrium = solveEquilibrium(robot, data, Q, guess, opt);
    if (!p.equilibrium.converged) {
      p.status = SweepStatus::NotConverged;
    } else {
      guess = p.equilibrium.q;
      const Equilibrium cold = solveEquilibrium(robot, data, Q, Eigen::VectorXd::Zero(n), opt);
      if (!p.equilibrium.stable)
        p.status = SweepStatus::Unstable;
      else if (cold.converged && (cold.q - p.equilibrium.q).cwiseAbs().maxCoeff() > 1e-6)
        p.status = SweepStatus::Multiple;
      else
        p.status = SweepStatus::Ok;
    }
    p.tip = tipPose(robot, p.equilibrium.q).position;
    out.push_back(p);
  }
  return out;
}

}  // namespace cdcr
