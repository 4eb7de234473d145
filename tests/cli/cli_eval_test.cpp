// `cdcr eval` and `cdcr info` end to end: the binary's JSON equals the library, every state
// prints finite numbers, bad input exits 2 with one line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "support/cli.hpp"

namespace cdcr {
namespace {

using test::CliRun;
using test::runCli;

Eigen::VectorXd vec(const nlohmann::json& j) {
  Eigen::VectorXd v(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v[i] = j[i].get<double>();
  return v;
}

TEST(CliEval, JsonEqualsTheLibrary) {
  const CliRun r = runCli("eval --q 0.3,-0.2 --qd 1.0,0.5 --tensions 2,0,0.5,1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"M", "c", "K", "Q", "qdd", "T", "U", "tip", "cable_lengths"}) EXPECT_TRUE(j.contains(key)) << key;
  const Robot robot = presets::dcmCdcr();
  Data d(robot);
  const Eigen::Vector2d q(0.3, -0.2), qd(1.0, 0.5);
  const Eigen::VectorXd Q = generalizedForce(robot, Eigen::Vector4d(2, 0, 0.5, 1));
  const Eigen::VectorXd qdd = forwardDynamics(robot, d, q, qd, Q);
  // JSON carries doubles with round-trip precision: equality is exact.
  EXPECT_EQ(vec(j["qdd"]), qdd);
  EXPECT_EQ(vec(j["Q"]), Q);
  EXPECT_EQ(vec(j["c"]), d.c);
  EXPECT_EQ(vec(j["K"]), d.K);
  EXPECT_EQ(j["M"][0][1].get<double>(), d.M(0, 1));
  EXPECT_EQ(j["M"].size(), 2u);
  EXPECT_EQ(vec(j["tip"]), tipPose(robot, q).position);
  EXPECT_EQ(vec(j["cable_lengths"]), cableLengths(robot, q));
  EXPECT_EQ(j["T"].get<double>(), kineticEnergy(robot, d, q, qd));
  EXPECT_EQ(j["U"].get<double>(), potentialEnergy(robot, d, q));
}

TEST(CliEval, FiniteNumbersForEveryStateIncludingExactlyZero) {
  for (const char* q : {"0,0", "0,0.5", "-0.7,0", "1e-12,-1e-12", "3.1,-3.1", "6.3,0"}) {
    const CliRun r = runCli(std::string("eval --q ") + q + " --qd 2,-3 --json");
    ASSERT_EQ(r.code, 0) << q << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);  // NaN/inf would not even be valid JSON numbers here
    for (const char* key : {"c", "K", "qdd", "tip", "cable_lengths"})
      for (const auto& x : j[key]) EXPECT_TRUE(x.is_number_float() && std::isfinite(x.get<double>())) << q << " " << key;
    for (const auto& row : j["M"])
      for (const auto& x : row) EXPECT_TRUE(x.is_number() && std::isfinite(x.get<double>()));
  }
}

TEST(CliEval, RobotFileGivesTheSameNumbersAsThePreset) {
  const CliRun a = runCli("eval --q 0.4,0.1 --json");
  const CliRun b = runCli(std::string("eval --robot ") + CDCR_SOURCE_DIR + "/examples/robots/dcm_cdcr.yaml --q 0.4,0.1 --json");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(CliEval, TableOutputWithoutJson) {
  const CliRun r = runCli("eval --q 0.3,-0.2");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("qdd [rad/s^2]"), std::string::npos);
  EXPECT_NE(r.out.find("cable lengths [m]"), std::string::npos);
}

void expectUsageError(const std::string& args, const std::string& message) {
  const CliRun r = runCli(args);
  EXPECT_EQ(r.code, 2) << args;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(r.err, message + "\n") << args;
}

TEST(CliEval, BadInputExitsTwoWithOneLine) {
  expectUsageError("eval --q 0.3", "cdcr: --q: expected 2 values (one per module), got 1");
  expectUsageError("eval --q 0.3,abc", "cdcr: --q: 'abc' is not a finite number (in '0.3,abc')");
  expectUsageError("eval --q 0.3,nan", "cdcr: --q: 'nan' is not a finite number (in '0.3,nan')");
  expectUsageError("eval --q 0.3,,1", "cdcr: --q: '' is not a finite number (in '0.3,,1')");
  expectUsageError("eval --q 0,0 --qd 1,2,3", "cdcr: --qd: expected 2 values (one per module), got 3");
  expectUsageError("eval --q 0,0 --tensions 1,2", "cdcr: --tensions: expected 4 values (F1_1,F1_2,...: two per module), got 2");
  expectUsageError("eval --q 0,0 --tensions 1,-2,0,0", "cdcr: --tensions: cable 1_2 has -2 N, but cables can only pull (>= 0)");
  expectUsageError("eval --q 0,0 --robot /nonexistent.yaml", "cdcr: /nonexistent.yaml: cannot open robot file");
  expectUsageError("eval --q 0,0 --preset nope", "cdcr: robot preset: unknown name 'nope' (known: dcm-cdcr)");
  const CliRun missing = runCli("eval");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
}

TEST(CliInfo, PrintsTheNaturalFrequencies) {
  const CliRun r = runCli("info");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("14.43"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("87.98"), std::string::npos) << r.out;
  const CliRun y = runCli("info --yaml");
  ASSERT_EQ(y.code, 0);
  EXPECT_NE(y.out.find("bending_stiffness: 0.163594"), std::string::npos) << y.out;
}

}  // namespace
}  // namespace cdcr
