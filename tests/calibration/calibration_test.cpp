// Calibration on synthetic bench data made from known parameters: exact recovery without
// noise; with noise, the known values lie within the reported uncertainty.
#include "cdcr/calibration/calibration.hpp"

#include <gtest/gtest.h>

#include <random>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace {

// A bench run: each cable alone from 0 to 30 N, and pairs of the two modules.
std::vector<TipMeasurement> bench(const Robot& truth, const Eigen::Vector3d& offset, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  Data d(truth);
  std::vector<TipMeasurement> out;
  auto measure = [&](const Eigen::VectorXd& F) {
    const Equilibrium eq = solveEquilibrium(truth, d, generalizedForce(truth, F), Eigen::VectorXd::Zero(truth.nq()));
    TipMeasurement m;
    m.tensions = F;
    m.tip = tipPose(truth, eq.q).position + offset;
    if (noise > 0) m.tip += Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    out.push_back(m);
  };
  for (int c = 0; c < truth.ncables(); ++c)
    for (double T = 0; T <= 30; T += 5) {
      Eigen::VectorXd F = Eigen::VectorXd::Zero(truth.ncables());
      F[c] = T;
      measure(F);
    }
  for (double T = 5; T <= 30; T += 5) measure(Eigen::Vector4d(T, 0, T, 0));
  return out;
}

Robot truthRobot() {
  Robot r = presets::dcmCdcr();
  for (Module& m : r.modules) {
    m.bending_stiffness *= 1.1;
    m.mass *= 0.9;
  }
  return r;
}

TEST(Calibration, RecoversKnownParametersFromNoiseFreeData) {
  const Robot truth = truthRobot();
  const Eigen::Vector3d offset(2e-3, -1e-3, 3e-3);
  const auto data = bench(truth, offset, 0.0, 1);
  const CalibrationResult r = calibrate(presets::dcmCdcr(), data, {"bending_stiffness", "mass", "offset"});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.values[0], truth.modules[0].bending_stiffness, 1e-9 * truth.modules[0].bending_stiffness);
  EXPECT_NEAR(r.values[1], truth.modules[0].mass, 1e-8 * truth.modules[0].mass);
  EXPECT_LT((r.offset - offset).norm(), 1e-11);
  EXPECT_LT(r.rms, 1e-12);
  EXPECT_EQ(r.robot.modules[1].bending_stiffness, r.values[0]);
}

TEST(Calibration, KnownValuesLieWithinTheReportedUncertainty) {
  const Robot truth = truthRobot();
  const Eigen::Vector3d offset(2e-3, -1e-3, 3e-3);
  const double sigma = 2e-4;  // 0.2 mm, a measuring arm's accuracy
  int inside = 0, total = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto data = bench(truth, offset, sigma, seed);
    const CalibrationResult r = calibrate(presets::dcmCdcr(), data, {"bending_stiffness", "mass", "offset"});
    ASSERT_TRUE(r.converged) << r.message;
    const Eigen::VectorXd known =
        (Eigen::VectorXd(5) << truth.modules[0].bending_stiffness, truth.modules[0].mass, offset.x(), offset.y(), offset.z()).finished();
    for (int i = 0; i < 5; ++i) {
      EXPECT_LT(std::abs(r.values[i] - known[i]), 4.0 * r.std_errors[i]) << r.names[i] << " seed " << seed;
      inside += std::abs(r.values[i] - known[i]) < r.std_errors[i];
      ++total;
    }
    EXPECT_NEAR(r.rms, sigma, 0.3 * sigma);       // the residuals are the noise
    EXPECT_LT(r.std_errors[0], 0.01 * known[0]);  // E I_b determined to better than 1 %
  }
  // About 68 % of 1-sigma intervals should cover the truth; allow a wide band for 25 draws.
  EXPECT_GE(inside, 9);
}

TEST(Calibration, RejectsBadRequests) {
  const Robot r = presets::dcmCdcr();
  const auto data = bench(r, Eigen::Vector3d::Zero(), 0.0, 1);
  EXPECT_THROW(calibrate(r, data, {"youngs"}), std::invalid_argument);
  EXPECT_THROW(calibrate(r, data, {"mass", "mass2"}), std::invalid_argument);
  EXPECT_THROW(calibrate(r, data, {"mass3"}), std::invalid_argument);
  EXPECT_THROW(calibrate(r, {data[0]}, {"bending_stiffness", "offset"}), std::invalid_argument);
  EXPECT_THROW(calibrate(r, {data[0]}, {"offset"}), std::invalid_argument);  // 3 residuals, 3 parameters: no residual left
  auto bad = data;
  bad[0].tensions[0] = -1;
  EXPECT_THROW(calibrate(r, bad, {"mass"}), std::invalid_argument);
}

// The frame offset alone enters the tip linearly (J = I per measurement, J^T J = n I), so its
// covariance is s^2 / n I with s^2 = |f|^2 / (m - p), m = 3 n residuals, p = 3: the reported
// standard errors are the closed form's.
TEST(Calibration, OffsetUncertaintyIsTheResidualVarianceOverTheDegreesOfFreedom) {
  const Robot truth = truthRobot();
  const auto data = bench(truth, Eigen::Vector3d(2e-3, -1e-3, 3e-3), 2e-4, 7);
  const CalibrationResult r = calibrate(truth, data, {"offset"});
  ASSERT_TRUE(r.converged) << r.message;
  const double n = static_cast<double>(data.size()), m = 3 * n, p = 3;
  const double s2 = r.residuals.squaredNorm() / (m - p);
  ASSERT_EQ(r.std_errors.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.std_errors[i], std::sqrt(s2 / n), 1e-6 * std::sqrt(s2 / n)) << i;
  EXPECT_NEAR(r.rms, std::sqrt(r.residuals.squaredNorm() / m), 1e-15);
}

TEST(Calibration, UndeterminedParametersAreReportedNotFitted) {
  // Only slack-cable measurements: the tip never moves, so E I_b is not determined.
  const Robot r = presets::dcmCdcr();
  std::vector<TipMeasurement> data(4, TipMeasurement{Eigen::VectorXd::Zero(4), Eigen::Vector3d(0, 0, 0.18)});
  const CalibrationResult res = calibrate(r, data, {"bending_stiffness"});
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.message.find("do not determine"), std::string::npos) << res.message;
}

TEST(Calibration, PerModuleStiffness) {
  Robot truth = presets::dcmCdcr();
  truth.modules[0].bending_stiffness *= 1.2;
  truth.modules[1].bending_stiffness *= 0.85;
  const auto data = bench(truth, Eigen::Vector3d::Zero(), 0.0, 1);
  const CalibrationResult r = calibrate(presets::dcmCdcr(), data, {"bending_stiffness1", "bending_stiffness2"});
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.values[0], truth.modules[0].bending_stiffness, 1e-9);
  EXPECT_NEAR(r.values[1], truth.modules[1].bending_stiffness, 1e-9);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

// The pcc model is fitted through the plant's statics (the Jacobian by central differences):
// noise-free data of a known pcc robot give its parameters back.
TEST(Calibration, RecoversKnownParametersOfThePccModel) {
  Robot truth = presets::dcmCdcr();
  truth.model.type = ModelType::pcc;
  truth.model.segments = 4;
  Robot nominal = truth;
  for (Module& m : truth.modules) {
    m.bending_stiffness *= 1.1;
    m.mass *= 0.9;
    m.sheets.mass *= 0.9;  // a fitted mass keeps the sheets' share of it
  }
  const Eigen::Vector3d offset(2e-3, -1e-3, 3e-3);
  const auto plant = makePlant(truth);
  std::vector<TipMeasurement> data;
  for (int c : {0, 2})
    for (double T = 5; T <= 30; T += 5) {
      Eigen::VectorXd F = Eigen::VectorXd::Zero(4);
      F[c] = T;
      const Equilibrium eq =
          solveEquilibrium(*plant, plant->inputMatrix() * F, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(plant->nq()));
      ASSERT_TRUE(eq.converged);
      data.push_back({F, plant->tipPosition(eq.q) + offset});
    }
  const CalibrationResult r = calibrate(nominal, data, {"bending_stiffness", "mass", "offset"});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.values[0], truth.modules[0].bending_stiffness, 1e-7 * truth.modules[0].bending_stiffness);
  EXPECT_NEAR(r.values[1], truth.modules[0].mass, 1e-6 * truth.modules[0].mass);
  EXPECT_LT((r.offset - offset).norm(), 1e-9);
  EXPECT_LT(r.rms, 1e-10);
  EXPECT_EQ(r.robot.model.type, ModelType::pcc);
  // The cc model fitted to the same data is off: the two models' statics differ under gravity.
  Robot cc = nominal;
  cc.model = ModelSpec{};
  const CalibrationResult rc = calibrate(cc, data, {"bending_stiffness", "mass", "offset"});
  EXPECT_GT(rc.rms, 10 * r.rms);
}

}  // namespace
}  // namespace cdcr
