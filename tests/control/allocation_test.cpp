// Tension allocation: never negative, exact differential for the paper's robot, the NNLS
// optimum for coupled routings, saturation reported.
#include "cdcr/control/allocation.hpp"

#include <gtest/gtest.h>

#include "cdcr/model/presets.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

TEST(Allocation, PaperRobotGivesTheExactDifferentialAbovePretension) {
  TensionAllocator a(presets::dcmCdcr(), {0.5, 50.0});
  Eigen::VectorXd F(4);
  for (const Eigen::Vector2d& u : {Eigen::Vector2d(2.0, -3.0), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-1e-3, 7.5)}) {
    EXPECT_FALSE(a.allocate(u, F));
    // Exact but for the rounding of p + |u| (one ulp).
    EXPECT_NEAR(F[0] - F[1], u[0], 2e-16 * (0.5 + std::abs(u[0])));
    EXPECT_NEAR(F[2] - F[3], u[1], 2e-16 * (0.5 + std::abs(u[1])));
    EXPECT_EQ(std::min(F[0], F[1]), 0.5);  // the slack cable stays at the pretension
    EXPECT_EQ(std::min(F[2], F[3]), 0.5);
  }
}

TEST(Allocation, SaturationIsClippedAndReported) {
  TensionAllocator a(presets::dcmCdcr(), {0.0, 10.0});
  Eigen::VectorXd F(4);
  EXPECT_TRUE(a.allocate(Eigen::Vector2d(25.0, -1.0), F));
  EXPECT_EQ(F[0], 10.0);
  EXPECT_EQ(F[1], 0.0);
  EXPECT_EQ(F[3], 1.0);
}

TEST(Allocation, NnlsSolvesKnownProblems) {
  // min |A x - b|, x >= 0 with the unconstrained optimum partly negative.
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 0, 1, 1, 1;
  Eigen::VectorXd x;
  nonNegativeLeastSquares(A, Eigen::Vector3d(2, -1, 1), x);
  // With x2 = 0: min (x1-2)^2 + 1 + (x1-1)^2 -> x1 = 1.5.
  EXPECT_NEAR(x[0], 1.5, 1e-14);
  EXPECT_EQ(x[1], 0.0);
  // Feasible optimum: equals the unconstrained least-squares solution.
  nonNegativeLeastSquares(A, Eigen::Vector3d(1, 2, 3), x);
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 2.0, 1e-14);
}

TEST(Allocation, CoupledRoutingRealisesTheForceWithNonNegativeTensions) {
  // Planes 0, 45, 100 deg: every distal cable loads the proximal modules.
  Robot r = presets::uniform(3, {0.0, 0.785398, 1.745329});
  TensionAllocator a(r, {0.2, 100.0});
  std::mt19937 rng(5);
  Eigen::VectorXd F(6);
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd tau = test::randomVector(rng, 3, 0.2);
    const bool saturated = a.allocateForce(tau, F);
    EXPECT_GE(F.minCoeff(), 0.2 - 1e-15);
    // The cables span both directions of every module here, so every tau is reachable.
    EXPECT_FALSE(saturated);
    EXPECT_LT((a.B() * F - tau).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Allocation, DecoupledForceAllocationEqualsTheNnlsOptimum) {
  // The paper's crossed planes take a closed form in allocateForce; it must be the NNLS answer.
  const Robot r = presets::dcmCdcr();
  TensionAllocator a(r, {0.3, 100.0});
  std::mt19937 rng(9);
  Eigen::VectorXd F(4), G;
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd tau = test::randomVector(rng, 2, 0.5);
    EXPECT_FALSE(a.allocateForce(tau, F));
    nonNegativeLeastSquares(a.B(), tau - a.B() * Eigen::VectorXd::Constant(4, 0.3), G);
    EXPECT_LT((F - (G.array() + 0.3).matrix()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((a.B() * F - tau).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_GE(F.minCoeff(), 0.3);
  }
  EXPECT_TRUE(a.allocateForce(Eigen::Vector2d(5.0, 0.0), F));  // 5 N m needs 217 N > 100 N
  EXPECT_EQ(F[0], 100.0);
}

TEST(Allocation, CoupledRoutingClipsAtTheMaximumTensionAndSaysSo) {
  // A coupled routing (the NNLS path) asked for more than its cables can give: every tension
  // stays at or below max_tension, at least one is there, and the call reports it.
  Robot r = presets::uniform(3, {0.0, 0.785398, 1.745329});
  TensionAllocator a(r, {0.2, 5.0});
  Eigen::VectorXd F(6);
  for (const Eigen::Vector3d& tau : {Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Vector3d(-1.0, 2.0, -2.5)}) {
    EXPECT_TRUE(a.allocateForce(tau, F)) << tau.transpose();
    EXPECT_LE(F.maxCoeff(), 5.0) << F.transpose();
    EXPECT_EQ(F.maxCoeff(), 5.0) << F.transpose();
    EXPECT_GE(F.minCoeff(), 0.2);
  }
}

TEST(Allocation, RejectsBadOptions) {
  EXPECT_THROW(TensionAllocator(presets::dcmCdcr(), {-1.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(TensionAllocator(presets::dcmCdcr(), {5.0, 5.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cdcr
