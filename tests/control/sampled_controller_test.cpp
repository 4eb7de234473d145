// The sampled (zero-order-hold) law of one module (control/sampled_controller.hpp): unit
// orders are the integer PID, fractional orders the Grunwald-Letnikov sums or the discretised
// Oustaloup filters they are built from, conditional integration and the derivative filter.
#include "cdcr/control/sampled_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cdcr {
namespace {

TEST(SampledLaw, UnitOrdersAreTheIntegerPidAndStateIsSeparate) {
  // One description, two independent states: the same inputs give the same outputs.
  const SampledLaw law(PidGains{2.0, 3.0, 0.5, 1.0, 1.0}, 1e-3, 100, 0.0);
  SampledLawState a(law), b(law);
  double sum = 0, prev = 0;
  for (int n = 0; n < 50; ++n) {
    const double e = std::sin(0.1 * n), d = -0.3 * n;
    sum += 1e-3 * e;
    const double expected = 2.0 * e + 3.0 * sum + 0.5 * (n == 0 ? 0.0 : (d - prev) / 1e-3);
    prev = d;
    const double ua = step(law, a, e, d, false);
    EXPECT_NEAR(ua, expected, 1e-12 * (1 + std::abs(expected)));
    if (n % 2 == 0) {
      EXPECT_EQ(step(law, b, e, d, false), ua);  // b follows a on even samples...
    } else {
      step(law, b, e, d, false);  // ...and on odd ones too, without being compared
    }
  }
  // A third state fed different inputs does not disturb the others' history.
  SampledLawState c(law);
  step(law, c, 100.0, 100.0, false);
  EXPECT_EQ(step(law, a, 0.0, 0.0, false), step(law, b, 0.0, 0.0, false));
}

TEST(SampledLaw, HeldIntegralFeedsZeroInsteadOfTheError) {
  // Integral only (ki = 1): holding keeps T_s sum e where it was.
  const double Ts = 1e-3;
  const SampledLaw law(PidGains{0.0, 1.0, 0.0, 1.0, 1.0}, Ts, 100, 0.0);
  SampledLawState s(law);
  EXPECT_DOUBLE_EQ(step(law, s, 2.0, 0.0, false), Ts * 2.0);
  EXPECT_DOUBLE_EQ(step(law, s, 5.0, 0.0, true), Ts * 2.0);  // held
  EXPECT_DOUBLE_EQ(step(law, s, 1.0, 0.0, false), Ts * 3.0);
}

TEST(SampledLaw, FractionalTermsAreTheirGrunwaldLetnikovSums) {
  // K_I D^-lambda e + K_D D^mu d with the GL operators of orders -lambda and mu.
  const double Ts = 1e-3, ki = 1.7, kd = 0.4;
  const PidGains g{0.0, ki, kd, 0.778, 0.712};
  const SampledLaw law(g, Ts, 50, 0.0);
  SampledLawState s(law);
  const GrunwaldLetnikov gi(-g.lambda, Ts, 50), gd(g.mu, Ts, 50);
  GrunwaldLetnikovState si(gi), sd(gd);
  for (int n = 0; n < 120; ++n) {  // past the memory, so the short-memory sums are exercised
    const double e = std::cos(0.05 * n), d = 0.01 * n * n;
    const double expected = ki * step(gi, si, e) + kd * step(gd, sd, d);
    EXPECT_NEAR(step(law, s, e, d, false), expected, 1e-12 * (1 + std::abs(expected))) << n;
  }
}

TEST(SampledLaw, OustaloupMethodIsTheDiscretisedFilterWithItsBandCappedAt1OverTs) {
  const double Ts = 1e-3;
  const PidGains g{0.0, 1.0, 0.0, 0.6, 1.0};  // integral only
  const OustaloupOptions band;                // omega_h = 1e6 > 1/Ts
  const SampledLaw law(g, Ts, 10, 0.0, SampledFractionalMethod::Oustaloup, band);
  SampledLawState s(law);
  OustaloupOptions capped = band;
  capped.omega_h = 1.0 / Ts;
  const DiscreteStateSpace f = discretize(realize(Oustaloup(-g.lambda, capped)), Ts);
  DiscreteState fs(f);
  for (int n = 0; n < 200; ++n) {
    const double e = n < 100 ? 1.0 : -0.5;
    const double expected = step(f, fs, e);
    EXPECT_NEAR(step(law, s, e, 0.0, false), expected, 1e-12 * (1 + std::abs(expected))) << n;
  }
}

TEST(SampledLaw, DerivativeFilterIsItsExactDiscretisation) {
  // Derivative only, d a unit ramp: D_n = 1 from the second sample, the filter
  // y_n = a y_{n-1} + (1 - a) D_n with a = exp(-T_s / T_f).
  const double Ts = 1e-3, Tf = 4e-3, a = std::exp(-Ts / Tf);
  const SampledLaw law(PidGains{0.0, 0.0, 1.0, 1.0, 1.0}, Ts, 10, Tf);
  SampledLawState s(law);
  double y = 0.0;
  for (int n = 0; n < 30; ++n) {
    const double D = n == 0 ? 0.0 : 1.0;
    y = a * y + (1 - a) * D;
    EXPECT_NEAR(step(law, s, 0.0, n * Ts, false), y, 1e-12) << n;
  }
  EXPECT_NEAR(y, 1.0 - std::pow(a, 29), 1e-12);
}

}  // namespace
}  // namespace cdcr
