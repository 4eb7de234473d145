// Every documented way a run ends as Diverged, each crossed on its own by a state that
// stays clear of the others: the state-size bound (|x| >= 1e100, finite), step-size
// underflow (a finite, small state whose derivative blows up), the step limit (a benign
// problem), and the model's range (a closed loop that grows slowly). Each bound is also
// approached from the safe side, so that a bound moved either way is noticed.
#include "cdcr/integration/integrator.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "cdcr/model/presets.hpp"
#include "cdcr/simulation/closed_loop.hpp"

namespace cdcr {
namespace {

const IntegrationMethod kAll[] = {IntegrationMethod::Dopri5, IntegrationMethod::Rk4, IntegrationMethod::BulirschStoer,
                                  IntegrationMethod::Rosenbrock4};
const IntegrationMethod kAdaptive[] = {IntegrationMethod::Dopri5, IntegrationMethod::BulirschStoer, IntegrationMethod::Rosenbrock4};

std::vector<double> grid(double t1, int intervals) {
  std::vector<double> t;
  for (int i = 0; i <= intervals; ++i) t.push_back(t1 * i / intervals);
  return t;
}

struct Outcome {
  IntegrationResult result;
  double last_output = 0;  // the last delivered state's first component
  bool finite = true;
};

Outcome run(const OdeSystem& s, const Eigen::VectorXd& x0, const std::vector<double>& times, const IntegratorOptions& o) {
  Outcome r;
  r.result = integrate(s, x0, times, o, [&](std::size_t, double, const Eigen::VectorXd& x) {
    r.finite = r.finite && x.allFinite();
    r.last_output = x[0];
  });
  return r;
}

// x' = k x, x(0) = 1: x = e^(k t) passes 1e100 at t* = 100 ln 10 / k and stays finite
// (below 1e109 at t = 1 for k = 250): only the size bound can end the run.
OdeSystem exponential(double k) {
  OdeSystem s;
  s.dim = 1;
  s.rhs = [k](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = k * x[0]; };
  return s;
}

TEST(DivergenceBounds, StateSizeBoundEndsARunThatStaysFinite) {
  const double k = 250, t_star = 100 * std::log(10.0) / k;  // 0.921 s
  for (IntegrationMethod m : kAll) {
    IntegratorOptions o;
    o.method = m;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.step = 1e-4;
    const Outcome r = run(exponential(k), Eigen::VectorXd::Ones(1), grid(1.0, 1000), o);
    EXPECT_EQ(r.result.status, IntegrationStatus::Diverged) << toString(m);
    EXPECT_NE(r.result.message.find("non-finite"), std::string::npos) << r.result.message;
    EXPECT_GT(r.result.end_time, t_star) << toString(m);
    // The first accepted step past 1e100: Bulirsch-Stoer takes long steps.
    EXPECT_LT(r.result.end_time, t_star + (m == IntegrationMethod::BulirschStoer ? 0.05 : 0.002)) << toString(m);
    EXPECT_TRUE(r.finite);
    EXPECT_LT(r.last_output, 1e100);
  }
}

TEST(DivergenceBounds, StatesJustBelowTheSizeBoundRunToTheEnd) {
  // The same growth stopped at t = 0.9 s: x(0.9) = e^225 = 5.2e97.
  for (IntegrationMethod m : kAll) {
    IntegratorOptions o;
    o.method = m;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.step = 1e-4;
    const Outcome r = run(exponential(250), Eigen::VectorXd::Ones(1), grid(0.9, 900), o);
    EXPECT_EQ(r.result.status, IntegrationStatus::Ok) << toString(m) << ": " << r.result.message;
    EXPECT_NEAR(std::log(r.last_output), 225.0, 1e-4) << toString(m);
  }
}

TEST(DivergenceBounds, InitialStateAtTheSizeBoundIsDiverged) {
  OdeSystem still;
  still.dim = 2;
  still.rhs = [](double, OdeSystem::Vec, OdeSystem::VecOut dx) { dx.setZero(); };
  for (IntegrationMethod m : kAll) {
    IntegratorOptions o;
    o.method = m;
    const Outcome below = run(still, Eigen::Vector2d(0.0, 9.9e99), grid(0.1, 10), o);
    EXPECT_EQ(below.result.status, IntegrationStatus::Ok) << toString(m);
    EXPECT_EQ(below.result.outputs, 11u);
    for (double big : {1e100, -1e100, double(INFINITY), double(NAN)}) {
      const Outcome at = run(still, Eigen::Vector2d(0.0, big), grid(0.1, 10), o);
      EXPECT_EQ(at.result.status, IntegrationStatus::Diverged) << toString(m) << " " << big;
      EXPECT_NE(at.result.message.find("initial state"), std::string::npos) << at.result.message;
      EXPECT_EQ(at.result.end_time, 0.0);
      EXPECT_EQ(at.result.outputs, 1u);  // x0 itself, as given
    }
  }
}

// x' = -1/(2x), x(0) = 1: x = sqrt(1 - t) stays in [0, 1] while x' -> -inf at t = 1. The
// adaptive steps shrink towards the singularity until they fall below 1e-14 (t ~ 1).
TEST(DivergenceBounds, StepSizeUnderflowEndsARunWhoseStateStaysSmall) {
  OdeSystem s;
  s.dim = 1;
  s.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = -0.5 / x[0]; };
  for (IntegrationMethod m : kAdaptive) {
    IntegratorOptions o;
    o.method = m;
    const Outcome r = run(s, Eigen::VectorXd::Ones(1), grid(1.5, 150), o);
    EXPECT_EQ(r.result.status, IntegrationStatus::Diverged) << toString(m);
    EXPECT_NE(r.result.message.find("step size underflow"), std::string::npos) << toString(m) << ": " << r.result.message;
    EXPECT_NEAR(r.result.end_time, 1.0, 1e-6) << toString(m);
    EXPECT_TRUE(r.finite);
    EXPECT_LT(std::abs(r.last_output), 1.0);
    EXPECT_LT(r.result.stats.steps, o.max_steps);
    // Everything up to the singularity is delivered (t = 1 itself only if a step passed it).
    EXPECT_GE(r.result.outputs, 100u) << toString(m);
    EXPECT_LE(r.result.outputs, 101u) << toString(m);
  }
}

// The same singularity at t = 1e-6, where steps far below 1e-14 s are still representable
// (the spacing of doubles there is 2e-22 s): the run ends at the first accepted step shorter
// than the bound, not at the limit of floating point.
TEST(DivergenceBounds, StepSizeUnderflowIsTheDocumentedBoundNotTheRoundOff) {
  OdeSystem s;
  s.dim = 1;
  s.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = -0.5e6 / x[0]; };  // x = sqrt(1 - t / 1e-6)
  for (IntegrationMethod m : kAdaptive) {
    IntegratorOptions o;
    o.method = m;
    o.step = 1e-9;
    const Outcome r = run(s, Eigen::VectorXd::Ones(1), grid(1.5e-6, 150), o);
    const std::string& msg = r.result.message;
    const auto open = msg.find("step size underflow (");
    ASSERT_NE(open, std::string::npos) << toString(m) << ": " << msg;
    const double taken = std::stod(msg.substr(open + 21));
    EXPECT_LT(taken, 1e-14) << toString(m) << ": " << msg;
    EXPECT_GT(taken, 1e-16) << toString(m) << ": " << msg;  // adaptive steps shrink by at most a factor 5 at a time
    EXPECT_NEAR(r.result.end_time, 1e-6, 1e-12) << toString(m);
  }
}

TEST(DivergenceBounds, StepLimitIsExact) {
  // x' = -x over 1 s: a benign problem whose run needs S steps; S allowed is enough,
  // S - 1 is not (and the run stops at the step after the limit, not before).
  OdeSystem decay;
  decay.dim = 1;
  decay.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = -x[0]; };
  for (IntegrationMethod m : kAll) {
    IntegratorOptions o;
    o.method = m;
    o.step = 1e-3;
    o.rtol = 1e-10;
    const Outcome unlimited = run(decay, Eigen::VectorXd::Ones(1), grid(1.0, 10), o);
    ASSERT_EQ(unlimited.result.status, IntegrationStatus::Ok);
    const long S = unlimited.result.stats.steps;
    ASSERT_GT(S, 3) << toString(m);
    if (m == IntegrationMethod::Rk4) {
      EXPECT_EQ(S, 1000);
    }  // 1 ms divides every 0.1 s interval
    o.max_steps = S;
    const Outcome enough = run(decay, Eigen::VectorXd::Ones(1), grid(1.0, 10), o);
    EXPECT_EQ(enough.result.status, IntegrationStatus::Ok) << toString(m) << ": " << enough.result.message;
    EXPECT_EQ(enough.last_output, unlimited.last_output);
    o.max_steps = S - 1;
    const Outcome short_ = run(decay, Eigen::VectorXd::Ones(1), grid(1.0, 10), o);
    EXPECT_EQ(short_.result.status, IntegrationStatus::Diverged) << toString(m);
    EXPECT_NE(short_.result.message.find(fmt::format("step limit of {} steps", S - 1)), std::string::npos) << short_.result.message;
    EXPECT_EQ(short_.result.stats.steps, S);
    EXPECT_TRUE(short_.finite);
    // The step past the limit is the one that would reach the end: the last output is not delivered.
    EXPECT_EQ(short_.result.end_time, 1.0);
    EXPECT_EQ(short_.result.outputs, 10u);
  }
}

// The closed loop's model range |theta_k| < 2 l_k / d_k (3.913 rad for the paper's
// modules), on each module separately and on both sides of zero.
ClosedLoopScenario holding(const Eigen::Vector2d& q0) {
  ClosedLoopScenario s;
  s.plant.robot = presets::dcmCdcr();
  s.plant.q0 = q0;
  s.plant.qd0 = Eigen::Vector2d::Zero();
  s.plant.inputs.ncables = 4;
  s.plant.duration = 0.1;
  s.controller = paperController("PID");
  s.setpoint = Eigen::Vector2d::Zero();
  return s;
}

TEST(DivergenceBounds, ModelRangeIsChecked) {
  const double range = 2 * 0.090 / 0.046;
  Eigen::VectorXd x0;
  const OdeSystem sys = closedLoopOde(holding(Eigen::Vector2d::Zero()), x0);
  ASSERT_TRUE(sys.check);
  for (int k = 0; k < 2; ++k)
    for (double sign : {1.0, -1.0}) {
      Eigen::VectorXd x = x0;
      x[k] = sign * range * (1 - 1e-9);
      EXPECT_EQ(sys.check(0.5, x), "") << k << " " << sign;
      x[k] = sign * range * (1 + 1e-9);
      const std::string why = sys.check(0.5, x);
      EXPECT_NE(why.find(fmt::format("theta{} = ", k + 1)), std::string::npos) << why;
      EXPECT_NE(why.find("left the model's range"), std::string::npos) << why;
      EXPECT_NE(why.find("t = 0.5 s"), std::string::npos) << why;
    }
}

// An unstable continuous loop (K_D = 0, no damping, K_I > 0: Routh fails) whose angles
// oscillate and grow without any number becoming large: the range check ends it.
TEST(DivergenceBounds, GrowingContinuousLoopEndsAtTheModelRange) {
  for (int k = 0; k < 2; ++k) {
    ClosedLoopScenario s = holding(Eigen::Vector2d::Zero());
    s.controller.modules.assign(2, PidGains{20.0, 400.0, 0.0, 1.0, 1.0});
    s.setpoint[k] = 0.01;
    s.plant.duration = 5.0;
    const ClosedLoopTrajectory tr = simulateClosedLoop(s);
    const IntegrationResult& r = tr.plant.integration;
    EXPECT_EQ(r.status, IntegrationStatus::Diverged) << k;
    EXPECT_NE(r.message.find(fmt::format("theta{} = ", k + 1)), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("left the model's range"), std::string::npos) << r.message;
    EXPECT_LT(r.end_time, 5.0);
    EXPECT_TRUE(tr.plant.q.allFinite() && tr.u.allFinite() && tr.plant.F.allFinite());
    EXPECT_LT(tr.plant.q.cwiseAbs().maxCoeff(), 2 * 0.090 / 0.046);  // the samples delivered are in range
    EXPECT_GT(tr.plant.q.col(k).cwiseAbs().maxCoeff(), 1.0);         // and grew far beyond the set-point
  }
}

}  // namespace
}  // namespace cdcr
