// The plant interface: the cc plant is the cc functions themselves; the tip load's terms are
// derivatives of its potential; the simulators and the statics run every model.
#include "cdcr/plant/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/dynamics/modes.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/simulation/simulate.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace {

using Eigen::VectorXd;

Robot pccPaper(int n) {
  Robot r = presets::dcmCdcr();
  r.model.type = ModelType::pcc;
  r.model.segments = n;
  return r;
}

TEST(Plant, CcPlantIsTheCcModelBitForBit) {
  const Robot robot = presets::dcmCdcr();
  const std::unique_ptr<Plant> plant = makePlant(robot);
  ASSERT_STREQ(plant->modelName(), "cc");
  Data data(robot);
  const VectorXd q = (VectorXd(2) << 0.3, -0.2).finished(), qd = (VectorXd(2) << 1.5, 0.7).finished();
  const VectorXd Q = (VectorXd(2) << 0.05, -0.02).finished();
  EXPECT_EQ(plant->forwardDynamics(q, qd, Q), forwardDynamics(robot, data, q, qd, Q));
  EXPECT_EQ(plant->potentialForces(q, Eigen::Vector3d::Zero()), computePotentialForces(robot, data, q));
  EXPECT_EQ(plant->stiffnessMatrix(q, Eigen::Vector3d::Zero()), computeStiffnessMatrix(robot, data, q));
  EXPECT_EQ(plant->kineticEnergy(q, qd), kineticEnergy(robot, data, q, qd));
  EXPECT_EQ(plant->potentialEnergy(q), potentialEnergy(robot, data, q));
  EXPECT_EQ(plant->inputMatrix(), -cableLengthJacobian(robot).transpose());
  EXPECT_EQ(plant->tipPosition(q), tipPose(robot, q).position);
}

TEST(Plant, TipLoadTermsAreDerivativesOfItsPotential) {
  const Eigen::Vector3d f(0.4, -0.9, 0.3);
  for (const Robot& robot : {presets::dcmCdcr(), presets::uniform(3, {0.0, 1.0, 2.5}), pccPaper(3)}) {
    const std::unique_ptr<Plant> plant = makePlant(robot);
    const int n = plant->nq();
    VectorXd q(n);
    for (int i = 0; i < n; ++i) q(i) = 0.3 * std::sin(1.7 * i + 0.4);
    auto U = [&](const VectorXd& x) { return plant->potentialEnergy(x) - f.dot(plant->tipPosition(x)); };
    const VectorXd K = plant->potentialForces(q, f);
    const Eigen::MatrixXd dK = plant->stiffnessMatrix(q, f);
    EXPECT_LT((dK - dK.transpose()).norm(), 1e-13 * dK.norm());
    for (int k = 0; k < n; ++k) {
      VectorXd e = VectorXd::Zero(n);
      e(k) = 1e-5;
      EXPECT_NEAR(K(k), (U(q + e) - U(q - e)) / 2e-5, 1e-8 * K.norm()) << plant->modelName() << " " << k;
      const VectorXd Kp = plant->potentialForces(q + e, f);  // copies: the plant returns its workspace
      const VectorXd Km = plant->potentialForces(q - e, f);
      const VectorXd col = (Kp - Km) / 2e-5;
      EXPECT_LT((dK.col(k) - col).norm(), 1e-7 * dK.norm()) << plant->modelName() << " " << k;
    }
  }
}

// Without gravity a module under cable tension is one arc of angle (d/2) F l / (E I) (the
// cables' resultant is a pure moment), whatever the resolution: statics and the damped
// dynamics must both find it, and every segment of the module bends alike.
TEST(Plant, PccUnderTensionWithoutGravityBendsIntoOneExactArc) {
  for (int n : {1, 4, 9}) {
    Robot robot = pccPaper(n);
    robot.gravity.setZero();
    const double F = 3.0;
    const Module& m = robot.modules[0];
    const double exact = 0.5 * m.cable_distance * F * m.length / m.bending_stiffness;
    const std::vector<SweepPoint> sweep = staticSweep(robot, {0}, {F});
    ASSERT_EQ(sweep[0].status, SweepStatus::Ok);
    EXPECT_NEAR(sweep[0].theta(0), exact, 1e-13) << n;
    EXPECT_NEAR(sweep[0].theta(1), 0.0, 1e-15) << n;
    for (int j = 0; j < n; ++j) EXPECT_NEAR(sweep[0].equilibrium.q(j), exact / n, 1e-13) << n;

    for (Module& mod : robot.modules) mod.damping = 0.02;  // N m s/rad: settles within the run
    Scenario sc;
    sc.robot = robot;
    sc.q0 = VectorXd::Zero(2);
    sc.qd0 = VectorXd::Zero(2);
    sc.inputs.ncables = 4;
    TensionProfile step;
    step.cable = 0;
    step.kind = TensionProfile::Kind::Step;
    step.value = F;
    sc.inputs.profiles.push_back(step);
    sc.duration = 0.6;
    sc.dt_out = 0.01;
    // Curvature-rate damping damps a segment's own modes hard (their rates grow like n^2): a
    // stiff system, so the implicit integrator.
    sc.integrator.method = IntegrationMethod::Rosenbrock4;
    sc.integrator.rtol = 1e-9;
    sc.integrator.atol = 1e-12;
    const Trajectory tr = simulate(sc);
    ASSERT_EQ(tr.integration.status, IntegrationStatus::Ok) << tr.integration.message;
    EXPECT_NEAR(tr.q(tr.q.rows() - 1, 0), exact, 2e-6 * exact) << n;
    EXPECT_EQ(tr.x.cols(), n == 1 ? 0 : 2 * n);  // one segment per module: the coordinates are the module angles
  }
}

// The same robot in both models agrees where the cc model is exact, and the pcc model's
// extra coordinates are reported as module angles everywhere.
TEST(Plant, TimeSeriesOfThePccModelHasTheCcColumns) {
  Scenario sc;
  sc.robot = pccPaper(5);
  sc.q0 = (VectorXd(2) << 0.2, -0.1).finished();
  sc.qd0 = VectorXd::Zero(2);
  sc.inputs.ncables = 4;
  sc.duration = 0.02;
  sc.dt_out = 0.005;
  const Trajectory tr = simulate(sc);
  ASSERT_EQ(tr.integration.status, IntegrationStatus::Ok);
  EXPECT_NEAR(tr.q(0, 0), 0.2, 1e-15);
  EXPECT_NEAR(tr.x(0, 2), 0.2 / 5, 1e-15);
  const Table t = timeSeries(sc.robot, tr);
  for (const char* col : {"theta1", "theta2", "tip_x", "tip2_z", "T", "U", "L1_1"}) EXPECT_GE(t.column(col), 0) << col;
  // The initial pose is the cc pose with the same angles: same tip.
  Scenario cc = sc;
  cc.robot.model = ModelSpec{};
  const Table tc = timeSeries(cc.robot, simulate(cc));
  for (const char* col : {"tip_x", "tip_y", "tip_z", "L1_1", "L2_2"})
    EXPECT_NEAR(t.values(0, t.column(col)), tc.values(0, tc.column(col)), 1e-15) << col;
  // Energy is conserved in the pcc run (no damping, no inputs).
  const Eigen::VectorXd E = t.values.col(t.column("T")) + t.values.col(t.column("U"));
  EXPECT_LT((E.array() - E(0)).abs().maxCoeff(), 1e-9 * std::abs(E(0)));
  // The model's coordinates follow, named q<k>_<j>: the shape for the viewer.
  ASSERT_GE(t.column("q2_5"), 0);
  EXPECT_EQ(t.column("q1_1"), t.column("U") + 1);
  for (Eigen::Index i = 0; i < t.values.rows(); ++i)
    for (int j = 0; j < 10; ++j) EXPECT_EQ(t.values(i, t.column("q1_1") + j), tr.x(i, j));
}

TEST(Plant, BackbonePointsLieOnEachModelsArcs) {
  // Uniform segment angles are one arc per module: the pcc frames equal the cc ones anywhere
  // along the backbone; at segment ends they are the kinematics' own frames; off the uniform
  // arcs the two models' frames part.
  const Robot cc = presets::dcmCdcr();
  const auto pcc = makePlant(pccPaper(4));
  const auto ccp = makePlant(cc);
  const VectorXd theta = (VectorXd(2) << 0.5, -0.35).finished();
  const std::vector<double> s = {0.0, 0.01, 0.0225, 0.045, 0.0871, 0.09};
  std::vector<Eigen::Vector3d> p, pc;
  std::vector<Eigen::Matrix3d> R, Rc;
  for (int k = 0; k < 2; ++k) {
    pcc->backbonePoints(pcc->coordinatesOf(theta), k, s, p, R);
    ccp->backbonePoints(theta, k, s, pc, Rc);
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_LT((p[i] - pc[i]).norm(), 1e-15) << k << " " << s[i];
      EXPECT_LT((R[i] - Rc[i]).cwiseAbs().maxCoeff(), 1e-15) << k << " " << s[i];
    }
  }
  VectorXd q = pcc->coordinatesOf(theta);
  q(1) += 0.2;
  q(2) -= 0.2;
  std::vector<Eigen::Vector3d> ends;
  pcc->moduleEnds(q, ends);
  pcc->backbonePoints(q, 1, {0.09}, p, R);
  EXPECT_LT((p[0] - pcc->tipPosition(q)).norm(), 1e-16);
  pcc->backbonePoints(q, 0, {0.09}, p, R);
  EXPECT_LT((p[0] - ends[0]).norm(), 1e-16);
  EXPECT_LT((R[0].transpose() * R[0] - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  pcc->backbonePoints(q, 0, {0.045}, p, R);
  ccp->backbonePoints(theta, 0, {0.045}, pc, Rc);
  EXPECT_GT((p[0] - pc[0]).norm(), 1e-4);
}

TEST(Plant, NaturalModesOfEveryModel) {
  // k1 = EI/l - (11/12) m g l, J1 = m l^2 (1 + 1/36) + (5/4) I_y (docs/model.md).
  const Robot r = presets::dcmCdcr();
  const Module& m = r.modules[0];
  const double g = 9.81, l = m.length;
  const double k1 = m.bending_stiffness / l - 11.0 / 12.0 * m.mass * g * l;
  const double J1 = m.mass * l * l * (1 + 1.0 / 36) + 1.25 * m.inertia.y();
  const std::vector<NaturalMode> modes = naturalModes(r);
  EXPECT_NEAR(modes[0].frequency, std::sqrt(k1 / J1) / (2 * std::numbers::pi), 1e-3);
  // The pcc model's modes: 2 n of them, each attributed to a module.
  Robot p = pccPaper(4);
  const std::vector<NaturalMode> pm = naturalModes(p);
  ASSERT_EQ(pm.size(), 8u);
  EXPECT_EQ(pm[0].dominant_module, 0);             // module 1 carries module 2: the lowest mode
  EXPECT_LT(pm[0].frequency, modes[0].frequency);  // distributed mass: lower than the lumped model
}

}  // namespace

// The model's range: every cable keeps a positive length in every piece the model bends as
// one arc. For cc that is |theta_k| < 2 l_k / d_k; for pcc every segment j of module k must keep
// |q_j| < h / max |delta| over the cables through it, which a module angle well inside the cc
// range can break when the bending is not uniform.
TEST(Plant, TheModelsRangeIsCheckedInEverySegment) {
  const Robot cc = presets::dcmCdcr();
  const std::unique_ptr<Plant> ccp = makePlant(cc);
  const Module& m1 = cc.modules[0];
  const double range = 2 * m1.length / m1.cable_distance;
  EXPECT_EQ(ccp->outsideRange((VectorXd(2) << 0.99 * range, 0).finished()), "");
  EXPECT_EQ(ccp->outsideRange((VectorXd(2) << 1.01 * range, 0).finished()),
            outsideModelRange(cc, (VectorXd(2) << 1.01 * range, 0).finished()));
  EXPECT_NE(ccp->outsideRange((VectorXd(2) << 0, -1.01 * 2 * cc.modules[1].length / cc.modules[1].cable_distance).finished(), "left")
                .find("theta2 = "),
            std::string::npos);

  const int n = 8;
  const std::unique_ptr<Plant> pcc = makePlant(pccPaper(n));
  // A uniform bend: each segment carries theta h / l, so the range is the cc range exactly.
  EXPECT_EQ(pcc->outsideRange(pcc->coordinatesOf((VectorXd(2) << 0.99 * range, -0.99 * range).finished())), "");
  const std::string uniform = pcc->outsideRange(pcc->coordinatesOf((VectorXd(2) << 1.01 * range, 0).finished()));
  EXPECT_NE(uniform.find("q1_1 = "), std::string::npos) << uniform;
  // One segment bent past 2 h / d: the module angle is an eighth of the cc range, yet a cable
  // would have a negative length in segment 3.
  VectorXd q = VectorXd::Zero(pcc->nq());
  const double h = m1.length / n, seg = 2 * h / m1.cable_distance;
  q(2) = 1.01 * seg;
  VectorXd theta(2);
  pcc->moduleAngles(q, theta);
  EXPECT_EQ(outsideModelRange(cc, theta), "");
  const std::string one = pcc->outsideRange(q, "left");
  EXPECT_NE(one.find("q1_3 = "), std::string::npos) << one;
  EXPECT_NE(one.find("left the model's range"), std::string::npos) << one;
  EXPECT_NE(one.find("segment 3 of module 1"), std::string::npos) << one;
  q(2) = 0.99 * seg;
  EXPECT_EQ(pcc->outsideRange(q), "");
  q(n + 4) = -1.01 * 2 * (cc.modules[1].length / n) / cc.modules[1].cable_distance;  // module 2, segment 5
  const std::string two = pcc->outsideRange(q);
  EXPECT_NE(two.find("q2_5 = "), std::string::npos) << two;

  // A cable that passes through a segment counts as well: module 2 bending in module 1's
  // plane with twice its cable distance limits module 1's segments to 2 h / d_2.
  Robot wide = pccPaper(n);
  wide.modules[1].plane_angle = wide.modules[0].plane_angle;
  wide.modules[1].cable_distance = 2 * m1.cable_distance;
  const std::unique_ptr<Plant> wp = makePlant(wide);
  VectorXd w = VectorXd::Zero(wp->nq());
  w(0) = 0.75 * seg;  // inside 2 h / d_1, outside 2 h / d_2 = seg / 2
  EXPECT_NE(wp->outsideRange(w).find("q1_1 = "), std::string::npos);
  w(0) = 0.45 * seg;
  EXPECT_EQ(wp->outsideRange(w), "");
}

// An open-loop pcc run that bends one segment past its range ends there, named, while the
// module angle is still well inside the cc model's range.
TEST(Plant, AnOpenLoopPccRunEndsWhereASegmentLeavesItsRange) {
  Scenario sc;
  sc.robot = pccPaper(4);
  sc.robot.gravity = Eigen::Vector3d(-9.81 * 400, 0, 0);  // a heavy sideways load bends the base segments most
  sc.q0 = VectorXd::Zero(2);
  sc.qd0 = VectorXd::Zero(2);
  sc.duration = 0.5;
  sc.dt_out = 1e-3;
  sc.inputs.ncables = sc.robot.ncables();
  const Trajectory tr = simulate(sc);
  ASSERT_NE(tr.integration.status, IntegrationStatus::Ok) << "the load must bend a segment out of range";
  EXPECT_NE(tr.integration.message.find("segment"), std::string::npos) << tr.integration.message;
  const double range = 2 * sc.robot.modules[0].length / sc.robot.modules[0].cable_distance;
  for (Eigen::Index i = 0; i < tr.q.rows(); ++i) EXPECT_LT(std::abs(tr.q(i, 0)), range);
}

}  // namespace cdcr
