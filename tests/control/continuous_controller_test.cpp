// The continuous law (control/continuous_controller.hpp): state layout, the integer PID as
// the unit orders, conditional integration, and lawJacobian against finite differences of
// law() itself (the closed-loop test checks the whole right-hand side).
#include "cdcr/control/continuous_controller.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace cdcr {
namespace {

ControllerSpec spec(std::vector<PidGains> gains, double tf = 0.0, double u_max = std::numeric_limits<double>::infinity()) {
  ControllerSpec c;
  c.modules = std::move(gains);
  c.derivative_filter = tf;
  c.u_max = u_max;
  c.u_min = -u_max;
  return c;
}

TEST(ContinuousLaw, StatesAreLaidOutModuleAfterModule) {
  const OustaloupOptions o;  // order 5: 11 zero/pole pairs
  const int filter = realize(Oustaloup(-0.5, o)).states();
  const std::vector<ModuleLaw> pid = buildLaws(spec({{1, 1, 1, 1, 1}, {1, 1, 1, 1, 1}}));
  EXPECT_EQ(controllerStates(pid), 2);  // one exact integrator each
  EXPECT_EQ(pid[1].offset, 1);
  const std::vector<ModuleLaw> mixed = buildLaws(spec({{1, 1, 1, 0.5, 1}, {1, 1, 1, 1.5, 0.7}}, 1e-3));
  EXPECT_EQ(mixed[0].states(), filter + 1);  // Oustaloup integral, filtered D
  EXPECT_EQ(mixed[1].offset, mixed[0].states());
  EXPECT_EQ(mixed[1].states(), 1 + filter + filter + 1);  // z, s^(1 - lambda), s^(mu - 1), filter
  EXPECT_EQ(controllerStates(mixed), mixed[0].states() + mixed[1].states());
  EXPECT_EQ(controllerStates({}), 0);
}

TEST(ContinuousLaw, UnitOrdersAreTheIntegerPidWithAntiWindup) {
  const ControllerSpec c = spec({{2.0, 3.0, 0.5, 1, 1}}, 0.0, 1.0);
  const std::vector<ModuleLaw> laws = buildLaws(c);
  LawOutput out(1, 1);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 0.1);
  law(c, laws, Eigen::VectorXd::Constant(1, 0.2), Eigen::VectorXd::Constant(1, -0.4), z, out);
  EXPECT_DOUBLE_EQ(out.u[0], 2.0 * 0.2 + 3.0 * 0.1 + 0.5 * -0.4);
  EXPECT_DOUBLE_EQ(out.integral[0], 0.1);
  EXPECT_EQ(out.cdot[0], 0.2);  // z' = e
  EXPECT_FALSE(out.saturated);
  // Clipped at u_max = 1 with the error pushing further: the integrator holds.
  law(c, laws, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1), z, out);
  EXPECT_EQ(out.u[0], 1.0);
  EXPECT_TRUE(out.saturated && out.clipped[0] && out.held[0]);
  EXPECT_EQ(out.cdot[0], 0.0);
  // Clipped, but the error pulls back out of the limit: it integrates.
  law(c, laws, Eigen::VectorXd::Constant(1, -0.1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1.0), out);
  EXPECT_EQ(out.u[0], 1.0);
  EXPECT_FALSE(out.held[0]);
  EXPECT_EQ(out.cdot[0], -0.1);
}

TEST(ContinuousLaw, JacobianMatchesFiniteDifferencesOfTheLaw) {
  const std::vector<ControllerSpec> cases = {
      spec({{6, 4, 1.2, 1, 1}, {3, 2, 0.5, 1, 1}}),
      spec({{2.1635, 11.2252, 5.232, 0.778, 0.712}, {5, 3, 1, 1.3, 1.4}}, 2e-3),
      spec({{50, 30, 1, 1, 1}, {4, 2, 0.7, 0.9, 1}}, 0.0, 0.3),
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const std::vector<ModuleLaw> laws = buildLaws(cases[c]);
    const int n = 2, ns = controllerStates(laws), m = 2 * n + ns;
    Eigen::VectorXd in(m);
    for (int i = 0; i < m; ++i) in[i] = (i < 2 * n ? 0.05 : 0.01) * U(rng);
    LawOutput lo(n, ns), op(n, ns), om(n, ns);
    auto eval = [&](const Eigen::VectorXd& v, LawOutput& out) { law(cases[c], laws, v.head(n), v.segment(n, n), v.tail(ns), out); };
    eval(in, lo);
    Eigen::MatrixXd du(n, m), dc(ns, m);
    lawJacobian(laws, lo, du, dc);
    for (int j = 0; j < m; ++j) {
      const double h = 1e-7;
      Eigen::VectorXd p = in, q = in;
      p[j] += h;
      q[j] -= h;
      eval(p, op);
      eval(q, om);
      for (int k = 0; k < n; ++k)
        EXPECT_NEAR(du(k, j), (op.u[k] - om.u[k]) / (2 * h), 1e-6 * std::max(1.0, du.row(k).cwiseAbs().maxCoeff())) << c << ", " << j;
      for (int i = 0; i < ns; ++i) {
        const double fd = (op.cdot[i] - om.cdot[i]) / (2 * h);
        // Row by row: the filter rows reach 1e6 1/s.
        EXPECT_NEAR(dc(i, j), fd, 1e-6 * std::max(1.0, dc.row(i).cwiseAbs().maxCoeff())) << c << ", state " << i << ", input " << j;
      }
    }
  }
}

}  // namespace
}  // namespace cdcr
