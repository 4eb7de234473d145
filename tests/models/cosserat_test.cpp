// The Cosserat rod's statics against exact cases: a pure tip moment bends one arc, a tip
// torque twists by T l / (G J), an out-of-plane force deflects with the strong-axis stiffness,
// a cable without gravity is a pure moment (the cc model's exact statics), the elastica under a
// dead tip force, agreement with the pcc model on the paper's robot under gravity, and the twist
// of module 1 when both modules bend.
#include "cdcr/models/cosserat.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"
#include "cdcr/verification/verification.hpp"

namespace cdcr {
namespace cosserat_test {

using Eigen::Vector3d;
using Eigen::VectorXd;

std::vector<CosseratSection> strips(const Robot& r) {
  std::vector<CosseratSection> s;
  for (const Module& m : r.modules) s.push_back(stripSection(m, 0.026, 0.0006, 0.3));
  return s;
}

TEST(Cosserat, StripSectionOfThePapersBackbone) {
  const Module m = presets::dcmCdcr().modules[0];
  const CosseratSection s = stripSection(m, 0.026, 0.0006, 0.3);
  EXPECT_NEAR(s.bending_stiffness_out / m.bending_stiffness, (26.0 / 0.6) * (26.0 / 0.6), 1e-9);
  // G J / E I = 4 G / E (1 - 0.63 t / w) for a thin strip: soft in torsion, about 1.5 E I.
  EXPECT_NEAR(s.torsional_stiffness / m.bending_stiffness, 4.0 / 2.6 * (1 - 0.63 * 0.6 / 26), 1e-12);
}

TEST(Cosserat, APureTipMomentBendsOneArcToTheIntegratorsFourthOrder) {
  const Robot r = verification::uniformModule(ModelType::cc, 1);
  const Module& m = r.modules[0];
  for (double M : {0.05, 0.5, 2.0}) {
    const double th = M * m.length / m.bending_stiffness;
    double previous = 0;
    for (int steps : {60, 120}) {
      const CosseratStatics st = CosseratRod(r, strips(r), CosseratOptions{steps, 1e-12, 60}).solve(VectorXd::Zero(2), Vector3d::Zero(), Vector3d(0, M, 0));
      ASSERT_TRUE(st.converged) << M;
      const double err = std::max({std::abs(st.theta[0] - th), std::abs(st.tip.x() - m.length * (1 - std::cos(th)) / th) / m.length,
                                   std::abs(st.tip.z() - m.length * std::sin(th) / th) / m.length});
      EXPECT_LT(err, 2e-9) << M << " " << steps;
      EXPECT_NEAR(st.twist[0], 0.0, 1e-12);
      if (steps == 120 && previous > 1e-13) EXPECT_GT(previous / err, 12.0) << M;  // 16 for fourth order
      previous = err;
    }
  }
}

TEST(Cosserat, ATipTorqueTwistsByTlOverGJ) {
  const Robot r = verification::uniformModule(ModelType::cc, 1);
  const auto sec = strips(r);
  const CosseratRod rod(r, sec);
  const double T = 0.3;
  const CosseratStatics st = rod.solve(VectorXd::Zero(2), Vector3d::Zero(), Vector3d(0, 0, T));
  ASSERT_TRUE(st.converged);
  EXPECT_NEAR(st.twist[0], T * r.modules[0].length / sec[0].torsional_stiffness, 1e-12);
  EXPECT_NEAR(st.theta[0], 0.0, 1e-14);
  EXPECT_NEAR(st.tip.z(), r.modules[0].length, 1e-14);
}

TEST(Cosserat, AnOutOfPlaneForceMeetsTheStrongAxis) {
  // A small force along the bending axis w (= y): the cantilever deflection F l^3 / (3 E I_out),
  // 1878 times stiffer than in the plane.
  const Robot r = verification::uniformModule(ModelType::cc, 1);
  const auto sec = strips(r);
  const CosseratRod rod(r, sec);
  const double F = 1e-2, l = r.modules[0].length;
  const CosseratStatics out = rod.solve(VectorXd::Zero(2), Vector3d(0, F, 0));
  const CosseratStatics in = rod.solve(VectorXd::Zero(2), Vector3d(1e-5 * F, 0, 0));
  ASSERT_TRUE(out.converged && in.converged);
  EXPECT_NEAR(out.tip.y() / (F * l * l * l / (3 * sec[0].bending_stiffness_out)), 1.0, 1e-6);
  EXPECT_NEAR(in.tip.x() / (1e-5 * F * l * l * l / (3 * r.modules[0].bending_stiffness)), 1.0, 1e-6);
}

TEST(Cosserat, ACableWithoutGravityIsAPureMomentAsInTheCcModel) {
  Robot r = presets::dcmCdcr();
  r.gravity.setZero();
  const CosseratRod rod(r, strips(r));
  for (double tau : {2.0, 20.0, 40.0}) {
    VectorXd F = VectorXd::Zero(4);
    F[0] = tau;
    const CosseratStatics st = rod.solve(F);
    ASSERT_TRUE(st.converged) << tau;
    const Module& m = r.modules[0];
    EXPECT_NEAR(st.theta[0], tau * 0.5 * m.cable_distance * m.length / m.bending_stiffness, 1e-10) << tau;
    EXPECT_NEAR(st.theta[1], 0.0, 1e-12);
    // The cc model's equilibrium under the same tension: the same tip.
    Data d(r);
    const Equilibrium eq = solveEquilibrium(r, d, generalizedForce(r, F), VectorXd::Zero(2));
    ASSERT_TRUE(eq.converged);
    EXPECT_LT((st.tip - tipPose(r, eq.q).position).norm(), 1e-10) << tau;
  }
}

TEST(Cosserat, TheElasticaUnderADeadTipForce) {
  const Robot r = verification::uniformModule(ModelType::cc, 1);
  const CosseratRod rod(r, strips(r), CosseratOptions{200, 1e-12, 80});
  const Module& m = r.modules[0];
  Vector3d guess = Vector3d::Zero();
  for (double alpha : {0.25, 1.0, 3.0, 10.0}) {
    const double F = alpha * m.bending_stiffness / (m.length * m.length);
    const CosseratStatics st = rod.solve(VectorXd::Zero(2), Vector3d(F, 0, 0), Vector3d::Zero(), guess);
    ASSERT_TRUE(st.converged) << alpha;
    guess = st.base_moment;
    const Eigen::Vector2d ref = verification::elasticaTip(alpha) * m.length;
    EXPECT_LT(std::hypot(st.tip.x() - ref.x(), st.tip.z() - ref.y()), 1e-7 * m.length) << alpha;
  }
}

TEST(Cosserat, AgreesWithThePccModelOnThePapersRobotUnderGravity) {
  // With the strip made rigid out of its plane (as pcc is), the two models of the same strip
  // and sheets meet on the paper's robot under gravity, for either module's cable.
  const Robot r = presets::dcmCdcr();
  auto rigid = strips(r);
  for (auto& s : rigid) s.bending_stiffness_out *= 1e6;
  const CosseratRod rod(r, rigid, CosseratOptions{240, 1e-12, 60});
  Robot pr = r;
  pr.model.type = ModelType::pcc;
  pr.model.segments = 64;
  const auto plant = makePlant(pr);
  for (int cable : {0, 2}) {
    VectorXd F = VectorXd::Zero(4);
    F[cable] = 20.0;
    const CosseratStatics st = rod.solve(F);
    ASSERT_TRUE(st.converged);
    const Equilibrium eq = solveEquilibrium(*plant, plant->inputMatrix() * F, Vector3d::Zero(), VectorXd::Zero(plant->nq()));
    ASSERT_TRUE(eq.converged);
    EXPECT_LT((st.tip - plant->tipPosition(eq.q)).norm(), 5e-7) << cable;
    VectorXd theta(2);
    plant->moduleAngles(eq.q, theta);
    EXPECT_LT((st.theta - theta).cwiseAbs().maxCoeff(), 1e-5) << cable;
    EXPECT_LT(st.twist.cwiseAbs().maxCoeff(), 1e-12) << cable;
  }
}

TEST(Cosserat, Module2sCablesBendModule1OutOfItsPlaneWithTheStrongAxis) {
  // Module 2's cables run through module 1 at +-d/2 across module 1's plane: their tension
  // is a moment tau d/2 on module 1 about its bending direction, which the strip's strong
  // axis resists: module 1 tilts by tau (d/2) l / (E I_out) out of its plane (pcc and cc,
  // rigid there, cannot), and the tip moves by about that angle times the robot's height.
  Robot r = presets::dcmCdcr();
  r.gravity.setZero();
  const auto sec = strips(r);
  VectorXd F = VectorXd::Zero(4);
  F[2] = 20.0;
  const CosseratStatics st = CosseratRod(r, sec).solve(F);
  ASSERT_TRUE(st.converged);
  const Module& m1 = r.modules[0];
  const double tilt = 20.0 * 0.5 * r.modules[1].cable_distance * m1.length / sec[0].bending_stiffness_out;
  // The tangent at module 1's end turns toward +y (about -x) by the tilt.
  std::size_t j = 0;
  while (st.module[j + 1] == 0) ++j;
  const Vector3d t = st.R[j].col(2);
  EXPECT_NEAR(std::atan2(t.y(), t.z()), tilt, 1e-9 * tilt + 1e-12);
  EXPECT_NEAR(st.theta[0], 0.0, 1e-12);  // in its own plane module 1 stays straight
}

TEST(Cosserat, Module1sTwistWhenBothModulesBendVanishesWithItsTorsionalStiffness) {
  // Module 2's cables carry its moment down through module 1, turning with module 1's frame,
  // so module 1's twist is small; a torsionally rigid strip shows none.
  const Robot r = presets::dcmCdcr();
  auto sec = strips(r);
  VectorXd F = VectorXd::Zero(4);
  F[0] = F[2] = 20.0;
  const CosseratStatics soft = CosseratRod(r, sec).solve(F);
  for (auto& s : sec) s.torsional_stiffness *= 1e4;
  const CosseratStatics rigid = CosseratRod(r, sec).solve(F);
  ASSERT_TRUE(soft.converged && rigid.converged);
  EXPECT_GT(std::abs(soft.twist[0]), 1e-6);
  EXPECT_LT(std::abs(rigid.twist[0]), 1e-3 * std::abs(soft.twist[0]));
}

}  // namespace cosserat_test
}  // namespace cdcr
