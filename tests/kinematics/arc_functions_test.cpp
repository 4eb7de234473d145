// The arc functions f0, f1, g1, g2 and their derivatives: exact limits at zero, agreement
// of the series and closed-form branches, derivatives against finite differences.
#include "cdcr/kinematics/arc_functions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cdcr::arc {
namespace {

// Reference values in long double (64-bit mantissa) from the closed forms, valid away from 0.
struct Ref {
  long double f0, f1, g1, g2;          // values
  long double f0d, f1d, g1d, g2d;      // first derivatives
  long double f0dd, f1dd, g1dd, g2dd;  // second derivatives
};
Ref closedFormLong(long double x) {
  const long double s = std::sin(x), c = std::cos(x), x2 = x * x, x3 = x2 * x, x4 = x2 * x2, omc = 1 - c;
  return {s / x,
          omc / x,
          (x - s) / x2,
          omc / x2,
          (x * c - s) / x2,
          (x * s - omc) / x2,
          (2 * s - x - x * c) / x3,
          (x * s - 2 * omc) / x3,
          (2 * s - 2 * x * c - x2 * s) / x3,
          (x2 * c - 2 * x * s + 2 * omc) / x3,
          (2 * x + 4 * x * c + x2 * s - 6 * s) / x4,
          (x2 * c - 4 * x * s + 6 * omc) / x4};
}

TEST(ArcFunctions, ExactLimitsAtZero) {
  const ArcFunctions a = arcFunctions(0.0);
  EXPECT_EQ(a.f0.v, 1.0);
  EXPECT_EQ(a.f0.d1, 0.0);
  EXPECT_DOUBLE_EQ(a.f0.d2, -1.0 / 3.0);
  EXPECT_EQ(a.f1.v, 0.0);
  EXPECT_DOUBLE_EQ(a.f1.d1, 0.5);
  EXPECT_EQ(a.f1.d2, 0.0);
  EXPECT_EQ(a.g1.v, 0.0);
  EXPECT_DOUBLE_EQ(a.g1.d1, 1.0 / 6.0);
  EXPECT_EQ(a.g1.d2, 0.0);
  EXPECT_DOUBLE_EQ(a.g2.v, 0.5);
  EXPECT_EQ(a.g2.d1, 0.0);
  EXPECT_DOUBLE_EQ(a.g2.d2, -1.0 / 12.0);
}

TEST(ArcFunctions, ValuesAtZeroEqualLimitFromPlusMinus1e8) {
  const ArcFunctions z = arcFunctions(0.0), p = arcFunctions(1e-8), m = arcFunctions(-1e-8);
  const Jet ArcFunctions::*fs[] = {&ArcFunctions::f0, &ArcFunctions::f1, &ArcFunctions::g1, &ArcFunctions::g2};
  for (auto f : fs) {
    EXPECT_NEAR((z.*f).v, 0.5 * ((p.*f).v + (m.*f).v), 1e-16);
    EXPECT_NEAR((z.*f).d1, 0.5 * ((p.*f).d1 + (m.*f).d1), 1e-16);
    EXPECT_NEAR((z.*f).d2, 0.5 * ((p.*f).d2 + (m.*f).d2), 1e-16);
    EXPECT_NEAR((p.*f).v, (m.*f).v, 1e-8);  // continuous through 0
  }
}

TEST(ArcFunctions, SeriesBranchMatchesLongDoubleClosedForm) {
  // Inside the series region, compare with the closed forms evaluated in extended
  // precision (trustworthy for |x| >= 0.3, where they lose at most ~5 of 19 digits).
  for (double x = 0.3; x < kSeriesThreshold; x += 0.0137) {
    for (double sx : {x, -x}) {
      const ArcFunctions a = arcFunctions(sx);
      const Ref r = closedFormLong(sx);
      EXPECT_NEAR(a.f0.v, static_cast<double>(r.f0), 4e-16) << sx;
      EXPECT_NEAR(a.f1.v, static_cast<double>(r.f1), 4e-16) << sx;
      EXPECT_NEAR(a.g1.v, static_cast<double>(r.g1), 4e-16) << sx;
      EXPECT_NEAR(a.g2.v, static_cast<double>(r.g2), 4e-16) << sx;
      EXPECT_NEAR(a.f0.d1, static_cast<double>(r.f0d), 1e-15) << sx;
      EXPECT_NEAR(a.f1.d1, static_cast<double>(r.f1d), 1e-15) << sx;
      EXPECT_NEAR(a.g1.d1, static_cast<double>(r.g1d), 1e-15) << sx;
      EXPECT_NEAR(a.g2.d1, static_cast<double>(r.g2d), 1e-15) << sx;
      EXPECT_NEAR(a.f0.d2, static_cast<double>(r.f0dd), 1e-15) << sx;
      EXPECT_NEAR(a.f1.d2, static_cast<double>(r.f1dd), 1e-15) << sx;
      EXPECT_NEAR(a.g1.d2, static_cast<double>(r.g1dd), 1e-15) << sx;
      EXPECT_NEAR(a.g2.d2, static_cast<double>(r.g2dd), 1e-15) << sx;
    }
  }
}

TEST(ArcFunctions, BranchesAgreeAtTheSwitch) {
  const double below = std::nextafter(kSeriesThreshold, 0.0);
  const ArcFunctions a = arcFunctions(below), b = arcFunctions(kSeriesThreshold);
  EXPECT_NEAR(a.f0.v, b.f0.v, 2e-15);
  EXPECT_NEAR(a.f1.v, b.f1.v, 2e-15);
  EXPECT_NEAR(a.g1.v, b.g1.v, 2e-15);
  EXPECT_NEAR(a.g2.v, b.g2.v, 2e-15);
  EXPECT_NEAR(a.f0.d1, b.f0.d1, 2e-15);
  EXPECT_NEAR(a.f1.d1, b.f1.d1, 2e-15);
  EXPECT_NEAR(a.g1.d1, b.g1.d1, 2e-15);
  EXPECT_NEAR(a.g2.d1, b.g2.d1, 2e-15);
  EXPECT_NEAR(a.f0.d2, b.f0.d2, 2e-15);
  EXPECT_NEAR(a.f1.d2, b.f1.d2, 2e-15);
  EXPECT_NEAR(a.g1.d2, b.g1.d2, 2e-15);
  EXPECT_NEAR(a.g2.d2, b.g2.d2, 2e-15);
}

TEST(ArcFunctions, DerivativesMatchFiniteDifferences) {
  const double h = 1e-5;
  for (double x = -6.0; x <= 6.0; x += 0.173) {
    const ArcFunctions a = arcFunctions(x), p = arcFunctions(x + h), m = arcFunctions(x - h);
    const Jet ArcFunctions::*fs[] = {&ArcFunctions::f0, &ArcFunctions::f1, &ArcFunctions::g1, &ArcFunctions::g2};
    for (auto f : fs) {
      EXPECT_NEAR((a.*f).d1, ((p.*f).v - (m.*f).v) / (2 * h), 1e-9) << x;
      EXPECT_NEAR((a.*f).d2, ((p.*f).d1 - (m.*f).d1) / (2 * h), 1e-9) << x;
    }
  }
}

TEST(ArcFunctions, ClosedFormsOutsideTheSeriesRegion) {
  for (double x : {2.0, 2.5, 3.1, -4.0, 7.5}) {
    const ArcFunctions a = arcFunctions(x);
    EXPECT_DOUBLE_EQ(a.f0.v, std::sin(x) / x);
    EXPECT_DOUBLE_EQ(a.g2.v, (1 - std::cos(x)) / (x * x));
  }
}

}  // namespace
}  // namespace cdcr::arc
