// The model choice on the command line: cdcr info --json (modes of any model), cdcr verify,
// cdcr static --tip-force, model keys in scenarios, and bad model settings (exit 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace cdcr {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::slurp;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";
const std::string kRobot = std::string(CDCR_SOURCE_DIR) + "/examples/robots/dcm_cdcr.yaml";

std::string tempDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("cdcr_models_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tempDir(name) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(CliModels, InfoJsonGivesTheModesOfEachModel) {
  const auto cc = runCli("info --robot " + kRobot + " --json");
  ASSERT_EQ(cc.code, 0) << cc.err;
  const nlohmann::json jc = nlohmann::json::parse(cc.out);
  ASSERT_EQ(jc["modes"].size(), 2u);
  EXPECT_NEAR(jc["modes"][0]["frequency_hz"].get<double>(), 14.434, 1e-3);
  EXPECT_TRUE(jc["modes"][0]["stable"].get<bool>());
  const std::string pcc = writeFile("pcc_robot", slurp(kRobot) + "model: {type: pcc, segments: 6}\n");
  const auto p = runCli("info --robot " + pcc + " --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(p.out);
  EXPECT_EQ(jp["model"], "pcc");
  ASSERT_EQ(jp["modes"].size(), 12u);
  for (std::size_t i = 1; i < jp["modes"].size(); ++i)
    EXPECT_LE(jp["modes"][i - 1]["eigenvalue"].get<double>(), jp["modes"][i]["eigenvalue"].get<double>());
  // The sheet-resolved model is softer than the lumped one in its first mode.
  EXPECT_LT(jp["modes"][0]["frequency_hz"].get<double>(), jc["modes"][0]["frequency_hz"].get<double>());
}

TEST(CliModels, VerifyPassesAndReportsEveryCheck) {
  const auto r = runCli("verify --quick --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["passed"].get<bool>());
  bool cc = false, elastica = false, greenhill = false;
  for (const auto& c : j["checks"]) {
    cc = cc || c["model"] == "cc";
    elastica = elastica || c["check"].get<std::string>().rfind("elastica", 0) == 0;
    greenhill = greenhill || c["check"] == "greenhill.load";
  }
  EXPECT_TRUE(cc && elastica && greenhill);
}

TEST(CliModels, StaticTipForceAloneBendsTheRobot) {
  const std::string out = tempDir("tipforce");
  const auto r = runCli("static --robot " + kRobot + " --tip-force 0.5,0,0 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/static.csv");
  EXPECT_NE(csv.find("tip_x,tip_y,tip_z"), std::string::npos);
  EXPECT_NE(csv.find(",ok"), std::string::npos);
  // --cables without --tension is a usage error; nothing written.
  const std::string bad = tempDir("tipforce_bad");
  EXPECT_EQ(runCli("static --robot " + kRobot + " --cables 1_1 --out " + bad).code, 2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST(CliModels, ScenarioModelKeyAndOverrideRunThePccModel) {
  const std::string out = tempDir("pcc_sim");
  const auto r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --duration 0.005 --set model.type=pcc --set model.segments=3 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(out + "/timeseries.csv").find("theta1"), std::string::npos);
}

TEST(CliModels, BadModelSettingsExitTwoNamingTheKeyAndWriteNothing) {
  for (const std::string& set : {"model.segments=0", "model.type=rod", "model.mass_distribution=lumpy", "model.segments=1.5"}) {
    const std::string out = tempDir("bad_model");
    const auto r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --set model.type=pcc --set " + set + " --out " + out);
    EXPECT_EQ(r.code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(set.substr(0, set.find('='))), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
  // Sheets that do not fit in the module's mass.
  const std::string heavy = writeFile("heavy", std::string(R"(
name: heavy
modules:
  - {length: 0.09, plane_angle: 0, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7, bending_stiffness: 0.16, cable_distance: 0.04,
     sheets: {count: 15, mass: 0.01, inertia_x: 1e-8, inertia_y: 1e-8}}
)"));
  const auto r = runCli("info --robot " + heavy);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sheets"), std::string::npos) << r.err;
}

TEST(CliModels, ClosedLoopRunsOnThePccModel) {
  // The controllers measure the module angles of whatever model the robot uses.
  const std::string out = tempDir("pcc_closed");
  const auto c = runCli("simulate " + kPaper + "fig15a_module1.yaml --duration 0.02 --set model.type=pcc --set model.segments=3 --out " + out);
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string series = slurp(out + "/timeseries.csv");
  EXPECT_NE(series.find("theta1_d"), std::string::npos);
  EXPECT_NE(series.find("u1"), std::string::npos);
  EXPECT_EQ(series.find("nan"), std::string::npos);
}

}  // namespace
}  // namespace cdcr
