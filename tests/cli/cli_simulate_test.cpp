// `cdcr simulate` and `cdcr static` end to end: outputs, exit codes, no output on bad input,
// finite files on divergence.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_cli_" + name;
  fs::remove_all(d);
  return d;
}

TEST(CliSimulate, WritesTimeSeriesAndSummary) {
  const std::string out = freshDir("fig7a");
  const CliRun r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + out + " --duration 0.05 --dt-out 1e-3");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,theta1,theta2,dtheta1,dtheta2,F1_1,F1_2,F2_1,F2_2,L1_1,L1_2,L2_1,L2_2,tip_x,tip_y,tip_z,tip1_x,tip1_y,tip1_z,"
            "tip2_x,tip2_y,tip2_z,T,U");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 52);  // header + 51 samples
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["duration"].get<double>(), 0.05);
  EXPECT_GT(j["integrator"]["steps"].get<long>(), 0);
  EXPECT_GT(j["wall_time"].get<double>(), 0.0);
  EXPECT_EQ(j["module_tips"].size(), 2u);
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST(CliSimulate, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "bad_duration.yaml") << "robot: dcm-cdcr\nduration: -1\n";
  std::ofstream(dir + "bad_preset.yaml") << "robot: nope\nduration: 1\n";
  std::ofstream(dir + "bad_csv.yaml") << "robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: /nonexistent.csv}\n";
  std::ofstream(dir + "bad_type.yaml") << "robot: dcm-cdcr\nduration: [1]\n";
  std::ofstream(dir + "missing_key.yaml") << "duration: 1\n";
  std::ofstream(dir + "nan.yaml") << "robot: dcm-cdcr\nduration: 1\ninitial: {q: [.nan, 0]}\n";
  const std::pair<const char*, const char*> cases[] = {{"bad_duration", "duration: must be > 0 [s], got -1"},
                                                       {"bad_preset", "robot: robot preset: unknown name 'nope'"},
                                                       {"bad_csv", "inputs[0].file: /nonexistent.csv: cannot open CSV file"},
                                                       {"bad_type", "duration: expected a number, got a list"},
                                                       {"missing_key", "robot: missing"},
                                                       {"nan", "initial.q[0]: expected a finite number, got .nan"}};
  for (const auto& [f, message] : cases) {
    const std::string out = freshDir(std::string("bad_") + f);
    const CliRun r = runCli(std::string("simulate ") + dir + f + ".yaml --out " + out);
    EXPECT_EQ(r.code, 2) << f;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << f << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << f << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << f;
  }
  EXPECT_EQ(runCli("simulate /nonexistent.yaml --out " + freshDir("none")).code, 2);
  EXPECT_EQ(runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + freshDir("set") + " --set integrator.rtol=abc").code, 2);
}

TEST(CliSimulate, DivergedRunExitsOneWithFiniteFilesAndStatus) {
  const std::string out = freshDir("diverge");
  const CliRun r = runCli("simulate " + kPaper + "fig7b_step_cable21.yaml --out " + out +
                          " --set integrator.method=rk4 --set integrator.step=0.01 --dt-out 0.01 --duration 5");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_LT(j["diverged_at"].get<double>(), 5.0);
  const std::string csv = slurp(out + "/timeseries.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

TEST(CliStatic, SweepWritesEquilibria) {
  const std::string out = freshDir("static");
  const CliRun r = runCli("static --cables 1_1,2_1 --tension 0:10:2.5 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/static.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "tension,theta1,theta2,tip_x,tip_y,tip_z,residual,iterations,stable,status");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), 'k'), 5);  // five ",ok" rows
  EXPECT_EQ(runCli("static --cables 3_1 --tension 1 --out " + freshDir("s2")).code, 2);
  // A range runs down as well as up (a release after a pull); its step must be positive.
  const std::string down = freshDir("s3");
  ASSERT_EQ(runCli("static --cables 1_1 --tension 5:1:1 --out " + down).code, 0);
  const std::string dcsv = slurp(down + "/static.csv");
  EXPECT_EQ(std::count(dcsv.begin(), dcsv.end(), '\n'), 6);  // 5, 4, 3, 2, 1 N
  EXPECT_EQ(dcsv.substr(dcsv.find('\n') + 1, 2), "5,");
  EXPECT_EQ(runCli("static --cables 1_1 --tension 5:1:-1 --out " + freshDir("s3b")).code, 2);
  EXPECT_EQ(runCli("static --cables 1_1 --tension 5:1:0 --out " + freshDir("s3c")).code, 2);
  EXPECT_EQ(runCli("static --cables 1_1 --tension -1 --out " + freshDir("s4")).code, 2);
}

}  // namespace

namespace {

TEST(CliCalibrate, FitsTheShippedSyntheticBench) {
  const std::string out = freshDir("calibrate");
  const CliRun r = runCli("calibrate --data " + std::string(CDCR_SOURCE_DIR) +
                          "/examples/calibration/bench_synthetic.csv --fit bending_stiffness,offset --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out + "/calibration.json"));
  EXPECT_TRUE(j["converged"].get<bool>());
  const double ei = j["parameters"][0]["value"].get<double>(), se = j["parameters"][0]["std_error"].get<double>();
  EXPECT_LT(std::abs(ei - 0.1799534), 4 * se);  // examples/calibration/true_robot.yaml
  EXPECT_TRUE(fs::exists(out + "/robot.yaml"));
  EXPECT_TRUE(fs::exists(out + "/residuals.csv"));
  EXPECT_EQ(runCli("calibrate --data /nonexistent.csv --out " + freshDir("c2")).code, 2);
  EXPECT_EQ(runCli("calibrate --data " + std::string(CDCR_SOURCE_DIR) + "/examples/calibration/bench_synthetic.csv --fit nope --out " +
                   freshDir("c3"))
                .code,
            2);
  EXPECT_FALSE(fs::exists(::testing::TempDir() + "cdcr_cli_c3"));
}

}  // namespace

namespace {

TEST(CliSimulate, ClosedLoopAddsSetpointAndOutputColumns) {
  const std::string out = freshDir("fig15a");
  const CliRun r = runCli("simulate " + kPaper + "fig15a_module1.yaml --out " + out + " --duration 0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/timeseries.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",theta1_d,theta2_d,u1,u2"), std::string::npos) << header;
  const auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(j["controller"]["name"], "PID");
  EXPECT_FALSE(j["energy"]["conservative"].get<bool>());
}

}  // namespace

namespace {

TEST(CliCompare, WritesTablesAndRuns) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "cli_cmp.yaml") << "scenarios: [" << kPaper << "fig15a_module1.yaml]\ncontrollers:\n"
                                      << "  - {label: PID, set: [duration=0.05]}\n";
  const std::string out = freshDir("compare");
  const CliRun r = runCli("compare " + dir + "cli_cmp.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"/comparison.csv", "/comparison.md", "/comparison.json", "/runs/PID/fig15a_module1/timeseries.csv"})
    EXPECT_TRUE(fs::exists(out + f)) << f;
  const auto j = nlohmann::json::parse(slurp(out + "/comparison.json"));
  EXPECT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(runCli("compare /nonexistent.yaml --out " + freshDir("compare2")).code, 2);
}

}  // namespace
