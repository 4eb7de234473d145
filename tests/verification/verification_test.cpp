// The verification suite's references against literature values and against a second,
// independent method each; then the pcc model against them, with its order of convergence.
#include "cdcr/verification/verification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "cdcr/dynamics/modes.hpp"
#include "cdcr/models/pcc.hpp"

namespace cdcr::verification {
namespace {

TEST(VerificationReferences, CantileverRootsAreTheLiteratureValues) {
  // beta_r l of the clamped-free beam (e.g. Blevins, Formulas for Natural Frequency and Mode Shape).
  EXPECT_NEAR(cantileverBeta(1), 1.875104068711961, 1e-12);
  EXPECT_NEAR(cantileverBeta(2), 4.694091132974175, 1e-12);
  EXPECT_NEAR(cantileverBeta(3), 7.854757438237613, 1e-12);
  for (int r = 1; r <= 6; ++r) {
    const double b = cantileverBeta(r);
    EXPECT_NEAR(std::cos(b) * std::cosh(b), -1.0, 1e-9 * std::cosh(b));
  }
}

// The elastica by its first integral: (1/2) phi'^2 = alpha (sin phi0 - sin phi) in units of l,
// so sqrt(alpha) = I(phi0) = int_0^phi0 dphi / sqrt(2 (sin phi0 - sin phi)), z_tip = sqrt(2 sin phi0 / alpha),
// x_tip = int sin phi ds. The square-root end point is removed by phi = phi0 (1 - w^2).
struct FirstIntegral {
  double length_integral, x_integral;
};
FirstIntegral firstIntegral(double phi0) {
  const int n = 20000;  // composite Simpson on w in [0, 1]
  double I = 0, X = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = double(i) / n;
    const double weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    double g;
    const double phi = phi0 * (1 - w * w);
    if (w == 0.0) {
      g = 2 * phi0 / std::sqrt(2 * std::cos(phi0) * phi0);  // limit of 2 phi0 w / sqrt(2 (sin phi0 - sin phi))
    } else {
      g = 2 * phi0 * w / std::sqrt(2 * (std::sin(phi0) - std::sin(phi)));
    }
    I += weight * g;
    X += weight * g * std::sin(phi);
  }
  return {I / (3.0 * n), X / (3.0 * n)};
}

TEST(VerificationReferences, ElasticaShootingAgreesWithTheFirstIntegral) {
  for (double alpha : {0.25, 1.0, 2.5, 5.0, 10.0}) {
    // phi0 from sqrt(alpha) = I(phi0), by bisection on (0, pi/2).
    double a = 1e-6, b = std::numbers::pi / 2 - 1e-9;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      (firstIntegral(m).length_integral < std::sqrt(alpha) ? a : b) = m;
    }
    const double phi0 = 0.5 * (a + b);
    const FirstIntegral fi = firstIntegral(phi0);
    const Eigen::Vector2d tip = elasticaTip(alpha);
    EXPECT_NEAR(tip.y(), std::sqrt(2 * std::sin(phi0) / alpha), 1e-8) << alpha;
    EXPECT_NEAR(tip.x(), fi.x_integral / std::sqrt(alpha), 1e-7) << alpha;
  }
  // Small loads: linear beam theory, x = alpha / 3.
  EXPECT_NEAR(elasticaTip(1e-3).x(), 1e-3 / 3, 1e-9);
}

TEST(VerificationReferences, GreenhillLoadIsTheBesselRoot) {
  // Buckling when J_{-1/3}((2/3) sqrt(lambda)) = 0; its first zero 1.866350858873... gives
  // lambda = (3/2 * 1.86635086)^2 = 7.8373 (Timoshenko & Gere, Theory of Elastic Stability, 2.10).
  EXPECT_NEAR(greenhillCriticalLoad(), std::pow(1.5 * 1.866350858873, 2), 1e-7);
}

TEST(Verification, ACheckAboveItsToleranceFails) {
  const auto passed = [](double error, double tolerance) { return makeCheck("x", "pcc", 4, 1, 1, error, tolerance, "-").passed; };
  EXPECT_TRUE(passed(0.05, 0.1));
  EXPECT_TRUE(passed(0.1, 0.1));
  EXPECT_FALSE(passed(0.1000001, 0.1));
  EXPECT_FALSE(passed(std::nan(""), 0.1));
  EXPECT_TRUE(passed(5.0, 0.0));  // reported only
  const Check c = makeCheck("cantilever.f1", "cosserat", 8, 50.0, 51.8, 0.035, 0.01, "Hz");
  EXPECT_EQ(c.model, "cosserat");
  EXPECT_EQ(c.segments, 8);
  EXPECT_FALSE(c.passed);
}

TEST(Verification, EveryCheckPasses) {
  const std::vector<Check> checks = runAll(false);
  ASSERT_FALSE(checks.empty());
  for (const Check& c : checks)
    EXPECT_TRUE(c.passed) << c.name << " " << c.model << " n=" << c.segments << ": " << c.computed << " vs " << c.reference << " error "
                          << c.error << " > " << c.tolerance;
}

TEST(Verification, CantileverFrequenciesConvergeAtSecondOrder) {
  const std::vector<Check> checks = runAll(false);
  std::map<int, double> err1, err3;
  for (const Check& c : checks) {
    if (c.model != "pcc") continue;
    if (c.name == "cantilever.f1") err1[c.segments] = c.error;
    if (c.name == "cantilever.f3") err3[c.segments] = c.error;
  }
  ASSERT_GE(err1.size(), 4u);
  for (auto it = std::next(err1.begin()); it != err1.end(); ++it) {
    const double order = std::log2(std::prev(it)->second / it->second);
    EXPECT_GT(order, 1.8) << "n = " << it->first;
    EXPECT_LT(order, 2.2) << "n = " << it->first;
  }
  EXPECT_LT(err3.rbegin()->second, err3.begin()->second / 50);
}

// The strain rod (the cosserat model's dynamics) out of the strip's plane (E I_out) and in
// torsion (G J): its first frequencies and its Greenhill load converge to the continuum's at
// second order in the segment length.
TEST(Verification, StrainRodFrequenciesAndGreenhillLoadConvergeAtSecondOrder) {
  std::map<std::string, std::map<int, double>> err;
  for (const Check& c : runAll(false))
    if (c.name.rfind("strain_rod.", 0) == 0 && c.name != "strain_rod.cable_2_1.tip_y") err[c.name][c.segments] = c.error;
  ASSERT_EQ(err.size(), 3u);
  for (const auto& [name, e] : err) {
    ASSERT_GE(e.size(), 3u) << name;
    for (auto it = std::next(e.begin()); it != e.end(); ++it) {
      const double order = std::log2(std::prev(it)->second / it->second);
      EXPECT_GT(order, 1.8) << name << " n = " << it->first;
      EXPECT_LT(order, 2.2) << name << " n = " << it->first;
    }
  }
}

// At the straight pose the strain rod's in-plane modes are the pcc model's, and the others are
// the strip's out-of-plane bending and torsion: the pcc model's spectrum is contained in it.
TEST(Verification, StrainRodContainsThePccSpectrum) {
  for (int n : {3, 6}) {
    Robot pcc = uniformModule(ModelType::pcc, n);
    Robot rod = uniformModule(ModelType::cosserat, n);
    rod.modules[0].inertia = Eigen::Vector3d(1e-6, 0, 1e-6);  // none about y: in-plane bending as pcc's
    const std::vector<NaturalMode> a = naturalModes(pcc), b = naturalModes(rod);
    ASSERT_EQ(b.size(), 3 * a.size());
    for (const NaturalMode& m : a) {
      const NaturalMode* closest = &b[0];
      for (const NaturalMode& r : b)
        if (std::abs(r.frequency - m.frequency) < std::abs(closest->frequency - m.frequency)) closest = &r;
      EXPECT_LT(std::abs(closest->frequency - m.frequency), 1e-9 * m.frequency) << "n = " << n << ", " << m.frequency << " Hz";
      EXPECT_EQ(closest->deformation, Deformation::in_plane) << m.frequency << " Hz";
    }
    int count[3] = {0, 0, 0};
    for (const NaturalMode& r : b) ++count[static_cast<int>(r.deformation)];
    EXPECT_EQ(count[0], n);
    EXPECT_EQ(count[1], n);
    EXPECT_EQ(count[2], n);
  }
}

TEST(Verification, ThePapersModelIsFarFromTheBeam) {
  for (const Check& c : runAll(true))
    if (c.model == "cc" && c.name == "cantilever.f1") {
      EXPECT_NEAR(c.computed, 88.4, 0.1);
      EXPECT_NEAR(c.reference, 51.8, 0.1);
      EXPECT_GT(c.error, 0.7);
      return;
    }
  FAIL() << "no cc cantilever check";
}

TEST(Verification, ElasticaConvergesWithResolution) {
  std::map<double, std::vector<double>> errors;  // tip error by alpha, coarse to fine
  for (const Check& c : runAll(false))
    if (c.name.rfind("elastica.", 0) == 0) errors[c.reference].push_back(c.error);
  ASSERT_EQ(errors.size(), 5u);
  for (const auto& [ref, e] : errors) {
    ASSERT_GE(e.size(), 3u);
    for (std::size_t i = 1; i < e.size(); ++i) EXPECT_LT(e[i], 0.3 * e[i - 1]) << "reference " << ref << " step " << i;
  }
}

}  // namespace
}  // namespace cdcr::verification
