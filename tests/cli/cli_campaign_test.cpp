// `cdcr campaign` end to end: the table is the same whatever the threads, --resume after a
// kill completes it exactly, SIGINT stops cleanly, bad files exit 2 writing nothing, robot
// parameters are applied.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "support/cli.hpp"

namespace cdcr::cli_campaign_test {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kPaperBase = std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig7c_step_both.yaml";

std::string campaignDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_campaign_" + name;
  fs::remove_all(d);
  return d;
}

std::string writeCampaign(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "cdcr_campaign_" + name + ".yaml";
  std::ofstream(path) << "base: " << kPaperBase << "\nset: [duration=0.02, output.dt=1e-3]\n" << body;
  return path;
}

std::vector<std::vector<std::string>> table(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);  // empty cells kept, the last one too
    for (const char c : line)
      if (c == ',')
        cells.emplace_back();
      else
        cells.back() += c;
    rows.push_back(cells);
  }
  return rows;
}

/// runs.csv without its wall_time column (the one column that may differ between runs).
std::string withoutWallTime(const std::string& csv) {
  const auto rows = table(csv);
  if (rows.empty()) return "";
  std::size_t col = 0;
  while (col < rows[0].size() && rows[0][col] != "wall_time") ++col;
  EXPECT_LT(col, rows[0].size());
  std::string out;
  for (const auto& r : rows) {
    for (std::size_t j = 0; j < r.size(); ++j)
      if (j != col) out += r[j] + ",";
    out += "\n";
  }
  return out;
}

const char* kRandom =
    "random:\n  n: 6\n  seed: 11\n  vary:\n    inputs[0].value: {uniform: [1, 3]}\n"
    "    robot.modules[0].bending_stiffness: {relative: 0.2}\n";

TEST(CliCampaign, SameTableWithOneAndTwoThreads) {
  const std::string file = writeCampaign("threads", kRandom);
  const std::string a = campaignDir("threads1"), b = campaignDir("threads2");
  const CliRun r1 = runCli(fmt::format("campaign {} --out {} --threads 1", file, a));
  ASSERT_EQ(r1.code, 0) << r1.err;
  const CliRun r2 = runCli(fmt::format("campaign {} --out {} --threads 2", file, b));
  ASSERT_EQ(r2.code, 0) << r2.err;
  const std::string t1 = slurp(a + "/runs.csv"), t2 = slurp(b + "/runs.csv");
  EXPECT_EQ(withoutWallTime(t1), withoutWallTime(t2));
  const auto rows = table(t1);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0][0], "index");
  EXPECT_EQ(rows[0][1], "inputs[0].value");
  EXPECT_EQ(rows[0][2], "robot.modules[0].bending_stiffness");
  EXPECT_EQ(rows[0][3], "status");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][0], std::to_string(i - 1));
    EXPECT_EQ(rows[i][3], "ok");
  }
  // keep: summary (the default): one summary.json per point; provenance and inputs.
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(fs::exists(fmt::format("{}/runs/{}/summary.json", a, i))) << i;
  EXPECT_FALSE(fs::exists(a + "/runs/0/timeseries.csv"));
  EXPECT_TRUE(fs::exists(a + "/provenance.json"));
  EXPECT_TRUE(fs::exists(a + "/inputs/campaign.yaml"));
  EXPECT_TRUE(fs::exists(a + "/inputs/base/scenario.yaml"));
  // cdcr rerun runs inputs/ again and finds every file equal (but the timings).
  fs::remove_all(a + ".rerun");
  const CliRun re = runCli("rerun " + a);
  EXPECT_EQ(re.code, 0) << re.out << re.err;
  EXPECT_NE(re.out.find("rerun: equal"), std::string::npos) << re.out;
}

TEST(CliCampaign, ResumeAfterATruncatedTableCompletesItExactly) {
  const std::string file = writeCampaign("resume", kRandom);
  const std::string whole = campaignDir("resume_whole"), cut = campaignDir("resume_cut");
  ASSERT_EQ(runCli(fmt::format("campaign {} --out {} --threads 2", file, whole)).code, 0);
  ASSERT_EQ(runCli(fmt::format("campaign {} --out {} --threads 1", file, cut)).code, 0);
  // A kill in the middle of row 3: rows 0..2 complete, half of row 3.
  const std::string t = slurp(cut + "/runs.csv");
  std::size_t pos = 0;
  for (int line = 0; line < 4; ++line) pos = t.find('\n', pos) + 1;  // header + 3 rows
  const std::size_t half = pos + (t.find('\n', pos) - pos) / 2;
  std::ofstream(cut + "/runs.csv", std::ios::trunc) << t.substr(0, half);
  fs::remove_all(cut + "/runs/4");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 2 --resume", file, cut));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 run now, 3 before"), std::string::npos) << r.out;
  const std::string resumed = slurp(cut + "/runs.csv");
  EXPECT_EQ(withoutWallTime(resumed), withoutWallTime(slurp(whole + "/runs.csv")));
  std::set<std::string> indices;
  for (const auto& row : table(resumed)) EXPECT_TRUE(indices.insert(row[0]).second) << row[0];
  EXPECT_EQ(indices.size(), 7u);
  EXPECT_TRUE(fs::exists(cut + "/runs/4/summary.json"));
  // A row missing from the middle (a table edited by hand): resumed, and the table sorted again.
  std::string holed, line;
  std::istringstream lines(resumed);
  while (std::getline(lines, line))
    if (line.rfind("2,", 0) != 0) holed += line + "\n";
  std::ofstream(cut + "/runs.csv", std::ios::trunc) << holed;
  const CliRun hole = runCli(fmt::format("campaign {} --out {} --resume", file, cut));
  ASSERT_EQ(hole.code, 0) << hole.err;
  EXPECT_NE(hole.out.find("1 run now, 5 before"), std::string::npos) << hole.out;
  EXPECT_EQ(withoutWallTime(slurp(cut + "/runs.csv")), withoutWallTime(slurp(whole + "/runs.csv")));
  // Resuming a complete table runs nothing and changes nothing.
  const std::string complete = slurp(cut + "/runs.csv");
  const CliRun again = runCli(fmt::format("campaign {} --out {} --resume", file, cut));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(cut + "/runs.csv"), complete);
  // Without --resume a folder holding a campaign is refused.
  const CliRun fresh = runCli(fmt::format("campaign {} --out {}", file, cut));
  EXPECT_EQ(fresh.code, 2);
  EXPECT_NE(fresh.err.find("--resume completes it"), std::string::npos) << fresh.err;
}

TEST(CliCampaign, SigintStopsCleanlyAndResumeCompletes) {
  const std::string file = writeCampaign("sigint",
                                         "keep: none\nrandom:\n  n: 60\n  seed: 2\n  vary:\n    inputs[0].value: {uniform: [1, 3]}\n"
                                         "    duration: {uniform: [0.15, 0.25]}\n");
  const std::string dir = campaignDir("sigint");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(CDCR_CLI_PATH, CDCR_CLI_PATH, "campaign", file.c_str(), "--out", dir.c_str(), "--threads", "2", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Stop it once two rows are written.
  const auto t0 = std::chrono::steady_clock::now();
  auto lines = [&] {
    const std::string t = slurp(dir + "/runs.csv");
    return std::count(t.begin(), t.end(), '\n');
  };
  while (lines() < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string stopped = slurp(dir + "/runs.csv");
  ASSERT_FALSE(stopped.empty());
  EXPECT_EQ(stopped.back(), '\n');  // complete rows only
  const auto before = table(stopped);
  EXPECT_LT(before.size(), 61u);
  for (std::size_t i = 1; i < before.size(); ++i) EXPECT_EQ(before[i][0], std::to_string(i - 1));
  EXPECT_FALSE(fs::exists(dir + "/.cdcr-run"));  // not a complete run
  EXPECT_TRUE(fs::exists(dir + "/provenance.json"));
  const CliRun r = runCli(fmt::format("campaign {} --out {} --resume", file, dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string done = slurp(dir + "/runs.csv");
  EXPECT_EQ(done.substr(0, stopped.size()), stopped);  // the rows written stay as they were
  const auto after = table(done);
  ASSERT_EQ(after.size(), 61u);
  for (std::size_t i = 1; i < after.size(); ++i) EXPECT_EQ(after[i][0], std::to_string(i - 1));
  EXPECT_TRUE(fs::exists(dir + "/.cdcr-run"));
}

TEST(CliCampaign, ResumeRefusesAnotherCampaignsTable) {
  const std::string dir = campaignDir("other");
  ASSERT_EQ(runCli(fmt::format("campaign {} --out {}", writeCampaign("other_a", "grid:\n  inputs[0].value: [1, 2]\n"), dir)).code, 0);
  const CliRun r =
      runCli(fmt::format("campaign {} --out {} --resume", writeCampaign("other_b", "grid:\n  inputs[0].value: [1, 3]\n"), dir));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("point 1 has inputs[0].value=2, this campaign gives it 3"), std::string::npos) << r.err;
}

TEST(CliCampaign, BadFilesExitTwoNamingTheKeyAndWriteNothing) {
  const std::pair<std::string, std::string> cases[] = {
      {"grid:\n  robot.modules[0].EI: [0.1]\n", "robot.modules[0].EI: unknown key"},
      {"grid:\n  duration: []\n", "grid.duration: expected a non-empty list of values"},
      {"random:\n  n: 0\n  vary: {duration: {uniform: [0.1, 0.2]}}\n", "random.n: must be in [1, 10000000], got 0"},
      {"random:\n  n: 3\n  vary: {duration: {beta: [1, 2]}}\n", "random.vary.duration.beta: unknown distribution"},
      {"grid: {duration: [0.1]}\nthreads: 2\n", "threads: unknown key"},
  };
  int k = 0;
  for (const auto& [body, message] : cases) {
    const std::string dir = campaignDir(fmt::format("bad{}", k));
    const CliRun r = runCli(fmt::format("campaign {} --out {}", writeCampaign(fmt::format("bad{}", k++), body), dir));
    EXPECT_EQ(r.code, 2) << body;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << body;
  }
}

TEST(CliCampaign, GridOverARobotParameterChangesTheMetrics) {
  const std::string dir = campaignDir("stiffness");
  const CliRun r = runCli(
      fmt::format("campaign {} --out {} --threads 2",
                  writeCampaign("stiffness", "keep: all\ngrid:\n  robot.modules[0].bending_stiffness: [0.1, 0.163594, 0.3]\n"), dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = table(slurp(dir + "/runs.csv"));
  ASSERT_EQ(rows.size(), 4u);
  std::size_t peak = 0;
  while (peak < rows[0].size() && rows[0][peak] != "peak_angle1") ++peak;
  ASSERT_LT(peak, rows[0].size());
  const double soft = std::stod(rows[1][peak]), paper = std::stod(rows[2][peak]), stiff = std::stod(rows[3][peak]);
  EXPECT_GT(soft, paper);  // the same tension bends a softer module further
  EXPECT_GT(paper, stiff);
  // The paper's value gives exactly what cdcr simulate gives.
  const std::string sim = campaignDir("stiffness_sim");
  ASSERT_EQ(runCli(fmt::format("simulate {} --out {} --duration 0.02 --dt-out 1e-3", kPaperBase, sim)).code, 0);
  const auto a = nlohmann::json::parse(slurp(sim + "/summary.json")), b = nlohmann::json::parse(slurp(dir + "/runs/1/summary.json"));
  EXPECT_EQ(a["module_response"], b["module_response"]);
  EXPECT_EQ(slurp(sim + "/timeseries.csv"), slurp(dir + "/runs/1/timeseries.csv"));
  const auto soft_json = nlohmann::json::parse(slurp(dir + "/runs/0/summary.json"));
  EXPECT_EQ(soft_json["robot"], "dcm-cdcr (modified)");
}

// The preset's I_z is the thin-plate rule's I_x + I_y. Perturbing I_x and I_y by 10 % must keep
// the rule (a robot written out in full leaves a derived I_z implicit), in the campaign and in
// cdcr rerun of its folder.
TEST(CliCampaign, PerturbedInertiasKeepTheThinPlateRuleAndRerun) {
  const std::string dir = campaignDir("inertia");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 2",
                                      writeCampaign("inertia",
                                                    "keep: summary\nrandom:\n  n: 6\n  seed: 2\n  vary:\n"
                                                    "    robot.modules[0].inertia_x: {relative: 0.10}\n"
                                                    "    robot.modules[0].inertia_y: {relative: 0.10}\n"),
                                      dir));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(table(slurp(dir + "/runs.csv")).size(), 7u);
  const CliRun re = runCli("rerun " + dir + " --out " + dir + ".rerun");
  EXPECT_EQ(re.code, 0) << re.out << re.err;
  EXPECT_NE(re.out.find("rerun: equal"), std::string::npos) << re.out;
  fs::remove_all(dir + ".rerun");
}

}  // namespace cdcr::cli_campaign_test
