// `cdcr track` end to end: outputs and their columns, the workspace file, exit codes,
// nothing written on bad input, finite files and exit 1 when the loop diverges.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace cli_track_test {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_cli_track_" + name;
  fs::remove_all(d);
  return d;
}

TEST(CliTrack, WritesTimeSeriesSummaryAndWorkspace) {
  const std::string out = freshDir("spatial");
  const CliRun r =
      runCli("track " + kPaper + "track_spatial.yaml --out " + out + " --workspace --set duration=0.5 --set workspace.samples=5");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,theta1_d,theta2_d,theta1,theta2,dtheta1_d,dtheta2_d,dtheta1,dtheta2,tip_x_d,tip_y_d,tip_z_d,tip_x,tip_y,tip_z,"
            "tip_error,F1_1,F1_2,F2_1,F2_2,L1_1,L1_2,L2_1,L2_2,F1_1_d,F1_2_d,F2_1_d,F2_2_d,L1_1_d,L1_2_d,L2_1_d,L2_2_d,"
            "tau1_d,tau2_d,u1,u2");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 502);  // header + 501 samples
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["mode"], "feedforward_feedback");
  EXPECT_LT(j["tip_rms_error"].get<double>(), 1e-9);
  EXPECT_LE(j["tip_rms_error"].get<double>(), j["tip_max_error"].get<double>());
  EXPECT_EQ(j["joint_rms_error"].size(), 2u);
  EXPECT_GE(j["min_tension"].get<double>(), 0.0);
  EXPECT_EQ(j["trajectory"]["knots"], 801);
  const std::string ws = slurp(out + "/workspace.csv");
  EXPECT_EQ(ws.substr(0, ws.find('\n')), "theta1,theta2,tip_x,tip_y,tip_z");
  EXPECT_EQ(std::count(ws.begin(), ws.end(), '\n'), 26);
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST(CliTrack, FeedbackOnlyHasALargerErrorThanWithFeedforward) {
  const std::string a = freshDir("p2p_fb"), b = freshDir("p2p_fffb");
  ASSERT_EQ(runCli("track " + kPaper + "track_p2p.yaml --out " + a + " --set mode=feedback --set duration=1.5").code, 0);
  ASSERT_EQ(runCli("track " + kPaper + "track_p2p.yaml --out " + b + " --set duration=1.5").code, 0);
  const auto ja = nlohmann::json::parse(slurp(a + "/summary.json")), jb = nlohmann::json::parse(slurp(b + "/summary.json"));
  EXPECT_GT(ja["tip_rms_error"].get<double>(), 1e3 * jb["tip_rms_error"].get<double>());
  EXPECT_GT(ja["tip_rms_error"].get<double>(), 1e-3);
}

TEST(CliTrack, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "trk_bad_mode.yaml") << "robot: dcm-cdcr\ntrajectory: {type: path}\nmode: fast\n";
  std::ofstream(dir + "trk_bad_shape.yaml") << "robot: dcm-cdcr\ntrajectory: {type: path, shape: star}\nmode: feedforward\n";
  std::ofstream(dir + "trk_missing.yaml") << "robot: dcm-cdcr\nmode: feedforward\n";
  const std::pair<const char*, const char*> cases[] = {{"trk_bad_mode", "mode: expected feedforward_feedback"},
                                                       {"trk_bad_shape", "trajectory.shape: expected circle"},
                                                       {"trk_missing", "trajectory: missing"}};
  for (const auto& [f, message] : cases) {
    const std::string out = freshDir(std::string("bad_") + f);
    const CliRun r = runCli(std::string("track ") + dir + f + ".yaml --out " + out + " --workspace");
    EXPECT_EQ(r.code, 2) << f;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << f << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << f << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << f;
  }
  const std::string out = freshDir("bad_set");
  EXPECT_EQ(runCli("track " + kPaper + "track_p2p.yaml --out " + out + " --set ik.tolerance=-1").code, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runCli("track /nonexistent.yaml --out " + freshDir("none")).code, 2);
}

TEST(CliTrack, DivergedLoopExitsOneWithFiniteFilesAndStatus) {
  // Table 2's PID sampled at 1 ms is unstable on module 2 (README, Fig. 15 study).
  const std::string out = freshDir("diverge");
  const CliRun r = runCli("track " + kPaper + "track_spatial.yaml --out " + out + " --set controller.sample_time=1e-3");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_LT(j["diverged_at"].get<double>(), 5.0);
  const std::string csv = slurp(out + "/timeseries.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

}  // namespace cli_track_test
