// Closed loop, continuous mode: PD + feedforward holds any set-point exactly, P alone
// leaves the error statics predicts, integral action removes it, anti-windup holds the
// integral while saturated, the crossed-plane symmetry is kept, and tensions never go negative.
#include "cdcr/simulation/closed_loop.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "cdcr/control/fractional.hpp"
#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace {

ClosedLoopScenario scenario(const ControllerSpec& c, const Eigen::Vector2d& setpoint, double duration) {
  ClosedLoopScenario s;
  s.plant.robot = presets::dcmCdcr();
  s.plant.q0 = s.plant.qd0 = Eigen::Vector2d::Zero();
  s.plant.inputs.ncables = 4;
  s.plant.duration = duration;
  s.plant.dt_out = 1e-3;
  s.controller = c;
  s.setpoint = setpoint;
  return s;
}

ControllerSpec pid(double kp, double ki, double kd) {
  ControllerSpec c;
  c.modules.assign(2, PidGains{kp, ki, kd, 1.0, 1.0});
  return c;
}

TEST(ClosedLoop, PdWithFeedforwardSettlesExactlyOnTheSetpoint) {
  ControllerSpec c = pid(6.186, 0.0, 1.175);
  c.feedforward = true;
  const Eigen::Vector2d target(0.1, -0.05);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(c, target, 1.5));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << tr.plant.integration.message;
  const Eigen::Index last = tr.plant.q.rows() - 1;
  EXPECT_LT((tr.plant.q.row(last).transpose() - target).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GE(tr.plant.F.minCoeff(), 0.0);         // cables only pull
  EXPECT_GT(tr.plant.F.col(3).maxCoeff(), 0.0);  // theta2 < 0 is pulled by cable 2_2
}

TEST(ClosedLoop, ProportionalControlLeavesTheStaticError) {
  // Without integral action or feedforward the robot rests where K(theta) = (d/2) K_P e.
  const ControllerSpec c = pid(6.186, 0.0, 1.175);
  const Eigen::Vector2d target(0.0256, 0.0);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(c, target, 1.5));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  ASSERT_EQ(tr.plant.t.back(), 1.5);
  const Eigen::Vector2d q = tr.plant.q.bottomRows(1).transpose();
  Data d(presets::dcmCdcr());
  const Eigen::VectorXd K = computePotentialForces(presets::dcmCdcr(), d, q);
  EXPECT_NEAR(K[0], 0.023 * 6.186 * (target[0] - q[0]), 1e-11);
  EXPECT_GT(target[0] - q[0], 0.9 * target[0]);  // P alone barely moves this stiff robot
}

TEST(ClosedLoop, IntegralActionRemovesTheError) {
  // K_I large enough that the integral time constant (~0.2 s) fits a short test; Table 2's
  // K_I = 3.725 gives ~20 s (docs/errata.md, 10). Routh: still stable (c k > J K_I (d/2)).
  const ControllerSpec c = pid(6.186, 400.0, 1.175);
  const Eigen::Vector2d target(0.0256, 0.02);
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(c, target, 4.0));
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  EXPECT_LT((tr.plant.q.bottomRows(1).transpose() - target).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ClosedLoop, AntiWindupHoldsTheIntegralWhileSaturated) {
  ControllerSpec c = pid(6.186, 3.725, 1.175);
  c.u_max = 0.5;  // N: far below what the set-point needs
  c.u_min = -0.5;
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(c, Eigen::Vector2d(0.2, 0.0), 1.0));
  EXPECT_TRUE(tr.saturated);
  EXPECT_EQ(tr.u.col(0).maxCoeff(), 0.5);
  for (Eigen::Index i = 0; i < tr.u.rows(); ++i)
    if (tr.u(i, 0) == 0.5) {
      EXPECT_EQ(tr.integral(i, 0), 0.0) << "sample " << i;
    }
  EXPECT_LE(tr.plant.F.col(0).maxCoeff(), 0.5);
}

TEST(ClosedLoop, ModuleTwoStaysExactlyStraightWhenOnlyModuleOneMoves) {
  const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(paperController("PID"), Eigen::Vector2d(0.0256, 0.0), 0.5));
  EXPECT_EQ(tr.plant.q.col(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(tr.plant.q.col(0).maxCoeff(), 1e-4);
}

TEST(ClosedLoop, StiffPaperGainsAgreeAcrossExplicitAndImplicitIntegrators) {
  // Table 2's OPID makes module 2's loop stiff (pole near -2.2e4 1/s, docs/errata.md, 10).
  ClosedLoopScenario s = scenario(paperController("OPID"), Eigen::Vector2d(0.0256, 0.0253), 0.5);
  s.plant.integrator.rtol = 1e-9;
  s.plant.integrator.atol = 1e-11;
  const ClosedLoopTrajectory a = simulateClosedLoop(s);
  s.plant.integrator.method = IntegrationMethod::Rosenbrock4;
  const ClosedLoopTrajectory b = simulateClosedLoop(s);
  ASSERT_EQ(a.plant.integration.status, IntegrationStatus::Ok);
  ASSERT_EQ(b.plant.integration.status, IntegrationStatus::Ok);
  EXPECT_LT((a.plant.q - b.plant.q).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(b.plant.integration.stats.steps, a.plant.integration.stats.steps);
}

TEST(ClosedLoop, FopidIntegralTermMatchesGrunwaldLetnikov) {
  // Two independent realisations of D^-lambda: the Oustaloup filter integrated with the
  // plant, and a full-memory GL sum over the recorded error.
  ClosedLoopScenario s = scenario(paperController("FOPID"), Eigen::Vector2d(0.0256, 0.0253), 0.5);
  s.plant.dt_out = 1e-4;
  s.plant.integrator.method = IntegrationMethod::Rosenbrock4;
  s.plant.integrator.rtol = 1e-9;
  s.plant.integrator.atol = 1e-11;
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << tr.plant.integration.message;
  const double lambda = 0.778;
  for (int k = 0; k < 2; ++k) {
    const GrunwaldLetnikov gl(-lambda, 1e-4, 6000);  // memory >= 5001 samples: the full GL sum
    GrunwaldLetnikovState st(gl);
    double worst = 0, scale = 0;
    for (Eigen::Index i = 0; i < tr.plant.q.rows(); ++i) {
      const double I = step(gl, st, s.setpoint[k] - tr.plant.q(i, k));
      scale = std::max(scale, std::abs(I));
      if (tr.plant.t[i] >= 0.05) worst = std::max(worst, std::abs(I - tr.integral(i, k)));
    }
    EXPECT_LT(worst, 0.01 * scale) << "module " << k + 1;
  }
}

TEST(ClosedLoop, FopidApproachesThePidAsTheOrdersApproachOne) {
  ControllerSpec near = paperController("PID");
  for (PidGains& g : near.modules) {
    g.lambda = 0.999;
    g.mu = 1.001;
  }
  ClosedLoopScenario a = scenario(paperController("PID"), Eigen::Vector2d(0.0256, 0.0253), 0.3);
  ClosedLoopScenario b = scenario(near, Eigen::Vector2d(0.0256, 0.0253), 0.3);
  for (ClosedLoopScenario* s : {&a, &b}) {
    s->plant.integrator.method = IntegrationMethod::Rosenbrock4;
    s->plant.integrator.rtol = 1e-9;
    s->plant.integrator.atol = 1e-11;
  }
  const ClosedLoopTrajectory pa = simulateClosedLoop(a), pb = simulateClosedLoop(b);
  const double range = pa.plant.q.cwiseAbs().maxCoeff();
  EXPECT_LT((pa.plant.q - pb.plant.q).cwiseAbs().maxCoeff(), 0.01 * range);
  EXPECT_GT((pa.plant.q - pb.plant.q).cwiseAbs().maxCoeff(), 0.0);  // and it is the fractional path
}

TEST(ClosedLoop, FractionalOrdersOutsideTheirRangeAreRejected) {
  ControllerSpec c = paperController("FOPID");
  c.modules[1].mu = 2.0;
  EXPECT_THROW(simulateClosedLoop(scenario(c, Eigen::Vector2d(0.0256, 0.0), 0.1)), std::invalid_argument);
}

TEST(ClosedLoop, SeriesHasSetpointAndOutputColumns) {
  const ClosedLoopScenario s = scenario(paperController("PID"), Eigen::Vector2d(0.0256, 0.0), 0.01);
  const Table t = closedLoopSeries(s, simulateClosedLoop(s));
  EXPECT_GE(t.column("theta1_d"), 0);
  EXPECT_GE(t.column("u2"), 0);
  EXPECT_EQ(t.values(3, t.column("theta1_d")), 0.0256);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

TEST(SampledLoop, ApproachesTheContinuousLoopAsTheSamplePeriodShrinks) {
  ControllerSpec c = paperController("PID");
  c.feedforward = true;
  const ClosedLoopScenario cont = scenario(c, Eigen::Vector2d(0.0256, 0.0), 0.3);
  const ClosedLoopTrajectory ref = simulateClosedLoop(cont);
  double previous = INFINITY;
  for (double Ts : {1e-3, 1e-4, 1e-5}) {
    ClosedLoopScenario s = cont;
    s.controller.sample_time = Ts;
    const ClosedLoopTrajectory tr = simulateClosedLoop(s);
    ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << Ts;
    ASSERT_EQ(tr.plant.t.size(), ref.plant.t.size());
    const double err = (tr.plant.q - ref.plant.q).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 0.5 * previous) << Ts;  // first order in Ts
    previous = err;
  }
  EXPECT_LT(previous, 1e-3 * 0.0256);
}

TEST(SampledLoop, OutputIsHeldBetweenSamples) {
  ClosedLoopScenario s = scenario(paperController("PID"), Eigen::Vector2d(0.0256, 0.0), 0.02);
  s.controller.sample_time = 1e-3;
  s.plant.dt_out = 1e-4;
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  ASSERT_EQ(tr.plant.t.size(), 201u);
  int changes = 0;
  for (Eigen::Index i = 1; i < tr.u.rows(); ++i)
    if (tr.u(i, 0) != tr.u(i - 1, 0)) {
      ++changes;
      // The recorded output is the value held over the interval ending at the sample, so it
      // changes just after a sample instant.
      EXPECT_NEAR(std::fmod(tr.plant.t[i] - 1e-4 + 1e-12, 1e-3), 0.0, 1e-9) << tr.plant.t[i];
    }
  EXPECT_GE(changes, 15);
}

TEST(SampledLoop, UnstableSampledLoopEndsAsDivergedWithFiniteSamples) {
  // Table 2's gains make module 2's loop too fast for 1 ms sampling (docs/errata.md, 10).
  ClosedLoopScenario s = scenario(paperController("OPID"), Eigen::Vector2d(0.0, 0.0253), 2.0);
  s.controller.sample_time = 1e-3;
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  EXPECT_EQ(tr.plant.integration.status, IntegrationStatus::Diverged);
  EXPECT_LT(tr.plant.integration.end_time, 0.1);
  EXPECT_NE(tr.plant.integration.message.find("unstable"), std::string::npos);
  EXPECT_TRUE(tr.plant.q.allFinite() && tr.plant.F.allFinite());
  EXPECT_EQ(static_cast<std::size_t>(tr.plant.q.rows()), tr.plant.t.size());
}

TEST(SampledLoop, SampledGrunwaldLetnikovFopidAgreesWithTheContinuousOustaloupOne) {
  // Two independent fractional implementations of the same closed loop: GL sums at 0.1 ms
  // (full memory over the run) and Oustaloup filters integrated with the plant.
  ClosedLoopScenario c = scenario(paperController("FOPID"), Eigen::Vector2d(0.0256, 0.0253), 1.0);
  c.controller.feedforward = true;
  c.plant.integrator.method = IntegrationMethod::Rosenbrock4;
  c.plant.integrator.rtol = 1e-8;
  c.plant.integrator.atol = 1e-10;
  ClosedLoopScenario s = c;
  s.plant.integrator = IntegratorOptions{};
  s.controller.sample_time = 1e-4;
  const ClosedLoopTrajectory a = simulateClosedLoop(c), b = simulateClosedLoop(s);
  ASSERT_EQ(a.plant.integration.status, IntegrationStatus::Ok);
  ASSERT_EQ(b.plant.integration.status, IntegrationStatus::Ok);
  EXPECT_LT((a.plant.q - b.plant.q).cwiseAbs().maxCoeff(), 0.05 * 0.0256);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

TEST(ClosedLoop, DerivativeFilterVanishesAsItsTimeConstantShrinks) {
  for (double Ts : {0.0, 1e-4}) {
    ControllerSpec c = paperController("PID");
    c.feedforward = true;
    c.sample_time = Ts;
    const ClosedLoopTrajectory ref = simulateClosedLoop(scenario(c, Eigen::Vector2d(0.0256, 0.0253), 0.2));
    double previous = INFINITY;
    for (double tf : {1e-2, 1e-3, 1e-4}) {
      ControllerSpec f = c;
      f.derivative_filter = tf;
      const ClosedLoopTrajectory tr = simulateClosedLoop(scenario(f, Eigen::Vector2d(0.0256, 0.0253), 0.2));
      ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << Ts << " " << tf;
      const double d = (tr.plant.q - ref.plant.q).cwiseAbs().maxCoeff();
      EXPECT_GT(d, 0.0);
      EXPECT_LT(d, previous) << "Ts " << Ts << " tf " << tf;
      previous = d;
    }
  }
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

TEST(SampledLoop, OustaloupAndGrunwaldLetnikovRealisationsAgree) {
  ClosedLoopScenario s = scenario(paperController("FOPID"), Eigen::Vector2d(0.0256, 0.0253), 1.0);
  s.controller.feedforward = true;
  s.controller.sample_time = 1e-4;
  const ClosedLoopTrajectory gl = simulateClosedLoop(s);
  s.controller.sampled_oustaloup = true;
  const ClosedLoopTrajectory ou = simulateClosedLoop(s);
  ASSERT_EQ(ou.plant.integration.status, IntegrationStatus::Ok);
  // Two different approximations of the same operators: GL sums over the whole run, and
  // Oustaloup filters whose band is capped at 1/Ts = 1e4 rad/s (accurate to about two decades
  // below). Measured: 5.4 % of the step on module 1, 3.7 % on module 2; a wrong realisation
  // (e.g. the uncapped band) destabilises the loop instead.
  const double d = (gl.plant.q - ou.plant.q).cwiseAbs().maxCoeff();
  EXPECT_LT(d, 0.1 * 0.0256);
  EXPECT_GT(d, 0.0);  // two different realisations
}

// The continuous loop's Jacobian (the law's exact derivatives, central differences of the
// plant only) against central differences of the whole right-hand side, for every law
// structure: integer, fractional integral (lambda < 1 and > 1), fractional derivative
// (mu < 1 and > 1), derivative filter, feedforward, output limits (clipped rows are zero).
TEST(ClosedLoop, JacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  struct Case {
    const char* name;
    std::vector<PidGains> gains;
    double tf = 0, u_max = std::numeric_limits<double>::infinity();
    bool ff = false;
  };
  const std::vector<Case> cases = {
      {"PID", {{6, 4, 1.2, 1, 1}, {3, 2, 0.5, 1, 1}}},
      {"FOPID paper", {{2.1635, 11.2252, 5.232, 0.778, 0.712}, {2.1635, 11.2252, 5.232, 0.778, 0.712}}},
      {"lambda>1, mu>1", {{5, 3, 1, 1.3, 1.4}, {4, 2, 0.7, 1.6, 1.2}}, 0.0, 1e9, true},
      {"filtered D", {{5, 3, 1, 0.8, 1}, {4, 2, 0.7, 1, 1.3}}, 2e-3},
      {"clipped", {{50, 30, 1, 1, 1}, {4, 2, 0.7, 0.9, 1}}, 0.0, 0.3},
  };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const Case& c : cases) {
    ControllerSpec spec;
    spec.modules = c.gains;
    spec.derivative_filter = c.tf;
    spec.u_max = c.u_max;
    spec.feedforward = c.ff;
    const ClosedLoopScenario sc = scenario(spec, Eigen::Vector2d(0.03, -0.02), 1.0);
    Eigen::VectorXd x;
    OdeSystem sys = closedLoopOde(sc, x);
    for (int trial = 0; trial < 3; ++trial) {
      for (int i = 0; i < x.size(); ++i) x[i] = (i < 2 ? 0.3 : i < 4 ? 2.0 : 0.01) * U(rng);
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
      for (int i = 0; i < x.size(); ++i) {  // row by row: the filter rows reach 1e6 1/s, the plant rows do not
        const double scale = std::max(1.0, Jfd.row(i).cwiseAbs().maxCoeff());
        EXPECT_LT((J.row(i) - Jfd.row(i)).cwiseAbs().maxCoeff(), 1e-6 * scale) << c.name << ", trial " << trial << ", row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace cdcr
