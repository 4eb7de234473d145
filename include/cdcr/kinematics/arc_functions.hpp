// Stable evaluation of the constant-curvature arc functions and their first two
// derivatives, exact at and near zero bending.
//
// Every closed form of the paper (Eqs. 3, 4, 8 and Appendices A, B) is built from
// four entire functions of the bending angle x:
//
//   f0(x) = sin x / x              (axial coordinate of an arc of unit length)
//   f1(x) = (1 - cos x) / x        (transverse coordinate of an arc of unit length)
//   g1(x) = (x - sin x) / x^2      (transverse coordinate of the arc's centroid)
//   g2(x) = (1 - cos x) / x^2      (axial coordinate of the arc's centroid)
//
// Written as quotients they lose all digits to cancellation for small x (the paper
// sidesteps x = 0 by substituting 0.002 rad, which is already far inside the region
// where the closed forms are wrong in double precision; docs/errata.md, 1). Here
// |x| < kSeriesThreshold uses the Maclaurin series, summed by Horner's rule to full
// double precision, and larger |x| the closed forms, whose cancellation error is a few
// ulp there. Both branches agree to ~1e-16 at the switch (tested to 2e-15).
#pragma once

#include <array>
#include <cmath>

namespace cdcr::arc {

/// A scalar function value with its first and second derivative.
struct Jet {
  double v = 0.0;   ///< f(x)
  double d1 = 0.0;  ///< f'(x)
  double d2 = 0.0;  ///< f''(x)
};

/// The four arc functions at one angle (see the file comment).
struct ArcFunctions {
  Jet f0;  ///< sin x / x
  Jet f1;  ///< (1 - cos x) / x
  Jet g1;  ///< (x - sin x) / x^2
  Jet g2;  ///< (1 - cos x) / x^2
};

/// Below this |x| [rad] the series branch is used.
inline constexpr double kSeriesThreshold = 2.0;
/// Terms of each series; at |x| = 2 the first omitted term of the second
/// derivative is below 1e-18.
inline constexpr int kSeriesTerms = 14;

namespace detail {

constexpr double factorial(int n) {
  double r = 1.0;
  for (int i = 2; i <= n; ++i) r *= i;
  return r;
}

// Coefficients of a series sum_n a_n x^(2n + P) with a_n = (-1)^n / (2n + P + Offset)! and
// of its first two derivatives, as polynomials in y = x^2 (see evalSeries).
template <int P, int Offset>
struct SeriesCoefficients {
  std::array<double, kSeriesTerms> v{}, d1{}, d2{};
  constexpr SeriesCoefficients() {
    for (int n = 0; n < kSeriesTerms; ++n) {
      const double a = (n % 2 == 0 ? 1.0 : -1.0) / factorial(2 * n + P + Offset);
      const double k = 2.0 * n + P;  // power of x
      v[n] = a;
      d1[n] = a * k;            // f'  = sum a k x^(k-1)
      d2[n] = a * k * (k - 1);  // f'' = sum a k (k-1) x^(k-2)
    }
  }
};

// Horner's rule for sum_{First <= n < Terms} coef[n] y^(n - First).
template <int First, int Terms>
inline double horner(const std::array<double, kSeriesTerms>& coef, double y) {
  double acc = coef[Terms - 1];
  for (int n = Terms - 2; n >= First; --n) acc = acc * y + coef[n];
  return acc;
}

// f = sum a_n x^(2n+P), P = 0 (even f) or 1 (odd f): value and derivatives, y = x^2.
//   even: f = H0(y),   f' = x H1'(y), f'' = H2'(y)   (primed: sums from n = 1, shifted)
//   odd:  f = x H0(y), f' = H1(y),    f'' = x H2'(y)
// Terms: how many terms to sum; fewer suffice for small |x| (see evalSeries).
template <int P, int Offset, int Terms>
inline Jet evalSeriesN(double x) {
  static constexpr SeriesCoefficients<P, Offset> c{};
  const double y = x * x;
  if constexpr (P == 0)
    return {horner<0, Terms>(c.v, y), x * horner<1, Terms>(c.d1, y), horner<1, Terms>(c.d2, y)};
  else
    return {x * horner<0, Terms>(c.v, y), horner<0, Terms>(c.d1, y), x * horner<1, Terms>(c.d2, y)};
}

// The first omitted term (with the derivative factor k^2) is below 1e-17 relative in each
// tier: |x| < 0.25: 6 terms; |x| < 1: 10 terms; |x| < 2: all 14.
template <int P, int Offset>
inline Jet evalSeries(double x) {
  const double ax = std::abs(x);
  if (ax < 0.25) return evalSeriesN<P, Offset, 6>(x);
  if (ax < 1.0) return evalSeriesN<P, Offset, 10>(x);
  return evalSeriesN<P, Offset, kSeriesTerms>(x);
}

}  // namespace detail

/// All four arc functions with derivatives at x [rad], given s = sin x and c = cos x
/// (passed in so that callers that need sin and cos anyway compute them once).
///
/// Only g1 and g2 are summed as series; f0 and f1 follow from the exact identities
/// f0 = 1 - x g1 and f1 = x g2 (products, no cancellation), differentiated by the
/// product rule: f0' = -g1 - x g1', f0'' = -2 g1' - x g1'', f1' = g2 + x g2', f1'' = 2 g2' + x g2''.
inline ArcFunctions arcFunctions(double x, double s, double c) {
  ArcFunctions r;
  if (std::abs(x) < kSeriesThreshold) {
    r.g1 = detail::evalSeries<1, 2>(x);  // (x - sin x)/x^2 = sum (-1)^n x^(2n+1)/(2n+3)!
    r.g2 = detail::evalSeries<0, 2>(x);  // (1 - cos x)/x^2 = sum (-1)^n x^(2n)/(2n+2)!
    r.f0 = {1.0 - x * r.g1.v, -r.g1.v - x * r.g1.d1, -2.0 * r.g1.d1 - x * r.g1.d2};
    r.f1 = {x * r.g2.v, r.g2.v + x * r.g2.d1, 2.0 * r.g2.d1 + x * r.g2.d2};
    return r;
  }
  const double x2 = x * x, x3 = x2 * x, x4 = x2 * x2;
  const double omc = 1.0 - c;
  r.f0 = {s / x, (x * c - s) / x2, (2.0 * s - 2.0 * x * c - x2 * s) / x3};
  r.f1 = {omc / x, (x * s - omc) / x2, (x2 * c - 2.0 * x * s + 2.0 * omc) / x3};
  r.g1 = {(x - s) / x2, (2.0 * s - x - x * c) / x3, (2.0 * x + 4.0 * x * c + x2 * s - 6.0 * s) / x4};
  r.g2 = {omc / x2, (x * s - 2.0 * omc) / x3, (x2 * c - 4.0 * x * s + 6.0 * omc) / x4};
  return r;
}

/// Convenience overload that computes sin and cos itself.
inline ArcFunctions arcFunctions(double x) { return arcFunctions(x, std::sin(x), std::cos(x)); }

}  // namespace cdcr::arc
