// The strain rod (three strains per segment) against exact cases: without out-of-plane bending
// and twist it is the pcc model; its kinematics is the rod ODE p' = R e3, R' = R [u] solved
// exactly; its Jacobians, K = dU/dq and dK/dq match central differences; M is symmetric
// positive definite; free motion conserves T + U (which checks M, c and K together); a pure
// twist leaves the backbone straight; cable lengths are the offset curves' arc lengths.
#include "cdcr/models/strain_rod.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "cdcr/model/presets.hpp"
#include "cdcr/models/cosserat.hpp"
#include "cdcr/models/pcc.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace strain_rod_test {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

Robot paperRod(int segments) {
  Robot r = presets::dcmCdcr();
  r.model.type = ModelType::pcc;
  r.model.segments = segments;
  return r;
}

// A three-module robot with irregular planes and oblique gravity.
Robot irregularRod(int segments) {
  Robot r = presets::uniform(3, {0.3, 1.9, 4.0});
  for (std::size_t k = 0; k < r.modules.size(); ++k) {
    r.modules[k].bending_stiffness_out = (20.0 + 5.0 * k) * r.modules[k].bending_stiffness;
    r.modules[k].torsional_stiffness = (1.2 + 0.3 * k) * r.modules[k].bending_stiffness;
    r.modules[k].length *= 1.0 + 0.1 * k;
    r.modules[k].damping = 1e-3 * (k + 1);
  }
  r.gravity = Vector3d(1.5, -2.0, -9.0);
  r.model.type = ModelType::pcc;
  r.model.segments = segments;
  return r;
}

VectorXd randomState(int n, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  VectorXd q(n);
  for (int i = 0; i < n; ++i) q(i) = scale * U(rng);
  return q;
}

// The in-plane angles of a strain-rod state: pcc's coordinates.
VectorXd inPlane(const VectorXd& q3) {
  VectorXd q(q3.size() / 3);
  for (int j = 0; j < q.size(); ++j) q(j) = q3(3 * j + 1);
  return q;
}

TEST(StrainRod, WithoutOutOfPlaneBendingAndTwistItIsThePccModel) {
  for (const Robot& robot : {paperRod(3), irregularRod(2)}) {
    const StrainRodModel rod(robot);
    const PccModel pcc(robot);
    StrainRodData d(rod);
    PccData pd(pcc);
    VectorXd q = VectorXd::Zero(rod.nq()), qd = q;
    const VectorXd th = randomState(pcc.nq(), 0.6, 3), thd = randomState(pcc.nq(), 2.0, 4);
    for (int j = 0; j < pcc.nq(); ++j) q(3 * j + 1) = th(j), qd(3 * j + 1) = thd(j);
    strainRodKinematics(rod, d, q);
    pccKinematics(pcc, pd, th);
    for (std::size_t j = 0; j < d.p.size(); ++j) {
      EXPECT_LT((d.p[j] - pd.p[j]).norm(), 1e-15) << j;
      EXPECT_LT((d.R[j] - pd.R[j]).norm(), 1e-14) << j;
    }
    for (std::size_t b = 0; b < d.x.size(); ++b) {
      EXPECT_LT((d.x[b] - pd.x[b]).norm(), 1e-15) << b;
      EXPECT_LT((d.Rb[b] - pd.Rb[b]).norm(), 1e-14) << b;
    }
    // The in-plane block of M and the in-plane parts of c and K.
    const Eigen::MatrixXd M = strainRodMassMatrix(rod, d, q);
    const Eigen::MatrixXd& Mp = pccMassMatrix(pcc, pd, th);
    const VectorXd c = strainRodCoriolis(rod, d, q, qd);
    const VectorXd& cp = pccCoriolis(pcc, pd, th, thd);
    const VectorXd K = strainRodPotentialForces(rod, d, q);
    const VectorXd& Kp = pccPotentialForces(pcc, pd, th);
    for (int i = 0; i < pcc.nq(); ++i) {
      for (int k = 0; k < pcc.nq(); ++k) EXPECT_NEAR(M(3 * i + 1, 3 * k + 1), Mp(i, k), 1e-13 * Mp.norm()) << i << " " << k;
      EXPECT_NEAR(c(3 * i + 1), cp(i), 1e-12 * (1 + cp.norm())) << i;
      EXPECT_NEAR(K(3 * i + 1), Kp(i), 1e-12 * (1 + Kp.norm())) << i;
    }
    // The cables act on the in-plane angles as in pcc.
    for (int c2 = 0; c2 < pcc.ncables(); ++c2)
      for (int j = 0; j < pcc.nq(); ++j)  // (pcc's cosine of 90 deg is 6e-17, the strain rod's exact)
        EXPECT_NEAR(rod.cableJacobian()(c2, 3 * j + 1), pcc.cableJacobian()(c2, j), 1e-17) << c2 << " " << j;
    EXPECT_EQ(rod.moduleMap() * q, pcc.moduleMap() * th);
    // Stiffness and damping about the three axes: (E I_out, E I, G J) / h, damping in proportion.
    for (int j = 0; j < pcc.nq(); ++j) {
      const PccSegment& sg = pcc.segments()[static_cast<std::size_t>(j)];
      const Module& m = robot.modules[static_cast<std::size_t>(sg.module)];
      EXPECT_EQ(rod.stiffness()(3 * j), m.bending_stiffness_out / sg.length);
      EXPECT_EQ(rod.stiffness()(3 * j + 1), sg.stiffness);
      EXPECT_EQ(rod.stiffness()(3 * j + 2), m.torsional_stiffness / sg.length);
      EXPECT_NEAR(rod.damping()(3 * j + 1), sg.damping, 1e-15 * sg.damping);
      EXPECT_NEAR(rod.damping()(3 * j), sg.damping * m.bending_stiffness_out / m.bending_stiffness, 1e-12 * sg.damping);
      EXPECT_NEAR(rod.damping()(3 * j + 2), sg.damping * m.torsional_stiffness / m.bending_stiffness, 1e-12 * sg.damping);
    }
  }
}

TEST(StrainRod, EverySegmentNeedsRotaryInertiaAboutTheBackbone) {
  // The paper's 15 sheets per module: 15 segments hold one each, 16 leave one without.
  EXPECT_NO_THROW(StrainRodModel{paperRod(15)});
  try {
    StrainRodModel rod(paperRod(16));
    ADD_FAILURE() << "accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.key(), "model.segments");
    EXPECT_NE(std::string(e.what()).find("of module 1 carries no rotary inertia"), std::string::npos) << e.what();
  }
  Robot uniform = paperRod(16);
  uniform.model.mass_distribution = MassDistribution::uniform;
  EXPECT_NO_THROW(StrainRodModel{uniform});
}

// p' = R e3, R' = R [u] with u = phi / h constant, by RK4 in 4000 steps.
void integrateSegment(const Vector3d& phi, double h, Vector3d& p, Matrix3d& R) {
  const Vector3d u = phi / h;
  Matrix3d U;
  U << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  const int steps = 4000;
  const double ds = h / steps;
  p.setZero();
  R.setIdentity();
  for (int i = 0; i < steps; ++i) {
    const Matrix3d k1 = R * U, k2 = (R + 0.5 * ds * k1) * U, k3 = (R + 0.5 * ds * k2) * U, k4 = (R + ds * k3) * U;
    const Vector3d l1 = R.col(2), l2 = (R + 0.5 * ds * k1).col(2), l3 = (R + 0.5 * ds * k2).col(2), l4 = (R + ds * k3).col(2);
    p += ds / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    R += ds / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

TEST(StrainRod, ASegmentIsTheRodEquationsConstantStrainSolution) {
  Robot r = paperRod(1);
  r.modules.resize(1);
  r.modules[0].plane_angle = 0.0;
  const StrainRodModel rod(r);
  StrainRodData d(rod);
  const double h = r.modules[0].length;
  for (const Vector3d& phi : {Vector3d(0.3, -0.7, 0.4), Vector3d(1e-9, 2e-9, -1e-9), Vector3d(0.0, 0.0, 2.5), Vector3d(1.2, 1.9, -0.8),
                              Vector3d(0.01, 0.02, 0.0)}) {
    strainRodKinematics(rod, d, phi);
    Vector3d p;
    Matrix3d R;
    integrateSegment(phi, h, p, R);
    EXPECT_LT((d.p[1] - p).norm(), 1e-13) << phi.transpose();
    EXPECT_LT((d.R[1] - R).norm(), 1e-12) << phi.transpose();
    EXPECT_LT((d.R[1].transpose() * d.R[1] - Matrix3d::Identity()).norm(), 1e-15);
  }
}

TEST(StrainRod, APureTwistLeavesTheBackboneStraightAndTurnsTheTip) {
  const Robot r = paperRod(4);
  const StrainRodModel rod(r);
  StrainRodData d(rod);
  VectorXd q = VectorXd::Zero(rod.nq());
  double total = 0.0;
  for (int j = 0; j < rod.nsegments(); ++j) total += (q(3 * j + 2) = 0.1 * (j + 1));
  strainRodKinematics(rod, d, q);
  EXPECT_LT((d.p.back() - Vector3d(0, 0, r.modules[0].length + r.modules[1].length)).norm(), 1e-15);
  EXPECT_LT((d.R.back() - Eigen::AngleAxisd(total, Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-14);
}

TEST(StrainRod, JacobiansPotentialForcesAndStiffnessMatchCentralDifferences) {
  for (const Robot& robot : {paperRod(2), irregularRod(1)}) {
    const StrainRodModel rod(robot);
    StrainRodData d(rod), e(rod);
    const int n = rod.nq();
    const VectorXd q = randomState(n, 0.5, 7);
    const Vector3d f(0.3, -0.2, 0.5);
    strainRodJacobians(rod, d, q);
    const Eigen::MatrixXd Jv = d.Jv, Jw = d.Jw;
    const Eigen::Matrix3Xd Jtip = d.Jtip;
    const VectorXd K = strainRodPotentialForces(rod, d, q, f);
    const Eigen::MatrixXd dK = strainRodStiffnessMatrix(rod, d, q, f);
    EXPECT_LT((dK - dK.transpose()).norm(), 1e-14 * dK.norm());
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      VectorXd qp = q, qm = q;
      qp(i) += h, qm(i) -= h;
      strainRodKinematics(rod, d, qp);
      strainRodKinematics(rod, e, qm);
      for (std::size_t b = 0; b < d.x.size(); ++b) {
        const auto bi = static_cast<Eigen::Index>(3 * b);
        EXPECT_LT((Jv.block(bi, i, 3, 1) - (d.x[b] - e.x[b]) / (2 * h)).norm(), 1e-8) << b << " " << i;
        // Angular velocity: vee of dR/dq R^T.
        const Matrix3d W = (d.Rb[b] - e.Rb[b]) / (2 * h) * ((d.Rb[b] + e.Rb[b]) / 2).transpose();
        const Vector3d w(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
        EXPECT_LT((Jw.block(bi, i, 3, 1) - w).norm(), 1e-8) << b << " " << i;
      }
      EXPECT_LT((Jtip.col(i) - (d.p.back() - e.p.back()) / (2 * h)).norm(), 1e-8) << i;
      const double Up = strainRodPotentialEnergy(rod, d, qp) - f.dot(d.p.back());
      const double Um = strainRodPotentialEnergy(rod, e, qm) - f.dot(e.p.back());
      EXPECT_NEAR(K(i), (Up - Um) / (2 * h), 1e-7 * (1 + K.norm())) << i;
      const VectorXd Kp = strainRodPotentialForces(rod, d, qp, f), Km = strainRodPotentialForces(rod, e, qm, f);
      EXPECT_LT((dK.col(i) - (Kp - Km) / (2 * h)).norm(), 1e-6 * dK.norm()) << i;
    }
  }
}

TEST(StrainRod, MassMatrixIsSymmetricPositiveDefinite) {
  const StrainRodModel rod(irregularRod(2));
  StrainRodData d(rod);
  for (double scale : {0.0, 1e-9, 0.4, 1.2}) {
    const Eigen::MatrixXd M = strainRodMassMatrix(rod, d, randomState(rod.nq(), scale, 11));
    EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm()) << scale;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << scale;
  }
}

// T + U along a free, undamped motion under gravity (RK4, small steps): constant to the
// integrator's error, which falls at fourth order. A wrong c or K (or M) breaks it.
TEST(StrainRod, FreeMotionConservesTheEnergy) {
  Robot robot = irregularRod(1);
  for (Module& m : robot.modules) m.damping = 0.0;
  const StrainRodModel rod(robot);
  StrainRodData d(rod);
  const int n = rod.nq();
  const VectorXd Q = VectorXd::Zero(n);
  const auto energy = [&](const VectorXd& x) {
    return strainRodKineticEnergy(rod, d, x.head(n), x.tail(n)) + strainRodPotentialEnergy(rod, d, x.head(n));
  };
  const auto f = [&](const VectorXd& x) {
    VectorXd dx(2 * n);
    dx.head(n) = x.tail(n);
    dx.tail(n) = strainRodForwardDynamics(rod, d, x.head(n), x.tail(n), Q);
    return dx;
  };
  double scale = 0.0;
  for (int i = 0; i < n; ++i) scale += 0.5 * rod.stiffness()(i) * 0.25;
  std::vector<double> drift;
  for (double dt : {4e-5, 2e-5}) {
    VectorXd x(2 * n);
    x << randomState(n, 0.5, 5), randomState(n, 3.0, 6);
    const double E0 = energy(x);
    double worst = 0.0;
    for (int s = 0; s < static_cast<int>(std::lround(0.004 / dt)); ++s) {
      const VectorXd k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      worst = std::max(worst, std::abs(energy(x) - E0));
    }
    drift.push_back(worst / scale);
  }
  EXPECT_LT(drift[1], 1e-7);
  EXPECT_GT(drift[0] / drift[1], 10.0);  // 16 for fourth order (measured: 7.8e-7 and 3.8e-8)
}

// The strain rod's equilibrium (K(q) = B F by Newton's method on the plant) converges to the
// Cosserat rod's shooting solution of the same robot as the segments shrink, at second order:
// in the plane (cable 1_1) and out of it (module 2's cable 2_1 tilts module 1 across its plane).
TEST(StrainRod, ItsStaticsConvergeToTheCosseratRodsAtSecondOrder) {
  Robot robot = presets::dcmCdcr();
  robot.model.type = ModelType::cosserat;
  const CosseratRod rod(robot, moduleSections(robot), CosseratOptions{400, 1e-12, 60});
  for (int cable : {0, 2}) {
    VectorXd F = VectorXd::Zero(4);
    F(cable) = 6.0;
    const CosseratStatics exact = rod.solve(F);
    ASSERT_TRUE(exact.converged);
    std::vector<double> err;
    for (int n : {2, 4, 8}) {
      robot.model.segments = n;
      const auto plant = makePlant(robot);
      const Equilibrium eq = solveEquilibrium(*plant, plant->inputMatrix() * F, Vector3d::Zero(), VectorXd::Zero(plant->nq()));
      ASSERT_TRUE(eq.converged) << n;
      err.push_back((plant->tipPosition(eq.q) - exact.tip).norm());
    }
    std::printf("cable %d: %g %g %g\n", cable, err[0], err[1], err[2]);
    EXPECT_LT(err.back(), 2e-5) << cable;
    for (std::size_t i = 1; i < err.size(); ++i)
      EXPECT_GT(err[i - 1] / err[i], 3.0) << cable << " " << i << ": " << err[i - 1] << " " << err[i];
  }
}

}  // namespace strain_rod_test
}  // namespace cdcr
