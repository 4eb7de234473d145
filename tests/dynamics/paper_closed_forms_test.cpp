// Cross-checks against the paper's closed forms that are correct (Appendix A with the
// correction of docs/errata.md, 7), Appendix B's K1 and the translational part of M22), and the
// demonstration that those closed forms cannot be evaluated near theta = 0 in doubles.
#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

// The closed forms are templates: evaluated in long double (64-bit mantissa) they are a
// trustworthy reference for |theta| >= 0.2; in double they show the paper's cancellation.
using LD = long double;
const LD kL = 0.09L, kM = 0.02621L, kG = 9.81L;

// Appendix B, K1 (correct as printed).
template <class T>
T paperK1(T t1, T t2, T EI) {
  return EI * t1 / T(kL) +
         T(kL * kG * kM) * (std::cos(t1) / t1 + 2 * (std::cos(t1) - 1) / (t1 * t1 * t1) + std::sin(t1) * (std::cos(t2) - 1) / (t2 * t2));
}
// Appendix B, K2 with the sign of its gravity term corrected (docs/errata.md, 4).
template <class T>
T correctedK2(T t1, T t2, T EI) {
  return EI * t2 / T(kL) + T(kL * kG * kM) * std::cos(t1) * (2 * std::cos(t2) + t2 * std::sin(t2) - 2) / (t2 * t2 * t2);
}
// Appendix B, translational part of M22 (its rotational part is I_x/4, not I_x/8).
template <class T>
T paperM22Translational(T t) {
  const T s = std::sin(t), c = std::cos(t);
  return T(kL * kL * kM) * (2 * t * t - 8 * t * s - 8 * c + 2 * t * t * c + 8) / std::pow(t, 6);
}
double rel(double a, LD b) { return static_cast<double>(std::abs((a - b) / b)); }

const double kStates[][2] = {{0.5, 0.5}, {0.3, -0.2}, {-1.1, 0.8}, {2.2, -1.7}, {0.9, 2.6}, {-2.9, -0.4}};

TEST(PaperClosedForms, K1MatchesAppendixB) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  for (const auto& s : kStates) {
    const Eigen::VectorXd& K = computePotentialForces(r, d, Eigen::Vector2d(s[0], s[1]));
    EXPECT_LT(rel(K[0], paperK1<LD>(s[0], s[1], r.modules[0].bending_stiffness)), 1e-13) << s[0] << ", " << s[1];
  }
}

TEST(PaperClosedForms, K2MatchesAppendixBWithItsGravitySignCorrected) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  for (const auto& s : kStates) {
    const Eigen::VectorXd& K = computePotentialForces(r, d, Eigen::Vector2d(s[0], s[1]));
    const LD EI = r.modules[1].bending_stiffness;
    EXPECT_LT(rel(K[1], correctedK2<LD>(s[0], s[1], EI)), 1e-13);
    // The printed sign is wrong: it differs from ours by twice the gravity term.
    const LD printed = EI * s[1] / kL - (correctedK2<LD>(s[0], s[1], EI) - EI * s[1] / kL);
    EXPECT_GT(std::abs(K[1] - printed), 1e-5L);
  }
}

TEST(PaperClosedForms, TranslationalPartOfM22MatchesAppendixB) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  for (const auto& s : kStates) {
    const Eigen::MatrixXd& M = computeMassMatrix(r, d, Eigen::Vector2d(s[0], s[1]));
    const double rotational = r.modules[1].inertia.x() / 4;  // docs/errata.md, 5: I_x/4
    EXPECT_LT(rel(M(1, 1) - rotational, paperM22Translational<LD>(s[1])), 1e-12) << s[1];
  }
}

TEST(PaperClosedForms, CentreOfMassVelocitiesMatchAppendixA) {
  const Robot r = presets::dcmCdcr();
  Data d(r);
  for (const auto& s : kStates) {
    const LD t1 = s[0], t2 = s[1];
    const LD s1 = std::sin(t1), c1 = std::cos(t1), s2 = std::sin(t2), c2 = std::cos(t2);
    computeJacobians(r, d, Eigen::Vector2d(t1, t2));
    const Eigen::Matrix3Xd& J1 = d.com_jacobian[0];
    const Eigen::Matrix3Xd& J2 = d.com_jacobian[1];
    // r_1,G dot
    EXPECT_NEAR(J1(0, 0), -kL * (t1 - 2 * s1 + t1 * c1) / std::pow(t1, 3), 1e-15);
    EXPECT_NEAR(J1(1, 0), 0.0, 1e-18);
    EXPECT_NEAR(J1(2, 0), kL * (s1 / (t1 * t1) + 2 * (c1 - 1) / std::pow(t1, 3)), 1e-15);
    // r_2,G dot, with the x-component's theta1 term corrected to (c1 - 1)/t1^2
    EXPECT_NEAR(J2(0, 0), kL * (s1 / t1 + (c1 - 1) / (t1 * t1) - c1 * (c2 - 1) / (t2 * t2)), 1e-15);
    EXPECT_NEAR(J2(0, 1), kL * (2 * s1 * (c2 - 1) / std::pow(t2, 3) + s1 * s2 / (t2 * t2)), 1e-15);
    EXPECT_NEAR(J2(1, 0), 0.0, 1e-18);
    EXPECT_NEAR(J2(1, 1), kL * (-2 * (t2 - s2) / std::pow(t2, 3) - (c2 - 1) / (t2 * t2)), 1e-15);
    EXPECT_NEAR(J2(2, 0), kL * (c1 / t1 - s1 / (t1 * t1) + s1 * (c2 - 1) / (t2 * t2)), 1e-15);
    EXPECT_NEAR(J2(2, 1), kL * (2 * c1 * (c2 - 1) / std::pow(t2, 3) + c1 * s2 / (t2 * t2)), 1e-15);
  }
}

TEST(PaperClosedForms, ClosedFormsLoseAllDigitsAtThePapers0002Radians) {
  // docs/errata.md, 1: the paper's substitution theta = 0.002 rad is far inside the region where
  // the closed forms cancel catastrophically. Our M22 is exact there (series branch).
  const Robot r = presets::dcmCdcr();
  Data d(r);
  // 50-digit references from tests/reference/m22_near_zero.py.
  const double exact0002 = 5.8972488205501010957092933334954e-06, exact02 = 5.8854656045806681479643620345863e-06;
  const double ours = computeMassMatrix(r, d, Eigen::Vector2d(0.3, 0.002))(1, 1) - r.modules[1].inertia.x() / 4;
  EXPECT_NEAR(ours, exact0002, 4e-16 * exact0002);
  EXPECT_GT(std::abs(paperM22Translational<double>(0.002) - exact0002), 1e-2 * exact0002);  // >1 % wrong
  const double ours02 = computeMassMatrix(r, d, Eigen::Vector2d(0.3, -0.2))(1, 1) - r.modules[1].inertia.x() / 4;
  EXPECT_NEAR(ours02, exact02, 4e-16 * exact02);
  EXPECT_GT(std::abs(paperM22Translational<double>(-0.2) - exact02), 1e-11 * exact02);  // already 10 digits lost
}

}  // namespace
}  // namespace cdcr
