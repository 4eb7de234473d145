// Dynamics: the physical invariants of the model (docs/model.md) on several robots, derivatives
// against finite differences, the Christoffel form against the fast recursion, energy
// conservation, the exact tip-moment equilibrium and the zero-bending limit.
#include "cdcr/dynamics/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>

#include "cdcr/kinematics/kinematics.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

using test::NamedRobot;

class DynamicsInvariants : public ::testing::TestWithParam<NamedRobot> {};

// Scale of M's entries for relative tolerances.
double scaleOf(const Eigen::MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

TEST_P(DynamicsInvariants, MassMatrixIsSymmetricPositiveDefiniteOnAGrid) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r);
  std::mt19937 rng(11);
  const double grid[] = {-3.0, -1.5, -1e-9, 0.0, 1e-9, 0.7, 2.0, 3.1};
  for (double a : grid)
    for (double b : grid) {
      Eigen::VectorXd q = test::randomVector(rng, n, 3.0);
      q[0] = a;
      if (n > 1) q[1] = b;
      const Eigen::MatrixXd& M = computeMassMatrix(r, d, q);
      ASSERT_TRUE(M.allFinite());
      EXPECT_EQ((M - M.transpose()).norm(), 0.0);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6 * es.eigenvalues().maxCoeff()) << q.transpose();
    }
}

TEST_P(DynamicsInvariants, KineticEnergyIsHalfQdMQd) {
  const Robot& r = GetParam().robot;
  Data d(r);
  std::mt19937 rng(12);
  for (int t = 0; t < 5; ++t) {
    const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 2.5), qd = test::randomVector(rng, r.nq(), 5.0);
    const double T = kineticEnergy(r, d, q, qd);
    const Eigen::MatrixXd M = computeMassMatrix(r, d, q);
    EXPECT_NEAR(T, 0.5 * qd.dot(M * qd), 1e-14 * T);
  }
}

TEST_P(DynamicsInvariants, MassMatrixDerivativesMatchFiniteDifferences) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r), dp(r), dm(r);
  std::mt19937 rng(13);
  const double h = 1e-6;
  for (int t = 0; t < 4; ++t) {
    Eigen::VectorXd q = test::randomVector(rng, n, 2.5);
    if (t == 0) q.setZero();
    computeMassMatrixDerivatives(r, d, q);
    const double scale = scaleOf(d.M);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::MatrixXd fd = (computeMassMatrix(r, dp, qp) - computeMassMatrix(r, dm, qm)) / (2 * h);
      EXPECT_LT((d.dM[i] - fd).cwiseAbs().maxCoeff(), 1e-8 * scale) << "dM/dq_" << i << " at " << q.transpose();
    }
  }
}

TEST_P(DynamicsInvariants, CoriolisRecursionEqualsChristoffelForm) {
  const Robot& r = GetParam().robot;
  Data d(r);
  std::mt19937 rng(14);
  for (int t = 0; t < 10; ++t) {
    Eigen::VectorXd q = test::randomVector(rng, r.nq(), 2.5), qd = test::randomVector(rng, r.nq(), 8.0);
    if (t == 0) q.setZero();
    const Eigen::VectorXd c = computeCoriolis(r, d, q, qd);
    const Eigen::VectorXd Cqd = computeCoriolisMatrix(r, d, q, qd) * qd;
    EXPECT_LT((c - Cqd).cwiseAbs().maxCoeff(), 1e-12 * (c.cwiseAbs().maxCoeff() + 1e-12)) << q.transpose();
  }
}

TEST_P(DynamicsInvariants, CoriolisEqualsLagrangianFromFiniteDifferencesOfM) {
  // c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k, with dM/dq from finite differences
  // of M alone: independent of both analytic routes.
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r), dp(r), dm(r);
  std::mt19937 rng(15);
  const double h = 1e-6;
  for (int t = 0; t < 4; ++t) {
    const Eigen::VectorXd q = test::randomVector(rng, n, 2.5), qd = test::randomVector(rng, n, 8.0);
    std::vector<Eigen::MatrixXd> dM(n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      dM[i] = (computeMassMatrix(r, dp, qp) - computeMassMatrix(r, dm, qm)) / (2 * h);
    }
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) {
      double ci = 0;
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) ci += (dM[k](i, j) - 0.5 * dM[i](j, k)) * qd[j] * qd[k];
      c[i] = ci;
    }
    const Eigen::VectorXd cr = computeCoriolis(r, d, q, qd);
    EXPECT_LT((cr - c).cwiseAbs().maxCoeff(), 1e-7 * (c.cwiseAbs().maxCoeff() + 1e-12));
  }
}

TEST_P(DynamicsInvariants, MdotMinusTwoCIsSkewSymmetric) {
  // dM/dt from a central difference of M along the motion, not from the dM/dq that C is
  // built from (with the same dM the identity would hold for any dM).
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r), dp(r), dm(r);
  std::mt19937 rng(16);
  const double h = 1e-6;
  for (int t = 0; t < 10; ++t) {
    Eigen::VectorXd q = test::randomVector(rng, n, 2.5), qd = test::randomVector(rng, n, 8.0);
    if (t == 0) q.setZero();
    const Eigen::MatrixXd C = computeCoriolisMatrix(r, d, q, qd);
    const Eigen::MatrixXd Mdot = (computeMassMatrix(r, dp, q + h * qd) - computeMassMatrix(r, dm, q - h * qd)) / (2 * h);
    const Eigen::MatrixXd S = Mdot - 2 * C;
    EXPECT_LT((S + S.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (Mdot.cwiseAbs().maxCoeff() + 1e-20));
    // And it is a real test: S itself is not zero for a moving, bent robot (N > 1; for N = 1, S = 0).
    if (t > 0 && n > 1) {
      EXPECT_GT(S.cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST_P(DynamicsInvariants, PotentialForcesAreTheGradientOfU) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r), dp(r);
  std::mt19937 rng(17);
  const double h = 1e-6;
  for (int t = 0; t < 5; ++t) {
    Eigen::VectorXd q = test::randomVector(rng, n, 2.5);
    if (t == 0) q.setZero();
    const Eigen::VectorXd K = computePotentialForces(r, d, q);
    const Eigen::MatrixXd dK = computeStiffnessMatrix(r, d, q);
    EXPECT_EQ((dK - dK.transpose()).norm(), 0.0);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      EXPECT_NEAR(K[i], (potentialEnergy(r, dp, qp) - potentialEnergy(r, dp, qm)) / (2 * h), 1e-8);
      const Eigen::VectorXd Kp = computePotentialForces(r, dp, qp);
      const Eigen::VectorXd Km = computePotentialForces(r, dp, qm);
      EXPECT_LT((dK.col(i) - (Kp - Km) / (2 * h)).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
}

// Free motion integrated with Dormand-Prince 5(4) at tight tolerances.
struct FreeMotion {
  const Robot& robot;
  Data& data;
  Eigen::VectorXd zero;
  void operator()(const std::vector<double>& x, std::vector<double>& dx, double) {
    const int n = robot.nq();
    const Eigen::Map<const Eigen::VectorXd> q(x.data(), n), qd(x.data() + n, n);
    const Eigen::VectorXd& qdd = forwardDynamics(robot, data, q, qd, zero);
    for (int i = 0; i < n; ++i) {
      dx[i] = x[n + i];
      dx[n + i] = qdd[i];
    }
  }
};

double totalEnergy(const Robot& r, Data& d, const std::vector<double>& x) {
  const int n = r.nq();
  const Eigen::Map<const Eigen::VectorXd> q(x.data(), n), qd(x.data() + n, n);
  return kineticEnergy(r, d, q, qd) + potentialEnergy(r, d, q);
}

TEST_P(DynamicsInvariants, EnergyIsConservedAlongAFreeTrajectory) {
  namespace odeint = boost::numeric::odeint;
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r), de(r);
  std::mt19937 rng(18);
  std::vector<double> x(2 * n);
  const Eigen::VectorXd q0 = test::randomVector(rng, n, 0.8), qd0 = test::randomVector(rng, n, 20.0);
  for (int i = 0; i < n; ++i) {
    x[i] = q0[i];
    x[n + i] = qd0[i];
  }
  x[0] = 0.0;  // start one module exactly straight: the trajectory crosses theta = 0 often
  const double E0 = totalEnergy(r, de, x);
  // Energy scale: the elastic energy of bending every module by 1 rad plus the kinetic energy.
  double scale = kineticEnergy(r, de, Eigen::Map<Eigen::VectorXd>(x.data(), n), Eigen::Map<Eigen::VectorXd>(x.data() + n, n));
  for (const Module& m : r.modules) scale += 0.5 * m.bending_stiffness / m.length;
  FreeMotion sys{r, d, Eigen::VectorXd::Zero(n)};
  auto stepper = odeint::make_dense_output(1e-12, 1e-12, odeint::runge_kutta_dopri5<std::vector<double>>());
  double worst = 0.0, swing = 0.0;
  odeint::integrate_const(stepper, sys, x, 0.0, 0.3, 1e-3, [&](const std::vector<double>& s, double) {
    worst = std::max(worst, std::abs(totalEnergy(r, de, s) - E0));
    swing = std::max(swing, std::abs(s[0]));
  });
  EXPECT_LT(worst, 1e-9 * scale) << "E0 = " << E0 << ", scale = " << scale;
  // The motion is real: module 1 swung far from straight.
  EXPECT_GT(swing, 1e-3);
}

TEST_P(DynamicsInvariants, PureTipMomentWithoutGravityBendsByQlOverEI) {
  // Constant curvature is the exact Euler-Bernoulli shape under a tip moment, so with no
  // gravity K(q) = Q has the solution theta_k = Q_k l_k / (E I_k) exactly, and it is a rest state.
  Robot r = GetParam().robot;
  r.gravity.setZero();
  const int n = r.nq();
  Data d(r);
  std::mt19937 rng(19);
  const Eigen::VectorXd Q = test::randomVector(rng, n, 0.3);
  Eigen::VectorXd theta(n);
  for (int k = 0; k < n; ++k) theta[k] = Q[k] * r.modules[k].length / r.modules[k].bending_stiffness;
  const Eigen::VectorXd qdd = forwardDynamics(r, d, theta, Eigen::VectorXd::Zero(n), Q);
  EXPECT_LT(qdd.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((d.K - Q).cwiseAbs().maxCoeff(), 1e-16);
  // Any other angle is not at rest.
  Eigen::VectorXd off = theta;
  off[n - 1] += 1e-3;
  EXPECT_GT(forwardDynamics(r, d, off, Eigen::VectorXd::Zero(n), Q).cwiseAbs().maxCoeff(), 1.0);
}

TEST_P(DynamicsInvariants, DampedMotionSettlesAtTheTipMomentEquilibrium) {
  namespace odeint = boost::numeric::odeint;
  Robot r = GetParam().robot;
  r.gravity.setZero();
  const int n = r.nq();
  Data d(r);
  {  // damping ratio ~0.5 per module: c_k = sqrt(K_kk M_kk) at rest
    const Eigen::MatrixXd M0 = computeMassMatrix(r, d, Eigen::VectorXd::Zero(n));
    const Eigen::MatrixXd K0 = computeStiffnessMatrix(r, d, Eigen::VectorXd::Zero(n));
    for (int k = 0; k < n; ++k) r.modules[k].damping = std::sqrt(K0(k, k) * M0(k, k));
  }
  const Eigen::VectorXd Q = Eigen::VectorXd::Constant(n, 0.05);
  std::vector<double> x(2 * n, 0.0);
  auto rhs = [&](const std::vector<double>& s, std::vector<double>& ds, double) {
    const Eigen::Map<const Eigen::VectorXd> q(s.data(), n), qd(s.data() + n, n);
    const Eigen::VectorXd& qdd = forwardDynamics(r, d, q, qd, Q);
    for (int i = 0; i < n; ++i) {
      ds[i] = s[n + i];
      ds[n + i] = qdd[i];
    }
  };
  odeint::integrate_adaptive(odeint::make_controlled(1e-10, 1e-10, odeint::runge_kutta_dopri5<std::vector<double>>()), rhs, x, 0.0, 4.0,
                             1e-4);
  for (int k = 0; k < n; ++k) EXPECT_NEAR(x[k], Q[k] * r.modules[k].length / r.modules[k].bending_stiffness, 1e-7) << "module " << k;
}

TEST_P(DynamicsInvariants, ZeroBendingEqualsLimitAndIsFinite) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d0(r), dp(r), dm(r);
  std::mt19937 rng(20);
  for (int k = -1; k < n; ++k) {  // k = -1: every module straight at once
    Eigen::VectorXd q = test::randomVector(rng, n, 1.0), qd = test::randomVector(rng, n, 5.0);
    Eigen::VectorXd qp = q, qm = q;
    for (int j = 0; j < n; ++j)
      if (k < 0 || j == k) {
        q[j] = 0.0;
        qp[j] = 1e-8;
        qm[j] = -1e-8;
      }
    const Eigen::VectorXd Q = test::randomVector(rng, n, 0.1);
    const Eigen::VectorXd a0 = forwardDynamics(r, d0, q, qd, Q);
    const Eigen::VectorXd ap = forwardDynamics(r, dp, qp, qd, Q);
    const Eigen::VectorXd am = forwardDynamics(r, dm, qm, qd, Q);
    ASSERT_TRUE(a0.allFinite() && d0.M.allFinite() && d0.c.allFinite() && d0.K.allFinite());
    const double sM = scaleOf(d0.M), sc = d0.c.cwiseAbs().maxCoeff() + 1e-12, sK = d0.K.cwiseAbs().maxCoeff() + 1e-12;
    // Values at 0 are the mean of the two one-sided neighbours, to the neighbours' own O(1e-8) slope.
    EXPECT_LT((d0.M - 0.5 * (dp.M + dm.M)).cwiseAbs().maxCoeff(), 1e-13 * sM);
    EXPECT_LT((d0.c - 0.5 * (dp.c + dm.c)).cwiseAbs().maxCoeff(), 1e-12 * sc);
    EXPECT_LT((d0.K - 0.5 * (dp.K + dm.K)).cwiseAbs().maxCoeff(), 1e-12 * sK);
    EXPECT_LT((a0 - 0.5 * (ap + am)).cwiseAbs().maxCoeff(), 1e-10 * (a0.cwiseAbs().maxCoeff() + 1.0));
    computeCoriolisMatrix(r, d0, q, qd);
    EXPECT_TRUE(d0.C.allFinite());
  }
}

TEST_P(DynamicsInvariants, StateSpaceFormMatchesForwardDynamics) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  Data d(r);
  std::mt19937 rng(21);
  const Eigen::VectorXd q = test::randomVector(rng, n, 1.5), qd = test::randomVector(rng, n, 3.0);
  Eigen::VectorXd F = test::randomVector(rng, 2 * n, 2.0).cwiseAbs();
  Eigen::VectorXd S(2 * n);
  for (int k = 0; k < n; ++k) {
    S[2 * k] = q[k];
    S[2 * k + 1] = qd[k];
  }
  const StateSpaceForm ss = stateSpace(r, d, S);
  const Eigen::VectorXd dS = ss.f + ss.h * F;
  const Eigen::VectorXd qdd = forwardDynamics(r, d, q, qd, generalizedForce(r, F));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(dS[2 * k], qd[k]);
    EXPECT_NEAR(dS[2 * k + 1], qdd[k], 1e-9 * (qdd.cwiseAbs().maxCoeff() + 1));
  }
}

TEST_P(DynamicsInvariants, CableForceSignMatchesVirtualWorkOfCableLengths) {
  // Q . dq = -F . dL for any virtual displacement dq (Q = -(dL/dq)^T F): the sign
  // convention between generalizedForce and cableLengths (the lengths themselves are
  // checked against geometry in kinematics_test).
  const Robot& r = GetParam().robot;
  std::mt19937 rng(22);
  const Eigen::VectorXd F = test::randomVector(rng, r.ncables(), 3.0).cwiseAbs();
  const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 1.0), dq = test::randomVector(rng, r.nq(), 1e-3);
  const double work = generalizedForce(r, F).dot(dq);
  EXPECT_NEAR(work, -F.dot(cableLengths(r, q + dq) - cableLengths(r, q)), 1e-15);
}

TEST(Dynamics, PaperGeneralizedForceIsEq13) {
  const Robot r = presets::dcmCdcr();
  Eigen::VectorXd F(4);
  F << 2.0, 0.5, 1.0, 3.0;
  const Eigen::VectorXd Q = generalizedForce(r, F);
  EXPECT_DOUBLE_EQ(Q[0], 0.023 * (2.0 - 0.5));
  EXPECT_DOUBLE_EQ(Q[1], 0.023 * (1.0 - 3.0));
}

TEST(Dynamics, StraightDistalModuleAtRestHasExactlyZeroAcceleration) {
  // Only module 1 bent and moving, no input on module 2: by the symmetry of the crossed
  // planes module 2 stays exactly straight (docs/errata.md, 2), not "minor oscillations".
  const Robot r = presets::dcmCdcr();
  Data d(r);
  for (double th1 : {-1.2, -0.3, 0.0, 0.4, 0.785398, 2.0})
    for (double w1 : {-7.0, 0.0, 3.0}) {
      const Eigen::VectorXd qdd = forwardDynamics(r, d, Eigen::Vector2d(th1, 0.0), Eigen::Vector2d(w1, 0.0),
                                                  generalizedForce(r, Eigen::Vector4d(1.3, 0.0, 0.0, 0.0)));
      EXPECT_EQ(qdd[1], 0.0) << th1 << " " << w1;
    }
}

TEST(Dynamics, SingleModuleRobotEqualsTheDistalModuleOfTheTwoModuleOne) {
  // With module 1 straight and at rest, module 2 of the paper's robot is a single module
  // standing on a rigid post: its row of the dynamics is that of an N = 1 robot.
  const Robot two = presets::dcmCdcr();
  Robot one = two;
  one.modules.erase(one.modules.begin());
  Data d2(two), d1(one);
  for (double th : {-1.0, 0.0, 0.35, 2.4})
    for (double w : {-4.0, 0.0, 6.0}) {
      const Eigen::VectorXd a2 = forwardDynamics(two, d2, Eigen::Vector2d(0.0, th), Eigen::Vector2d(0.0, w), Eigen::Vector2d(0.0, 0.01));
      const Eigen::VectorXd a1 =
          forwardDynamics(one, d1, Eigen::VectorXd::Constant(1, th), Eigen::VectorXd::Constant(1, w), Eigen::VectorXd::Constant(1, 0.01));
      EXPECT_NEAR(d2.M(1, 1), d1.M(0, 0), 1e-20);
      EXPECT_EQ(d2.M(0, 1), 0.0);
      EXPECT_NEAR(d2.c[1], d1.c[0], 1e-18);
      EXPECT_NEAR(d2.K[1], d1.K[0], 1e-16);
      EXPECT_NEAR(a2[1], a1[0], 1e-10 * std::abs(a1[0]) + 1e-12);
    }
}

TEST(Dynamics, PaperRobotNaturalFrequenciesMatchTheSmallAngleFormulas) {
  // About q = 0 the two modules decouple; each is a torsional oscillator with
  //   k_1 = EI/l - m g l (11/12),          J_1 = m l^2 (1 + 1/36) + I_y (1 + 1/4)
  //   k_2 = EI/l - m g l (1/12),           J_2 = m l^2 / 36 + I_x / 4
  // from expanding Eqs. (8), (10)-(12) to second order by hand.
  const Robot r = presets::dcmCdcr();
  Data d(r);
  const Eigen::MatrixXd M = computeMassMatrix(r, d, Eigen::Vector2d::Zero());
  const Eigen::MatrixXd Kq = computeStiffnessMatrix(r, d, Eigen::Vector2d::Zero());
  const Module& m = r.modules[0];
  const double l = m.length, g = 9.81, EI = m.bending_stiffness;
  EXPECT_NEAR(M(0, 0), m.mass * l * l * (1 + 1.0 / 36) + m.inertia.y() * 1.25, 1e-18);
  EXPECT_NEAR(M(1, 1), m.mass * l * l / 36 + m.inertia.x() / 4, 1e-18);
  EXPECT_NEAR(M(0, 1), 0.0, 1e-20);
  EXPECT_NEAR(Kq(0, 0), EI / l - m.mass * g * l * 11.0 / 12.0, 1e-14);
  EXPECT_NEAR(Kq(1, 1), EI / l - m.mass * g * l / 12.0, 1e-14);
  EXPECT_NEAR(Kq(0, 1), 0.0, 1e-16);
  const double f1 = std::sqrt(Kq(0, 0) / M(0, 0)) / (2 * std::numbers::pi);
  const double f2 = std::sqrt(Kq(1, 1) / M(1, 1)) / (2 * std::numbers::pi);
  EXPECT_NEAR(f1, 14.43, 0.01);  // docs/model.md, "Numbers for the paper's robot"
  EXPECT_NEAR(f2, 87.99, 0.01);
}

TEST(Dynamics, BadSizesAreRejectedWithTheSizes) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  EXPECT_THROW(forwardDynamics(r, d, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()), std::invalid_argument);
  try {
    generalizedForce(r, Eigen::Vector3d::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tensions: expected 4 values (two per module), got 3");
  }
}

TEST(Dynamics, CopiedWorkspacesGiveIdenticalResults) {
  // One Data per thread is made by copying: the copy must be complete and independent.
  const Robot r = presets::dcmCdcr();
  Data d(r);
  Data copy = d;
  const Eigen::Vector2d q(0.4, -0.3), qd(1.0, 2.0), Q(0.01, 0.02);
  const Eigen::VectorXd a = forwardDynamics(r, d, q, qd, Q);
  const Eigen::VectorXd b = forwardDynamics(r, copy, q, qd, Q);
  EXPECT_EQ(a, b);  // bit-identical: determinism
  forwardDynamics(r, d, Eigen::Vector2d(1.0, 1.0), qd, Q);
  EXPECT_EQ(copy.qdd, b);  // independent storage
}

TEST(Dynamics, NonFiniteStateGivesNaNAccelerationNotACrash) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  const Eigen::VectorXd qdd = forwardDynamics(r, d, Eigen::Vector2d(std::nan(""), 0.0), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  EXPECT_FALSE(qdd.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsInvariants, ::testing::ValuesIn(test::invariantRobots()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace cdcr
