// Every controller feature, in continuous and in sampled mode: output limits, anti-windup
// (conditional integration), the derivative filter and the static and tracking
// feedforward. Each run is checked sample by sample against the law as documented in
// controller.hpp and sampled_controller.hpp, recomputed here from the recorded angles:
//   u = clamp(K_P e + K_I I + K_D D, u_min, u_max),  e = theta_d - theta,
//   I integrates e except while u is clipped and e pushes further into the limit,
//   D = -dtheta/dt (constant set-point), low-passed by 1/(T_f s + 1) when T_f > 0,
//   tensions with generalized force (d/2) u (+ tau_ff = K(theta_d) with feedforward).
// Sampled mode: I = T_s sum e, D the backward difference, the filter its exact
// discretisation y_n = a y_(n-1) + (1 - a) D_n with a = exp(-T_s/T_f), and the hold decided
// from the previous sample's clipping.
#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/simulation/closed_loop.hpp"

namespace cdcr {
namespace {

enum class Mode { Continuous, Sampled };
const char* name(Mode m) { return m == Mode::Continuous ? "continuous" : "sampled"; }

constexpr double kTs = 1e-4, kUmin = -0.8, kUmax = 1.0;
const PidGains kGains{150.0, 400.0, 1.0, 1.0, 1.0};

// Module 1 starts above its set-point moving down fast (D pushes u to u_max while e < 0:
// clipped, but integrating), then falls below it (clipped and held); module 2 steps down
// into u_min. Both leave the limits later on.
ClosedLoopScenario features(Mode m, double tf, bool feedforward, double duration = 0.3) {
  ClosedLoopScenario s;
  s.plant.robot = presets::dcmCdcr();
  s.plant.q0 = Eigen::Vector2d(0.05, 0.0);
  s.plant.qd0 = Eigen::Vector2d(-5.0, 0.0);
  s.plant.inputs.ncables = 4;
  s.plant.duration = duration;
  if (m == Mode::Sampled) {
    s.plant.dt_out = kTs;  // one output per controller sample
  } else {
    // Fixed steps of 10 us, one per output: no step straddles two output intervals, so an
    // interval whose ends are both held (or both integrating) was integrated that way throughout.
    s.plant.dt_out = 1e-5;
    s.plant.integrator.method = IntegrationMethod::Rk4;
    s.plant.integrator.step = 1e-5;
  }
  s.controller.modules.assign(2, kGains);
  s.controller.u_min = kUmin;
  s.controller.u_max = kUmax;
  s.controller.derivative_filter = tf;
  s.controller.feedforward = feedforward;
  s.controller.sample_time = m == Mode::Sampled ? kTs : 0.0;
  s.setpoint = Eigen::Vector2d(0.03, -0.02);
  return s;
}

// How often each branch of the law was taken, per module: so that a check cannot pass
// because a branch never ran.
struct Branches {
  int free = 0, clipped_integrating = 0, clipped_held = 0, at_max = 0, at_min = 0;
};

// Continuous mode, at every output sample: u is the law's value (without a filter), the
// filter state y = (u - K_P e - K_I I)/K_D obeys T_f y' = D - y (with one), and I' = e
// except while held. Clipped means u sits exactly on a limit; held means clipped with e
// pushing further (e > 0 at u_max, e < 0 at u_min).
Branches checkContinuous(const ClosedLoopScenario& s, const ClosedLoopTrajectory& tr, int k) {
  Branches b;
  const PidGains& g = s.controller.modules[k];
  const double tf = s.controller.derivative_filter;
  const Eigen::Index rows = tr.u.rows();
  std::vector<int> state(static_cast<std::size_t>(rows));  // 0 free, 1 clipped and integrating, 2 held
  std::vector<double> y(static_cast<std::size_t>(rows)), margin(static_cast<std::size_t>(rows), INFINITY);
  double y_est = 0;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double e = s.setpoint[k] - tr.plant.q(i, k), D = -tr.plant.qd(i, k), I = tr.integral(i, k), u = tr.u(i, k);
    const bool at_max = u == kUmax, at_min = u == kUmin;
    const double raw = g.kp * e + g.ki * I + g.kd * D;  // without a filter
    if (tf == 0 && !at_max && !at_min) {
      EXPECT_NEAR(u, raw, 1e-12 * std::max(1.0, std::abs(raw))) << "module " << k + 1 << ", t = " << tr.plant.t[i];
    }
    if (tf == 0 && at_max) {
      EXPECT_GE(raw, kUmax);
    }
    if (tf == 0 && at_min) {
      EXPECT_LE(raw, kUmin);
    }
    // How close the law is to switching; with a filter, from y integrated along the recorded D
    // (trapezoidal rule: accurate to ~1e-5 here, far inside the margin used below).
    if (tf > 0 && i > 0) {
      const double c = 0.5 * (tr.plant.t[i] - tr.plant.t[i - 1]) / tf;
      y_est = (y_est * (1 - c) + c * (D - tr.plant.qd(i - 1, k))) / (1 + c);
    }
    const double raw_est = tf > 0 ? g.kp * e + g.ki * I + g.kd * y_est : raw;
    margin[i] = std::min(std::abs(raw_est - kUmax), std::abs(raw_est - kUmin));
    y[i] = (u - g.kp * e - g.ki * I) / g.kd;
    state[i] = !(at_max || at_min) ? 0 : (at_max ? e > 0 : e < 0) ? 2 : 1;
    b.free += state[i] == 0;
    b.clipped_integrating += state[i] == 1;
    b.clipped_held += state[i] == 2;
    b.at_max += at_max;
    b.at_min += at_min;
  }
  double y_rate = 0;
  for (Eigen::Index i = 1; i < rows; ++i) y_rate = std::max(y_rate, std::abs(y[i] - y[i - 1]) / (tr.plant.t[i] - tr.plant.t[i - 1]));
  // Intervals inside one phase, where no integrator stage can have seen another: the same
  // state 10 samples either side, e clear of 0 and the law clear of the limits.
  const Eigen::Index w = 10;
  for (Eigen::Index i = w; i + w < rows; ++i) {
    const double e0 = s.setpoint[k] - tr.plant.q(i - 1, k), e1 = s.setpoint[k] - tr.plant.q(i, k);
    bool inside = std::abs(e0) > 1e-5 && std::abs(e1) > 1e-5 && margin[i - 1] > 1e-3 && margin[i] > 1e-3;
    for (Eigen::Index j = i - w; inside && j <= i + w; ++j) inside = state[j] == state[i];
    if (!inside) continue;
    const double h = tr.plant.t[i] - tr.plant.t[i - 1], dI = tr.integral(i, k) - tr.integral(i - 1, k);
    const double de0 = -tr.plant.qd(i - 1, k), de1 = -tr.plant.qd(i, k);
    if (state[i] == 2) {
      EXPECT_EQ(dI, 0.0) << "held, module " << k + 1 << ", t = " << tr.plant.t[i];
    } else {  // the integral of e over the interval by the cubic Hermite rule (e' = -dtheta/dt)
      EXPECT_NEAR(dI, 0.5 * h * (e0 + e1) + h * h / 12 * (de0 - de1), 1e-7 * h * std::max(std::abs(e0), std::abs(e1)) + 1e-14)
          << "integrating, module " << k + 1 << ", t = " << tr.plant.t[i];
    }
    if (tf > 0 && state[i] == 0) {  // y(t_i) - y(t_i-1) = int (D - y)/T_f dt, trapezoidal
      const double D0 = -tr.plant.qd(i - 1, k), D1 = -tr.plant.qd(i, k);
      EXPECT_NEAR(y[i] - y[i - 1], 0.5 * h * ((D0 - y[i - 1]) + (D1 - y[i])) / tf, 1e-3 * h * y_rate + 1e-12)
          << "filter, module " << k + 1 << ", t = " << tr.plant.t[i];
    }
  }
  return b;
}

// Sampled mode: the law replayed from the angles at the sample instants. Output row i + 1
// holds the value computed at sample i (held over the interval that ends there), row 0 that of sample 0.
Branches checkSampled(const ClosedLoopScenario& s, const ClosedLoopTrajectory& tr, int k) {
  Branches b;
  const PidGains& g = s.controller.modules[k];
  const double tf = s.controller.derivative_filter, a = tf > 0 ? std::exp(-kTs / tf) : 0.0;
  double sum = 0, previous = 0, filtered = 0, raw = 0, u = 0;
  const Eigen::Index samples = tr.u.rows() - 1;
  for (Eigen::Index n = 0; n < samples; ++n) {
    const double theta = tr.plant.q(n, k), e = s.setpoint[k] - theta, d = -theta;
    const bool clipped = raw != u, hold = clipped && e * (raw - u) > 0;  // the previous sample's output
    if (n > 0 && !clipped) {
      ++b.free;
    } else if (n > 0 && hold) {
      ++b.clipped_held;
    } else if (n > 0) {
      ++b.clipped_integrating;
    }
    sum += kTs * (hold ? 0.0 : e);
    const double D = n == 0 ? 0.0 : (d - previous) / kTs;
    previous = d;
    filtered = a * filtered + (1 - a) * D;
    raw = g.kp * e + g.ki * sum + g.kd * filtered;
    u = std::clamp(raw, kUmin, kUmax);
    b.at_max += u == kUmax;
    b.at_min += u == kUmin;
    EXPECT_NEAR(tr.u(n + 1, k), u, 1e-12 * std::max(1.0, std::abs(raw))) << "module " << k + 1 << ", sample " << n;
    if (n == 0) {
      EXPECT_EQ(tr.u(0, k), tr.u(1, k));
    }
  }
  return b;
}

// The generalized force of the recorded tensions is what the law asked for.
void checkActuation(const ClosedLoopScenario& s, const ClosedLoopTrajectory& tr, const Eigen::VectorXd& tau_ff) {
  const Robot& r = s.plant.robot;
  for (Eigen::Index i = 0; i < tr.u.rows(); ++i) {
    const Eigen::VectorXd Q = generalizedForce(r, tr.plant.F.row(i).transpose());
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(Q[k], tau_ff[k] + 0.5 * r.modules[k].cable_distance * tr.u(i, k), 1e-12) << "module " << k + 1 << ", row " << i;
  }
  EXPECT_GE(tr.plant.F.minCoeff(), 0.0);
}

class ControllerFeatures : public ::testing::TestWithParam<Mode> {};

TEST_P(ControllerFeatures, LimitsAndAntiWindupFollowTheLaw) {
  const Mode m = GetParam();
  for (double tf : {0.0, 2e-3}) {
    const ClosedLoopScenario s = features(m, tf, false);
    const ClosedLoopTrajectory tr = simulateClosedLoop(s);
    ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << tr.plant.integration.message;
    ASSERT_EQ(tr.u.rows(), m == Mode::Sampled ? 3001 : 30001);
    EXPECT_TRUE(tr.saturated);
    EXPECT_EQ(tr.u.maxCoeff(), kUmax);
    EXPECT_EQ(tr.u.minCoeff(), kUmin);
    for (int k = 0; k < 2; ++k) {
      const Branches b = m == Mode::Continuous ? checkContinuous(s, tr, k) : checkSampled(s, tr, k);
      SCOPED_TRACE(::testing::Message() << name(m) << ", T_f = " << tf << ", module " << k + 1);
      EXPECT_GT(b.free, 20);
      EXPECT_GT(b.clipped_held, 20);
      if (k == 0) {
        EXPECT_GT(b.clipped_integrating, 3);  // module 1's start: u_max while e < 0
        EXPECT_GT(b.at_max, 20);
      } else {
        EXPECT_GT(b.at_min, 20);
      }
    }
    checkActuation(s, tr, Eigen::Vector2d::Zero());
  }
}

TEST_P(ControllerFeatures, WideLimitsChangeNothing) {
  ClosedLoopScenario s = features(GetParam(), 2e-3, true, 0.1);
  s.controller.u_min = -std::numeric_limits<double>::infinity();
  s.controller.u_max = std::numeric_limits<double>::infinity();
  const ClosedLoopTrajectory free = simulateClosedLoop(s);
  s.controller.u_min = -1e6;
  s.controller.u_max = 1e6;
  const ClosedLoopTrajectory wide = simulateClosedLoop(s);
  EXPECT_FALSE(free.saturated);
  EXPECT_FALSE(wide.saturated);
  EXPECT_EQ(free.plant.q, wide.plant.q);
  EXPECT_EQ(free.u, wide.u);
  EXPECT_GT(free.u.cwiseAbs().maxCoeff(), 2 * kUmax);  // the narrow limits do clip this run
}

// The filter state starts at 0: a T_f comparable to the dynamics changes the run, and the
// recorded output follows the filtered derivative (checked inside the law checks above).
TEST_P(ControllerFeatures, DerivativeFilterFollowsItsTimeConstant) {
  const Mode m = GetParam();
  const ClosedLoopTrajectory none = simulateClosedLoop(features(m, 0.0, false, 0.1));
  double previous = 0;
  for (double tf : {1e-4, 1e-3, 1e-2}) {
    const ClosedLoopScenario s = features(m, tf, false, 0.1);
    const ClosedLoopTrajectory tr = simulateClosedLoop(s);
    ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
    for (int k = 0; k < 2; ++k) {
      if (m == Mode::Continuous) {
        checkContinuous(s, tr, k);
      } else {
        checkSampled(s, tr, k);
      }
    }
    const double d = (tr.plant.q - none.plant.q).cwiseAbs().maxCoeff();
    EXPECT_GT(d, previous) << name(m) << ", T_f = " << tf;  // a slower filter, a larger change
    previous = d;
  }
}

TEST_P(ControllerFeatures, StaticFeedforwardAddsTheHoldingForce) {
  const Mode m = GetParam();
  const ClosedLoopScenario s = features(m, 2e-3, true, 0.3);
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  for (int k = 0; k < 2; ++k) {
    if (m == Mode::Continuous) {
      checkContinuous(s, tr, k);
    } else {
      checkSampled(s, tr, k);
    }
  }
  Data d(s.plant.robot);
  checkActuation(s, tr, computePotentialForces(s.plant.robot, d, s.setpoint));
  // PD plus feedforward holds the set-point exactly: no integral needed.
  ClosedLoopScenario pd = features(m, 0.0, true, 0.6);
  for (PidGains& g : pd.controller.modules) g.ki = 0;
  pd.controller.u_min = -std::numeric_limits<double>::infinity();
  pd.controller.u_max = std::numeric_limits<double>::infinity();
  const ClosedLoopTrajectory held = simulateClosedLoop(pd);
  ASSERT_EQ(held.plant.integration.status, IntegrationStatus::Ok);
  EXPECT_LT((held.plant.q.bottomRows(1).transpose() - pd.setpoint).cwiseAbs().maxCoeff(), 1e-9) << name(m);
  // Without it, P + D rests where K(theta) = (d/2) K_P e: short of the set-point.
  pd.controller.feedforward = false;
  const ClosedLoopTrajectory short_ = simulateClosedLoop(pd);
  EXPECT_GT((short_.plant.q.bottomRows(1).transpose() - pd.setpoint).cwiseAbs().maxCoeff(), 1e-3) << name(m);
}

// A time-varying reference brings its own feedforward; here a constant one away from the
// scenario's set-point, whose K(theta_d) would be the wrong force.
TEST_P(ControllerFeatures, TrackingFeedforwardComesFromTheReference) {
  const Mode m = GetParam();
  ClosedLoopScenario s = features(m, 0.0, true, 0.6);
  for (PidGains& g : s.controller.modules) g.ki = 0;
  s.controller.u_min = -std::numeric_limits<double>::infinity();
  s.controller.u_max = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d target(-0.04, 0.025);
  Data d(s.plant.robot);
  const Eigen::VectorXd tau = computePotentialForces(s.plant.robot, d, target);
  s.reference = [target, tau](double, Data&, ReferenceSample& out) {
    out.theta = target;
    out.dtheta.setZero();
    out.tau_ff = tau;
  };
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  ASSERT_EQ(tr.plant.integration.status, IntegrationStatus::Ok);
  checkActuation(s, tr, tau);
  EXPECT_LT((tr.plant.q.bottomRows(1).transpose() - target).cwiseAbs().maxCoeff(), 1e-9) << name(m);
}

INSTANTIATE_TEST_SUITE_P(Modes, ControllerFeatures, ::testing::Values(Mode::Continuous, Mode::Sampled),
                         [](const auto& info) { return std::string(name(info.param)); });

}  // namespace
}  // namespace cdcr
