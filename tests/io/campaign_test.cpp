// Campaign files: the points depend only on (seed, index), a Latin hypercube puts one value in
// every stratum, grid points are the mixed-radix digits of the index, and bad files are refused
// naming the key and the value; the table takes points in any order and writes each row once,
// in index order, as the thread pool does.
#include "cdcr/io/campaign.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "cdcr/io/number.hpp"
#include "cdcr/io/tuning_yaml.hpp"

namespace cdcr::campaign_test {

namespace fs = std::filesystem;
using io::CampaignSpec;

const std::string kBase = std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig7c_step_both.yaml";

CampaignSpec parse(const std::string& yaml) { return io::parseCampaignYaml("base: " + kBase + "\n" + yaml, "c.yaml", ""); }

std::string campaignError(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(accepted)";
}

double value(const io::CampaignPoint& p, std::size_t j) {
  double v = 0;
  EXPECT_EQ(io::parseNumber(p.values[j], v), io::NumberStatus::Ok) << p.values[j];
  return v;
}

TEST(Campaign, GridPointsAreTheIndexDigitsFirstKeySlowest) {
  const CampaignSpec spec = parse("grid:\n  duration: [0.1, 0.2]\n  inputs[0].value: [1, 2, 3]\n");
  ASSERT_EQ(io::campaignSize(spec), 6);
  const std::vector<std::vector<std::string>> expected = {{"0.1", "1"}, {"0.1", "2"}, {"0.1", "3"},
                                                          {"0.2", "1"}, {"0.2", "2"}, {"0.2", "3"}};
  for (long i = 0; i < 6; ++i) EXPECT_EQ(io::campaignPoint(spec, i).values, expected[static_cast<std::size_t>(i)]) << i;
  const std::vector<std::string> o = io::campaignOverrides(spec, io::campaignPoint(spec, 4));
  EXPECT_EQ(o, (std::vector<std::string>{"duration=0.2", "inputs[0].value=2"}));
  EXPECT_EQ(io::campaignScenario(spec, io::campaignPoint(spec, 4)).plant.duration, 0.2);
}

TEST(Campaign, RandomPointDependsOnlyOnSeedAndIndex) {
  const std::string vary =
      "  seed: 7\n  vary:\n    duration: {uniform: [0.1, 0.3]}\n    inputs[0].value: {normal: [2, 0.5]}\n"
      "    inputs[1].value: {log_uniform: [0.5, 4]}\n    robot.modules[0].bending_stiffness: {relative: 0.1}\n";
  const CampaignSpec a = parse("random:\n  n: 10\n" + vary), b = parse("random:\n  n: 20\n" + vary);
  for (long i = 0; i < 10; ++i) EXPECT_EQ(io::campaignPoint(a, i).values, io::campaignPoint(b, i).values) << i;
  const CampaignSpec c =
      parse("random:\n  n: 20\n" + vary.substr(0, vary.find("seed: 7")) + "seed: 8" + vary.substr(vary.find("seed: 7") + 7));
  EXPECT_NE(io::campaignPoint(b, 7).values, io::campaignPoint(c, 7).values);
  // Every point draws its own values.
  std::set<std::string> distinct;
  for (long i = 0; i < 20; ++i) distinct.insert(io::campaignPoint(b, i).values[0]);
  EXPECT_EQ(distinct.size(), 20u);
  // In range, and the text reads back as the drawn double.
  for (long i = 0; i < 20; ++i) {
    const io::CampaignPoint p = io::campaignPoint(b, i);
    EXPECT_GE(value(p, 0), 0.1);
    EXPECT_LT(value(p, 0), 0.3);
    EXPECT_GE(value(p, 2), 0.5);
    EXPECT_LT(value(p, 2), 4.0);
    EXPECT_GE(value(p, 3), 0.163594 * 0.9);
    EXPECT_LE(value(p, 3), 0.163594 * 1.1);
  }
}

TEST(Campaign, LatinHypercubePutsOneValueInEveryStratum) {
  const long n = 37;
  const CampaignSpec spec =
      parse(fmt::format("latin_hypercube:\n  n: {}\n  seed: 3\n  vary:\n    duration: {{uniform: [0.1, 0.5]}}\n"
                        "    inputs[0].value: {{log_uniform: [1, 100]}}\n    inputs[1].value: {{normal: [0, 1]}}\n",
                        n));
  std::vector<std::set<long>> strata(3);
  std::vector<std::vector<long>> of_point(3);  // the stratum of every point, per key
  for (long i = 0; i < n; ++i) {
    const io::CampaignPoint p = io::campaignPoint(spec, i);
    of_point[0].push_back(static_cast<long>(std::floor((value(p, 0) - 0.1) / 0.4 * n)));
    of_point[1].push_back(static_cast<long>(std::floor(std::log(value(p, 1)) / std::log(100.0) * n)));
    of_point[2].push_back(static_cast<long>(std::floor(0.5 * std::erfc(-value(p, 2) / std::sqrt(2.0)) * n)));
    for (int j = 0; j < 3; ++j) strata[j].insert(of_point[j].back());
  }
  // The keys are paired at random, not along the diagonal (which has one value per stratum too).
  EXPECT_NE(of_point[0], of_point[1]);
  EXPECT_NE(of_point[1], of_point[2]);
  EXPECT_NE(of_point[0], spec.strata[1]);
  EXPECT_EQ(of_point[0], spec.strata[0]);
  for (const auto& s : strata) {
    EXPECT_EQ(static_cast<long>(s.size()), n);
    EXPECT_EQ(*s.begin(), 0);
    EXPECT_EQ(*s.rbegin(), n - 1);
  }
  // The keys' permutations differ (a diagonal design would pass the check above).
  EXPECT_NE(spec.strata[0], spec.strata[1]);
}

TEST(Campaign, NormalQuantileInvertsTheCdf) {
  for (const double p : {1e-12, 1e-6, 0.01, 0.02425, 0.1, 0.5, 0.7, 0.975, 0.999999}) {
    const double x = io::campaign_detail::normalQuantile(p);
    EXPECT_NEAR(0.5 * std::erfc(-x / std::sqrt(2.0)), p, 1e-15 + 1e-13 * p) << p;
  }
  EXPECT_EQ(io::campaign_detail::normalQuantile(0.5), 0.0);
  EXPECT_NEAR(io::campaign_detail::normalQuantile(0.975), 1.959963984540054, 1e-14);
}

TEST(Campaign, Splitmix64KnownValues) {
  // The first outputs of splitmix64 seeded with 0 (Vigna's reference implementation).
  EXPECT_EQ(io::campaign_detail::splitmix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(io::campaign_detail::splitmix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(Campaign, BadFilesNameTheKeyAndValue) {
  const std::pair<const char*, const char*> cases[] = {
      {"grid: {}\n", "c.yaml:2: grid: expected a mapping of key paths to lists of values, got a mapping"},
      {"grid:\n  duration: []\n", "c.yaml:3: grid.duration: expected a non-empty list of values, got a list"},
      {"random:\n  n: 0\n  vary: {duration: {uniform: [0.1, 0.2]}}\n", "random.n: must be in [1, 10000000], got 0"},
      {"random:\n  n: -3\n  vary: {duration: {uniform: [0.1, 0.2]}}\n", "random.n: must be in [1, 10000000], got -3"},
      {"random:\n  n: 5\n  vary: {duration: {uniform: [0.2, 0.1]}}\n", "random.vary.duration.uniform: expected a < b, got [0.2, 0.1]"},
      {"random:\n  n: 5\n  vary: {duration: {gauss: [0.2, 0.1]}}\n", "random.vary.duration.gauss: unknown distribution"},
      {"random:\n  n: 5\n  vary: {duration: {normal: [0.2, -1]}}\n", "the standard deviation must be > 0, got -1"},
      {"random:\n  n: 5\n  vary: {duration: {log_uniform: [0, 1]}}\n", "log_uniform: expected 0 < a < b, got [0, 1]"},
      {"random:\n  n: 5\n  vary: {duration: {relative: -0.1}}\n", "random.vary.duration.relative: must be > 0"},
      {"random:\n  n: 5\n  vary: {integrator.rtol: {relative: 0.1}}\n", "the base file has no number at integrator.rtol"},
      {"grid: {duration: [0.1]}\nsweep: 1\n",
       "c.yaml:3: sweep: unknown key (expected one of: command, base, keep, set, grid, random, latin_hypercube)"},
      {"grid: {duration: [0.1]}\nkeep: some\n", "keep: expected summary, all or none, got 'some'"},
      {"grid: {duration: [0.1]}\nrandom: {n: 1, vary: {duration: {relative: 0.1}}}\n",
       "give exactly one of grid, random or latin_hypercube"},
      {"grid: {a..b: [1]}\n", "c.yaml:2: grid: \"a..b\" is not a key path"},
      {"grid:\n  inputs[x].value: [1]\n", "c.yaml:3: grid: \"inputs[x].value\" is not a key path"},
      {"set: [duration]\ngrid: {duration: [0.1]}\n", "set[0]: expected key.path=value, got 'duration'"},
      {"random:\n  n: 5\n  vary: {duration: {uniform: [0.1, 0.2]}, name: {uniform: [0.1, 0.2]}, duration: {uniform: [1, 2]}}\n",
       "random.vary.duration: given twice"},
  };
  for (const auto& [yaml, message] : cases) EXPECT_NE(campaignError(yaml).find(message), std::string::npos) << yaml << campaignError(yaml);
}

TEST(Campaign, ABaseThatIsTheCampaignFileItselfIsRefusedOnce) {
  // Named by its own name or by another spelling of the same path: one location, not the
  // campaign's error quoted inside itself.
  const std::string d = ::testing::TempDir() + "cdcr_campaign_self";
  fs::remove_all(d);
  fs::create_directories(d + "/sub");
  for (const char* base : {"c.yaml", "./c.yaml", "sub/../c.yaml"}) {
    const std::string path = d + "/c.yaml";
    std::ofstream(path) << "base: " << base << "\ngrid:\n  duration: [0.1]\n";
    try {
      io::loadCampaignFile(path);
      ADD_FAILURE() << base << ": accepted";
    } catch (const InvalidParameter& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("c.yaml:1: base: "), std::string::npos) << m;
      EXPECT_NE(m.find("is this campaign file"), std::string::npos) << m;
      EXPECT_EQ(m.find("c.yaml:1: base: "), m.rfind("c.yaml:1: base: ")) << m;
    }
  }
  fs::remove_all(d);
}

TEST(Campaign, PointsThatDoNotLoadNameThePointKeyAndValue) {
  const CampaignSpec unknown = parse("grid:\n  robot.modules[0].EI: [0.1, 0.2]\n");
  try {
    io::checkCampaignPoints(unknown);
    FAIL() << "accepted";
  } catch (const InvalidParameter& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("c.yaml: point 0 (robot.modules[0].EI=0.1): "), std::string::npos) << m;
    EXPECT_NE(m.find("robot.modules[0].EI: unknown key (expected one of: length,"), std::string::npos) << m;
  }
  // The lowest index that fails, whatever the threads that check.
  const CampaignSpec negative = parse("grid:\n  duration: [0.1, 0.2, 0.3, -1, 0.4, -2, -3]\n");
  for (const int threads : {1, 2, 3, 8}) {
    try {
      io::checkCampaignPoints(negative, threads);
      FAIL() << "accepted";
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find("point 3 (duration=-1): --set duration: must be > 0 [s], got -1"), std::string::npos)
          << threads << e.what();
    }
  }
  EXPECT_EQ(io::checkCampaignPoints(parse("grid:\n  duration: [0.1, 0.2, 0.3]\n"), 2).modules, 2);
}

TEST(Campaign, RobotKeysWriteOutAPresetRobot) {
  const CampaignSpec spec = parse("grid:\n  robot.modules[1].damping: [0.001]\n");
  EXPECT_EQ(spec.robot_override.rfind("robot=", 0), 0u);
  const io::ScenarioFile f = io::campaignScenario(spec, io::campaignPoint(spec, 0));
  EXPECT_EQ(f.plant.robot.modules[1].damping, 0.001);
  EXPECT_EQ(f.plant.robot.modules[0].damping, 0.0);
  EXPECT_EQ(f.plant.robot.modules[0].bending_stiffness, 0.163594);
  EXPECT_TRUE(parse("grid:\n  duration: [0.1]\n").robot_override.empty());
}

std::string slurpFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string tableDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_campaign_table_" + name;
  fs::remove_all(d);
  return d;
}

TEST(CampaignTable, TakesPointsInAnyOrderAndWritesEachRowOnceInIndexOrder) {
  const CampaignSpec spec = parse("set: [duration=0.01, output.dt=1e-3]\ngrid:\n  inputs[0].value: [1.0, 2.0, 3.0, 4.0]\n");
  const std::string dir = tableDir("order");
  io::CampaignTable table(spec, dir, false, 1);
  ASSERT_EQ(table.todo(), (std::vector<long>{0, 1, 2, 3}));
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header());
  const std::vector<io::CampaignPointResult> r = io::runCampaignPoints(spec, table.shape(), {3, 1, 0, 2});
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].index, 3);
  EXPECT_EQ(r[0].row.rfind("3,4.0,ok,", 0), 0u) << r[0].row;
  EXPECT_EQ(r[0].files.size(), 1u);  // keep: summary
  EXPECT_TRUE(table.add(r[0]));
  EXPECT_TRUE(table.add(r[1]));
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header());  // 3 and 1 wait for 0
  EXPECT_TRUE(fs::exists(dir + "/runs/3/summary.json"));    // a point's files come first
  EXPECT_FALSE(table.add(r[1]));                            // a point run twice: written once
  EXPECT_TRUE(table.add(r[2]));
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header() + r[2].row + "\n" + r[1].row + "\n");
  EXPECT_FALSE(table.add(r[2]));
  EXPECT_TRUE(table.finish().stopped);
  EXPECT_TRUE(table.add(r[3]));
  const io::CampaignResult done = table.finish();
  EXPECT_FALSE(done.stopped);
  EXPECT_EQ(done.done, 4);
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header() + r[2].row + "\n" + r[1].row + "\n" + r[3].row + "\n" + r[0].row + "\n");
  // The rows are those of runCampaign (but wall_time, the column after status).
  const std::string local = tableDir("order_local");
  io::CampaignOptions o;
  o.out = local;
  o.threads = 2;
  io::runCampaign(spec, o);
  auto cut = [](const std::string& csv) {
    std::string out;
    std::size_t pos = 0;
    while (pos < csv.size()) {
      const std::size_t nl = csv.find('\n', pos);
      std::string line = csv.substr(pos, nl - pos);
      const std::size_t status = line.find(",ok,");
      if (status != std::string::npos) line.erase(status + 4, line.find(',', status + 4) - status - 4);
      out += line + "\n";
      pos = nl + 1;
    }
    return out;
  };
  EXPECT_EQ(cut(slurpFile(dir + "/runs.csv")), cut(slurpFile(local + "/runs.csv")));
}

TEST(CampaignTable, AddAllWritesTheRowsItMakesNextTogetherAndSkipsPointsAddedBefore) {
  const CampaignSpec spec =
      parse("set: [duration=0.01, output.dt=1e-3]\nkeep: none\ngrid:\n  inputs[0].value: [1.0, 2.0, 3.0, 4.0, 5.0]\n");
  const std::string dir = tableDir("all");
  io::CampaignTable table(spec, dir, false, 1);
  const std::vector<io::CampaignPointResult> r = io::runCampaignPoints(spec, table.shape(), {0, 1, 2, 3, 4});
  EXPECT_EQ(table.addAll({r[2], r[3]}), 2);
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header());  // they wait for 0 and 1
  EXPECT_EQ(table.addAll({r[1], r[0], r[3]}), 2);           // 3 came before
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header() + r[0].row + "\n" + r[1].row + "\n" + r[2].row + "\n" + r[3].row + "\n");
  EXPECT_EQ(table.addAll({r[4], r[4]}), 1);
  EXPECT_FALSE(table.finish().stopped);
  EXPECT_EQ(slurpFile(dir + "/runs.csv"),
            table.header() + r[0].row + "\n" + r[1].row + "\n" + r[2].row + "\n" + r[3].row + "\n" + r[4].row + "\n");
}

TEST(CampaignTable, RefusesARowThatIsNotThePointsOrAPointNotToDo) {
  const CampaignSpec spec = parse("set: [duration=0.01, output.dt=1e-3]\nkeep: none\ngrid:\n  inputs[0].value: [1.0, 2.0]\n");
  const std::string dir = tableDir("refuse");
  io::CampaignTable table(spec, dir, false, 1);
  io::CampaignPointResult r = io::runCampaignPoint(spec, table.shape(), 1);
  EXPECT_TRUE(r.files.empty());  // keep: none
  io::CampaignPointResult wrong = r;
  wrong.index = 0;  // point 1's row given as point 0's
  EXPECT_THROW(table.add(wrong), std::invalid_argument);
  io::CampaignPointResult outside = r;
  outside.index = 2;
  EXPECT_THROW(table.add(outside), std::invalid_argument);
  io::CampaignPointResult two_lines = r;
  two_lines.row += "\n1,2.0,ok";
  EXPECT_THROW(table.add(two_lines), std::invalid_argument);
  EXPECT_TRUE(table.add(r));
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header());  // waits for point 0
  EXPECT_THROW(io::runCampaignPoints(spec, table.shape(), {2}), std::out_of_range);
}

// A point's files are named under its folder: names separated by '/' (a comparison's
// runs/<label>/<scenario>/), none empty or starting with '.'; anything else is refused
// before a file or its row is written.
TEST(CampaignTable, TakesFileNamesUnderThePointsFolderOnly) {
  const CampaignSpec spec = parse("set: [duration=0.01, output.dt=1e-3]\nkeep: none\ngrid:\n  inputs[0].value: [1.0]\n");
  const std::string dir = tableDir("names");
  io::CampaignTable table(spec, dir, false, 1);
  const io::CampaignPointResult r = io::runCampaignPoint(spec, table.shape(), 0);
  for (const std::string bad : {"", "/abs", "../up", "a/../b", "a//b", "a/", ".hidden", "a/.b", "runs/./x"}) {
    io::CampaignPointResult named = r;
    named.files = {{bad, "x"}};
    EXPECT_THROW(table.add(named), std::invalid_argument) << bad;
  }
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header());
  io::CampaignPointResult nested = r;
  nested.files = {{"runs/PID+ff/fig15a_module1/summary.json", "{}"}, {"comparison.csv", "c"}};
  EXPECT_TRUE(table.add(nested));
  EXPECT_EQ(slurpFile(dir + "/runs/0/runs/PID+ff/fig15a_module1/summary.json"), "{}");
  EXPECT_EQ(slurpFile(dir + "/runs.csv"), table.header() + r.row + "\n");
}

// Tuning files need the tuning component: refused naming `command` until it is installed,
// then loaded with the tuned parameters as the columns.
TEST(Campaign, TuneCampaignsNeedTheTuningPart) {
  const std::string tuning = std::string(CDCR_SOURCE_DIR) + "/examples/campaigns/bases/tune_pid_small.yaml";
  const std::string file = "command: tune\nbase: " + tuning + "\ngrid:\n  seed: [1, 2]\n";
  ASSERT_FALSE(io::campaignTuningEnabled());  // nothing in this program installed it before
  try {
    (void)io::parseCampaignYaml(file, "c.yaml", "");
    ADD_FAILURE() << "accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml:1: command: tune needs the tuning component"), std::string::npos) << e.what();
  }
  io::enableTuningCampaigns();
  const CampaignSpec spec = io::parseCampaignYaml(file, "c.yaml", "");
  EXPECT_EQ(spec.command, io::CampaignCommand::Tune);
  EXPECT_EQ(spec.labels, (std::vector<std::string>{"kp", "kd"}));
  const std::string header = io::campaignHeader(spec, io::checkCampaignPoints(spec));
  EXPECT_EQ(header, "index,seed,status,wall_time,best_cost,start_cost,evaluations,generations,stopped_by,kp,kd,message\n");
  // Every point runs on one thread, last.
  EXPECT_EQ(io::campaignOverrides(spec, io::campaignPoint(spec, 1)), (std::vector<std::string>{"seed=2", "threads=1"}));
}

}  // namespace cdcr::campaign_test
