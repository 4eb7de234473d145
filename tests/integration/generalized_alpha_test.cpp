// The generalized-alpha integrator: second order on a resolved oscillator, no numerical
// damping at rho_inf = 1 (the trapezoidal rule keeps a linear oscillator's energy at any step),
// an unresolved mode removed at the rate rho_inf per step (in two steps at rho_inf = 0), the
// output grid hit exactly, and its options checked.
#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/integration/integrator.hpp"

namespace cdcr {
namespace generalized_alpha_test {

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

IntegratorOptions alpha(double step, double rho) {
  IntegratorOptions o;
  o.method = IntegrationMethod::GeneralizedAlpha;
  o.step = step;
  o.rho_inf = rho;
  o.rtol = 1e-13;
  o.atol = 1e-15;
  return o;
}

// The state at the grid points of [0, t1] spaced dt.
std::vector<Eigen::VectorXd> run(const OdeSystem& s, const Eigen::VectorXd& x0, double t1, double dt, const IntegratorOptions& o,
                                 IntegrationResult* res = nullptr) {
  std::vector<double> t;
  for (int i = 0; i * dt <= t1 + 1e-12; ++i) t.push_back(i * dt);
  std::vector<Eigen::VectorXd> out;
  const IntegrationResult r = integrate(s, x0, t, o, [&](std::size_t i, double ti, const Eigen::VectorXd& x) {
    EXPECT_EQ(ti, t[i]);
    out.push_back(x);
  });
  EXPECT_EQ(r.status, IntegrationStatus::Ok) << r.message;
  if (res) *res = r;
  return out;
}

TEST(GeneralizedAlpha, IsSecondOrderOnAResolvedOscillator) {
  const double w = 2 * M_PI * 5;
  for (double rho : {0.0, 0.5, 0.9, 1.0}) {
    std::vector<double> err;
    for (double h : {2e-3, 1e-3, 5e-4}) {
      const auto xs = run(oscillator(w), Eigen::Vector2d(1, 0), 1.0, 0.01, alpha(h, rho));
      double e = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) e = std::max(e, std::abs(xs[i][0] - std::cos(w * 0.01 * static_cast<double>(i))));
      err.push_back(e);
    }
    for (std::size_t k = 1; k < err.size(); ++k) {
      const double order = std::log2(err[k - 1] / err[k]);
      EXPECT_GT(order, 1.9) << "rho_inf " << rho;
      EXPECT_LT(order, 2.1) << "rho_inf " << rho;
    }
    EXPECT_LT(err.back(), 2e-2) << rho;
  }
}

TEST(GeneralizedAlpha, WithoutDampingTheEnergyOfALinearOscillatorIsKeptAtAnyStep) {
  // rho_inf = 1 is the trapezoidal rule: it conserves the quadratic invariant exactly, even
  // for a mode 100 times too fast for the step.
  const double w = 1e5;
  const auto xs = run(oscillator(w), Eigen::Vector2d(1, 0), 1.0, 1e-3, alpha(1e-3, 1.0));
  for (const Eigen::VectorXd& x : xs) EXPECT_NEAR(x[0] * x[0] + x[1] * x[1] / (w * w), 1.0, 1e-9);
}

TEST(GeneralizedAlpha, AnUnresolvedModeDecaysByRhoInfPerStep) {
  // w h = 1e4: far beyond resolution. The amplification matrix then has the double
  // eigenvalue -rho_inf, so the mode decays like k rho_inf^k (zero after two steps at 0).
  const double w = 1e7, h = 1e-3;
  for (double rho : {0.0, 0.3, 0.6}) {
    const auto xs = run(oscillator(w), Eigen::Vector2d(1, 0), 40 * h, h, alpha(h, rho));
    auto amplitude = [&](const Eigen::VectorXd& x) { return std::hypot(x[0], x[1] / w); };
    if (rho == 0.0) {
      EXPECT_LT(amplitude(xs[2]), 1e-3) << "two steps";  // O(1 / (w h)) at a finite step
      EXPECT_LT(amplitude(xs[40]), 1e-9);
      continue;
    }
    const double ratio = amplitude(xs[40]) / amplitude(xs[30]);
    const double expected = std::pow(rho, 10) * 40.0 / 30.0;  // k rho^k
    EXPECT_NEAR(ratio / expected, 1.0, 0.1) << "rho_inf " << rho;
  }
}

TEST(GeneralizedAlpha, TakesStepsThatDivideEachOutputInterval) {
  IntegrationResult r;
  run(oscillator(10), Eigen::Vector2d(1, 0), 0.1, 0.01, alpha(3e-3, 0.5), &r);
  EXPECT_EQ(r.stats.steps, 10 * 4);            // ceil(0.01 / 3e-3) = 4 steps per interval
  EXPECT_EQ(r.stats.jacobian_evaluations, 1);  // linear: the first iteration matrix serves the run
}

TEST(GeneralizedAlpha, IsSecondOrderOnANonlinearStiffSystem) {
  // Van der Pol with mu = 10 over one relaxation cycle: the Jacobian changes sign along the
  // way, the modified Newton iteration refreshes its matrix, and the error against a tight
  // Rosenbrock solution falls like h^2.
  OdeSystem s;
  s.dim = 2;
  const double mu = 10;
  s.rhs = [mu](double, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx[0] = x[1];
    dx[1] = mu * ((1 - x[0] * x[0]) * x[1]) - x[0];
  };
  IntegratorOptions ros;
  ros.method = IntegrationMethod::Rosenbrock4;
  ros.rtol = 1e-12;
  ros.atol = 1e-14;
  const auto ref = run(s, Eigen::Vector2d(2, 0), 20.0, 0.5, ros);
  std::vector<double> err;
  for (double h : {2e-3, 1e-3, 5e-4}) {
    IntegrationResult r;
    const auto got = run(s, Eigen::Vector2d(2, 0), 20.0, 0.5, alpha(h, 0.5), &r);
    double e = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) e = std::max(e, std::abs(got[i][0] - ref[i][0]));
    err.push_back(e);
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    EXPECT_GT(std::log2(err[k - 1] / err[k]), 1.8) << err[k - 1] << " " << err[k];
    EXPECT_LT(std::log2(err[k - 1] / err[k]), 2.2) << err[k - 1] << " " << err[k];
  }
}

TEST(GeneralizedAlpha, RefreshesItsMatrixOnRobertsonsProblemAndKeepsItsLinearInvariant) {
  // Robertson's kinetics (rates 0.04, 1e4, 3e7): stiff, and its Jacobian at the start (no
  // intermediate species) is far from the one later on, so the first iteration matrix stops
  // converging and is refreshed. y1 + y2 + y3 = 1 is kept to the Newton tolerance, since the
  // scheme is linear in the rates.
  OdeSystem s;
  s.dim = 3;
  s.rhs = [](double, OdeSystem::Vec y, OdeSystem::VecOut dy) {
    dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    dy[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
    dy[2] = 3e7 * y[1] * y[1];
  };
  IntegratorOptions ros;
  ros.method = IntegrationMethod::Rosenbrock4;
  ros.rtol = 1e-10;
  ros.atol = 1e-14;
  const auto ref = run(s, Eigen::Vector3d(1, 0, 0), 40.0, 1.0, ros);
  IntegrationResult r;
  IntegratorOptions o = alpha(1e-2, 0.5);
  o.rtol = 1e-10;
  o.atol = 1e-14;
  const auto got = run(s, Eigen::Vector3d(1, 0, 0), 40.0, 1.0, o, &r);
  EXPECT_GT(r.stats.jacobian_evaluations, 1);
  for (const Eigen::VectorXd& y : got) EXPECT_NEAR(y.sum(), 1.0, 1e-9);
  EXPECT_NEAR(got.back()[0], ref.back()[0], 1e-3 * ref.back()[0]);
}

TEST(GeneralizedAlpha, RhoInfOutsideItsRangeIsRejected) {
  for (double rho : {-0.1, 1.5, std::nan("")}) {
    IntegratorOptions o = alpha(1e-3, rho);
    try {
      o.validate();
      ADD_FAILURE() << rho;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rho_inf"), std::string::npos) << e.what();
    }
  }
}

}  // namespace generalized_alpha_test
}  // namespace cdcr
