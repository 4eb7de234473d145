// The closed loops on a resolved model (pcc): the controllers measure the module angles
// theta = A q, the cables act as B = A^T B_cc, the static feedforward holds the set-point
// exactly (holdingTorques), integral action removes the error in continuous and sampled mode,
// and the loop's Jacobian matches central differences of its right-hand side.
#include <gtest/gtest.h>

#include <random>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/simulation/closed_loop.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace closed_loop_models_test {

Robot pccRobot(int segments) {
  Robot r = presets::dcmCdcr();
  r.model.type = ModelType::pcc;
  r.model.segments = segments;
  return r;
}

ClosedLoopScenario scenario(const Robot& robot, const ControllerSpec& c, const Eigen::Vector2d& setpoint, double duration) {
  ClosedLoopScenario s;
  s.plant.robot = robot;
  s.plant.q0 = s.plant.qd0 = Eigen::Vector2d::Zero();
  s.plant.inputs.ncables = 4;
  s.plant.duration = duration;
  s.plant.dt_out = 1e-3;
  s.plant.integrator.rtol = 1e-9;  // dopri5: the sub-segment modes are resolved, not stiff
  s.plant.integrator.atol = 1e-11;
  s.controller = c;
  s.setpoint = setpoint;
  return s;
}

ControllerSpec pid(double kp, double ki, double kd) {
  ControllerSpec c;
  c.modules.assign(2, PidGains{kp, ki, kd, 1.0, 1.0});
  return c;
}

TEST(ResolvedPlant, CablesActThroughTheModuleAnglesAlone) {
  // B = A^T B_cc: a module torque is the generalized force A^T tau, and the cable lengths of
  // the resolved model are those of the cc model at its module angles.
  const Robot cc = presets::dcmCdcr();
  const Eigen::MatrixXd Bcc = -cableLengthJacobian(cc).transpose();
  for (int segments : {1, 3, 15}) {
    const auto plant = makePlant(pccRobot(segments));
    const Eigen::MatrixXd& A = plant->angleMatrix();
    ASSERT_EQ(A.rows(), 2);
    ASSERT_EQ(A.cols(), plant->nq());
    EXPECT_LT((plant->inputMatrix() - A.transpose() * Bcc).cwiseAbs().maxCoeff(), 1e-15) << segments;
    std::mt19937 rng(segments);
    std::uniform_real_distribution<double> U(-0.2, 0.2);
    Eigen::VectorXd q(plant->nq()), theta(2), L(4);
    for (int i = 0; i < q.size(); ++i) q[i] = U(rng);
    plant->moduleAngles(q, theta);
    EXPECT_LT((theta - A * q).cwiseAbs().maxCoeff(), 1e-15);
    plant->cableLengths(q, L);
    EXPECT_LT((L - cableLengths(cc, theta)).cwiseAbs().maxCoeff(), 1e-15) << segments;
  }
}

TEST(HoldingTorques, CcIsThePotentialForceAtTheSetpoint) {
  const Robot robot = presets::dcmCdcr();
  const auto plant = makePlant(robot);
  const Eigen::Vector2d theta(0.4, -0.3);
  const HoldingTorques h = holdingTorques(*plant, theta);
  ASSERT_TRUE(h.converged);
  Data d(robot);
  EXPECT_EQ(h.tau, computePotentialForces(robot, d, theta));  // the same arithmetic
}

TEST(HoldingTorques, WithoutGravityAPureMomentBendsEachModuleIntoOneArc) {
  // U is the elastic energy alone: sum E I q_i^2 / (2 h_i) under sum q_i = theta_k is least
  // at q_i = theta_k h_i / l_k, and tau_k = E I theta_k / l_k exactly.
  Robot robot = pccRobot(6);
  robot.gravity.setZero();
  const auto plant = makePlant(robot);
  const Eigen::Vector2d theta(0.7, -0.45);
  const HoldingTorques h = holdingTorques(*plant, theta);
  ASSERT_TRUE(h.converged);
  for (int k = 0; k < 2; ++k) {
    const Module& m = robot.modules[static_cast<std::size_t>(k)];
    EXPECT_NEAR(h.tau[k], m.bending_stiffness * theta[k] / m.length, 1e-12);
  }
  EXPECT_LT((h.q - plant->coordinatesOf(theta)).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(HoldingTorques, UnderGravityTheTorquesHoldAnEquilibriumWithTheRequestedAngles) {
  // The robot's own weight makes the held pose non-uniform; released under the same
  // generalized force A^T tau, the statics solver finds that pose and its module angles.
  for (int segments : {2, 8}) {
    const auto plant = makePlant(pccRobot(segments));
    const Eigen::Vector2d theta(0.9, 0.6);
    const HoldingTorques h = holdingTorques(*plant, theta);
    ASSERT_TRUE(h.converged) << h.residual;
    EXPECT_GT((h.q - plant->coordinatesOf(theta)).cwiseAbs().maxCoeff(), 1e-6);  // gravity matters
    const Eigen::VectorXd Q = plant->angleMatrix().transpose() * h.tau;
    const Equilibrium eq = solveEquilibrium(*plant, Q, Eigen::Vector3d::Zero(), h.q + Eigen::VectorXd::Constant(h.q.size(), 1e-3));
    ASSERT_TRUE(eq.converged);
    EXPECT_TRUE(eq.stable);
    Eigen::VectorXd got(2);
    plant->moduleAngles(eq.q, got);
    EXPECT_LT((got - theta).cwiseAbs().maxCoeff(), 1e-10) << segments;
  }
}

TEST(ClosedLoopPcc, PdWithFeedforwardSettlesExactlyOnTheSetpoint) {
  ControllerSpec c = pid(6.186, 0.0, 1.175);
  c.feedforward = true;
  const Eigen::Vector2d target(0.1, -0.05);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(pccRobot(4), c, target, 1.5));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << tr.plant.integration.message;
  ASSERT_EQ(tr.plant.x.cols(), 8);
  const Eigen::Index last = tr.plant.q.rows() - 1;
  EXPECT_LT((tr.plant.q.row(last).transpose() - target).cwiseAbs().maxCoeff(), 1e-8);
  // The recorded module angles are those of the recorded coordinates.
  const auto plant = makePlant(pccRobot(4));
  Eigen::VectorXd theta(2);
  plant->moduleAngles(tr.plant.x.row(last).transpose(), theta);
  EXPECT_EQ(theta, tr.plant.q.row(last).transpose());
  EXPECT_GE(tr.plant.F.minCoeff(), 0.0);
}

TEST(ClosedLoopPcc, ProportionalControlLeavesTheErrorTheModelsStaticsPredict) {
  // Without integral action or feedforward the robot rests where the held torques of its
  // angles equal (d/2) K_P e: the statics of the pcc model, not of cc.
  const ControllerSpec c = pid(6.186, 0.0, 1.175);
  const Eigen::Vector2d target(0.3, 0.0);
  const Robot robot = pccRobot(4);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(robot, c, target, 1.5));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  const Eigen::Vector2d theta = tr.plant.q.bottomRows(1).transpose();
  const auto plant = makePlant(robot);
  const HoldingTorques h = holdingTorques(*plant, theta);
  ASSERT_TRUE(h.converged);
  EXPECT_NEAR(h.tau[0], 0.5 * robot.modules[0].cable_distance * 6.186 * (target[0] - theta[0]), 1e-9);
  EXPECT_GT(target[0] - theta[0], 0.5 * target[0]);
}

TEST(ClosedLoopPcc, IntegralActionRemovesTheError) {
  const ControllerSpec c = pid(6.186, 400.0, 1.175);
  const Eigen::Vector2d target(0.0256, 0.02);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(pccRobot(2), c, target, 4.0));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  EXPECT_LT((tr.plant.q.bottomRows(1).transpose() - target).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ClosedLoopPcc, SampledLoopApproachesTheContinuousLoopAsTheSamplePeriodShrinks) {
  ControllerSpec c = pid(6.186, 3.725, 1.175);
  c.feedforward = true;
  const ClosedLoopScenario cont = scenario(pccRobot(2), c, Eigen::Vector2d(0.0256, 0.0), 0.05);
  const ClosedLoopTrajectory ref = simulateClosedLoop(cont);
  ASSERT_EQ(ref.plant.integration.status, IntegrationStatus::Ok);
  double previous = INFINITY;
  for (double Ts : {4e-5, 2e-5, 1e-5}) {
    ClosedLoopScenario s = cont;
    s.controller.sample_time = Ts;
    const ClosedLoopTrajectory tr = simulateClosedLoop(s);
    ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << Ts << ": " << tr.plant.integration.message;
    ASSERT_EQ(tr.plant.t.size(), ref.plant.t.size());
    const double err = (tr.plant.q - ref.plant.q).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 0.6 * previous) << Ts;  // first order in Ts
    previous = err;
  }
  EXPECT_LT(previous, 1e-2 * 0.0256);
}

TEST(ClosedLoopPcc, JacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  struct Case {
    const char* name;
    std::vector<PidGains> gains;
    bool ff = false;
  };
  const std::vector<Case> cases = {
      {"PID + feedforward", {{6, 4, 1.2, 1, 1}, {3, 2, 0.5, 1, 1}}, true},
      {"FOPID paper", {{2.1635, 11.2252, 5.232, 0.778, 0.712}, {2.1635, 11.2252, 5.232, 0.778, 0.712}}},
  };
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const Case& c : cases) {
    ControllerSpec spec;
    spec.modules = c.gains;
    spec.feedforward = c.ff;
    const ClosedLoopScenario sc = scenario(pccRobot(3), spec, Eigen::Vector2d(0.03, -0.02), 1.0);
    Eigen::VectorXd x;
    OdeSystem sys = closedLoopOde(sc, x);
    ASSERT_GT(x.size(), 12);  // 6 angles, 6 rates, the controller's states
    for (int trial = 0; trial < 2; ++trial) {
      for (int i = 0; i < x.size(); ++i) x[i] = (i < 6 ? 0.1 : i < 12 ? 1.0 : 0.01) * U(rng);
      Eigen::MatrixXd J(x.size(), x.size()), Jfd(x.size(), x.size());
      sys.jacobian(0.0, x, J);
      Eigen::VectorXd fp(x.size()), fm(x.size());
      for (int j = 0; j < x.size(); ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        sys.rhs(0.0, xp, fp);
        sys.rhs(0.0, xm, fm);
        Jfd.col(j) = (fp - fm) / (2 * h);
      }
      for (int i = 0; i < x.size(); ++i) {
        const double scale = std::max(1.0, Jfd.row(i).cwiseAbs().maxCoeff());
        EXPECT_LT((J.row(i) - Jfd.row(i)).cwiseAbs().maxCoeff(), 1e-6 * scale) << c.name << ", trial " << trial << ", row " << i;
      }
    }
  }
}

}  // namespace closed_loop_models_test
}  // namespace cdcr
