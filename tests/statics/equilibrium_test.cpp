// Statics: Newton equilibria satisfy K(q) = Q to 1e-12, reproduce the exact tip-moment
// solution, and sweeps flag unstable equilibria.
#include "cdcr/statics/equilibrium.hpp"

#include <gtest/gtest.h>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

TEST(Equilibrium, SatisfiesKEqualsQToTheTolerance) {
  for (const auto& [name, robot] : test::invariantRobots()) {
    Data d(robot);
    std::mt19937 rng(3);
    for (int t = 0; t < 5; ++t) {
      const Eigen::VectorXd F = test::randomVector(rng, robot.ncables(), 10.0).cwiseAbs();
      const Eigen::VectorXd Q = generalizedForce(robot, F);
      const Equilibrium eq = solveEquilibrium(robot, d, Q, Eigen::VectorXd::Zero(robot.nq()));
      ASSERT_TRUE(eq.converged) << name;
      EXPECT_LE((computePotentialForces(robot, d, eq.q) - Q).cwiseAbs().maxCoeff(), 1e-12) << name;
      EXPECT_LE(eq.residual, 1e-12);
      EXPECT_TRUE(eq.stable);
      EXPECT_LT(eq.iterations, 20);
    }
  }
}

TEST(Equilibrium, WithoutGravityIsTheExactTipMomentSolution) {
  Robot r = test::irregularRobot(4, 9);
  r.gravity.setZero();
  Data d(r);
  const Eigen::Vector4d Q(0.05, -0.1, 0.2, 0.01);
  const Equilibrium eq = solveEquilibrium(r, d, Q, Eigen::VectorXd::Zero(4));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(eq.q[k], Q[k] * r.modules[k].length / r.modules[k].bending_stiffness, 1e-14);
}

TEST(Equilibrium, SweepOfThePaperRobotIsSmoothAndMonotonic) {
  const Robot r = presets::dcmCdcr();
  std::vector<double> T;
  for (int i = 0; i <= 80; ++i) T.push_back(0.5 * i);
  const auto sweep = staticSweep(r, {0}, T);
  ASSERT_EQ(sweep.size(), T.size());
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    EXPECT_EQ(sweep[i].status, SweepStatus::Ok) << T[i];
    EXPECT_EQ(sweep[i].equilibrium.q[1], 0.0);  // module 2 untouched
    if (i > 0) {
      EXPECT_GT(sweep[i].equilibrium.q[0], sweep[i - 1].equilibrium.q[0]);
    }
    EXPECT_TRUE(sweep[i].tip.isApprox(tipPose(r, sweep[i].equilibrium.q).position));
  }
  EXPECT_NEAR(sweep.back().equilibrium.q[0], 0.5119, 1e-3);  // 40 N: about 0.51 rad
}

TEST(Equilibrium, UprightPoseOfAnOverloadedRobotIsFlaggedUnstable) {
  // With a backbone too weak to hold the robot up, q = 0 is an equilibrium (K(0) = 0) but
  // unstable; the sweep reports it instead of presenting it as the answer.
  Robot r = presets::dcmCdcr();
  for (Module& m : r.modules) m.bending_stiffness = 1e-4;
  const auto sweep = staticSweep(r, {0}, {0.0});
  ASSERT_EQ(sweep.size(), 1u);
  EXPECT_TRUE(sweep[0].equilibrium.converged);
  EXPECT_FALSE(sweep[0].equilibrium.stable);
  EXPECT_EQ(sweep[0].status, SweepStatus::Unstable);
}

TEST(Equilibrium, ReportsNotConverged) {
  const Robot r = presets::dcmCdcr();
  EquilibriumOptions opt;
  opt.max_iterations = 1;  // one Newton step cannot reach 1e-12 at 30 N
  const auto sweep = staticSweep(r, {0}, {30.0}, opt);
  EXPECT_FALSE(sweep[0].equilibrium.converged);
  EXPECT_EQ(sweep[0].status, SweepStatus::NotConverged);
}

TEST(Equilibrium, ToleranceScalesWithHeavyLoads) {
  Robot r = presets::dcmCdcr();
  for (Module& m : r.modules) m.bending_stiffness *= 1e4;
  Data d(r);
  const Eigen::VectorXd Q = generalizedForce(r, Eigen::Vector4d(4e5, 0, 0, 0));  // 9200 N m
  const Equilibrium eq = solveEquilibrium(r, d, Q, Eigen::Vector2d::Zero());
  EXPECT_TRUE(eq.converged);
  EXPECT_LE(eq.residual, 1e-12 * Q.cwiseAbs().maxCoeff());
}

TEST(Equilibrium, RejectsBadSweeps) {
  const Robot r = presets::dcmCdcr();
  EXPECT_THROW(staticSweep(r, {4}, {1.0}), std::invalid_argument);
  EXPECT_THROW(staticSweep(r, {0}, {-1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cdcr
