// Inverse kinematics: reachable targets are reproduced to 1e-9 m (round trip through the
// forward kinematics), unreachable ones give the globally nearest reachable point (checked
// against a brute-force dense search), limits hold, the answer is deterministic.
#include "cdcr/kinematics/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "cdcr/kinematics/kinematics.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

using test::NamedRobot;

class IkRoundTrip : public ::testing::TestWithParam<NamedRobot> {};

TEST_P(IkRoundTrip, ForwardKinematicsOfTheAnswerReproducesReachableTargets) {
  const Robot& r = GetParam().robot;
  Data d(r);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 1.5);
    const Eigen::Vector3d target = tipPose(r, q).position;
    const IkResult ik = solveIk(r, d, target, Eigen::VectorXd::Zero(r.nq()));
    EXPECT_EQ(ik.status, IkStatus::Converged) << "trial " << trial << " distance " << ik.distance;
    EXPECT_LT((tipPose(r, ik.theta).position - target).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT((ik.tip - tipPose(r, ik.theta).position).norm(), 1e-15);
    if (r.nq() <= 2) {  // not redundant: the angles themselves come back (one branch for |theta| < 1.5)
      EXPECT_LT((ik.theta - q).norm(), 1e-8) << "trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, IkRoundTrip, ::testing::ValuesIn(test::invariantRobots()),
                         [](const auto& info) { return info.param.name; });

TEST(Ik, TheDefaultLimitsAreTheModelsRangeTwoLOverD) {
  const Robot r = presets::dcmCdcr();
  const Eigen::VectorXd b = defaultJointLimits(r);
  for (int k = 0; k < r.nq(); ++k) EXPECT_EQ(b[k], 2.0 * r.modules[k].length / r.modules[k].cable_distance) << k;
  // So a pose beyond l/d (1.96 rad) but inside 2 l/d (3.91 rad) is reached with the defaults.
  Data d(r);
  const Eigen::Vector2d q(2.5, 0.3);
  const Eigen::Vector3d target = tipPose(r, q).position;
  const IkResult ik = solveIk(r, d, target, Eigen::Vector2d(2.4, 0.2));
  EXPECT_EQ(ik.status, IkStatus::Converged) << ik.distance;
  EXPECT_LT((tipPose(r, ik.theta).position - target).norm(), 1e-9);
}

TEST(Ik, WarmStartNearTheAnswerConvergesInAFewIterations) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  const Eigen::Vector2d q(0.4, -0.3);
  const IkResult ik = solveIk(r, d, tipPose(r, q).position, Eigen::Vector2d(0.41, -0.29));
  EXPECT_EQ(ik.status, IkStatus::Converged);
  EXPECT_EQ(ik.starts, 1);
  EXPECT_LE(ik.iterations, 8);
}

// The nearest point by brute force: a grid over the box, then a fine grid of +-2 cells
// around each of the 5 best coarse points (the distance is quadratic near an interior
// minimum, so the fine grid's 5e-5 rad cells leave an error far below 1e-7 m).
double bruteForceDistance(const Robot& r, const Eigen::Vector3d& target, const Eigen::Vector2d& limits, int per_module) {
  const WorkspaceSample w = sampleWorkspace(r, limits, per_module);
  const Eigen::VectorXd dist = (w.tip.rowwise() - target.transpose()).rowwise().norm();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(dist.size()));
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + 5, order.end(), [&](auto a, auto b) { return dist[a] < dist[b]; });
  double best = dist[order[0]];
  const Eigen::Vector2d cell = 2 * limits / (per_module - 1);
  for (int c = 0; c < 5; ++c) {
    const Eigen::Vector2d q0 = w.theta.row(order[c]).transpose();
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j <= 80; ++j) {
        Eigen::Vector2d q = q0 + Eigen::Vector2d((i - 40) / 20.0 * cell[0], (j - 40) / 20.0 * cell[1]);
        q = q.cwiseMax(-limits).cwiseMin(limits);
        best = std::min(best, (tipPose(r, q).position - target).norm());
      }
  }
  return best;
}

TEST(Ik, UnreachableTargetsGiveTheGloballyNearestPointAndTheDistance) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  IkOptions o;
  o.limits = Eigen::Vector2d(1.5, 1.5);
  const Eigen::Vector3d targets[] = {{0.05, 0.05, 0.10}, {0.0, 0.0, 0.25},  {0.02, -0.03, 0.17},
                                     {0.5, 0.5, 0.0},    {-0.1, 0.0, 0.05}, {0.0, 0.12, 0.12}};
  for (const Eigen::Vector3d& t : targets) {
    const IkResult ik = solveIk(r, d, t, Eigen::Vector2d::Zero(), o);
    const double brute = bruteForceDistance(r, t, o.limits, 601);
    EXPECT_EQ(ik.status, IkStatus::NearestPoint) << t.transpose();
    EXPECT_GT(ik.distance, 1e-4) << t.transpose();
    EXPECT_LE(ik.distance, brute + 1e-12) << t.transpose();  // no grid point is nearer: the global minimum
    EXPECT_GT(ik.distance, brute - 1e-7) << t.transpose();   // and the grid agrees to its resolution
    EXPECT_NEAR(ik.distance, (tipPose(r, ik.theta).position - t).norm(), 1e-15);
    EXPECT_LE(ik.theta.cwiseAbs().maxCoeff(), 1.5);
  }
}

TEST(Ik, NearestPointOfAnInteriorMinimumHasTheResidualNormalToTheSurface) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  const Eigen::Vector2d q(0.5, 0.3);
  Eigen::Matrix3Xd J(3, 2);
  const Eigen::Vector3d p = tipJacobian(r, d, q, J);
  const Eigen::Vector3d normal = J.col(0).cross(J.col(1)).normalized();
  const Eigen::Vector3d target = p + 0.004 * normal;  // 4 mm off the surface, well inside its curvature radius
  const IkResult ik = solveIk(r, d, target, Eigen::Vector2d::Zero());
  EXPECT_EQ(ik.status, IkStatus::NearestPoint);
  EXPECT_NEAR(ik.distance, 0.004, 1e-4);
  tipJacobian(r, d, ik.theta, J);
  const Eigen::Vector3d res = ik.tip - target;
  EXPECT_LT((J.transpose() * res).norm(), 1e-9 * J.norm() * res.norm());
}

TEST(Ik, HorizontalWeightsLetTheHeightFollowTheSurface) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  IkOptions o;
  o.weights = Eigen::Vector3d(1, 1, 0);
  const Eigen::Vector2d q(0.3, -0.6);
  const Eigen::Vector3d p = tipPose(r, q).position;
  const IkResult ik = solveIk(r, d, Eigen::Vector3d(p.x(), p.y(), 123.0), Eigen::Vector2d::Zero(), o);
  EXPECT_EQ(ik.status, IkStatus::Converged);
  EXPECT_LT((ik.tip - p).norm(), 1e-9);
}

TEST(Ik, IsDeterministicAndRejectsBadOptions) {
  const Robot r = presets::dcmCdcr();
  Data d1(r), d2(r);
  const Eigen::Vector3d t(0.05, 0.05, 0.10);
  const IkResult a = solveIk(r, d1, t, Eigen::Vector2d(0.1, 0.2)), b = solveIk(r, d2, t, Eigen::Vector2d(0.1, 0.2));
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.iterations, b.iterations);
  IkOptions o;
  o.limits = Eigen::Vector2d(1.0, -1.0);
  try {
    solveIk(r, d1, t, Eigen::Vector2d::Zero(), o);
    FAIL() << "negative limit accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ik.limits[1]"), std::string::npos) << e.what();
  }
  o = IkOptions{};
  o.weights.setZero();
  EXPECT_THROW(solveIk(r, d1, t, Eigen::Vector2d::Zero(), o), std::invalid_argument);
}

TEST(Workspace, GridCoversTheBoxAndContainsTheUprightPose) {
  const Robot r = presets::dcmCdcr();
  const WorkspaceSample w = sampleWorkspace(r, Eigen::Vector2d(1.0, 2.0), 5);
  ASSERT_EQ(w.theta.rows(), 25);
  EXPECT_EQ(w.theta(0, 0), -1.0);
  EXPECT_EQ(w.theta(24, 1), 2.0);
  EXPECT_EQ(w.theta(12, 0), 0.0);
  EXPECT_EQ(w.theta(12, 1), 0.0);
  EXPECT_NEAR(w.tip(12, 2), 0.18, 1e-15);
  for (Eigen::Index i = 0; i < 25; ++i) {
    EXPECT_LT((w.tip.row(i).transpose() - tipPose(r, w.theta.row(i).transpose()).position).norm(), 1e-15);
  }
  EXPECT_THROW(sampleWorkspace(r, Eigen::Vector2d(1.0, 1.0), 1), std::invalid_argument);
}

}  // namespace
}  // namespace cdcr
