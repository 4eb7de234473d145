// The fractional operators against analytic results:
//  - Grunwald-Letnikov: Riemann-Liouville derivatives and integrals of powers and of the unit
//    step, first-order convergence in h, the short-memory error against Podlubny's bound, the
//    exact integer cases, and the ring buffer against a direct sum;
//  - Oustaloup: frequency response against (j w)^alpha in the band, its convergence in N, the
//    refined variant at the edges, the state-space realisation against the zero-pole form,
//    stability, the discretisations (ZOH step invariance, Tustin convergence and prewarping)
//    and the time-domain step response against the fractional derivative/integral of a step.
#include "cdcr/control/fractional.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdcr {
namespace {

// ----------------------------------------------------------------------------------------
// helpers
// ----------------------------------------------------------------------------------------

/// Runs GL over x(t_j) = f(j h), j = 0..n; returns the output at t_n = n h.
double glAt(double alpha, double h, int memory, int n, const std::function<double(double)>& f) {
  const GrunwaldLetnikov op(alpha, h, memory);
  GrunwaldLetnikovState state(op);
  double y = 0.0;
  for (int j = 0; j <= n; ++j) y = step(op, state, f(j * h));
  return y;
}

/// Riemann-Liouville D^alpha t^k (alpha < 0: integral) = Gamma(k+1)/Gamma(k+1-alpha) t^(k-alpha).
double powerLaw(double alpha, int k, double t) { return std::tgamma(k + 1.0) / std::tgamma(k + 1.0 - alpha) * std::pow(t, k - alpha); }

/// `f` throws std::invalid_argument whose message contains every one of `parts`.
void expectInvalid(const std::function<void()>& f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning " << *parts.begin();
  } catch (const std::invalid_argument& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks '" << p << "'";
  }
}

struct BandError {
  double magnitude_db = 0.0;  ///< max |20 log10 |G / (j w)^alpha||
  double phase_deg = 0.0;     ///< max |arg(G / (j w)^alpha)|
};

/// Largest deviation of the filter from (j w)^alpha on [lo, hi], 200 points per decade.
BandError bandError(const Oustaloup& f, double lo, double hi) {
  BandError e;
  const int n = static_cast<int>(std::ceil(200 * std::log10(hi / lo)));
  for (int i = 0; i <= n; ++i) {
    const double w = lo * std::pow(hi / lo, static_cast<double>(i) / n);
    const std::complex<double> ratio = frequencyResponse(f, w) / idealFractionalResponse(f.alpha(), w);
    e.magnitude_db = std::max(e.magnitude_db, std::abs(20.0 * std::log10(std::abs(ratio))));
    e.phase_deg = std::max(e.phase_deg, std::abs(std::arg(ratio)) * 180.0 / M_PI);
  }
  return e;
}

OustaloupOptions withVariant(OustaloupVariant v, int order = 5) {
  OustaloupOptions o;
  o.variant = v;
  o.order = order;
  return o;
}

/// Continuous unit-step response of the zero-pole form, from its partial fractions (distinct
/// poles): G = D + sum r_i/(s + p_i), y(t) = D + sum r_i (1 - exp(-p_i t))/p_i. Long double,
/// and independent of the state-space code.
long double continuousStepResponse(const Oustaloup& f, long double t) {
  const auto& fs = f.factors();
  const long double K = f.gain();
  long double y = K;
  for (const auto& x : fs)
    if (!x.has_zero) y = 0.0L;
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const long double p = fs[i].pole;
    long double r = K;
    for (std::size_t j = 0; j < fs.size(); ++j) {
      r *= fs[j].has_zero ? static_cast<long double>(fs[j].zero) - p : static_cast<long double>(fs[j].pole);
      if (j != i) r /= static_cast<long double>(fs[j].pole) - p;
    }
    y += r / p * -std::expm1(-p * t);
  }
  return y;
}

const std::vector<double> kFractionalOrders = {0.3, 0.5, 0.712, 0.95, -0.3, -0.5, -0.778, -0.95};
const std::vector<double> kAllOrders = {0.3, 0.712, -0.5, -0.778, 1.0, -1.0, 1.5, -1.5, 1.2, -1.712};

// ----------------------------------------------------------------------------------------
// Grunwald-Letnikov
// ----------------------------------------------------------------------------------------

TEST(GrunwaldLetnikov, WeightsAreTheSignedBinomialCoefficients) {
  for (double a : {0.3, 0.712, 1.5, -0.778, -1.5}) {
    const GrunwaldLetnikov op(a, 1e-3, 1000);
    // w_j = Gamma(j - alpha)/(Gamma(-alpha) Gamma(j + 1)), j small enough for tgamma.
    for (int j = 0; j < 30; ++j)
      EXPECT_NEAR(op.weights()[j], std::tgamma(j - a) / (std::tgamma(-a) * std::tgamma(j + 1.0)), 1e-13) << a << " " << j;
    // Partial sums: sum_{j<=m} w_j = Gamma(m + 1 - alpha)/(Gamma(1 - alpha) Gamma(m + 1)), m = 999:
    // checks the whole recurrence, not only its start.
    double sum = 0.0;
    for (double w : op.weights()) sum += w;
    const double exact = std::exp(std::lgamma(1000.0 - a) - std::lgamma(1000.0)) / std::tgamma(1.0 - a);
    EXPECT_NEAR(sum, exact, 1e-12 * std::max(1.0, std::abs(exact))) << a;
  }
}

TEST(GrunwaldLetnikov, OrderOneIsTheBackwardDifferenceExactly) {
  const double h = 1e-3;
  const GrunwaldLetnikov op(1.0, h, 50);
  EXPECT_EQ(op.weights()[0], 1.0);
  EXPECT_EQ(op.weights()[1], -1.0);
  for (int j = 2; j < 50; ++j) EXPECT_EQ(op.weights()[j], 0.0) << j;
  GrunwaldLetnikovState s(op);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  double previous = 0.0;  // zero history before the first sample
  for (int n = 0; n < 200; ++n) {
    const double x = u(rng);
    EXPECT_DOUBLE_EQ(step(op, s, x), (x - previous) / h) << n;
    previous = x;
  }
}

TEST(GrunwaldLetnikov, OrderMinusOneIsTheRectangleSumExactly) {
  // alpha = -1: every weight is exactly 1, the output is h sum_{j<L} x_{n-j}: the right-endpoint
  // rectangle rule over the last L samples (a sliding window once n >= L). With integer samples
  // and h a power of 2 every operation is exact.
  const double h = 1.0 / 64.0;
  const int L = 16;
  const GrunwaldLetnikov op(-1.0, h, L);
  for (double w : op.weights()) EXPECT_EQ(w, 1.0);
  GrunwaldLetnikovState s(op);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(-1000, 1000);
  std::vector<double> x;
  for (int n = 0; n < 100; ++n) {
    x.push_back(u(rng));
    double window = 0.0;
    for (int j = std::max(0, n - L + 1); j <= n; ++j) window += x[j];
    EXPECT_EQ(step(op, s, x.back()), h * window) << n;
  }
}

TEST(GrunwaldLetnikov, DerivativesAndIntegralsOfPowersMatchTheGammaFormula) {
  // Full memory, h = 1e-3, at t = 1: the GL error is first order, measured below 2.7 h for every
  // case here (largest: the integral of order 1.5 of t^2).
  const double h = 1e-3;
  const int n = 1000;
  for (double a : {0.3, 0.5, 0.712, 1.2, 1.5, 1.8, -0.3, -0.778, -1.5})
    for (int k : {1, 2}) {
      const double y = glAt(a, h, n + 1, n, [k](double t) { return std::pow(t, k); });
      const double exact = powerLaw(a, k, 1.0);
      EXPECT_LT(std::abs(y - exact), 3.0 * h * std::abs(exact)) << "alpha " << a << " k " << k;
    }
}

TEST(GrunwaldLetnikov, IntegralOfUnitStepIsThePowerLaw) {
  // I^lambda 1 = t^lambda / Gamma(1 + lambda). The GL sum is h^lambda Gamma(n+1+lambda) /
  // (Gamma(1+lambda) Gamma(n+1)), relative error ~ lambda (lambda + 1)/(2n).
  const double h = 1e-3;
  for (double lambda : {0.3, 0.5, 0.778, 1.5})
    for (double t : {0.25, 0.5, 1.0}) {
      const int n = static_cast<int>(std::lround(t / h));
      const double y = glAt(-lambda, h, n + 1, n, [](double) { return 1.0; });
      const double exact = std::pow(t, lambda) / std::tgamma(1.0 + lambda);
      const double predicted = lambda * (lambda + 1.0) / (2.0 * n);
      EXPECT_NEAR(y / exact - 1.0, predicted, 0.05 * predicted) << lambda << " " << t;
    }
}

TEST(GrunwaldLetnikov, ErrorIsFirstOrderInTheStep) {
  struct Case {
    double alpha;
    int k;
  };
  for (const Case c : {Case{0.5, 1}, Case{0.712, 2}, Case{1.5, 1}, Case{-0.778, 0}, Case{-0.778, 2}}) {
    std::vector<double> err;
    for (int n : {100, 200, 400, 800, 1600}) {
      const double h = 1.0 / n;
      const double y = glAt(c.alpha, h, n + 1, n, [c](double t) { return std::pow(t, c.k); });
      err.push_back(std::abs(y - powerLaw(c.alpha, c.k, 1.0)));
    }
    for (std::size_t i = 1; i < err.size(); ++i) {
      const double order = std::log2(err[i - 1] / err[i]);
      EXPECT_NEAR(order, 1.0, 0.02) << "alpha " << c.alpha << " k " << c.k << " halving " << i;
    }
  }
}

TEST(GrunwaldLetnikov, ShortMemoryErrorShrinksWithMemoryWithinPodlubnysBound) {
  // D^alpha t^2 at t = 1, h = 1e-3 (1001 samples). For alpha in (0, 1) the weights beyond w_0 are
  // negative and sum to -1, so dropping j >= L changes the result by at most
  //   M h^-alpha sum_{j>=L} |w_j| = M h^-alpha sum_{j<L} w_j = M h^-alpha Gamma(L - alpha)/(Gamma(1 - alpha) Gamma(L)),
  // M = max |x| = 1: the discrete form of Podlubny's (1999, Sec. 7.3) M (L h)^-alpha/|Gamma(1 - alpha)|.
  const double h = 1e-3;
  const int n = 1000;
  auto f = [](double t) { return t * t; };
  for (double a : {0.3, 0.712}) {
    const double full = glAt(a, h, n + 1, n, f);
    double previous = INFINITY;
    for (int L : {10, 30, 100, 300, 1000}) {
      const double err = std::abs(glAt(a, h, L, n, f) - full);
      const double bound = std::pow(h, -a) * std::exp(std::lgamma(L - a) - std::lgamma(L)) / std::tgamma(1.0 - a);
      EXPECT_LE(err, bound) << a << " " << L;
      EXPECT_LT(err, previous) << a << " " << L;
      previous = err;
    }
    // Memory >= number of samples: the full GL sum (to round-off; the dot product's grouping
    // depends on its length).
    EXPECT_NEAR(glAt(a, h, n + 1, n, f), glAt(a, h, 5000, n, f), 1e-14 * std::abs(full));
  }
  // The integral keeps memory longer: the short-memory error of I^0.778 of a step is the whole
  // dropped tail h^lambda sum_{j>=L} w_j, positive and shrinking to 0 as L reaches n + 1.
  const double lambda = 0.778;
  const double full = glAt(-lambda, h, n + 1, n, [](double) { return 1.0; });
  double previous = INFINITY;
  for (int L : {10, 100, 500, 900, 1000}) {
    const double err = full - glAt(-lambda, h, L, n, [](double) { return 1.0; });
    EXPECT_GT(err, 0.0) << L;
    EXPECT_LT(err, previous) << L;
    previous = err;
  }
}

TEST(GrunwaldLetnikov, RingBufferEqualsTheDirectSum) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int L : {1, 2, 7, 64}) {
    const double a = 0.712, h = 2e-3;
    const GrunwaldLetnikov op(a, h, L);
    GrunwaldLetnikovState s(op);
    std::vector<double> x;
    for (int n = 0; n < 300; ++n) {
      x.push_back(u(rng));
      const double y = step(op, s, x.back());
      long double direct = 0.0L;  // w_j computed independently, in long double
      long double w = 1.0L;
      for (int j = 0; j <= std::min(n, L - 1); ++j) {
        if (j > 0) w *= 1.0L - (a + 1.0L) / j;
        direct += w * x[n - j];
      }
      direct *= std::pow(static_cast<long double>(h), -a);
      EXPECT_NEAR(y, static_cast<double>(direct), 1e-12 * std::max(1.0L, std::abs(direct))) << L << " " << n;
    }
    EXPECT_EQ(s.steps, 300);
  }
}

// The FFT bands (lags >= kDirectLags) against a long-double direct sum: every memory shape
// (one partial band, exactly full bands, many bands, memory longer than the run), orders of
// both kinds and both sides of 1, over runs that cross the memory (steady-state truncation)
// and every band's block boundary. The tolerance is relative to the sum's own scale
// h^-alpha sum_j |w_j x_{n-j}|, the size of its round-off in any order of summation.
TEST(GrunwaldLetnikov, FftBandsGiveTheDirectSum) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  struct Case {
    int memory, steps;
  };
  for (const Case c : {Case{129, 1000}, Case{256, 1300}, Case{1000, 5000}, Case{4097, 9000}, Case{100001, 3000}})
    for (double a : {0.3, 0.712, 1.5, -0.3, -0.778, -1.5}) {
      const double h = 1e-3;
      const GrunwaldLetnikov op(a, h, c.memory);
      ASSERT_EQ(op.directLags(), GrunwaldLetnikov::kDirectLags);
      int bands = 0;
      for (long s = GrunwaldLetnikov::kDirectLags; s < c.memory; s *= 2) ++bands;
      ASSERT_EQ(op.bands(), bands);
      std::vector<long double> w(static_cast<std::size_t>(c.memory));  // independently, in long double
      w[0] = 1.0L;
      for (int j = 1; j < c.memory; ++j) w[j] = w[j - 1] * (1.0L - (a + 1.0L) / j);
      GrunwaldLetnikovState s(op);
      std::vector<double> x;
      double worst = 0.0;
      int checked = 0;
      for (int n = 0; n < c.steps; ++n) {
        // A smooth part (a controller's error) plus noise.
        x.push_back(std::sin(0.01 * n) + 0.3 * u(rng));
        const double y = step(op, s, x.back());
        const int r = n % GrunwaldLetnikov::kDirectLags;
        if (!(n < 300 || r == 0 || r == 1 || r == GrunwaldLetnikov::kDirectLags - 1 || n % 37 == 0)) continue;
        long double direct = 0.0L, size = 0.0L;
        for (int j = 0; j <= std::min(n, c.memory - 1); ++j) {
          direct += w[j] * x[n - j];
          size += std::abs(w[j] * x[n - j]);
        }
        const long double scale = std::pow(static_cast<long double>(h), -a);
        const double err = static_cast<double>(std::abs(y - scale * direct) / (scale * size));
        worst = std::max(worst, err);
        ++checked;
        ASSERT_LT(err, 1e-13) << "alpha " << a << " memory " << c.memory << " step " << n;
      }
      EXPECT_GT(checked, 300);
      RecordProperty("worst_relative_error", std::to_string(worst));
    }
}

TEST(GrunwaldLetnikov, FftBandStateResetsAndCopies) {
  // reset() forgets the bands' pending sums and past too; a copy continues independently.
  const GrunwaldLetnikov op(-0.778, 1e-3, 1000);
  ASSERT_GT(op.bands(), 0);
  GrunwaldLetnikovState s(op), fresh(op);
  for (int n = 0; n < 700; ++n) step(op, s, std::sin(0.1 * n));
  GrunwaldLetnikovState copy = s;
  s.reset();
  EXPECT_EQ(s.steps, 0);
  for (int n = 0; n < 3000; ++n) EXPECT_EQ(step(op, s, std::cos(0.2 * n)), step(op, fresh, std::cos(0.2 * n))) << n;
  GrunwaldLetnikovState again(op);
  for (int n = 0; n < 700; ++n) step(op, again, std::sin(0.1 * n));
  for (int n = 0; n < 2000; ++n) EXPECT_EQ(step(op, copy, std::sin(0.3 * n)), step(op, again, std::sin(0.3 * n))) << n;
}

TEST(GrunwaldLetnikov, ResetForgetsTheHistory) {
  const GrunwaldLetnikov op(0.5, 1e-3, 20);
  GrunwaldLetnikovState s(op), fresh(op);
  for (int n = 0; n < 50; ++n) step(op, s, std::sin(0.1 * n));
  s.reset();
  EXPECT_EQ(s.steps, 0);
  for (int n = 0; n < 30; ++n) EXPECT_EQ(step(op, s, std::cos(0.2 * n)), step(op, fresh, std::cos(0.2 * n)));
}

TEST(GrunwaldLetnikov, RejectsInvalidParametersNamingTheField) {
  expectInvalid([] { GrunwaldLetnikov(0.0, 1e-3, 10); }, {"alpha", "got 0"});
  expectInvalid([] { GrunwaldLetnikov(2.0, 1e-3, 10); }, {"alpha", "got 2"});
  expectInvalid([] { GrunwaldLetnikov(-2.5, 1e-3, 10); }, {"alpha", "got -2.5"});
  expectInvalid([] { GrunwaldLetnikov(NAN, 1e-3, 10); }, {"alpha", "nan"});
  expectInvalid([] { GrunwaldLetnikov(0.5, 0.0, 10); }, {"h", "got 0"});
  expectInvalid([] { GrunwaldLetnikov(0.5, -1e-3, 10); }, {"h", "got -0.001"});
  expectInvalid([] { GrunwaldLetnikov(0.5, INFINITY, 10); }, {"h", "inf"});
  expectInvalid([] { GrunwaldLetnikov(0.5, 1e-3, 0); }, {"memory", "got 0"});
  expectInvalid([] { GrunwaldLetnikov(0.5, 1e-3, GrunwaldLetnikov::kMaxMemory + 1); }, {"memory", "got 10000001"});
}

TEST(GrunwaldLetnikov, StateOfAnotherMemoryLengthIsRejected) {
  const GrunwaldLetnikov a(0.5, 1e-3, 10), b(0.5, 1e-3, 11);
  GrunwaldLetnikovState s(a);
  expectInvalid([&] { step(b, s, 1.0); }, {"state", "10", "11"});
}

// ----------------------------------------------------------------------------------------
// Oustaloup: frequency response
// ----------------------------------------------------------------------------------------

TEST(Oustaloup, ClassicMatchesTheFractionalPowerTwoDecadesInsideTheBand) {
  // Default band [1e-3, 1e6] rad/s, N = 5: measured at most 0.70 deg and 0.092 dB on
  // [0.1, 1e4] rad/s for these orders (the largest for |alpha| = 0.5).
  for (double a : kFractionalOrders) {
    const Oustaloup f(a);
    const BandError e = bandError(f, 1e-1, 1e4);
    EXPECT_LT(e.phase_deg, 0.75) << a;
    EXPECT_LT(e.magnitude_db, 0.1) << a;
  }
}

TEST(Oustaloup, OrdersAboveOneMatchTheFractionalPowerInsideTheBand) {
  // s^alpha = (band-limited s^n) s^(alpha - n): the lead/lag adds atan(omega_b/w) + atan(w/omega_h)
  // of phase error (0.57 deg two decades in) to that of the fractional part. Measured at most
  // 0.91 deg and 0.092 dB on [0.1, 1e4] rad/s.
  for (double a : {1.2, 1.5, 1.712, -1.2, -1.5, -1.778}) {
    const Oustaloup f(a);
    const BandError e = bandError(f, 1e-1, 1e4);
    EXPECT_LT(e.phase_deg, 1.0) << a;
    EXPECT_LT(e.magnitude_db, 0.1) << a;
  }
}

TEST(Oustaloup, IntegerPartIsTheBandLimitedLeadOrLag) {
  const OustaloupOptions o;
  const double wb = o.omega_b, wh = o.omega_h;
  // The classic formula with 2N+1 pairs evaluated at order +-1, computed here directly: its
  // product telescopes to the one pair the filter uses.
  auto classicFormula = [&](double a, double w) {
    const int N = o.order;
    const std::complex<double> s(0.0, w);
    std::complex<double> g = std::pow(wh, a);
    for (int k = -N; k <= N; ++k)
      g *= (s + wb * std::pow(wh / wb, (k + N + 0.5 - 0.5 * a) / (2 * N + 1))) /
           (s + wb * std::pow(wh / wb, (k + N + 0.5 + 0.5 * a) / (2 * N + 1)));
    return g;
  };
  const Oustaloup lead(1.0), lag(-1.0);
  ASSERT_EQ(lead.states(), 1);
  ASSERT_EQ(lag.states(), 1);
  EXPECT_EQ(lead.integerPart(), 1);
  EXPECT_EQ(lag.integerPart(), -1);
  for (double w : {1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6, 1e8}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> gl = wh * (s + wb) / (s + wh), gi = (s + wh) / (wh * (s + wb));
    EXPECT_LT(std::abs(frequencyResponse(lead, w) - gl), 1e-13 * std::abs(gl)) << w;
    EXPECT_LT(std::abs(frequencyResponse(lag, w) - gi), 1e-13 * std::abs(gi)) << w;
    EXPECT_LT(std::abs(classicFormula(1.0, w) - gl), 1e-11 * std::abs(gl)) << w;
    EXPECT_LT(std::abs(classicFormula(-1.0, w) - gi), 1e-11 * std::abs(gi)) << w;
    // Order 1.5 = the lead times the order-0.5 filter; order -1.5 = the lag times order -0.5.
    const Oustaloup f15(1.5), f05(0.5), fm15(-1.5), fm05(-0.5);
    EXPECT_NEAR(f15.fractionalPart(), 0.5, 1e-15);
    EXPECT_LT(std::abs(frequencyResponse(f15, w) - gl * frequencyResponse(f05, w)), 1e-12 * std::abs(frequencyResponse(f15, w)));
    EXPECT_LT(std::abs(frequencyResponse(fm15, w) - gi * frequencyResponse(fm05, w)), 1e-12 * std::abs(frequencyResponse(fm15, w)));
  }
}

TEST(Oustaloup, ErrorShrinksAsTheOrderGrows) {
  // In the band's centre (three decades inside each edge), where the ripple of the recursive
  // distribution dominates; closer to the edges the truncation error does not depend on N.
  for (double a : {0.3, 0.5, 0.712, -0.5, -0.778}) {
    BandError previous{INFINITY, INFINITY};
    for (int N = 1; N <= 7; ++N) {
      const BandError e = bandError(Oustaloup(a, withVariant(OustaloupVariant::Classic, N)), 1.0, 1e3);
      EXPECT_LT(e.phase_deg, previous.phase_deg) << a << " N " << N;
      EXPECT_LT(e.magnitude_db, previous.magnitude_db) << a << " N " << N;
      previous = e;
    }
    EXPECT_LT(previous.phase_deg, 0.15) << a;  // N = 7
  }
}

TEST(Oustaloup, RefinedIsAtLeastAsGoodNearTheBandEdges) {
  // Edge decades [omega_b, 10 omega_b] and [omega_h/10, omega_h], default band.
  const OustaloupOptions o;
  for (double a : {0.3, 0.5, 0.712, 0.95, 1.5, -0.3, -0.5, -0.778, -0.95, -1.5}) {
    const Oustaloup classic(a), refined(a, withVariant(OustaloupVariant::Refined));
    const BandError ch = bandError(classic, o.omega_h / 10, o.omega_h), rh = bandError(refined, o.omega_h / 10, o.omega_h);
    EXPECT_LE(rh.phase_deg, ch.phase_deg) << a;
    EXPECT_LE(rh.magnitude_db, ch.magnitude_db) << a;
    // The high edge is what the refinement is for: for |alpha| < 1, 2.8 to 50 times less phase error.
    if (std::abs(a) < 1) {
      EXPECT_LT(2.5 * rh.phase_deg, ch.phase_deg) << a;
    }
    // Low edge: for derivatives, and for integrals of order lambda >= 1/2 (see the next test).
    if (a > 0 || a <= -0.5) {
      const BandError cl = bandError(classic, o.omega_b, 10 * o.omega_b), rl = bandError(refined, o.omega_b, 10 * o.omega_b);
      EXPECT_LE(rl.phase_deg, cl.phase_deg) << a;
      EXPECT_LE(rl.magnitude_db, cl.magnitude_db) << a;
    }
  }
}

TEST(Oustaloup, RefinedIntegralKeepsIntegratingBelowTheBand) {
  // A refined integral is s^-1 times the refined filter of order 1 - lambda: below the band it
  // falls at -20 dB/decade like 1/s (integral action), where the classic one levels off at
  // omega_b^-lambda. Near the low edge its phase error is thus about (1 - lambda) 90 deg instead
  // of lambda 90 deg: smaller for lambda > 1/2, larger for lambda < 1/2.
  for (double lambda : {0.3, 0.5, 0.778, 0.95}) {
    const Oustaloup classic(-lambda), refined(-lambda, withVariant(OustaloupVariant::Refined));
    const double rr = std::abs(frequencyResponse(refined, 1e-5)) / std::abs(frequencyResponse(refined, 1e-4));
    const double rc = std::abs(frequencyResponse(classic, 1e-5)) / std::abs(frequencyResponse(classic, 1e-4));
    EXPECT_NEAR(rr, 10.0, 0.1) << lambda;
    EXPECT_NEAR(rc, 1.0, 0.01) << lambda;
  }
  const OustaloupOptions o;
  const BandError cl = bandError(Oustaloup(-0.3), o.omega_b, 10 * o.omega_b);
  const BandError rl = bandError(Oustaloup(-0.3, withVariant(OustaloupVariant::Refined)), o.omega_b, 10 * o.omega_b);
  EXPECT_GT(rl.phase_deg, 2.0 * cl.phase_deg);  // measured 31.7 vs 13.7 deg
}

TEST(Oustaloup, RefinedHasTheDocumentedMidBandGainOffset) {
  // (d/b)^g at the band's centre, g the order the refined filter is built for (alpha, or
  // alpha + 1 for an integral), and no phase offset there.
  const OustaloupOptions o = withVariant(OustaloupVariant::Refined);
  const double centre = std::sqrt(o.omega_b * o.omega_h);
  for (double a : {0.3, 0.712, -0.778, -0.3}) {
    const Oustaloup f(a, o);
    const double g = a > 0 ? a : a + 1.0;
    const std::complex<double> ratio = frequencyResponse(f, centre) / idealFractionalResponse(a, centre);
    EXPECT_NEAR(20 * std::log10(std::abs(ratio)), 20 * g * std::log10(o.d / o.b), 0.05) << a;
    EXPECT_LT(std::abs(std::arg(ratio)) * 180 / M_PI, 0.5) << a;
  }
}

TEST(Oustaloup, DefaultsCoverTheRobotsLoopFrequencies) {
  // The loops of the paper's robot reach a few 1e3 rad/s (module 2); a 2 s run sees little
  // below 0.1 rad/s: the Table-2 FOPID orders mu = 0.712 and lambda = 0.778 must be accurate
  // over [0.1, 1e4] rad/s with the defaults (and are within 1.2 deg down to 0.05 rad/s).
  const OustaloupOptions o;
  EXPECT_LE(o.omega_b, 1e-3);
  EXPECT_GE(o.omega_h, 1e6);
  EXPECT_EQ(o.order, 5);
  for (double a : {0.712, -0.778}) {
    const BandError e = bandError(Oustaloup(a), 0.1, 1e4);
    EXPECT_LT(e.phase_deg, 0.7) << a;
    EXPECT_LT(e.magnitude_db, 0.1) << a;
  }
}

TEST(Oustaloup, RejectsInvalidOptionsNamingTheField) {
  auto with = [](auto change) {
    OustaloupOptions o;
    change(o);
    return o;
  };
  expectInvalid([] { Oustaloup(0.0); }, {"alpha", "got 0"});
  expectInvalid([] { Oustaloup(-2.0); }, {"alpha", "got -2"});
  expectInvalid([&] { Oustaloup(0.5, with([](OustaloupOptions& o) { o.omega_b = 0.0; })); }, {"omega_b", "got 0"});
  expectInvalid([&] { Oustaloup(0.5, with([](OustaloupOptions& o) { o.omega_h = 1e-4; })); }, {"omega_h", "got 0.0001"});
  expectInvalid([&] { Oustaloup(0.5, with([](OustaloupOptions& o) { o.order = 0; })); }, {"order", "got 0"});
  expectInvalid([&] { Oustaloup(0.5, with([](OustaloupOptions& o) { o.b = -1.0; })); }, {"b", "got -1"});
  expectInvalid([&] { Oustaloup(0.5, with([](OustaloupOptions& o) { o.d = NAN; })); }, {"d", "nan"});
  // The refined filter's denominator has complex roots when b omega_h < 2 d sqrt(g (1 - g)).
  expectInvalid(
      [&] {
        Oustaloup(0.5, with([](OustaloupOptions& o) {
                    o.variant = OustaloupVariant::Refined;
                    o.omega_b = 1e-4;
                    o.omega_h = 0.5;
                  }));
      },
      {"omega_h", "got 0.5"});
  EXPECT_EQ(parseOustaloupVariant(toString(OustaloupVariant::Refined)), OustaloupVariant::Refined);
  EXPECT_EQ(parseOustaloupVariant("classic"), OustaloupVariant::Classic);
  expectInvalid([] { parseOustaloupVariant("crone"); }, {"crone"});
}

// ----------------------------------------------------------------------------------------
// Oustaloup: realisation and discretisation
// ----------------------------------------------------------------------------------------

TEST(Oustaloup, StateSpaceResponseEqualsTheZeroPoleProduct) {
  // To round-off relative to |G(jw)| + |D|: a realisation with feedthrough D computes a small
  // low-frequency gain of a derivative as D u + C x, a difference, so its relative accuracy at w
  // is eps |D|/|G(jw)| at best (eps (omega_h/w)^alpha); the zero-pole product has no such limit.
  // Measured at most 1.5e-15 for the classic filters, 1.2e-11 for the refined integrals (whose
  // derivative-type part is integrated by the slow pole p2 afterwards).
  for (double a : kAllOrders)
    for (auto v : {OustaloupVariant::Classic, OustaloupVariant::Refined}) {
      const Oustaloup f(a, withVariant(v));
      const StateSpace ss = realize(f);
      ASSERT_EQ(ss.states(), f.states());
      for (int i = 0; i <= 130; ++i) {
        const double w = std::pow(10.0, -5.0 + 0.1 * i);
        const std::complex<double> g = frequencyResponse(f, w);
        EXPECT_LT(std::abs(frequencyResponse(ss, w) - g), 1e-10 * (std::abs(g) + std::abs(ss.D))) << a << " " << toString(v) << " " << w;
      }
      // Inside the band, for orders up to 1, also relative to |G| itself.
      if (std::abs(a) <= 1.0) {
        for (double w : {1e-3, 1e-1, 1e1, 1e3, 1e5})
          EXPECT_LT(std::abs(frequencyResponse(ss, w) / frequencyResponse(f, w) - 1.0), 1e-7) << a << " " << w;
      }
    }
}

TEST(Oustaloup, RealisationIsStableWithNegativeRealPoles) {
  for (double a : kAllOrders)
    for (auto v : {OustaloupVariant::Classic, OustaloupVariant::Refined}) {
      const Oustaloup f(a, withVariant(v));
      const StateSpace ss = realize(f);
      const DiscreteStateSpace dz = discretize(ss, 1e-4);
      // The cascade is exactly lower triangular with the poles on its diagonal, and so is its
      // zero-order hold, with exp(-p Ts) in (0, 1).
      EXPECT_TRUE(ss.A.isLowerTriangular(0.0)) << a;
      EXPECT_TRUE(dz.A.isLowerTriangular(1e-15 * dz.A.norm())) << a;
      std::vector<double> diagonal, poles, discrete;
      for (int i = 0; i < ss.states(); ++i) {
        diagonal.push_back(-ss.A(i, i));
        poles.push_back(f.factors()[i].pole);
        EXPECT_GT(f.factors()[i].pole, 0.0) << a;
        discrete.push_back(dz.A(i, i));
        EXPECT_NEAR(dz.A(i, i), std::exp(ss.A(i, i) * 1e-4), 1e-13) << a;
        EXPECT_GE(dz.A(i, i), 0.0);
        EXPECT_LT(dz.A(i, i), 1.0);
      }
      std::sort(diagonal.begin(), diagonal.end());
      std::sort(poles.begin(), poles.end());
      EXPECT_EQ(diagonal, poles) << a;
      // Independently of the structure, a general eigensolver (no balancing in Eigen) finds
      // real negative eigenvalues equal to the poles. Skipped with the integer lag
      // (alpha <= -1): its DC gain omega_h/omega_b = 1e9 couples its slow state to every
      // other one and the unbalanced QR iteration loses digits of the smallest eigenvalues.
      if (a <= -1.0) continue;
      const Eigen::EigenSolver<Eigen::MatrixXd> es(ss.A, false);
      std::vector<double> eig;
      for (int i = 0; i < ss.states(); ++i) {
        const std::complex<double> l = es.eigenvalues()[i];
        EXPECT_LT(l.real(), 0.0) << a;
        EXPECT_LE(std::abs(l.imag()), 1e-9 * std::abs(l.real())) << a;
        eig.push_back(-l.real());
      }
      std::sort(eig.begin(), eig.end());
      for (std::size_t i = 0; i < eig.size(); ++i) EXPECT_NEAR(eig[i], poles[i], 1e-9 * poles[i]) << a << " " << toString(v);
    }
}

TEST(Oustaloup, ZeroOrderHoldIsStepInvariant) {
  // A held unit step is what the ZOH equivalent is exact for: its response equals the continuous
  // step response at every sample, at any Ts (here to 1e-9 of |y| + |D| over 1e4 samples).
  for (double a : {0.712, -0.778, 0.5, 1.5, -1.5, 1.0, -1.0})
    for (auto v : {OustaloupVariant::Classic, OustaloupVariant::Refined}) {
      const Oustaloup f(a, withVariant(v));
      for (double Ts : {1e-3, 1e-4}) {
        const DiscreteStateSpace dz = discretize(realize(f), Ts);
        DiscreteState st(dz);
        const int n = static_cast<int>(std::lround(1.0 / Ts));
        double worst = 0.0;
        for (int k = 0; k <= n; ++k) {
          const double y = step(dz, st, 1.0);
          const long double yc = continuousStepResponse(f, k * static_cast<long double>(Ts));
          worst = std::max(worst, static_cast<double>(std::abs(y - yc) / (std::abs(yc) + std::abs(dz.D))));
        }
        EXPECT_LT(worst, 1e-9) << a << " " << toString(v) << " Ts " << Ts;
      }
    }
}

TEST(Oustaloup, TustinStepResponseConvergesAsTheSampleTimeShrinks) {
  // Over t in [0.01, 0.1] s. Tustin treats the step's jump as a ramp over the first sample, an
  // O(Ts) error; at Ts = 1e-4 the poles near 8e5 s^-1 also map to z ~ -0.95 and still ring.
  DiscretizationOptions tustin;
  tustin.method = Discretization::Tustin;
  for (double a : {0.712, -0.778}) {
    const Oustaloup f(a);
    const StateSpace ss = realize(f);
    std::vector<double> err;
    for (double Ts : {1e-4, 1e-5, 1e-6}) {
      const DiscreteStateSpace dz = discretize(ss, Ts, tustin);
      DiscreteState st(dz);
      const int n = static_cast<int>(std::lround(0.1 / Ts)), every = static_cast<int>(std::lround(0.01 / Ts));
      double worst = 0.0;
      for (int k = 0; k <= n; ++k) {
        const double y = step(dz, st, 1.0);
        if (k > 0 && k % every == 0) {
          const long double yc = continuousStepResponse(f, k * static_cast<long double>(Ts));
          worst = std::max(worst, static_cast<double>(std::abs(y - yc) / std::abs(yc)));
        }
      }
      err.push_back(worst);
    }
    EXPECT_LT(5.0 * err[1], err[0]) << a;
    EXPECT_LT(5.0 * err[2], err[1]) << a;
    EXPECT_LT(err[2], 1e-4) << a;
  }
}

TEST(Oustaloup, TustinMatchesTheContinuousResponseAtTheWarpedFrequency) {
  // Plain Tustin: H(exp(j w Ts)) = G(j (2/Ts) tan(w Ts/2)); prewarped at w0: H = G(j w0) at w0.
  const double Ts = 1e-3;
  const Oustaloup f(0.712, withVariant(OustaloupVariant::Classic));
  const StateSpace ss = realize(f);
  DiscretizationOptions plain, warped;
  plain.method = warped.method = Discretization::Tustin;
  warped.prewarp = 1e3;
  const DiscreteStateSpace dp = discretize(ss, Ts, plain), dw = discretize(ss, Ts, warped);
  for (double w : {0.1, 10.0, 300.0, 1e3, 3e3}) {
    const std::complex<double> g = frequencyResponse(f, 2.0 / Ts * std::tan(0.5 * w * Ts));
    EXPECT_LT(std::abs(frequencyResponse(dp, w) - g), 1e-9 * std::abs(g)) << w;
  }
  const std::complex<double> g0 = frequencyResponse(f, 1e3);
  EXPECT_LT(std::abs(frequencyResponse(dw, 1e3) - g0), 1e-9 * std::abs(g0));
  EXPECT_GT(std::abs(frequencyResponse(dp, 1e3) - g0), 1e-3 * std::abs(g0));  // warping is visible
}

TEST(Oustaloup, StepResponseFollowsTheFractionalDerivativeAndIntegralOfAStep) {
  // D^alpha 1 = t^-alpha/Gamma(1 - alpha), I^lambda 1 = t^lambda/Gamma(1 + lambda), for t in
  // [1e-4, 1] s (the time scales of the band [1, 1e4] rad/s). Classic filter, default band.
  // The derivative's step response ripples in log t (+-2.5 %, the time-domain image of the
  // recursive distribution, measured at most 2.9 %); the integral's is smooth (0.5 %).
  for (double a : {0.5, 0.712, -0.5, -0.778}) {
    const Oustaloup f(a);
    double worst = 0.0;
    for (int i = 0; i <= 40; ++i) {
      const double t = 1e-4 * std::pow(10.0, 0.1 * i);
      const double exact = std::pow(t, -a) / std::tgamma(1.0 - a);
      worst = std::max(worst, std::abs(static_cast<double>(continuousStepResponse(f, t)) / exact - 1.0));
    }
    EXPECT_LT(worst, a > 0 ? 0.03 : 0.006) << a;
  }
}

TEST(FractionalStateSpace, DiscretizeRejectsBadSampleTimeAndPrewarp) {
  const StateSpace ss = realize(Oustaloup(0.5));
  expectInvalid([&] { discretize(ss, 0.0); }, {"Ts", "got 0"});
  expectInvalid([&] { discretize(ss, -1e-3); }, {"Ts", "got -0.001"});
  DiscretizationOptions o;
  o.method = Discretization::Tustin;
  o.prewarp = 4000.0;  // pi/Ts = 3141.6
  expectInvalid([&] { discretize(ss, 1e-3, o); }, {"prewarp", "got 4000"});
  StateSpace bad = ss;
  bad.B.resize(3);
  expectInvalid([&] { discretize(bad, 1e-3); }, {"system"});
}

TEST(FractionalStateSpace, StateOfAnotherSizeIsRejectedAndResetRestarts) {
  const DiscreteStateSpace a = discretize(realize(Oustaloup(0.5)), 1e-3), b = discretize(realize(Oustaloup(1.5)), 1e-3);
  DiscreteState s(a), fresh(a);
  expectInvalid([&] { step(b, s, 1.0); }, {"state", "11", "12"});
  for (int k = 0; k < 20; ++k) step(a, s, 1.0);
  s.reset();
  for (int k = 0; k < 20; ++k) EXPECT_EQ(step(a, s, std::sin(k)), step(a, fresh, std::sin(k)));
}

}  // namespace
}  // namespace cdcr
