#include "cdcr/statics/equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr {

namespace {

// Newton's method with a backtracking line search on |r|^2 for r(q) = K(q) - Q, with the
// tangent stiffness J = dr/dq; where J is not positive definite the step is a Levenberg
// step, which still descends. Shared by every model's equilibrium.
template <class Residual, class Stiffness>
Equilibrium newtonEquilibrium(const Residual& residual, const Stiffness& stiffness, const Eigen::VectorXd& guess,
                              double tol, const EquilibriumOptions& opt) {
  const auto n = guess.size();
  Equilibrium eq;
  eq.q = guess;
  Eigen::VectorXd r = residual(eq.q);
  for (eq.iterations = 0; eq.iterations < opt.max_iterations; ++eq.iterations) {
    eq.residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(eq.residual)) break;
    if (eq.residual <= tol) {
      eq.converged = true;
      break;
    }
    const Eigen::MatrixXd J = stiffness(eq.q);
    Eigen::LLT<Eigen::MatrixXd> llt(J);
    Eigen::VectorXd step;
    if (llt.info() == Eigen::Success) {
      step = -llt.solve(r);
    } else {
      // Not positive definite (past a buckling point): a Levenberg step on J^T J, which
      // always descends on |r|^2.
      const double mu = 1e-6 * (J.transpose() * J).trace() / static_cast<double>(n) + 1e-300;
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
  if (eq.converged) eq.stable = Eigen::LLT<Eigen::MatrixXd>(stiffness(eq.q)).info() == Eigen::Success;
  return eq;
}

}  // namespace

Equilibrium solveEquilibrium(const Robot& robot, Data& data, const Eigen::VectorXd& Q, const Eigen::VectorXd& guess,
                             const EquilibriumOptions& opt) {
  const int n = robot.nq();
  if (Q.size() != n || guess.size() != n)
    throw std::invalid_argument(fmt::format("solveEquilibrium: expected {} values for Q and the guess", n));
  const double tol = opt.tolerance * std::max(1.0, Q.cwiseAbs().maxCoeff());
  return newtonEquilibrium([&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return computePotentialForces(robot, data, q) - Q; },
                           [&](const Eigen::VectorXd& q) -> Eigen::MatrixXd { return computeStiffnessMatrix(robot, data, q); },
                           guess, tol, opt);
}

Equilibrium solveEquilibrium(Plant& plant, const Eigen::VectorXd& Q, const Eigen::Vector3d& tip_force,
                             const Eigen::VectorXd& guess, const EquilibriumOptions& opt) {
  const int n = plant.nq();
  if (Q.size() != n || guess.size() != n)
    throw std::invalid_argument(fmt::format("solveEquilibrium: expected {} values for Q and the guess", n));
  double length = 0;
  for (const Module& m : plant.robot().modules) length += m.length;
  const double tol = opt.tolerance * std::max({1.0, Q.cwiseAbs().maxCoeff(), tip_force.stableNorm() * length});
  return newtonEquilibrium(
      [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return plant.potentialForces(q, tip_force) - Q; },
      [&](const Eigen::VectorXd& q) -> Eigen::MatrixXd { return plant.stiffnessMatrix(q, tip_force); }, guess, tol, opt);
}

std::vector<SweepPoint> staticSweep(const Robot& robot, const std::vector<int>& cables, const std::vector<double>& tensions,
                                    const EquilibriumOptions& opt, const Eigen::Vector3d& tip_force) {
  robot.validate();
  for (int c : cables)
    if (c < 0 || c >= robot.ncables())
      throw std::invalid_argument(fmt::format("cables: index {} outside 0..{}", c, robot.ncables() - 1));
  if (!tip_force.allFinite())
    throw std::invalid_argument(fmt::format("tip force: must be finite [N], got ({}, {}, {})", tip_force.x(), tip_force.y(), tip_force.z()));
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int n = plant->nq();
  std::vector<SweepPoint> out;
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
  for (double T : tensions) {
    if (!std::isfinite(T) || T < 0) throw std::invalid_argument(fmt::format("tension: must be finite and >= 0 [N], got {}", T));
    Eigen::VectorXd F = Eigen::VectorXd::Zero(robot.ncables());
    for (int c : cables) F[c] = T;
    const Eigen::VectorXd Q = plant->inputMatrix() * F;
    SweepPoint p;
    p.tension = T;
    p.equilibrium = solveEquilibrium(*plant, Q, tip_force, guess, opt);
    if (!p.equilibrium.converged) {
      p.status = "not_converged";
    } else {
      guess = p.equilibrium.q;
      const Equilibrium cold = solveEquilibrium(*plant, Q, tip_force, Eigen::VectorXd::Zero(n), opt);
      Eigen::VectorXd theta(plant->nmodules());
      plant->moduleAngles(p.equilibrium.q, theta);  // the model's range is one of the module angles
      if (!outsideModelRange(robot, theta).empty())
        p.status = "out_of_range";  // a cable length would be negative: no equilibrium of the robot
      else if (!p.equilibrium.stable)
        p.status = "unstable";
      else if (cold.converged && (cold.q - p.equilibrium.q).cwiseAbs().maxCoeff() > 1e-6)
        p.status = "multiple";
      else
        p.status = "ok";
    }
    p.theta.resize(plant->nmodules());
    plant->moduleAngles(p.equilibrium.q, p.theta);
    p.tip = plant->tipPosition(p.equilibrium.q);
    out.push_back(p);
  }
  return out;
}

}  // namespace cdcr
