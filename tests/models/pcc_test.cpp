// The pcc model's invariants: M from the kinetic energy, c from the Christoffel symbols of M,
// K and dK/dq from the potential energy (finite differences in the test only), energy
// conservation, the straight pose as an ordinary point, cables against geometry.
#include "cdcr/models/pcc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

#include "cdcr/integration/integrator.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

using Eigen::VectorXd;

// The paper's robot as a pcc model with n segments per module; `sheets` selects the mass distribution.
Robot pccRobot(int n, MassDistribution dist, const Eigen::Vector3d& gravity = {0, 0, -9.81}) {
  Robot r = presets::dcmCdcr();
  r.gravity = gravity;
  for (Module& m : r.modules) {
    m.sheets.count = 15;
    m.sheets.mass = 1.0e-3;
    m.sheets.inertia = m.inertia;
  }
  r.model.type = ModelType::pcc;
  r.model.segments = n;
  r.model.mass_distribution = dist;
  return r;
}

// A three-module robot with skewed planes and unequal modules (a harder case than the paper's).
Robot skewRobot(int n, MassDistribution dist) {
  Robot r = pccRobot(n, dist, {1.5, -2.0, -9.81});
  r.modules.push_back(r.modules[0]);
  r.modules[1].plane_angle = 1.1;
  r.modules[2].plane_angle = -0.4;
  r.modules[2].length = 0.07;
  r.modules[2].mass = 0.02;
  r.modules[2].sheets.count = 7;
  r.modules[2].sheets.positions = {0.005, 0.012, 0.02, 0.033, 0.05, 0.061, 0.07};
  r.modules[2].damping = 0.01;
  return r;
}

VectorXd randomVector(int n, double scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(gen);
  return v;
}

struct Case {
  const char* name;
  Robot robot;
};

std::vector<Case> cases() {
  return {{"paper_uniform_n3", pccRobot(3, MassDistribution::uniform)},
          {"paper_sheets_n4", pccRobot(4, MassDistribution::sheets)},
          {"skew_sheets_n2", skewRobot(2, MassDistribution::sheets)},
          {"skew_uniform_n5", skewRobot(5, MassDistribution::uniform)}};
}

TEST(PccModel, MassMatrixIsTwiceTheKineticEnergyAndPositiveDefinite) {
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const VectorXd q = randomVector(model.nq(), 0.6, seed), qd = randomVector(model.nq(), 3.0, seed + 10);
      const Eigen::MatrixXd M = pccMassMatrix(model, d, q);
      EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm()) << c.name;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0) << c.name;
      const double T = pccKineticEnergy(model, d, q, qd);
      EXPECT_NEAR(0.5 * qd.dot(M * qd), T, 1e-13 * T) << c.name;
      // Each entry on its own: the kinetic energy is a quadratic form, so M_ij follows from
      // T at unit velocities (polarisation).
      for (int i = 0; i < model.nq(); i += 2)
        for (int j = 0; j <= i; j += 3) {
          VectorXd ei = VectorXd::Zero(model.nq()), ej = ei;
          ei(i) = 1;
          ej(j) = 1;
          const double Tij = pccKineticEnergy(model, d, q, ei + ej), Ti = pccKineticEnergy(model, d, q, ei),
                       Tj = pccKineticEnergy(model, d, q, ej);
          const double Mij = (i == j) ? 2.0 * Ti : Tij - Ti - Tj;
          EXPECT_NEAR(M(i, j), Mij, 1e-12 * M.norm()) << c.name << " " << i << "," << j;
        }
    }
  }
}

TEST(PccModel, CoriolisEqualsTheChristoffelFormOfTheMassMatrix) {
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    const int S = model.nq();
    const VectorXd q = randomVector(S, 0.7, 4), qd = randomVector(S, 2.0, 5);
    // dM/dq_k by central differences (4th order).
    std::vector<Eigen::MatrixXd> dM(static_cast<std::size_t>(S));
    const double h = 1e-4;
    for (int k = 0; k < S; ++k) {
      VectorXd dq = VectorXd::Zero(S);
      dq(k) = h;
      const Eigen::MatrixXd Mp = pccMassMatrix(model, d, q + dq), Mm = pccMassMatrix(model, d, q - dq);
      const Eigen::MatrixXd Mp2 = pccMassMatrix(model, d, q + 2 * dq), Mm2 = pccMassMatrix(model, d, q - 2 * dq);
      dM[static_cast<std::size_t>(k)] = (8.0 * (Mp - Mm) - (Mp2 - Mm2)) / (12.0 * h);
    }
    VectorXd expect = VectorXd::Zero(S);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(S, S), Mdot = Eigen::MatrixXd::Zero(S, S);
    for (int i = 0; i < S; ++i)
      for (int j = 0; j < S; ++j)
        for (int k = 0; k < S; ++k) {
          const auto ks = static_cast<std::size_t>(k), is = static_cast<std::size_t>(i), js = static_cast<std::size_t>(j);
          C(i, j) += 0.5 * (dM[ks](i, j) + dM[js](i, k) - dM[is](j, k)) * qd(k);
          Mdot(i, j) += dM[ks](i, j) * qd(k);
        }
    expect = C * qd;
    const VectorXd got = pccCoriolis(model, d, q, qd);
    EXPECT_LT((got - expect).norm(), 1e-7 * expect.norm()) << c.name;
    const Eigen::MatrixXd N = Mdot - 2.0 * C;
    EXPECT_LT((N + N.transpose()).norm(), 1e-7 * N.norm()) << c.name;
  }
}

TEST(PccModel, PotentialForcesAndStiffnessAreDerivativesOfThePotential) {
  const Eigen::Vector3d tip_force(0.7, -0.3, 0.4);
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    const int S = model.nq();
    const VectorXd q = randomVector(S, 0.8, 6);
    auto U = [&](const VectorXd& x) {
      pccKinematics(model, d, x);
      return pccPotentialEnergy(model, d, x) - tip_force.dot(d.p[static_cast<std::size_t>(S)]);
    };
    const VectorXd K = pccPotentialForces(model, d, q, tip_force);
    const Eigen::MatrixXd dK = pccStiffnessMatrix(model, d, q, tip_force);
    EXPECT_LT((dK - dK.transpose()).norm(), 1e-14 * dK.norm()) << c.name;
    const double h = 1e-5;
    for (int k = 0; k < S; ++k) {
      VectorXd e = VectorXd::Zero(S);
      e(k) = h;
      EXPECT_NEAR(K(k), (U(q + e) - U(q - e)) / (2 * h), 1e-8 * K.norm()) << c.name << " K" << k;
      const VectorXd Kp = pccPotentialForces(model, d, q + e, tip_force), Km = pccPotentialForces(model, d, q - e, tip_force);
      const VectorXd col = (Kp - Km) / (2 * h);
      EXPECT_LT((dK.col(k) - col).norm(), 1e-7 * dK.norm()) << c.name << " dK col " << k;
    }
  }
}

TEST(PccModel, TipJacobianIsTheDerivativeOfTheTipPosition) {
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    const int S = model.nq();
    const VectorXd q = randomVector(S, 0.8, 7);
    pccKinematics(model, d, q);
    const Eigen::Matrix3Xd J = pccTipJacobian(model, d);
    for (int k = 0; k < S; ++k) {
      VectorXd e = VectorXd::Zero(S);
      e(k) = 1e-6;
      pccKinematics(model, d, q + e);
      const Eigen::Vector3d pp = d.p[static_cast<std::size_t>(S)];
      pccKinematics(model, d, q - e);
      const Eigen::Vector3d pm = d.p[static_cast<std::size_t>(S)];
      EXPECT_LT((J.col(k) - (pp - pm) / 2e-6).norm(), 1e-8) << c.name << " column " << k;
    }
  }
}

TEST(PccModel, StraightPoseIsAnOrdinaryPoint) {
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    const int S = model.nq();
    const VectorXd qd = randomVector(S, 2.0, 8);
    const VectorXd zero = VectorXd::Zero(S);
    const VectorXd Q = randomVector(S, 0.1, 9);
    const VectorXd a0 = pccForwardDynamics(model, d, zero, qd, Q);
    ASSERT_TRUE(a0.allFinite());
    for (double eps : {1e-8, -1e-8}) {
      const VectorXd a = pccForwardDynamics(model, d, VectorXd::Constant(S, eps), qd, Q);
      EXPECT_LT((a - a0).norm(), 1e-5 * a0.norm()) << c.name;
    }
    // Straight and at rest without gravity: the tip is at the summed length on +z.
    pccKinematics(model, d, zero);
    double length = 0;
    for (const PccSegment& sg : model.segments()) length += sg.length;
    EXPECT_NEAR(d.p[static_cast<std::size_t>(S)].z(), length, 1e-15);
  }
}

TEST(PccModel, EnergyIsConservedWithoutDampingOrInputs) {
  Robot r = skewRobot(3, MassDistribution::sheets);
  for (Module& m : r.modules) m.damping = 0.0;
  const PccModel model(r);
  PccData d(model);
  const int S = model.nq();
  OdeSystem sys;
  sys.dim = 2 * S;
  const VectorXd Q = VectorXd::Zero(S);
  sys.rhs = [&](double, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    dx.head(S) = x.tail(S);
    dx.tail(S) = pccForwardDynamics(model, d, x.head(S), x.tail(S), Q);
  };
  VectorXd x0(2 * S);
  x0 << randomVector(S, 0.3, 11), randomVector(S, 1.0, 12);
  auto energy = [&](const VectorXd& x) {
    return pccKineticEnergy(model, d, x.head(S), x.tail(S)) + pccPotentialEnergy(model, d, x.head(S));
  };
  const double E0 = energy(x0);
  IntegratorOptions opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  double drift = 0;
  const std::vector<double> times = {0.0, 0.005, 0.01, 0.02};
  const IntegrationResult res =
      integrate(sys, x0, times, opt, [&](std::size_t, double, const VectorXd& x) { drift = std::max(drift, std::abs(energy(x) - E0)); });
  ASSERT_EQ(res.status, IntegrationStatus::Ok) << res.message;
  EXPECT_LT(drift, 1e-8 * std::abs(E0));
  // The motion is not trivial: the state moved.
  EXPECT_GT(std::abs(E0), 1e-4);
}

TEST(PccModel, CableLengthsAreTheLengthsOfTheOffsetCurves) {
  for (const Case& c : cases()) {
    const PccModel model(c.robot);
    PccData d(model);
    const int S = model.nq();
    // Inside the model's range: every segment's cable stays on its side of the centre of
    // curvature, |theta_j| < h_j / delta (docs/models.md).
    const VectorXd q = randomVector(S, 0.8 / c.robot.model.segments, 13);
    pccKinematics(model, d, q);
    const VectorXd L = pccCableLengths(model, q);
    for (int k = 0; k < model.nmodules(); ++k) {
      const Module& mk = c.robot.modules[static_cast<std::size_t>(k)];
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;
        // The cable's offset in the local frame of module k's segments: along module k's
        // bending direction; in module j's frames it is the same vector (the plane angles are
        // measured in a frame that does not twist), o = (d/2) (cos phi_k, sin phi_k, 0).
        const Eigen::Vector3d o = sign * 0.5 * mk.cable_distance * Eigen::Vector3d(std::cos(mk.plane_angle), std::sin(mk.plane_angle), 0);
        double len = 0;
        const int steps = 2000;
        for (int j = 0; j < model.firstSegment(k + 1); ++j) {
          const auto js = static_cast<std::size_t>(j);
          const PccSegment& sg = model.segments()[js];
          auto curve = [&](double sigma) {
            const double al = sigma * q(j);
            const double f1 = std::abs(al) < 1e-12 ? 0.5 * al : (1 - std::cos(al)) / al;
            const double f0 = std::abs(al) < 1e-12 ? 1.0 : std::sin(al) / al;
            const Eigen::Vector3d x = d.p[js] + sigma * sg.length * (f1 * d.e[js] + f0 * d.z[js]);
            const Eigen::Matrix3d Rs = Eigen::AngleAxisd(al, d.w[js]).toRotationMatrix() * d.R[js];
            return Eigen::Vector3d(x + Rs * o);
          };
          Eigen::Vector3d prev = curve(0.0);
          for (int i = 1; i <= steps; ++i) {
            const Eigen::Vector3d next = curve(double(i) / steps);
            len += (next - prev).norm();
            prev = next;
          }
        }
        EXPECT_NEAR(L(2 * k + side), len, 1e-7) << c.name << " cable " << k << "," << side;
      }
    }
  }
}

TEST(PccModel, BadModelSettingsNameTheKey) {
  Robot r = pccRobot(0, MassDistribution::sheets);
  EXPECT_THROW(
      {
        try {
          PccModel m(r);
        } catch (const InvalidParameter& e) {
          EXPECT_NE(std::string(e.what()).find("model.segments"), std::string::npos) << e.what();
          throw;
        }
      },
      InvalidParameter);
  r = pccRobot(4, MassDistribution::sheets);
  r.modules[1].sheets.mass = 0.01;  // 15 x 10 g > 26 g
  EXPECT_THROW(PccModel{r}, InvalidParameter);
  r = pccRobot(4, MassDistribution::sheets);
  r.modules[0].sheets.positions = {0.01, 0.2};
  EXPECT_THROW(PccModel{r}, InvalidParameter);
  r = pccRobot(4, MassDistribution::sheets);
  r.modules[0].sheets.count = 0;
  EXPECT_THROW(PccModel{r}, InvalidParameter);  // sheets distribution needs every module's sheets
}

}  // namespace
}  // namespace cdcr
