// Control metrics on responses with closed-form answers.
#include "cdcr/simulation/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

// A recorded run whose module 1 follows theta(t) and module 2 stays at its set-point 0.
ClosedLoopTrajectory synthetic(const std::function<double(double)>& theta, double T, double dt, double u) {
  ClosedLoopTrajectory tr;
  const int rows = static_cast<int>(std::round(T / dt)) + 1;
  tr.plant.q = Eigen::MatrixXd::Zero(rows, 2);
  tr.plant.qd = tr.plant.q;
  tr.plant.F = Eigen::MatrixXd::Constant(rows, 4, 0.5);
  tr.plant.F(rows / 2, 2) = 3.0;
  tr.u = Eigen::MatrixXd::Constant(rows, 2, u);
  tr.integral = tr.plant.q;
  for (int i = 0; i < rows; ++i) {
    tr.plant.t.push_back(i * dt);
    tr.plant.q(i, 0) = theta(i * dt);
  }
  return tr;
}

ClosedLoopScenario setpoint(double th) {
  ClosedLoopScenario s;
  s.plant.robot = presets::dcmCdcr();
  s.setpoint = Eigen::Vector2d(th, 0.0);
  return s;
}

TEST(ControlMetrics, FirstOrderResponse) {
  const double a = 0.02, tau = 0.1, T = 2.0;
  const auto tr = synthetic([&](double t) { return a * (1 - std::exp(-t / tau)); }, T, 1e-5, 0.5);
  const ControlMetrics m = controlMetrics(setpoint(a), tr);
  EXPECT_NEAR(m.iae, a * tau * (1 - std::exp(-T / tau)), 1e-9);
  EXPECT_NEAR(m.ise, a * a * tau / 2 * (1 - std::exp(-2 * T / tau)), 1e-11);
  EXPECT_NEAR(m.itae, a * tau * tau * (1 - std::exp(-T / tau) * (1 + T / tau)), 1e-9);
  EXPECT_NEAR(m.itse, a * a * tau * tau / 4 * (1 - std::exp(-2 * T / tau) * (1 + 2 * T / tau)), 1e-12);
  EXPECT_EQ(m.overshoot, 0.0);
  EXPECT_NEAR(m.rise_time, tau * std::log(9.0), 2e-5);
  EXPECT_NEAR(m.settling_time, tau * std::log(50.0), 2e-5);
  EXPECT_NEAR(m.steady_state_error, a * std::exp(-T / tau), 1e-15);
  EXPECT_EQ(m.peak_tension, 3.0);
  EXPECT_NEAR(m.control_effort, 2 * 0.25 * T, 1e-12);
}

TEST(ControlMetrics, UnderdampedOvershootMatchesTheSecondOrderFormula) {
  const double zeta = 0.3, wn = 50, a = 0.03, wd = wn * std::sqrt(1 - zeta * zeta);
  const auto tr = synthetic(
      [&](double t) {
        return a * (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
      },
      2.0, 1e-5, 0.0);
  const ControlMetrics m = controlMetrics(setpoint(a), tr);
  EXPECT_NEAR(m.overshoot, 100 * std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 1e-3);
  EXPECT_GT(m.settling_time, 3.0 / (zeta * wn));  // the 2 % envelope time is about 4/(zeta wn)
  EXPECT_LT(m.settling_time, 4.5 / (zeta * wn));
}

TEST(ControlMetrics, NeverSettlingIsNaN) {
  const auto tr = synthetic([&](double t) { return 0.01 * t; }, 1.0, 1e-3, 0.0);  // reaches 50 % only
  const ControlMetrics m = controlMetrics(setpoint(0.02), tr);
  EXPECT_TRUE(std::isnan(m.rise_time));
  EXPECT_TRUE(std::isnan(m.settling_time));
}

}  // namespace
}  // namespace cdcr
