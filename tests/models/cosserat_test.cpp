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
      const CosseratStatics st =
          CosseratRod(r, strips(r), CosseratOptions{steps, 1e-12, 60}).solve(VectorXd::Zero(2), Vector3d::Zero(), Vector3d(0, M, 0));
      ASSERT_TRUE(st.converged) << M;
      const double err = std::max({std::abs(st.theta[0] - th), std::abs(st.tip.x() - m.length * (1 - std::cos(th)) / th) / m.length,
                                   std::abs(st.tip.z() - m.length * std::sin(th) / th) / m.length});
      EXPECT_LT(err, 2e-9) << M << " " << steps;
      EXPECT_NEAR(st.twist[0], 0.0, 1e-12);
      if (steps == 120 && previous > 1e-13) {
        EXPECT_GT(previous / err, 12.0) << M;  // 16 for fourth order
      }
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

TEST(Cosserat, ATipTorqueTwistsEveryModuleByItsOwnTlOverGJ) {
  // The paper's two modules, weightless: the tip torque is carried whole by both strips, and
  // each module's twist is its own integral, not the sum over the modules below it.
  Robot r = presets::dcmCdcr();
  r.gravity = Vector3d::Zero();
  r.modules[1].length *= 0.7;
  auto sec = strips(r);
  sec[1].torsional_stiffness *= 2.5;
  const CosseratRod rod(r, sec);
  const double T = 0.2;
  const CosseratStatics st = rod.solve(VectorXd::Zero(r.ncables()), Vector3d::Zero(), Vector3d(0, 0, T));
  ASSERT_TRUE(st.converged);
  ASSERT_EQ(st.twist.size(), 2);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(st.twist[k], T * r.modules[k].length / sec[k].torsional_stiffness, 1e-12) << "module " << k + 1;
  EXPECT_NEAR(st.tip.z(), r.modules[0].length + r.modules[1].length, 1e-14);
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

// --- Cable friction (capstan): exact cases, retracing without friction, the hysteresis loop ---

// One module without gravity, cable (1, 1) pulled by T: the rod carries no moment, so
// E I u = tau(s) r, the cable turns as the backbone (u per unit length) and the capstan gives
// dtau = -+mu tau dphi. Loading from slack: phi(l) = ln(1 + mu T r l / E I) / mu; unloading
// with the cable slipping all along: phi(l) = -ln(1 - mu T r l / E I) / mu.
double capstanAngle(const Module& m, double mu, double T, bool loading) {
  const double a = mu * T * 0.5 * m.cable_distance * m.length / m.bending_stiffness;
  return loading ? std::log1p(a) / mu : -std::log1p(-a) / mu;
}

Robot frictionModule(double mu) {
  Robot r = verification::uniformModule(ModelType::cosserat, 1);
  r.modules[0].friction_coefficient = mu;
  return r;
}

TEST(CosseratFriction, PulledFromSlackTheCableMeetsTheCapstanClosedFormToFourthOrder) {
  for (double mu : {0.1, 0.4})
    for (double T : {5.0, 20.0}) {
      const Robot r = frictionModule(mu);
      const double exact = capstanAngle(r.modules[0], mu, T, true);
      const double frictionless = T * 0.5 * r.modules[0].cable_distance * r.modules[0].length / r.modules[0].bending_stiffness;
      ASSERT_GT(frictionless - exact, 1e-3 * exact) << "friction must matter far beyond the tolerance below";
      double previous = 0;
      for (int steps : {30, 60}) {
        const CosseratStatics st = CosseratRod(r, strips(r), CosseratOptions{steps, 1e-12, 60}).solve(Eigen::Vector2d(T, 0));
        ASSERT_TRUE(st.converged) << mu << " " << T;
        const double err = std::abs(std::abs(st.theta[0]) - exact);
        EXPECT_LT(err, 1e-7 * exact) << mu << " " << T << " " << steps;
        // The tension reaching the anchor: T exp(-mu phi(l)).
        EXPECT_NEAR(st.tension(st.tension.rows() - 1, 0), T * std::exp(-mu * exact), 1e-6 * T);
        EXPECT_NEAR(st.tension(0, 0), T, 1e-12 * T);
        if (steps == 60 && previous > 1e-13) {
          EXPECT_GT(previous / err, 12.0) << mu << " " << T;  // 16 for fourth order
        }
        previous = err;
      }
    }
}

TEST(CosseratFriction, ReleasedFarEnoughTheCableSlipsBackAndMeetsTheUnloadingClosedForm) {
  const double mu = 0.3;
  const Robot r = frictionModule(mu);
  const CosseratRod rod(r, strips(r), CosseratOptions{60, 1e-12, 60});
  const CosseratStatics up = rod.solve(Eigen::Vector2d(20, 0));
  ASSERT_TRUE(up.converged);
  for (double T : {1.0, 3.0}) {
    const CosseratStatics down = rod.solve(Eigen::Vector2d(T, 0), Vector3d::Zero(), Vector3d::Zero(), up.base_moment, &up.tension);
    ASSERT_TRUE(down.converged) << T;
    EXPECT_NEAR(std::abs(down.theta[0]), capstanAngle(r.modules[0], mu, T, false), 1e-7) << T;
    // On the way down the cable holds more tension distally than it is pulled with.
    EXPECT_GT(down.tension(down.tension.rows() - 1, 0), T) << T;
  }
  // A profile of the wrong size is refused, naming what was expected.
  const Eigen::MatrixXd wrong = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(rod.solve(Eigen::Vector2d(1, 0), Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), &wrong), InvalidParameter);
}

std::vector<double> upAndDown(double top, double step) {
  std::vector<double> t;
  for (double x = 0; x <= top + 1e-9; x += step) t.push_back(x);
  for (double x = top - step; x >= -1e-9; x -= step) t.push_back(std::max(x, 0.0));
  return t;
}

Robot papersRod(double mu) {
  Robot r = presets::dcmCdcr();
  r.model.type = ModelType::cosserat;
  for (Module& m : r.modules) m.friction_coefficient = mu;
  return r;
}

TEST(CosseratFriction, WithoutFrictionASweepUpAndDownRetracesItself) {
  const std::vector<double> t = upAndDown(20, 2);
  const std::vector<SweepPoint> sweep = staticSweep(papersRod(0.0), {0, 2}, t, {}, Vector3d::Zero());
  const std::size_t n = t.size();
  for (std::size_t i = 0; i < n / 2; ++i) {
    const SweepPoint &a = sweep[i], &b = sweep[n - 1 - i];
    ASSERT_EQ(a.status, SweepStatus::Ok);
    ASSERT_EQ(b.status, SweepStatus::Ok);
    ASSERT_EQ(a.tension, b.tension);
    // Equal to the solver's tolerance: each point starts Newton's method from a different guess.
    EXPECT_LT((a.theta - b.theta).cwiseAbs().maxCoeff(), 1e-10) << a.tension;
    EXPECT_LT((a.tip - b.tip).norm(), 1e-11) << a.tension;
  }
}

TEST(CosseratFriction, WithFrictionTheSweepIsAHysteresisLoopThatWidensWithTheCoefficient) {
  const std::vector<double> t = upAndDown(20, 2);
  const std::size_t n = t.size();
  double width_before = 0;
  for (double mu : {0.05, 0.1, 0.2}) {
    const std::vector<SweepPoint> sweep = staticSweep(papersRod(mu), {0}, t, {}, Vector3d::Zero());
    double width = 0;
    for (std::size_t i = 1; i < n / 2; ++i) {
      const SweepPoint &up = sweep[i], &down = sweep[n - 1 - i];
      ASSERT_EQ(up.status, SweepStatus::Ok) << mu;
      ASSERT_EQ(down.status, SweepStatus::Ok) << mu;
      // Pulled to the same tension, the robot bends further on the way down: the cables hold
      // the tension that friction keeps them from giving back. Slipping, the tension is at
      // least T on the way down and at most T e^-lambda on the way up, lambda about mu theta,
      // so the bending grows by a factor of at least about 1 + mu theta (here: half of that).
      EXPECT_GT(std::abs(down.theta[0]), std::abs(up.theta[0]) * (1 + 0.5 * mu * std::abs(up.theta[0])))
          << mu << " at " << up.tension << " N";
      width = std::max(width, std::abs(down.theta[0]) - std::abs(up.theta[0]));
    }
    // The loop closes at slack: no tension, no bending (the robot hangs straight).
    EXPECT_LT(std::abs(sweep.back().theta[0]), 1e-12) << mu;
    EXPECT_GT(width, 1.5 * width_before) << mu;
    width_before = width;
  }
}

}  // namespace cosserat_test
}  // namespace cdcr
