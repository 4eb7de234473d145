// Natural modes (dynamics/modes.hpp) against closed forms: the paper's robot about the upright
// pose (docs/model.md, "Numbers for the paper's robot"), one module, an unstable column, and
// the M-orthogonality of the mode shapes of an irregular robot.
#include "cdcr/dynamics/modes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/model/presets.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

TEST(NaturalModes, PaperRobotEqualsTheHandDerivedSmallAngleFormulas) {
  // About q = 0 the modules decouple into torsional oscillators
  //   k_1 = EI/l - (11/12) m g l,  J_1 = m l^2 (1 + 1/36) + (5/4) I_y
  //   k_2 = EI/l - m g l / 12,     J_2 = m l^2 / 36 + I_x / 4.
  const Robot r = presets::dcmCdcr();
  const Module& m = r.modules[0];
  const double l = m.length, g = 9.81, EI = m.bending_stiffness;
  const double k1 = EI / l - 11.0 / 12.0 * m.mass * g * l, J1 = m.mass * l * l * (1 + 1.0 / 36) + 1.25 * m.inertia.y();
  const double k2 = EI / l - m.mass * g * l / 12.0, J2 = m.mass * l * l / 36 + m.inertia.x() / 4;
  const std::vector<NaturalMode> modes = naturalModes(r);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_NEAR(modes[0].omega_squared, k1 / J1, 1e-9 * k1 / J1);
  EXPECT_NEAR(modes[1].omega_squared, k2 / J2, 1e-9 * k2 / J2);
  EXPECT_NEAR(modes[0].frequency, std::sqrt(k1 / J1) / (2 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(modes[1].omega, std::sqrt(k2 / J2), 1e-9);
  EXPECT_NEAR(modes[0].frequency, 14.434, 5e-4);
  EXPECT_NEAR(modes[1].frequency, 87.99, 5e-3);
  // Decoupled: each shape is one module's angle alone.
  EXPECT_EQ(modes[0].dominant_module, 0);
  EXPECT_EQ(modes[1].dominant_module, 1);
  EXPECT_NEAR(std::abs(modes[0].shape[0]), 1.0, 1e-12);
  EXPECT_NEAR(modes[0].shape[1], 0.0, 1e-12);
  EXPECT_NEAR(std::abs(modes[1].shape[1]), 1.0, 1e-12);
}

TEST(NaturalModes, HangingModuleEqualsItsClosedForm) {
  // One module alone is module 2's oscillator of the paper's robot (bending about y, plane
  // angle 0): J = m l^2 / 36 + I_y / 4; hanging (gravity reversed) flips the sign of its
  // gravity term, k = EI/l + m g l / 12.
  Robot r = presets::dcmCdcr();
  r.modules.resize(1);
  r.gravity = Eigen::Vector3d(0, 0, 9.81);
  const Module& m = r.modules[0];
  const double l = m.length;
  const double k = m.bending_stiffness / l + m.mass * 9.81 * l / 12.0;
  const double J = m.mass * l * l / 36 + m.inertia.y() / 4;
  const std::vector<NaturalMode> modes = naturalModes(r);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].omega_squared, k / J, 1e-9 * k / J);
}

TEST(NaturalModes, GravityAboveTheStiffnessIsUnstableWithoutAFrequency) {
  Robot r = presets::dcmCdcr();
  r.modules.resize(1);
  r.modules[0].bending_stiffness = 1e-4;  // EI/l = 1.1e-3 N m/rad < m g l / 12 = 1.9e-3 N m/rad
  const std::vector<NaturalMode> modes = naturalModes(r);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_LT(modes[0].omega_squared, 0.0);
  EXPECT_TRUE(std::isnan(modes[0].omega));
  EXPECT_TRUE(std::isnan(modes[0].frequency));
}

TEST(NaturalModes, ShapesAreMassOrthogonalAndSolveTheEigenproblem) {
  for (const test::NamedRobot& nr : test::invariantRobots()) {
    const Robot& r = nr.robot;
    Data d(r);
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(r.nq());
    const Eigen::MatrixXd M = computeMassMatrix(r, d, q);
    const Eigen::MatrixXd K = computeStiffnessMatrix(r, d, q);
    const std::vector<NaturalMode> modes = naturalModes(r, q);
    ASSERT_EQ(static_cast<int>(modes.size()), r.nq()) << nr.name;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const Eigen::VectorXd& v = modes[i].shape;
      EXPECT_NEAR(v.norm(), 1.0, 1e-12) << nr.name;
      const Eigen::VectorXd res = K * v - modes[i].omega_squared * (M * v);
      EXPECT_LT(res.norm(), 1e-9 * K.norm()) << nr.name << " mode " << i;
      if (i > 0) {
        EXPECT_LE(modes[i - 1].omega_squared, modes[i].omega_squared) << nr.name;
      }
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_NEAR(modes[j].shape.dot(M * v), 0.0, 1e-9 * M.norm()) << nr.name << " modes " << j << ", " << i;
    }
  }
}

TEST(NaturalModes, WrongPoseSizeIsAnInvalidParameter) {
  EXPECT_THROW(naturalModes(presets::dcmCdcr(), Eigen::VectorXd::Zero(3)), InvalidParameter);
}

}  // namespace
}  // namespace cdcr
