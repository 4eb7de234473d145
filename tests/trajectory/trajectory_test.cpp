// Trajectories: minimum-jerk point-to-point, the quintic Hermite's rates are the derivatives
// of its angles (finite differences), task-space paths follow the curve with the IK's rates,
// inverse dynamics inverts forward dynamics, required tensions are non-negative and the
// cable lengths are the constant-curvature L = l -/+ (d/2) theta of the paper's robot.
#include "cdcr/trajectory/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/trajectory/tracking.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

// Central differences of theta and dtheta against dtheta and ddtheta at `times`.
void expectConsistentRates(const JointTrajectory& tr, const std::vector<double>& times, double tol_rate, double tol_acc, double h = 1e-5) {
  const int n = tr.nq();
  Eigen::VectorXd q(n), qd(n), qdd(n), qp(n), qdp(n), qddp(n), qm(n), qdm(n), qddm(n);
  for (double t : times) {
    tr.evaluate(t, q, qd, qdd);
    tr.evaluate(t + h, qp, qdp, qddp);
    tr.evaluate(t - h, qm, qdm, qddm);
    const double scale_v = std::max(1.0, qd.cwiseAbs().maxCoeff()), scale_a = std::max(1.0, qdd.cwiseAbs().maxCoeff());
    EXPECT_LT(((qp - qm) / (2 * h) - qd).cwiseAbs().maxCoeff(), tol_rate * scale_v) << "t = " << t;
    EXPECT_LT(((qdp - qdm) / (2 * h) - qdd).cwiseAbs().maxCoeff(), tol_acc * scale_a) << "t = " << t;
  }
}

TEST(Trajectory, PointToPointIsMinimumJerkRestToRestThroughTheWaypoints) {
  Eigen::MatrixXd w(3, 2);
  w << 0.0, 0.0, 0.4, -0.2, -0.1, 0.3;
  const JointTrajectory tr = pointToPoint({0.0, 1.0, 3.0}, w);
  Eigen::VectorXd q(2), qd(2), qdd(2);
  const double times[] = {0.0, 1.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    tr.evaluate(times[i], q, qd, qdd);
    EXPECT_EQ(q, w.row(i).transpose());
    EXPECT_EQ(qd.norm(), 0.0);
    EXPECT_EQ(qdd.norm(), 0.0);
  }
  tr.evaluate(2.0, q, qd, qdd);  // the middle of a minimum-jerk segment: half way, peak speed 15/8 of the mean
  EXPECT_NEAR(q[0], 0.15, 1e-15);
  EXPECT_NEAR(qd[0], 1.875 * (-0.5) / 2.0, 1e-14);
  EXPECT_NEAR(qdd[0], 0.0, 1e-14);
  tr.evaluate(1.25, q, qd, qdd);  // s = 1/8 of the second segment
  const double s = 0.125;
  EXPECT_NEAR(q[1], -0.2 + 0.5 * s * s * s * (10 - 15 * s + 6 * s * s), 1e-15);
  tr.evaluate(5.0, q, qd, qdd);  // held after the end
  EXPECT_EQ(q, w.row(2).transpose());
  EXPECT_EQ(qd.norm(), 0.0);
  std::vector<double> probe;
  for (int i = 1; i < 60; ++i) probe.push_back(0.05 * i + 0.0013);
  expectConsistentRates(tr, probe, 1e-9, 1e-8);
}

TEST(Trajectory, QuinticHermiteIsTwiceContinuouslyDifferentiableAtRandomKnots) {
  std::mt19937 rng(5);
  const int m = 7, n = 3;
  std::vector<double> t = {0.0};
  for (int i = 1; i < m; ++i) t.push_back(t.back() + 0.1 + 0.3 * std::uniform_real_distribution<double>(0, 1)(rng));
  Eigen::MatrixXd q(m, n), qd(m, n), qdd(m, n);
  for (int i = 0; i < m; ++i) {
    q.row(i) = test::randomVector(rng, n, 1.0).transpose();
    qd.row(i) = test::randomVector(rng, n, 2.0).transpose();
    qdd.row(i) = test::randomVector(rng, n, 5.0).transpose();
  }
  const JointTrajectory tr(t, q, qd, qdd);
  Eigen::VectorXd a(n), da(n), dda(n), b(n), db(n), ddb(n);
  for (int i = 1; i + 1 < m; ++i) {  // both sides of every inner knot agree with the knot values
    tr.evaluate(t[i] - 1e-10, a, da, dda);
    tr.evaluate(t[i] + 1e-10, b, db, ddb);
    EXPECT_LT((a - q.row(i).transpose()).norm(), 1e-8);
    EXPECT_LT((b - q.row(i).transpose()).norm(), 1e-8);
    EXPECT_LT((da - qd.row(i).transpose()).norm(), 1e-7);
    EXPECT_LT((db - qd.row(i).transpose()).norm(), 1e-7);
    EXPECT_LT((dda - qdd.row(i).transpose()).norm(), 1e-5);
    EXPECT_LT((ddb - qdd.row(i).transpose()).norm(), 1e-5);
  }
  std::vector<double> probe;
  for (int i = 1; i < 40; ++i) probe.push_back(t.back() * i / 40.0 + 1e-4);
  expectConsistentRates(tr, probe, 1e-8, 1e-7, 1e-6);  // large jerks: a short difference step
  EXPECT_THROW(JointTrajectory({0.0, 0.0}, q.topRows(2), qd.topRows(2), qdd.topRows(2)), std::invalid_argument);
}

IkOptions horizontal() {
  IkOptions o;
  o.weights = Eigen::Vector3d(1, 1, 0);
  return o;
}

TEST(Trajectory, CircleFollowsTheCurveAndTheKnotRatesAreTheIkDerivatives) {
  const Robot r = presets::dcmCdcr();
  PathShape shape;
  shape.shape = "circle";
  shape.center = Eigen::Vector2d(0.02, 0.01);
  shape.radius = 0.03;
  shape.duration = 2.0;
  const TaskPath path = builtInPath(shape);
  TrajectoryIkReport rep;
  const JointTrajectory tr = followPath(r, path, horizontal(), 0.01, &rep);
  EXPECT_EQ(rep.points, 201);
  EXPECT_EQ(rep.nearest_points, 0);
  EXPECT_LT(rep.max_distance, 1e-12);
  Data d(r);
  Eigen::VectorXd q(2), qd(2), qdd(2);
  Eigen::Vector3d p, dp, ddp;
  double worst = 0;
  for (int i = 0; i <= 997; ++i) {  // between the knots too
    const double t = 2.0 * i / 997.0;
    tr.evaluate(t, q, qd, qdd);
    path.at(t, p, dp, ddp);
    worst = std::max(worst, (tipPose(r, q).position.head<2>() - p.head<2>()).norm());
  }
  EXPECT_LT(worst, 1e-9);
  // Knot rates against central differences of the IK answers themselves.
  const double h = 1e-3;
  for (int i : {1, 50, 100, 150, 199}) {
    const double t = tr.times()[i];
    IkOptions o = horizontal();
    o.multi_start = false;
    o.position_tolerance = 1e-15;  // the second difference divides the IK's residual by h^2
    auto ik = [&](double tt) {
      path.at(tt, p, dp, ddp);
      return Eigen::VectorXd(solveIk(r, d, p, tr.knotTheta().row(i).transpose(), o).theta);
    };
    const Eigen::VectorXd q2 = ik(t + 2 * h), q1 = ik(t + h), q0 = ik(t), qm1 = ik(t - h), qm2 = ik(t - 2 * h);
    // Five-point stencils: O(h^4) truncation.
    const Eigen::VectorXd fd_v = (-q2 + 8 * q1 - 8 * qm1 + qm2) / (12 * h);
    const Eigen::VectorXd fd_a = (-q2 + 16 * q1 - 30 * q0 + 16 * qm1 - qm2) / (12 * h * h);
    EXPECT_LT((fd_v - tr.knotRate().row(i).transpose()).norm(), 1e-8 * std::max(1.0, fd_v.norm())) << "knot " << i;
    EXPECT_LT((fd_a - tr.knotAcceleration().row(i).transpose()).norm(), 1e-6 * std::max(1.0, fd_a.norm())) << "knot " << i;
  }
  std::vector<double> probe;
  for (int i = 1; i < 50; ++i) probe.push_back(0.04 * i + 0.0007);
  expectConsistentRates(tr, probe, 1e-8, 1e-6);
}

TEST(Trajectory, FigureEightAndSpiralStartAndEndAtRest) {
  const Robot r = presets::dcmCdcr();
  for (const char* s : {"figure_eight", "spiral"}) {
    PathShape shape;
    shape.shape = s;
    shape.radius = 0.04;
    shape.turns = 2;
    shape.duration = 3.0;
    const JointTrajectory tr = followPath(r, builtInPath(shape), horizontal(), 0.01);
    EXPECT_LT(tr.knotRate().row(0).norm(), 1e-12) << s;
    EXPECT_LT(tr.knotRate().bottomRows(1).norm(), 1e-12) << s;
    EXPECT_LT(tr.knotAcceleration().row(0).norm(), 1e-9) << s;
  }
  PathShape bad;
  bad.shape = "square";
  try {
    builtInPath(bad);
    FAIL() << "unknown shape accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.shape"), std::string::npos) << e.what();
  }
}

// The built-in curves are their documented closed forms (trajectory.hpp), with velocity and
// acceleration their time derivatives (central differences), for both timings.
TEST(Trajectory, BuiltInPathsAreTheirClosedFormsAndTheirDerivatives) {
  for (const char* timing : {"linear", "min_jerk"})
    for (const char* name : {"circle", "figure_eight", "spiral"}) {
      PathShape sh;
      sh.shape = name;
      sh.timing = timing;
      sh.center = Eigen::Vector2d(0.01, -0.02);
      sh.height = 0.17;
      sh.radius = 0.03;
      sh.radius_start = 0.01;
      sh.turns = 1.5;
      sh.phase = 0.3;
      sh.duration = 2.0;
      const TaskPath path = builtInPath(sh);
      for (double t : {0.13, 0.71, 1.42, 1.9}) {
        const double tau = t / sh.duration;
        const double sigma = std::string(timing) == "linear" ? tau : tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
        const double u = 2 * std::numbers::pi * sh.turns * sigma + sh.phase;
        Eigen::Vector2d x;
        if (std::string(name) == "circle") x = sh.radius * Eigen::Vector2d(std::cos(u), std::sin(u));
        if (std::string(name) == "figure_eight") x = sh.radius * Eigen::Vector2d(std::sin(u), std::sin(u) * std::cos(u));
        if (std::string(name) == "spiral")
          x = (sh.radius_start + (sh.radius - sh.radius_start) * sigma) * Eigen::Vector2d(std::cos(u), std::sin(u));
        Eigen::Vector3d p, dp, ddp, pp, dpp, ddpp, pm, dpm, ddpm;
        path.at(t, p, dp, ddp);
        EXPECT_LT((p - Eigen::Vector3d(sh.center.x() + x.x(), sh.center.y() + x.y(), sh.height)).norm(), 1e-15) << name << " " << timing;
        const double h = 1e-5;
        path.at(t + h, pp, dpp, ddpp);
        path.at(t - h, pm, dpm, ddpm);
        EXPECT_LT((dp - (pp - pm) / (2 * h)).norm(), 1e-7 * std::max(1.0, dp.norm())) << name << " " << timing;
        EXPECT_LT((ddp - (dpp - dpm) / (2 * h)).norm(), 1e-6 * std::max(1.0, ddp.norm())) << name << " " << timing;
      }
    }
}

TEST(Trajectory, TaskThatDoesNotDetermineTheAnglesIsRejected) {
  const Robot r = test::irregularRobot(3, 2);
  PathShape shape;
  shape.radius = 0.005;
  shape.center = Eigen::Vector2d(0.01, 0.0);
  EXPECT_THROW(followPath(r, builtInPath(shape), horizontal(), 0.01), std::invalid_argument);
}

TEST(InverseDynamics, ForwardDynamicsOfTheInverseReturnsTheAcceleration) {
  for (const auto& nr : test::invariantRobots()) {
    Robot r = nr.robot;
    for (Module& m : r.modules) m.damping = 0.01;
    Data d(r);
    std::mt19937 rng(3);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = test::randomVector(rng, r.nq(), 1.5), qd = test::randomVector(rng, r.nq(), 3.0),
                            qdd = test::randomVector(rng, r.nq(), 50.0);
      const Eigen::VectorXd Q = inverseDynamics(r, d, q, qd, qdd);
      const Eigen::VectorXd back = forwardDynamics(r, d, q, qd, Q);
      EXPECT_LT((back - qdd).norm(), 1e-9 * qdd.norm()) << nr.name;
    }
  }
}

TEST(RequiredActuation, TensionsAreNonNegativeAndCableLengthsAreConstantCurvature) {
  const Robot r = presets::dcmCdcr();
  PathShape shape;
  shape.shape = "figure_eight";
  shape.radius = 0.05;
  shape.duration = 1.0;  // fast: the dynamics matter
  const JointTrajectory tr = followPath(r, builtInPath(shape), horizontal(), 0.005);
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) t.push_back(i * 1e-3);
  AllocationOptions a;
  a.pretension = 0.5;
  const RequiredActuation req = requiredActuation(r, tr, t, a);
  EXPECT_GE(req.F.minCoeff(), 0.5);
  EXPECT_FALSE(req.saturated);
  const double l = 0.09, hd = 0.023;
  const Eigen::MatrixXd B = -cableLengthJacobian(r).transpose();
  Eigen::VectorXd q(2), qd(2), qdd(2);
  for (std::size_t i = 0; i < t.size(); ++i) {
    tr.evaluate(t[i], q, qd, qdd);
    const auto L = req.L.row(static_cast<Eigen::Index>(i));
    EXPECT_NEAR(L[0], l - hd * q[0], 1e-15);
    EXPECT_NEAR(L[1], l + hd * q[0], 1e-15);
    EXPECT_NEAR(L[2], 2 * l - hd * q[1], 1e-15);
    EXPECT_NEAR(L[3], 2 * l + hd * q[1], 1e-15);
    // The tensions realise the inverse dynamics exactly (Eq. 13).
    const Eigen::VectorXd F = req.F.row(static_cast<Eigen::Index>(i)).transpose();
    EXPECT_LT((B * F - req.tau.row(static_cast<Eigen::Index>(i)).transpose()).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace cdcr
