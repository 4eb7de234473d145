// Kinematics: closed forms of a single arc, the chain of Eqs. (1)-(2), Jacobians against
// finite differences, Eq. (8) against quadrature, cable lengths against the geometry of
// the offset curves, and the zero-bending limit.
#include "cdcr/kinematics/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.hpp"

namespace cdcr {
namespace {

using test::NamedRobot;

class KinematicsInvariants : public ::testing::TestWithParam<NamedRobot> {};

TEST(Kinematics, StraightRobotStandsAlongZ) {
  const Robot r = test::irregularRobot(4, 3);
  double height = 0;
  for (const Module& m : r.modules) height += m.length;
  const Pose tip = tipPose(r, Eigen::VectorXd::Zero(4));
  EXPECT_NEAR(tip.position.x(), 0.0, 1e-17);
  EXPECT_NEAR(tip.position.y(), 0.0, 1e-17);
  EXPECT_NEAR(tip.position.z(), height, 1e-15);
  EXPECT_TRUE(tip.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-15));
}

TEST(Kinematics, SingleArcMatchesEqs3And4) {
  // Module 1 of the paper bends in x-z (Eq. 3), module 2 in the y-z plane of module 1's tip (Eq. 4).
  const Robot r = presets::dcmCdcr();
  const double l = 0.09;
  for (double th : {0.5, 1.0, -2.5}) {
    const Pose p1 = backbonePose(r, Eigen::Vector2d(th, 0.0), 0, l);
    EXPECT_NEAR(p1.position.x(), l / th * (1 - std::cos(th)), 1e-15);
    EXPECT_NEAR(p1.position.y(), 0.0, 1e-17);
    EXPECT_NEAR(p1.position.z(), l / th * std::sin(th), 1e-15);
    Eigen::Matrix3d Ry;
    Ry << std::cos(th), 0, std::sin(th), 0, 1, 0, -std::sin(th), 0, std::cos(th);
    EXPECT_TRUE(p1.rotation.isApprox(Ry, 1e-14));
    const Pose p2 = backbonePose(r, Eigen::Vector2d(0.0, th), 1, l);
    EXPECT_NEAR(p2.position.x(), 0.0, 1e-17);
    EXPECT_NEAR(p2.position.y(), l / th * (1 - std::cos(th)), 1e-15);
    EXPECT_NEAR(p2.position.z(), l + l / th * std::sin(th), 1e-15);
    Eigen::Matrix3d Rx;  // the paper's R_2,lcl: rotation about -x
    Rx << 1, 0, 0, 0, std::cos(th), std::sin(th), 0, -std::sin(th), std::cos(th);
    EXPECT_TRUE(p2.rotation.isApprox(Rx, 1e-14));
  }
}

TEST_P(KinematicsInvariants, BackbonePoseAgreesWithForwardKinematics) {
  const Robot& r = GetParam().robot;
  std::mt19937 rng(1);
  Data d(r);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 2.5);
    computeJacobians(r, d, q);
    for (int k = 0; k < r.nq(); ++k) {
      const double l = r.modules[k].length;
      const Pose tip = backbonePose(r, q, k, l), base = backbonePose(r, q, k, 0.0), mid = backbonePose(r, q, k, l / 2);
      EXPECT_TRUE(tip.position.isApprox(d.tip_position[k], 1e-14));
      EXPECT_TRUE(tip.rotation.isApprox(d.tip_rotation[k], 1e-14));
      EXPECT_TRUE(base.position.isApprox(d.base_position[k], 1e-14) || d.base_position[k].norm() == 0.0);
      EXPECT_TRUE(mid.rotation.isApprox(d.mid_rotation[k], 1e-14));
      // Orthonormal frames
      EXPECT_TRUE((tip.rotation * tip.rotation.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
      EXPECT_NEAR(tip.rotation.determinant(), 1.0, 1e-14);
    }
  }
}

TEST_P(KinematicsInvariants, CentreOfMassIsTheArcAverageOfEq8) {
  const Robot& r = GetParam().robot;
  std::mt19937 rng(2);
  Data d(r);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 2.5);
    forwardKinematics(r, d, q);
    for (int k = 0; k < r.nq(); ++k) {
      // Composite Simpson rule over the backbone, 2000 panels: error ~1e-15 of l.
      const double l = r.modules[k].length;
      const int n = 2000;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int i = 0; i <= n; ++i) {
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * backbonePose(r, q, k, l * i / n).position;
      }
      const Eigen::Vector3d avg = sum / (3.0 * n);
      EXPECT_NEAR((avg - d.com[k]).norm(), 0.0, 1e-13 * l);
    }
  }
}

TEST_P(KinematicsInvariants, JacobiansMatchFiniteDifferences) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  std::mt19937 rng(3);
  Data d(r), dp(r), dm(r);
  const double h = 1e-6;
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd q = test::randomVector(rng, n, 2.5);
    if (trial == 0) q.setZero();  // exactly straight
    if (trial == 1) q[0] = 0.0;   // one straight module
    computeJacobians(r, d, q);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      forwardKinematics(r, dp, qp);
      forwardKinematics(r, dm, qm);
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d fd = (dp.com[k] - dm.com[k]) / (2 * h);
        EXPECT_NEAR((d.com_jacobian[k].col(j) - fd).norm(), 0.0, 1e-9) << "module " << k << " column " << j;
        const Eigen::Vector3d wfd = test::angularRate(dp.mid_rotation[k], dm.mid_rotation[k], h);
        EXPECT_NEAR((d.mid_angular_jacobian[k].col(j) - wfd).norm(), 0.0, 1e-8) << "module " << k << " column " << j;
      }
    }
  }
}

TEST_P(KinematicsInvariants, BackboneJacobianMatchesFiniteDifferences) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = trial == 0 ? Eigen::VectorXd::Zero(n) : test::randomVector(rng, n, 2.0);
    for (int k = 0; k < n; ++k)
      for (double frac : {0.0, 0.3, 1.0}) {
        const double s = frac * r.modules[k].length;
        const auto J = backboneJacobian(r, q, k, s);
        for (int j = 0; j < n; ++j) {
          Eigen::VectorXd qp = q, qm = q;
          qp[j] += h;
          qm[j] -= h;
          const Pose pp = backbonePose(r, qp, k, s), pm = backbonePose(r, qm, k, s);
          EXPECT_NEAR((J.block<3, 1>(0, j) - (pp.position - pm.position) / (2 * h)).norm(), 0.0, 1e-9);
          EXPECT_NEAR((J.block<3, 1>(3, j) - test::angularRate(pp.rotation, pm.rotation, h)).norm(), 0.0, 1e-8);
        }
      }
  }
}

TEST_P(KinematicsInvariants, ZeroBendingEqualsLimitFromBothSides) {
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  std::mt19937 rng(5);
  Data d0(r), dp(r), dm(r);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = test::randomVector(rng, n, 1.0);
    q[k] = 0.0;
    Eigen::VectorXd qp = q, qm = q;
    qp[k] = 1e-8;
    qm[k] = -1e-8;
    computeJacobians(r, d0, q);
    computeJacobians(r, dp, qp);
    computeJacobians(r, dm, qm);
    for (int b = 0; b < n; ++b) {
      EXPECT_TRUE(d0.com[b].allFinite());
      EXPECT_NEAR((d0.com[b] - 0.5 * (dp.com[b] + dm.com[b])).norm(), 0.0, 1e-16);
      EXPECT_NEAR((d0.com_jacobian[b] - 0.5 * (dp.com_jacobian[b] + dm.com_jacobian[b])).norm(), 0.0, 1e-15);
      EXPECT_NEAR((d0.com_column_d[b] - 0.5 * (dp.com_column_d[b] + dm.com_column_d[b])).norm(), 0.0, 1e-15);
      EXPECT_NEAR((d0.tip_column_d[b] - 0.5 * (dp.tip_column_d[b] + dm.tip_column_d[b])).norm(), 0.0, 1e-15);
    }
  }
}

TEST_P(KinematicsInvariants, CableLengthsMatchOffsetCurveLength) {
  // Each cable runs parallel to the backbone at a fixed offset in the cross-section. Its
  // length is the arc length of r(s) + R(s) o, integrated numerically along every module.
  const Robot& r = GetParam().robot;
  const int n = r.nq();
  // Several states: the lengths are affine in q, so this also checks dL/dq.
  std::mt19937 rng(6);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = test::randomVector(rng, n, 1.5);
    const Eigen::VectorXd L = cableLengths(r, q);
    for (int c = 0; c < 2 * n; ++c) {
      const int k = c / 2;
      const double sign = c % 2 == 0 ? 1.0 : -1.0;
      const double phi = r.modules[k].plane_angle;
      const Eigen::Vector3d o = sign * 0.5 * r.modules[k].cable_distance * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
      // Polygon length with `steps` chords per module; the chord error is O(h^2), so a
      // Richardson step on 1000 and 2000 chords leaves O(h^4) ~ 1e-15 m.
      auto polygon = [&](int steps) {
        double length = 0.0;
        for (int j = 0; j <= k; ++j) {
          const double l = r.modules[j].length;
          Pose prev = backbonePose(r, q, j, 0.0);
          for (int i = 1; i <= steps; ++i) {
            const Pose cur = backbonePose(r, q, j, l * i / steps);
            length += ((cur.position + cur.rotation * o) - (prev.position + prev.rotation * o)).norm();
            prev = cur;
          }
        }
        return length;
      };
      const double length = (4.0 * polygon(2000) - polygon(1000)) / 3.0;
      EXPECT_NEAR(L[c], length, 1e-12) << "cable " << cableName(c);
    }
  }
}

TEST(Kinematics, PaperCableLengthsAreLMinusHalfDTheta) {
  const Robot r = presets::dcmCdcr();
  const Eigen::Vector2d q(0.3, -0.7);
  const Eigen::VectorXd L = cableLengths(r, q);
  const double l = 0.09, h = 0.023;
  EXPECT_NEAR(L[0], l - h * q[0], 1e-16);
  EXPECT_NEAR(L[1], l + h * q[0], 1e-16);
  EXPECT_NEAR(L[2], 2 * l - h * q[1], 1e-16);  // module 2's cables cross module 1 on its neutral plane
  EXPECT_NEAR(L[3], 2 * l + h * q[1], 1e-16);
  const Eigen::MatrixXd J = cableLengthJacobian(r);
  EXPECT_EQ(J(2, 0), 0.0);  // exactly: crossed planes do not couple
  EXPECT_EQ(J(3, 0), 0.0);
}

TEST(Kinematics, LargePlaneAnglesAreReducedExactly) {
  Robot r = presets::dcmCdcr();
  const Eigen::Vector2d q(0.3, 0.4);
  const Eigen::Vector3d ref = tipPose(r, q).position;
  r.modules[1].plane_angle += 2 * M_PI * 1000;  // the same plane
  EXPECT_NEAR((tipPose(r, q).position - ref).norm(), 0.0, 1e-15);
  r.modules[1].plane_angle = 1e17;  // far outside any cast range: no undefined behaviour
  EXPECT_TRUE(tipPose(r, q).position.allFinite());
}

TEST(Kinematics, BadArgumentsNameTheSizes) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  Data wrong(presets::uniform(5, {0, 1, 2, 3, 4}));
  try {
    forwardKinematics(r, wrong, Eigen::Vector2d::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "data: built for 5 modules, used with a robot of 2");
  }
  try {
    forwardKinematics(r, d, Eigen::VectorXd::Zero(3));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "q: expected 2 values (one per module), got 3");
  }
  EXPECT_THROW(backbonePose(r, Eigen::Vector2d::Zero(), 2, 0.0), std::out_of_range);
  EXPECT_THROW(backbonePose(r, Eigen::Vector2d::Zero(), 0, 0.1), std::out_of_range);
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsInvariants, ::testing::ValuesIn(test::invariantRobots()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace cdcr
