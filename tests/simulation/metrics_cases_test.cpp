// Control metrics against closed forms on responses that start away from zero, step
// downwards, cross zero, have steps far from 1 rad, and move several modules at once.
// Overshoot, rise and settling are fractions of the step theta_d - theta(0), never of the
// set-point: every case below where the two differ would expose the confusion.
#include "cdcr/simulation/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

using Shape = std::function<double(double)>;  // normalised response: 0 at t = 0, 1 at the end

// theta_k(t) = start_k + step_k s_k(t) on a grid of spacing dt over [0, T]; u_k = u.
ClosedLoopTrajectory recorded(const std::vector<Shape>& s, const Eigen::VectorXd& start, const Eigen::VectorXd& target, double T, double dt,
                              double u = 0.0) {
  const int n = static_cast<int>(s.size());
  const int rows = static_cast<int>(std::round(T / dt)) + 1;
  ClosedLoopTrajectory tr;
  tr.plant.q.resize(rows, n);
  tr.plant.qd = Eigen::MatrixXd::Zero(rows, n);
  tr.plant.F = Eigen::MatrixXd::Constant(rows, 2 * n, 0.25);
  tr.u = Eigen::MatrixXd::Constant(rows, n, u);
  tr.integral = Eigen::MatrixXd::Zero(rows, n);
  for (int i = 0; i < rows; ++i) {
    const double t = i * dt;
    tr.plant.t.push_back(t);
    for (int k = 0; k < n; ++k) tr.plant.q(i, k) = start[k] + (target[k] - start[k]) * s[k](t);
  }
  return tr;
}

ClosedLoopScenario holding(const Eigen::VectorXd& target) {
  ClosedLoopScenario sc;
  sc.plant.robot = presets::uniform(static_cast<int>(target.size()), std::vector<double>(target.size(), 0.0));
  sc.setpoint = target;
  return sc;
}

Shape firstOrder(double tau) {
  return [tau](double t) { return 1.0 - std::exp(-t / tau); };
}

// The standard second-order step response 1 - e^(-zeta wn t) (cos wd t + zeta/beta sin wd t).
struct SecondOrder {
  double zeta, wn;
  double beta() const { return std::sqrt(1 - zeta * zeta); }
  double wd() const { return wn * beta(); }
  double operator()(double t) const { return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd() * t) + zeta / beta() * std::sin(wd() * t)); }
  double overshootPercent() const { return 100.0 * std::exp(-M_PI * zeta / beta()); }
  // Integral of the squared unit error over [0, inf).
  double ise() const { return (1 + 4 * zeta * zeta) / (4 * zeta * wn); }
  // Where f changes sign in [a, b] (f(a) and f(b) of opposite signs).
  static double root(const std::function<double(double)>& f, double a, double b) {
    const bool fa = f(a) > 0;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      ((f(m) > 0) == fa ? a : b) = m;
    }
    return 0.5 * (a + b);
  }
  // s rises monotonically until the first peak at pi / wd.
  double riseTime() const {
    const double tp = M_PI / wd();
    return root([&](double t) { return (*this)(t)-0.9; }, 0, tp) - root([&](double t) { return (*this)(t)-0.1; }, 0, tp);
  }
  // |s - 1| peaks at t_n = n pi / wd with e^(-n pi zeta / beta) and falls monotonically to
  // the next zero at ((n + 1) pi - acos zeta) / wd: the last peak above 2 % brackets the
  // settling time.
  double settlingTime() const {
    int last = 0;
    while (std::exp(-(last + 1) * M_PI * zeta / beta()) > 0.02) ++last;
    return root([&](double t) { return std::abs((*this)(t)-1.0) - 0.02; }, last * M_PI / wd(),
                ((last + 1) * M_PI - std::acos(zeta)) / wd());
  }
};

struct StepCase {
  const char* name;
  double start1, target1, start2, target2;
};
void PrintTo(const StepCase& c, std::ostream* os) { *os << c.name; }

class MetricsOfAnyStep : public ::testing::TestWithParam<StepCase> {};

// Two first-order modules (time constants 0.1 s and 0.05 s): every integral is the sum of
// the modules' closed forms with a_k = |theta_k,d - theta_k(0)|.
TEST_P(MetricsOfAnyStep, FirstOrderModulesMatchTheClosedForms) {
  const StepCase c = GetParam();
  const double T = 1.5, dt = 1e-5, tau[2] = {0.1, 0.05};
  const Eigen::Vector2d start(c.start1, c.start2), target(c.target1, c.target2);
  const ClosedLoopTrajectory tr = recorded({firstOrder(tau[0]), firstOrder(tau[1])}, start, target, T, dt, 0.3);
  const ControlMetrics m = controlMetrics(holding(target), tr);
  double iae = 0, ise = 0, itae = 0, itse = 0, sse = 0, rise = 0, settle = 0;
  for (int k = 0; k < 2; ++k) {
    const double a = std::abs(target[k] - start[k]), x = T / tau[k], ta = tau[k];
    iae += a * ta * (1 - std::exp(-x));
    ise += a * a * ta / 2 * (1 - std::exp(-2 * x));
    itae += a * ta * ta * (1 - std::exp(-x) * (1 + x));
    itse += a * a * ta * ta / 4 * (1 - std::exp(-2 * x) * (1 + 2 * x));
    sse = std::max(sse, a * std::exp(-x));
    rise = std::max(rise, ta * std::log(9.0));
    settle = std::max(settle, ta * std::log(50.0));
  }
  EXPECT_NEAR(m.iae, iae, 1e-8 * iae);
  EXPECT_NEAR(m.ise, ise, 1e-8 * ise);
  EXPECT_NEAR(m.itae, itae, 1e-7 * itae);
  EXPECT_NEAR(m.itse, itse, 1e-7 * itse);
  // e(T) = theta_d - theta(T) carries the rounding of theta (a few ulp of the angles).
  EXPECT_NEAR(m.steady_state_error, sse, 1e-12 * sse + 4e-16 * std::max(start.cwiseAbs().maxCoeff(), target.cwiseAbs().maxCoeff()));
  EXPECT_EQ(m.overshoot, 0.0);
  EXPECT_NEAR(m.rise_time, rise, 2 * dt);
  EXPECT_NEAR(m.settling_time, settle, 2 * dt);
  EXPECT_EQ(m.peak_tension, 0.25);
  EXPECT_NEAR(m.control_effort, 2 * 0.09 * T, 1e-12);
}

// Module 1 underdamped (zeta = 0.3, wn = 50 rad/s), module 2 first order: the overshoot,
// rise and settling times are module 1's closed forms (the worst module), ISE the sum.
TEST_P(MetricsOfAnyStep, UnderdampedModuleSetsTheWorstOvershootRiseAndSettling) {
  const StepCase c = GetParam();
  const SecondOrder so{0.3, 50.0};
  const double T = 1.5, dt = 1e-5, tau = 0.01;
  const Eigen::Vector2d start(c.start1, c.start2), target(c.target1, c.target2);
  const ClosedLoopTrajectory tr = recorded({so, firstOrder(tau)}, start, target, T, dt);
  const ControlMetrics m = controlMetrics(holding(target), tr);
  const double a1 = target[0] - start[0], a2 = target[1] - start[1];
  EXPECT_NEAR(m.overshoot, so.overshootPercent(), 1e-3);
  EXPECT_NEAR(m.rise_time, so.riseTime(), 2 * dt);
  EXPECT_GT(so.riseTime(), tau * std::log(9.0));  // module 1 is the slower one...
  EXPECT_NEAR(m.settling_time, so.settlingTime(), 2 * dt);
  EXPECT_GT(so.settlingTime(), tau * std::log(50.0));  // ...on both counts
  const double ise = a1 * a1 * so.ise() + a2 * a2 * tau / 2;
  EXPECT_NEAR(m.ise, ise, 1e-7 * ise);
}

INSTANTIATE_TEST_SUITE_P(Steps, MetricsOfAnyStep,
                         ::testing::Values(StepCase{"up_from_zero", 0.0, 0.02, 0.0, -0.01},
                                           StepCase{"up_from_nonzero", 0.05, 0.08, 0.02, 0.03}, StepCase{"down", 0.08, 0.02, 0.03, -0.01},
                                           StepCase{"down_negative", -0.01, -0.05, -0.02, -0.04},
                                           StepCase{"crossing_zero", -0.03, 0.04, 0.04, -0.03}, StepCase{"large", 0.2, 1.7, -1.0, 0.25},
                                           StepCase{"unit", 0.5, 1.5, -0.5, -1.5}, StepCase{"tiny", 1e-3, 1.1e-3, -2e-4, -2.5e-4}),
                         [](const auto& info) { return std::string(info.param.name); });

// A module whose set-point equals its start is not "active": it adds to the integrals and
// the steady-state error but never to overshoot, rise or settling, even when disturbed.
TEST(MetricsCases, ADisturbedHoldingModuleCountsOnlyInTheIntegrals) {
  const double T = 1.0, dt = 1e-5, tau = 0.1, b = 0.002, w = 40.0;
  const Eigen::Vector2d start(0.01, 0.03), target(0.04, 0.03);
  ClosedLoopTrajectory tr = recorded({firstOrder(tau), [](double) { return 0.0; }}, start, target, T, dt);
  for (Eigen::Index i = 0; i < tr.plant.q.rows(); ++i) tr.plant.q(i, 1) += b * std::sin(w * tr.plant.t[i]);
  const ControlMetrics m = controlMetrics(holding(target), tr);
  const double a = 0.03, x = T / tau;
  // int_0^T b^2 sin^2(w t) dt = b^2 (T/2 - sin(2 w T) / (4 w)).
  const double ise = a * a * tau / 2 * (1 - std::exp(-2 * x)) + b * b * (T / 2 - std::sin(2 * w * T) / (4 * w));
  EXPECT_NEAR(m.ise, ise, 1e-8 * ise);
  EXPECT_NEAR(m.rise_time, tau * std::log(9.0), 2 * dt);
  EXPECT_NEAR(m.settling_time, tau * std::log(50.0), 2 * dt);
  EXPECT_EQ(m.overshoot, 0.0);
  EXPECT_NEAR(m.steady_state_error, std::max(a * std::exp(-x), b * std::abs(std::sin(w * T))), 1e-15);
}

// Not even one module active: rise and settling are 0, not NaN.
TEST(MetricsCases, NoActiveModuleHasZeroRiseAndSettling) {
  const Eigen::Vector2d start(0.02, -0.01);
  const ControlMetrics m = controlMetrics(holding(start), recorded({firstOrder(0.1), firstOrder(0.1)}, start, start, 0.5, 1e-3));
  EXPECT_EQ(m.rise_time, 0.0);
  EXPECT_EQ(m.settling_time, 0.0);
  EXPECT_EQ(m.iae, 0.0);
}

// A downward response that stops halfway: it never rises (90 %) nor settles, whichever module.
TEST(MetricsCases, AResponseStuckHalfwayNeverRisesNorSettlesInEitherDirection) {
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d start(0.06, -0.02), target(k == 0 ? 0.02 : 0.06, k == 1 ? 0.03 : -0.02);
    const Shape half = [](double t) { return 0.5 * (1 - std::exp(-t / 0.05)); }, none = [](double) { return 0.0; };
    const ControlMetrics m = controlMetrics(
        holding(target), recorded(k == 0 ? std::vector<Shape>{half, none} : std::vector<Shape>{none, half}, start, target, 1.0, 1e-4));
    EXPECT_TRUE(std::isnan(m.rise_time)) << "module " << k + 1;
    EXPECT_TRUE(std::isnan(m.settling_time)) << "module " << k + 1;
    EXPECT_EQ(m.overshoot, 0.0);
  }
}

// Settling counts from the last exit of the 2 % band: a response that enters the band,
// leaves it and comes back settles at its return.
TEST(MetricsCases, SettlingIsTheLastExitOfTheBand) {
  const double dt = 1e-4;
  // s = 1 - e^(-t/0.02) until 0.5 s, a 5 % bump between 0.5 and 0.6 s, then back.
  const Shape s = [](double t) { return 1.0 - std::exp(-t / 0.02) + (t > 0.5 && t < 0.6 ? -0.05 : 0.0); };
  const Eigen::Vector2d start(0.1, 0.0), target(0.04, 0.0);
  const ControlMetrics m = controlMetrics(holding(target), recorded({s, [](double) { return 0.0; }}, start, target, 1.0, dt));
  EXPECT_NEAR(m.settling_time, 0.6, 1.5 * dt);
  EXPECT_NEAR(m.rise_time, 0.02 * std::log(9.0), 2 * dt);
}

}  // namespace
}  // namespace cdcr
