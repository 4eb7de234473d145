#include "cdcr/statics/equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/models/cosserat.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr {

namespace {

// Newton's method with a backtracking line search on |r|^2 for r(q) = K(q) - Q, with the
// tangent stiffness J = dr/dq; where J is not positive definite the step is a Levenberg
// step, which still descends. Shared by every model's equilibrium.
template <class Residual, class Stiffness>
Equilibrium newtonEquilibrium(const Residual& residual, const Stiffness& stiffness, const Eigen::VectorXd& guess, double tol,
                              const EquilibriumOptions& opt) {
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
                           [&](const Eigen::VectorXd& q) -> Eigen::MatrixXd { return computeStiffnessMatrix(robot, data, q); }, guess, tol,
                           opt);
}

Equilibrium solveEquilibrium(Plant& plant, const Eigen::VectorXd& Q, const Eigen::Vector3d& tip_force, const Eigen::VectorXd& guess,
                             const EquilibriumOptions& opt) {
  const int n = plant.nq();
  if (Q.size() != n || guess.size() != n)
    throw std::invalid_argument(fmt::format("solveEquilibrium: expected {} values for Q and the guess", n));
  double length = 0;
  for (const Module& m : plant.robot().modules) length += m.length;
  const double tol = opt.tolerance * std::max({1.0, Q.cwiseAbs().maxCoeff(), tip_force.stableNorm() * length});
  return newtonEquilibrium([&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return plant.potentialForces(q, tip_force) - Q; },
                           [&](const Eigen::VectorXd& q) -> Eigen::MatrixXd { return plant.stiffnessMatrix(q, tip_force); }, guess, tol,
                           opt);
}

HoldingTorques holdingTorques(Plant& plant, const Eigen::VectorXd& theta, const EquilibriumOptions& opt) {
  const int n = plant.nq(), N = plant.nmodules();
  if (theta.size() != N) throw std::invalid_argument(fmt::format("holdingTorques: expected {} module angles, got {}", N, theta.size()));
  HoldingTorques h;
  h.q = plant.coordinatesOf(theta);
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  if (n == N) {  // cc: the pose is theta itself
    h.tau = plant.potentialForces(h.q, none);
    h.converged = h.tau.allFinite();
    return h;
  }
  const Eigen::MatrixXd& A = plant.angleMatrix();
  // Start from the least-squares multipliers at the uniform-arc pose.
  h.tau = (A * A.transpose()).ldlt().solve(A * plant.potentialForces(h.q, none));
  Eigen::VectorXd r(n + N);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n + N, n + N);
  J.topRightCorner(n, N) = -A.transpose();
  J.bottomLeftCorner(N, n) = A;
  const auto residual = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& tau) {
    r.head(n) = plant.potentialForces(q, none) - A.transpose() * tau;
    r.tail(N) = A * q - theta;
    return r.cwiseAbs().maxCoeff();
  };
  double scale = 1.0;
  for (const Module& m : plant.robot().modules) scale = std::max(scale, m.bending_stiffness / m.length);
  const double tol = opt.tolerance * std::max(1.0, scale * theta.cwiseAbs().maxCoeff());
  h.residual = residual(h.q, h.tau);
  for (h.iterations = 0; h.iterations < opt.max_iterations && std::isfinite(h.residual) && h.residual > tol; ++h.iterations) {
    J.topLeftCorner(n, n) = plant.stiffnessMatrix(h.q, none);
    const Eigen::VectorXd step = -J.partialPivLu().solve(r);
    if (!step.allFinite()) break;
    h.q += step.head(n);
    h.tau += step.tail(N);
    h.residual = residual(h.q, h.tau);
  }
  h.converged = std::isfinite(h.residual) && h.residual <= tol;
  return h;
}

std::vector<SweepPoint> staticSweep(const Robot& robot, const std::vector<int>& cables, const std::vector<double>& tensions,
                                    const EquilibriumOptions& opt, const Eigen::Vector3d& tip_force) {
  robot.validate();
  for (int c : cables)
    if (c < 0 || c >= robot.ncables()) throw InvalidParameter("cables", fmt::format("index {} outside 0..{}", c, robot.ncables() - 1));
  if (!tip_force.allFinite())
    throw InvalidParameter("tip force", fmt::format("must be finite [N], got ({}, {}, {})", tip_force.x(), tip_force.y(), tip_force.z()));
  if (robot.model.type == ModelType::cosserat) {
    const CosseratRod rod(robot, moduleSections(robot), CosseratOptions{robot.model.nodes, 1e-11, 60});
    std::vector<SweepPoint> out;
    Eigen::Vector3d guess = Eigen::Vector3d::Zero();
    // With cable friction the sweep is a loading history: each point starts from the cables'
    // tension profile at the last one (the first from slack).
    Eigen::MatrixXd history;
    for (double T : tensions) {
      if (!std::isfinite(T) || T < 0) throw InvalidParameter("tension", fmt::format("must be finite and >= 0 [N], got {}", T));
      Eigen::VectorXd F = Eigen::VectorXd::Zero(robot.ncables());
      for (int c : cables) F[c] = T;
      const CosseratStatics st = rod.solve(F, tip_force, Eigen::Vector3d::Zero(), guess, history.size() ? &history : nullptr);
      if (st.converged && st.tension.allFinite()) history = st.tension;
      SweepPoint p;
      p.tension = T;
      p.equilibrium.converged = st.converged;
      p.equilibrium.residual = st.residual;
      p.equilibrium.iterations = st.iterations;
      p.equilibrium.stable = st.converged;  // the shooting does not test stability: reported as found
      p.status = st.converged ? SweepStatus::Ok : SweepStatus::NotConverged;
      if (st.converged) guess = st.base_moment;
      p.theta = st.theta;
      p.twist = st.twist;
      p.tip = st.tip;
      if (!p.theta.allFinite() || !p.tip.allFinite() || !p.twist.allFinite()) {  // never a NaN row
        p.theta = Eigen::VectorXd::Zero(robot.nq());
        p.twist = Eigen::VectorXd::Zero(robot.nq());
        p.tip = Eigen::Vector3d::Zero();
        p.status = SweepStatus::NotConverged;
        p.equilibrium.converged = false;
      }
      out.push_back(p);
    }
    return out;
  }
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int n = plant->nq();
  std::vector<SweepPoint> out;
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
  for (double T : tensions) {
    if (!std::isfinite(T) || T < 0) throw InvalidParameter("tension", fmt::format("must be finite and >= 0 [N], got {}", T));
    Eigen::VectorXd F = Eigen::VectorXd::Zero(robot.ncables());
    for (int c : cables) F[c] = T;
    const Eigen::VectorXd Q = plant->inputMatrix() * F;
    SweepPoint p;
    p.tension = T;
    p.equilibrium = solveEquilibrium(*plant, Q, tip_force, guess, opt);
    if (!p.equilibrium.converged) {
      p.status = SweepStatus::NotConverged;
    } else {
      guess = p.equilibrium.q;
      const Equilibrium cold = solveEquilibrium(*plant, Q, tip_force, Eigen::VectorXd::Zero(n), opt);
      if (!plant->outsideRange(p.equilibrium.q).empty())
        p.status = SweepStatus::OutOfRange;  // a cable length would be negative: no equilibrium of the robot
      else if (!p.equilibrium.stable)
        p.status = SweepStatus::Unstable;
      else if (cold.converged && (cold.q - p.equilibrium.q).cwiseAbs().maxCoeff() > 1e-6)
        p.status = SweepStatus::Multiple;
      else
        p.status = SweepStatus::Ok;
    }
    p.theta.resize(plant->nmodules());
    plant->moduleAngles(p.equilibrium.q, p.theta);
    p.tip = plant->tipPosition(p.equilibrium.q);
    out.push_back(p);
  }
  return out;
}

}  // namespace cdcr
