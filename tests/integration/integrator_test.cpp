// The integrators on problems with known solutions: accuracy, convergence order, stiff
// stability, restarts at discontinuities, and divergence ending as a status.
#include "cdcr/integration/integrator.hpp"

#include "cdcr/errors.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

namespace cdcr {
namespace {

// x'' = -w^2 x, x(0) = 1, x'(0) = 0: x = cos(w t).
OdeSystem oscillator(double w) {
  OdeSystem s;
  s.dim = 2;
  s.rhs = [w](double, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = x[1];
    dx[1] = -w * w * x[0];
  };
  return s;
}

std::vector<double> grid(double t1, double dt) {
  std::vector<double> t;
  for (int i = 0; i * dt <= t1 + 1e-12; ++i) t.push_back(i * dt);
  return t;
}

double maxErrorOscillator(const IntegratorOptions& opt, IntegrationResult* out = nullptr) {
  const double w = 2 * M_PI * 10;
  double err = 0;
  const auto res =
      integrate(oscillator(w), Eigen::Vector2d(1, 0), grid(1.0, 1e-3), opt,
                [&](std::size_t, double t, const Eigen::VectorXd& x) { err = std::max(err, std::abs(x[0] - std::cos(w * t))); });
  if (out) *out = res;
  EXPECT_EQ(res.status, IntegrationStatus::Ok);
  EXPECT_EQ(res.outputs, 1001u);
  return err;
}

TEST(Integrator, AdaptiveMethodsMeetTheirTolerance) {
  for (IntegrationMethod m : {IntegrationMethod::Dopri5, IntegrationMethod::BulirschStoer, IntegrationMethod::Rosenbrock4}) {
    IntegratorOptions opt;
    opt.method = m;
    opt.rtol = 1e-10;
    opt.atol = 1e-12;
    const double err = maxErrorOscillator(opt);
    EXPECT_LT(err, m == IntegrationMethod::Rosenbrock4 ? 1e-6 : 1e-8) << toString(m);
    // ... and tightening the tolerance reduces the error.
    opt.rtol = 1e-12;
    opt.atol = 1e-14;
    EXPECT_LT(maxErrorOscillator(opt), err) << toString(m);
  }
}

TEST(Integrator, Rk4IsFourthOrder) {
  IntegratorOptions opt;
  opt.method = IntegrationMethod::Rk4;
  opt.step = 1e-3;
  const double e1 = maxErrorOscillator(opt);
  opt.step = 5e-4;
  const double e2 = maxErrorOscillator(opt);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.2);
}

TEST(Integrator, ReportsStatistics) {
  IntegratorOptions opt;
  IntegrationResult res;
  maxErrorOscillator(opt, &res);
  EXPECT_GT(res.stats.steps, 10);
  EXPECT_GT(res.stats.rhs_evaluations, 5 * res.stats.steps);
  EXPECT_GT(res.stats.wall_time, 0.0);
}

TEST(Integrator, RosenbrockIsStableOnAStiffSystem) {
  // x1' = -1e4 (x1 - x2), x2' = -x2, x(0) = (1, 1): eigenvalues -1e4 and -1.
  // x2 = e^-t, x1 = a e^-t + (1 - a) e^-1e4 t with a = 1e4 / (1e4 - 1). An explicit method
  // needs h < 2.8e-4 for stability (over 7000 steps on [0, 2]); Rosenbrock takes few.
  OdeSystem s;
  s.dim = 2;
  s.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = -1e4 * (x[0] - x[1]);
    dx[1] = -x[1];
  };
  const double a = 1e4 / (1e4 - 1);
  for (bool analytic : {false, true}) {
    if (analytic) s.jacobian = [](double, OdeSystem::Vec, Eigen::Ref<Eigen::MatrixXd> J) { J << -1e4, 1e4, 0, -1; };
    IntegratorOptions opt;
    opt.method = IntegrationMethod::Rosenbrock4;
    opt.rtol = 1e-8;
    opt.atol = 1e-10;
    double err = 0;
    const auto res = integrate(s, Eigen::Vector2d(1, 1), grid(2.0, 0.01), opt, [&](std::size_t, double t, const Eigen::VectorXd& x) {
      err = std::max(err, std::abs(x[0] - (a * std::exp(-t) + (1 - a) * std::exp(-1e4 * t))));
      err = std::max(err, std::abs(x[1] - std::exp(-t)));
    });
    EXPECT_EQ(res.status, IntegrationStatus::Ok);
    EXPECT_LT(err, 1e-7);
    EXPECT_LT(res.stats.steps, 300);
    EXPECT_GT(res.stats.jacobian_evaluations, 0);
  }
}

TEST(Integrator, RestartsAtBreakpoints) {
  // x' = u(t), u = 0 before 0.5037 and 1 after: x = max(0, t - 0.5037), exactly piecewise linear.
  const double tb = 0.5037;
  OdeSystem s;
  s.dim = 1;
  s.rhs = [tb](double t, OdeSystem::Vec, OdeSystem::VecOut dx) { dx[0] = t < tb ? 0.0 : 1.0; };
  for (IntegrationMethod m :
       {IntegrationMethod::Dopri5, IntegrationMethod::Rk4, IntegrationMethod::BulirschStoer, IntegrationMethod::GeneralizedAlpha}) {
    IntegratorOptions opt;
    opt.method = m;
    double err = 0;
    integrate(s, Eigen::VectorXd::Zero(1), grid(1.0, 0.01), opt,
              [&](std::size_t, double t, const Eigen::VectorXd& x) { err = std::max(err, std::abs(x[0] - std::max(0.0, t - tb))); }, {tb});
    EXPECT_LT(err, 1e-10) << toString(m);  // rounding of ~1e5 steps; stepping across the jump costs O(h)
  }
  // Without the restart a fixed-step method smears the jump.
  IntegratorOptions rk4;
  rk4.method = IntegrationMethod::Rk4;
  rk4.step = 1e-3;
  double err = 0;
  integrate(s, Eigen::VectorXd::Zero(1), grid(1.0, 0.01), rk4,
            [&](std::size_t, double t, const Eigen::VectorXd& x) { err = std::max(err, std::abs(x[0] - std::max(0.0, t - tb))); });
  EXPECT_GT(err, 1e-5);
}

TEST(Integrator, BlowUpEndsAsDivergedWithoutNonFiniteOutput) {
  // x' = x^2, x(0) = 1: x = 1/(1 - t) blows up at t = 1.
  OdeSystem s;
  s.dim = 1;
  s.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = x[0] * x[0]; };
  for (IntegrationMethod m : {IntegrationMethod::Dopri5, IntegrationMethod::Rk4, IntegrationMethod::Rosenbrock4}) {
    IntegratorOptions opt;
    opt.method = m;
    opt.step = 1e-3;
    bool finite = true;
    const auto res = integrate(s, Eigen::VectorXd::Ones(1), grid(2.0, 0.01), opt,
                               [&](std::size_t, double, const Eigen::VectorXd& x) { finite = finite && x.allFinite(); });
    EXPECT_EQ(res.status, IntegrationStatus::Diverged) << toString(m);
    EXPECT_TRUE(finite);
    EXPECT_LE(res.end_time, 1.01);  // a fixed step may step a little past the pole before overflowing
    EXPECT_GT(res.end_time, 0.9);
    EXPECT_FALSE(res.message.empty());
  }
}

TEST(Integrator, StepLimitEndsTheRun) {
  IntegratorOptions opt;
  opt.max_steps = 10;
  const auto res =
      integrate(oscillator(60.0), Eigen::Vector2d(1, 0), grid(1.0, 0.1), opt, [](std::size_t, double, const Eigen::VectorXd&) {});
  EXPECT_EQ(res.status, IntegrationStatus::Diverged);
  EXPECT_NE(res.message.find("step limit"), std::string::npos);
}

TEST(Integrator, BadOptionsNameTheField) {
  IntegratorOptions opt;
  opt.rtol = -1;
  try {
    opt.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "rtol: must be a finite number > 0, got -1");
  }
  // A step budget must allow a step.
  for (long steps : {0L, -1L}) {
    IntegratorOptions o;
    o.max_steps = steps;
    try {
      o.validate();
      ADD_FAILURE() << "max_steps " << steps << " accepted";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.key(), "max_steps");
      EXPECT_EQ(std::string(e.what()), fmt::format("max_steps: must be >= 1, got {}", steps));
    }
  }
  IntegratorOptions one;
  one.max_steps = 1;
  EXPECT_NO_THROW(one.validate());
  EXPECT_THROW(parseIntegrationMethod("euler"), std::invalid_argument);
  EXPECT_EQ(parseIntegrationMethod("rosenbrock4"), IntegrationMethod::Rosenbrock4);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

// The system's own validity check ends a run as diverged at the first accepted step past
// the limit, with the system's message, for every method.
TEST(Integrator, SystemCheckEndsTheRun) {
  OdeSystem s;
  s.dim = 1;
  s.rhs = [](double, OdeSystem::Vec x, OdeSystem::VecOut dx) { dx[0] = x[0]; };  // x = e^t
  s.check = [](double t, OdeSystem::Vec x) { return x[0] > 2.0 ? "x > 2 at t = " + std::to_string(t) : std::string(); };
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) times.push_back(0.01 * i);
  for (IntegrationMethod m :
       {IntegrationMethod::Dopri5, IntegrationMethod::Rk4, IntegrationMethod::BulirschStoer, IntegrationMethod::Rosenbrock4}) {
    IntegratorOptions o;
    o.method = m;
    o.step = 1e-3;
    std::size_t seen = 0;
    const IntegrationResult r =
        integrate(s, Eigen::VectorXd::Ones(1), times, o, [&](std::size_t i, double, const Eigen::VectorXd&) { seen = i; });
    EXPECT_EQ(r.status, IntegrationStatus::Diverged) << toString(m);
    EXPECT_EQ(r.message.rfind("x > 2", 0), 0u) << r.message;
    EXPECT_GT(r.end_time, std::log(2.0) - 1e-12) << toString(m);
    // Checked after accepted steps: Bulirsch-Stoer's long steps notice later.
    EXPECT_LT(r.end_time, std::log(2.0) + (m == IntegrationMethod::BulirschStoer ? 1.0 : 0.05)) << toString(m);
    EXPECT_LE(times[seen], r.end_time);  // nothing delivered past the failure
  }
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

// Time-dependent forcing exercises the Rosenbrock stages' df/dt terms (autonomous problems
// never do): a damped oscillator driven by sin 30t + t^2, against a tight dopri5 reference.
// With Boost 1.74's RODAS coefficient d4 (wrong sign) Rosenbrock took 388 steps and missed
// by 1.7e-6; the corrected coefficient takes ~64 and meets the tolerance.
TEST(Integrator, RosenbrockIsAccurateWithTimeDependentForcing) {
  OdeSystem s;
  s.dim = 2;
  s.rhs = [](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = x[1];
    dx[1] = -100 * x[0] - 2 * x[1] + std::sin(30 * t) + t * t;
  };
  const std::vector<double> times = {0.0, 0.1, 0.2};
  auto run = [&](IntegrationMethod m, double rtol, double atol, Eigen::VectorXd& end) {
    IntegratorOptions o;
    o.method = m;
    o.rtol = rtol;
    o.atol = atol;
    return integrate(s, Eigen::VectorXd::Zero(2), times, o, [&](std::size_t i, double, const Eigen::VectorXd& x) {
      if (i == 2) end = x;
    });
  };
  Eigen::VectorXd ref, got;
  run(IntegrationMethod::Dopri5, 1e-13, 1e-15, ref);
  const IntegrationResult r = run(IntegrationMethod::Rosenbrock4, 1e-6, 1e-8, got);
  EXPECT_LT(std::abs(got[0] - ref[0]), 1e-8);
  EXPECT_LT(std::abs(got[1] - ref[1]), 1e-6);
  EXPECT_LT(r.stats.steps, 120);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

// One Integrator over many short runs (as the sampled closed loop uses it) gives exactly the
// numbers of a fresh integrate() per run, for every method: its stepper's memory (step size,
// error history, order) does not leak from one run into the next. A stiff, driven system so
// that the step-size controllers have a history to forget; runs from different states, with
// a breakpoint inside some of them.
TEST(Integrator, ReusedIntegratorEqualsAFreshOneForEveryRun) {
  OdeSystem s;
  s.dim = 2;
  s.rhs = [](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = x[1];
    dx[1] = -400 * x[0] - 30 * x[1] + std::sin(50 * t) + (t > 0.31 ? 1.0 : 0.0);
  };
  for (IntegrationMethod m :
       {IntegrationMethod::Dopri5, IntegrationMethod::Rk4, IntegrationMethod::BulirschStoer, IntegrationMethod::Rosenbrock4}) {
    IntegratorOptions o;
    o.method = m;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.step = 1e-3;
    Integrator reused(s, o);
    Eigen::VectorXd x = Eigen::Vector2d(0.3, -1.0);
    for (int run = 0; run < 6; ++run) {
      const double t0 = 0.1 * run, t1 = t0 + 0.1;
      const std::vector<double> times = {t0, t0 + 0.037, t1};
      const std::vector<double> breaks = run % 2 ? std::vector<double>{t0 + 0.05} : std::vector<double>{};
      std::vector<Eigen::VectorXd> a, b;
      const IntegrationResult ra = reused.run(
          x, times, [&](std::size_t, double, const Eigen::VectorXd& v) { a.push_back(v); }, breaks);
      const IntegrationResult rb = integrate(
          s, x, times, o, [&](std::size_t, double, const Eigen::VectorXd& v) { b.push_back(v); }, breaks);
      ASSERT_EQ(ra.status, IntegrationStatus::Ok) << toString(m);
      ASSERT_EQ(a.size(), 3u);
      ASSERT_EQ(b.size(), 3u);
      for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]) << toString(m) << " run " << run << " output " << i;
      EXPECT_EQ(ra.stats.steps, rb.stats.steps) << toString(m);
      EXPECT_EQ(ra.stats.rhs_evaluations, rb.stats.rhs_evaluations) << toString(m);
      EXPECT_EQ(ra.stats.jacobian_evaluations, rb.stats.jacobian_evaluations) << toString(m);
      x = a.back() + Eigen::Vector2d(0.05, 0.0);  // a jump in the state, as a new sample's
    }
  }
}

// generalized_alpha keeps its Newton iteration matrix from run to run: the same steps, and
// states equal to the iteration's tolerance, with fewer Jacobians than fresh integrators.
TEST(Integrator, ReusedGeneralizedAlphaAgreesWithAFreshOneToItsTolerance) {
  OdeSystem s;
  s.dim = 2;
  s.rhs = [](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = x[1];
    dx[1] = -400 * x[0] - 30 * x[1] + std::sin(50 * t) + (t > 0.31 ? 1.0 : 0.0);
  };
  IntegratorOptions o;
  o.method = IntegrationMethod::GeneralizedAlpha;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.step = 1e-3;
  Integrator reused(s, o);
  Eigen::VectorXd x = Eigen::Vector2d(0.3, -1.0);
  long jac_reused = 0, jac_fresh = 0;
  for (int run = 0; run < 6; ++run) {
    const double t0 = 0.1 * run, t1 = t0 + 0.1;
    const std::vector<double> times = {t0, t0 + 0.037, t1};
    std::vector<Eigen::VectorXd> a, b;
    const IntegrationResult ra = reused.run(x, times, [&](std::size_t, double, const Eigen::VectorXd& v) { a.push_back(v); });
    const IntegrationResult rb = integrate(s, x, times, o, [&](std::size_t, double, const Eigen::VectorXd& v) { b.push_back(v); });
    ASSERT_EQ(ra.status, IntegrationStatus::Ok);
    ASSERT_EQ(a.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT((a[i] - b[i]).cwiseAbs().maxCoeff(), 1e-9) << "run " << run << " output " << i;
    EXPECT_EQ(ra.stats.steps, rb.stats.steps);
    jac_reused += ra.stats.jacobian_evaluations;
    jac_fresh += rb.stats.jacobian_evaluations;
    x = a.back() + Eigen::Vector2d(0.05, 0.0);
  }
  EXPECT_EQ(jac_reused, 1);
  EXPECT_EQ(jac_fresh, 6);
}

}  // namespace
}  // namespace cdcr
