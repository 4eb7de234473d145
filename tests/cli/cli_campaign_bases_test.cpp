// `cdcr campaign` over comparison, tracking and tuning files (`command: compare | track |
// tune`): every row holds what the command itself gives for the same overrides, to full
// precision (and the kept files are its files), the table is the same at 1 and 2 threads and
// reruns equal, and bad files exit 2 naming the key, writing nothing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace cdcr::cli_campaign_bases_test {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kExamples = std::string(CDCR_SOURCE_DIR) + "/examples";

std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_campaign_bases_" + name;
  fs::remove_all(d);
  fs::remove_all(d + ".rerun");
  return d;
}

std::string writeFile(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "cdcr_campaign_bases_" + name + ".yaml";
  std::ofstream(path) << body;
  return path;
}

/// Splits CSV text into rows of cells (RFC 4180 quotes: labels with '+' or '@' are never quoted, messages may be).
std::vector<std::vector<std::string>> table(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.emplace_back();
      } else {
        cells.back() += c;
      }
    }
    rows.push_back(cells);
  }
  return rows;
}

/// The cell of `row` in the column named `column` (a failure when there is none).
std::string cell(const std::vector<std::vector<std::string>>& t, std::size_t row, const std::string& column) {
  for (std::size_t j = 0; j < t[0].size(); ++j)
    if (t[0][j] == column) return t.at(row).at(j);
  ADD_FAILURE() << "no column " << column;
  return "";
}

/// The number a cell holds, to full precision (17 significant digits read back exactly); NaN for an empty cell.
double number(const std::string& s) { return s.empty() ? NAN : std::stod(s); }

/// runs.csv without its wall_time column.
std::string withoutWallTime(const std::string& csv) {
  const auto t = table(csv);
  std::size_t col = 0;
  while (col < t[0].size() && t[0][col] != "wall_time") ++col;
  EXPECT_LT(col, t[0].size());
  std::string out;
  for (const auto& r : t) {
    for (std::size_t j = 0; j < r.size(); ++j)
      if (j != col) out += r[j] + "|";
    out += "\n";
  }
  return out;
}

void expectSameTableAtTwoThreads(const std::string& file, const std::string& one, const std::string& name) {
  const std::string two = freshDir(name + "_t2");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 2", file, two));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(withoutWallTime(slurp(one + "/runs.csv")), withoutWallTime(slurp(two + "/runs.csv")));
}

void expectRerunEqual(const std::string& dir) {
  const CliRun re = runCli("rerun " + dir + " --out " + dir + ".rerun");
  EXPECT_EQ(re.code, 0) << re.out << re.err;
  EXPECT_NE(re.out.find("rerun: equal"), std::string::npos) << re.out << re.err;
}

const char* const kMetrics[] = {
    "IAE", "ISE", "ITAE", "ITSE", "overshoot", "rise_time", "settling_time", "steady_state_error", "peak_tension", "control_effort"};

TEST(CliCampaignBases, CompareRowsAreWhatCdcrCompareGives) {
  const std::string base = kExamples + "/campaigns/bases/fig15_sampled.yaml";
  const std::string file =
      writeFile("compare", fmt::format("command: compare\nbase: {}\nkeep: all\n"
                                       "set: [\"controllers[0].set[2]=duration=0.2\", \"controllers[1].set[2]=duration=0.2\"]\n"
                                       "grid:\n  controllers[0].set[1]: [controller.sample_time=1e-4, "
                                       "controller.sample_time=1e-3]\n",
                                       base));
  const std::string dir = freshDir("compare");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 1", file, dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto t = table(slurp(dir + "/runs.csv"));
  ASSERT_EQ(t.size(), 3u);
  // The columns: one status and every metric per (controller, scenario) cell, controller-major.
  EXPECT_EQ(t[0][4], "PID/fig15a_module1/status");
  EXPECT_EQ(t[0][5], "PID/fig15a_module1/IAE");
  EXPECT_EQ(t[0].back(), "message");
  EXPECT_EQ(t[0].size(), 4u + 4 * 11 + 1);
  for (int point = 0; point < 2; ++point) {
    const std::string hold = point == 0 ? "1e-4" : "1e-3";
    const std::string out = freshDir(fmt::format("compare_cli{}", point));
    const CliRun c =
        runCli(fmt::format("compare {} --out {} --set 'controllers[0].set[2]=duration=0.2' --set 'controllers[1].set[2]=duration=0.2' "
                           "--set 'controllers[0].set[1]=controller.sample_time={}'",
                           base, out, hold));
    ASSERT_LE(c.code, 1) << c.err;  // 1: a run diverged (the 1 ms hold on module 2)
    const auto j = nlohmann::json::parse(slurp(out + "/comparison.json"));
    const std::size_t row = static_cast<std::size_t>(point) + 1;
    bool any_diverged = false;
    for (const auto& cellj : j["rows"]) {
      const std::string prefix = fmt::format("{}/{}/", cellj["controller"].get<std::string>(), cellj["scenario"].get<std::string>());
      EXPECT_EQ(cell(t, row, prefix + "status"), cellj["status"].get<std::string>()) << prefix;
      any_diverged = any_diverged || cellj["status"] != "ok";
      for (const char* m : kMetrics) {
        const double want = cellj[m].is_null() ? NAN : cellj[m].get<double>(), got = number(cell(t, row, prefix + m));
        if (std::isnan(want))
          EXPECT_TRUE(std::isnan(got)) << prefix << m;
        else
          EXPECT_EQ(got, want) << prefix << m;
      }
    }
    EXPECT_EQ(cell(t, row, "status"), any_diverged ? "diverged" : "ok");
    // keep: all: the files cdcr compare writes, the same bytes (but wall times).
    EXPECT_EQ(slurp(fmt::format("{}/runs/{}/comparison.md", dir, point)), slurp(out + "/comparison.md"));
    EXPECT_EQ(slurp(fmt::format("{}/runs/{}/runs/PID/fig15b_module2/timeseries.csv", dir, point)),
              slurp(out + "/runs/PID/fig15b_module2/timeseries.csv"));
  }
  EXPECT_EQ(cell(t, 2, "PID/fig15b_module2/status"), "diverged");  // module 2's loop is too fast for a 1 ms hold
  EXPECT_NE(cell(t, 2, "message").find("PID/fig15b_module2: "), std::string::npos) << cell(t, 2, "message");
  EXPECT_TRUE(fs::exists(dir + "/inputs/base/comparison.yaml"));
  expectSameTableAtTwoThreads(file, dir, "compare");
  expectRerunEqual(dir);
}

TEST(CliCampaignBases, TrackRowsAreWhatCdcrTrackGivesAndRobotKeysApply) {
  const std::string base = kExamples + "/paper/track_p2p.yaml";
  const std::string shorter =
      "duration=0.3, mode=feedback, \"trajectory.points=[{t: 0, tip: [0, 0, 0.18]}, {t: 0.3, tip: [0.039819, 0.008970, 0.174064]}]\"";
  const std::string file =
      writeFile("track", fmt::format("command: track\nbase: {}\nkeep: all\nset: [{}]\n"
                                     "grid:\n  robot.modules[0].bending_stiffness: [0.163594, 0.12]\n  controller.preset: [PID, OPID]\n",
                                     base, shorter));
  const std::string dir = freshDir("track");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 1", file, dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto t = table(slurp(dir + "/runs.csv"));
  ASSERT_EQ(t.size(), 5u);
  // Points 0 and 1 keep the preset's stiffness (the robot written out round-trips exactly):
  // cdcr track with the same overrides gives the same numbers and the same series.
  for (int point = 0; point < 2; ++point) {
    const std::string preset = point == 0 ? "PID" : "OPID";
    const std::string out = freshDir(fmt::format("track_cli{}", point));
    const CliRun c = runCli(
        fmt::format("track {} --out {} --set duration=0.3 --set mode=feedback --set \"trajectory.points=[{{t: 0, tip: [0, 0, 0.18]}}, "
                    "{{t: 0.3, tip: [0.039819, 0.008970, 0.174064]}}]\" --set controller.preset={}",
                    base, out, preset));
    ASSERT_EQ(c.code, 0) << c.err;
    const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
    const std::size_t row = static_cast<std::size_t>(point) + 1;
    EXPECT_EQ(cell(t, row, "status"), "ok");
    for (const char* k : {"tip_rms_error", "tip_max_error", "tip_final_error", "peak_tension", "peak_required_tension", "min_tension"})
      EXPECT_EQ(number(cell(t, row, k)), s[k].get<double>()) << k;
    for (int m = 0; m < 2; ++m) {
      EXPECT_EQ(number(cell(t, row, fmt::format("joint_rms_error{}", m + 1))), s["joint_rms_error"][m].get<double>());
      EXPECT_EQ(number(cell(t, row, fmt::format("joint_max_error{}", m + 1))), s["joint_max_error"][m].get<double>());
    }
    EXPECT_EQ(cell(t, row, "saturated"), s["saturated"].get<bool>() ? "true" : "false");
    EXPECT_EQ(number(cell(t, row, "end_time")), s["end_time"].get<double>());
    EXPECT_EQ(slurp(fmt::format("{}/runs/{}/timeseries.csv", dir, point)), slurp(out + "/timeseries.csv"));
    EXPECT_GT(number(cell(t, row, "tip_rms_error")), 1e-4);  // feedback alone lags the reference
  }
  // A softer first module changes the run: the robot key reaches the preset's robot.
  EXPECT_NE(cell(t, 3, "tip_rms_error"), cell(t, 1, "tip_rms_error"));
  EXPECT_NE(cell(t, 3, "peak_required_tension"), cell(t, 1, "peak_required_tension"));
  EXPECT_TRUE(fs::exists(dir + "/inputs/base/track.yaml"));
  expectSameTableAtTwoThreads(file, dir, "track");
  expectRerunEqual(dir);
}

TEST(CliCampaignBases, TuneRowsAreWhatCdcrTuneGivesWhateverItsThreads) {
  const std::string base = kExamples + "/campaigns/bases/tune_pid_small.yaml";
  const std::string file =
      writeFile("tune", fmt::format("command: tune\nbase: {}\nkeep: all\nset: [budget.generations=2]\ngrid:\n  seed: [1, 2]\n", base));
  const std::string dir = freshDir("tune");
  const CliRun r = runCli(fmt::format("campaign {} --out {} --threads 1", file, dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto t = table(slurp(dir + "/runs.csv"));
  ASSERT_EQ(t.size(), 3u);
  const std::vector<std::string> header(t[0].begin() + 2, t[0].end());
  EXPECT_EQ(header, (std::vector<std::string>{"status", "wall_time", "best_cost", "start_cost", "evaluations", "generations", "stopped_by",
                                              "kp", "kd", "message"}));
  for (int point = 0; point < 2; ++point) {
    const std::string out = freshDir(fmt::format("tune_cli{}", point));
    // cdcr tune on two threads: the point ran on one, and the result does not depend on it.
    const CliRun c = runCli(fmt::format("tune {} --out {} --threads 2 --set budget.generations=2 --seed {}", base, out, point + 1));
    ASSERT_EQ(c.code, 0) << c.err;
    const auto b = nlohmann::json::parse(slurp(out + "/best.json"));
    const std::size_t row = static_cast<std::size_t>(point) + 1;
    EXPECT_EQ(cell(t, row, "status"), "ok");
    EXPECT_EQ(number(cell(t, row, "best_cost")), b["cost"].get<double>());
    EXPECT_EQ(number(cell(t, row, "kp")), b["params"]["kp"].get<double>());
    EXPECT_EQ(number(cell(t, row, "kd")), b["params"]["kd"].get<double>());
    EXPECT_EQ(std::stol(cell(t, row, "evaluations")), b["evaluations"].get<long>());
    EXPECT_EQ(std::stol(cell(t, row, "generations")), 2);
    EXPECT_EQ(cell(t, row, "stopped_by"), "generations");
    EXPECT_EQ(slurp(fmt::format("{}/runs/{}/best.json", dir, point)), slurp(out + "/best.json"));
    EXPECT_TRUE(fs::exists(fmt::format("{}/runs/{}/tuned/fig15a_module1.yaml", dir, point)));
  }
  EXPECT_NE(cell(t, 1, "best_cost"), cell(t, 2, "best_cost"));  // the seed is the point's
  EXPECT_TRUE(fs::exists(dir + "/inputs/base/tuning.yaml"));
  expectSameTableAtTwoThreads(file, dir, "tune");
  expectRerunEqual(dir);
}

TEST(CliCampaignBases, BadFilesExitTwoNamingTheKeyAndWriteNothing) {
  const std::string scenario = kExamples + "/paper/fig7c_step_both.yaml";
  const std::string comparison = kExamples + "/campaigns/bases/fig15_sampled.yaml";
  const std::string tuning = kExamples + "/campaigns/bases/tune_pid_small.yaml";
  const std::pair<std::string, std::string> cases[] = {
      {fmt::format("command: optimise\nbase: {}\ngrid: {{duration: [0.1]}}\n", scenario),
       "command: expected simulate, compare, track or tune, got optimise"},
      {fmt::format("command: track\nbase: {}\ngrid: {{duration: [0.1]}}\n", scenario), "does not load as a tracking file (command: track)"},
      {fmt::format("command: compare\nbase: {}\ngrid: {{duration: [0.1]}}\n", tuning),
       "does not load as a comparison file (command: compare)"},
      {fmt::format("command: tune\nbase: {}\ngrid: {{seed: [1]}}\n", comparison), "does not load as a tuning file (command: tune)"},
      {fmt::format("base: {}\ngrid: {{seed: [1]}}\n", tuning), "does not load as a scenario file (command: simulate)"},
      // Key paths are the command's own: a comparison file has no duration, a tuning file no robot.
      {fmt::format("command: compare\nbase: {}\ngrid: {{duration: [0.1]}}\n", comparison),
       "point 0 (duration=0.1): --set duration: unknown key"},
      {fmt::format("command: tune\nbase: {}\ngrid:\n  robot.gravity: [[0, 0, -9.81]]\n", tuning),
       "point 0 (robot.gravity=[0, 0, -9.81]): " + tuning + ": robot: unknown key"},
      // The columns are the base's cells and parameters: a point may not change them.
      {fmt::format("command: compare\nbase: {}\ngrid:\n  controllers[0].label: [PID, P2]\n", comparison),
       "point 1 (controllers[0].label=P2): its cells controller/scenario"},
      {fmt::format("command: tune\nbase: {}\ngrid:\n  parameters: [{{kp: [1, 2]}}]\n", tuning),
       "point 0 (parameters={kp: [1, 2]}): its tuned parameters (kp)"},
  };
  int k = 0;
  for (const auto& [body, message] : cases) {
    const std::string dir = freshDir(fmt::format("bad{}", k));
    const CliRun r = runCli(fmt::format("campaign {} --out {}", writeFile(fmt::format("bad{}", k++), body), dir));
    EXPECT_EQ(r.code, 2) << body;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << body;
  }
}

}  // namespace cdcr::cli_campaign_bases_test
