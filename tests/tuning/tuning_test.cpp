// Controller tuning: the cost is the metrics of the simulated runs, unstable candidates are
// finite bad costs, tuned gains beat Table 2's under the same cost, runs are reproducible
// for any thread count, tuning files are strict, and `cdcr tune` writes files that
// `cdcr simulate` runs to the same metrics.
#include "cdcr/tuning/tuning.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/model/presets.hpp"
#include "support/cli.hpp"

namespace cdcr::tuning {
namespace {

namespace fs = std::filesystem;
using test::slurp;

// A short version of the Fig. 15 tasks: 0.3 s, Rosenbrock (high gains make the loop stiff).
std::string writeTuningFile(const std::string& name, const std::string& extra, const std::string& set = "controller.preset=OPID") {
  const std::string dir = ::testing::TempDir() + "cdcr_tune_" + name + "/";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [file, eq] : {std::pair{"a.yaml", "{1_1: 2.0}"}, {"b.yaml", "{2_1: 2.0}"}})
    std::ofstream(dir + file) << fmt::format(
        "robot: dcm-cdcr\ncontroller: {{preset: PID}}\nreference: {{equilibrium_of: {}}}\nduration: 0.3\noutput: {{dt: 1.0e-3}}\n"
        "integrator: {{method: rosenbrock4, rtol: 1.0e-8, atol: 1.0e-10}}\n",
        eq);
  std::ofstream(dir + "tune.yaml") << fmt::format(
      "name: {}\nscenarios: [a.yaml, {{file: b.yaml, weight: 2}}]\nset: [{}]\n"
      "parameters:\n  kp: [0, 60]\n  ki: [0, 120]\n  kd: [0, 10]\n{}",
      name, set, extra);
  return dir + "tune.yaml";
}

TEST(Tuning, CostIsTheWeightedSumOfTheSimulatedMetrics) {
  const io::TuningFile f = io::loadTuningFile(writeTuningFile("cost", "cost: {penalties: {control_effort: 0.01}}\n"));
  ASSERT_EQ(f.spec.scenarios.size(), 2u);
  EXPECT_EQ(f.spec.scenarios[1].weight, 2.0);
  const std::vector<double> x = {6.0, 20.0, 1.5};
  const CandidateOutcome c = evaluateCandidate(f.spec, x);
  double expect = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    ClosedLoopScenario sc = f.spec.scenarios[i].scenario;
    sc.controller = withParameters(sc.controller, f.spec.parameters, x);
    EXPECT_EQ(sc.controller.modules[1].kd, 1.5);
    EXPECT_EQ(sc.controller.modules[0].lambda, 1.0);  // not a free parameter: the preset's
    const ControlMetrics m = controlMetrics(sc, simulateClosedLoop(sc));
    EXPECT_EQ(c.scenarios[i].status, RunStatus::Ok);
    EXPECT_EQ(c.scenarios[i].metrics.itae, m.itae);
    EXPECT_GT(m.control_effort, 0.0);
    expect += f.spec.scenarios[i].weight * (m.itae + 0.01 * m.control_effort);
  }
  EXPECT_DOUBLE_EQ(c.cost, expect);
  EXPECT_EQ(evaluateCandidate(f.spec, x, /*parallel=*/true).cost, c.cost);  // scenario threads change nothing
}

TEST(Tuning, ARunThatNeverSettlesCostsItsWholeDurationOfSettling) {
  // A weak controller does not reach the 2 % band in 0.3 s: its settling penalty is the run's
  // duration, not nothing (docs/tuning-file.md).
  const io::TuningFile f = io::loadTuningFile(writeTuningFile("unsettled", "cost: {penalties: {settling_time: 2.0}}\n"));
  const CandidateOutcome c = evaluateCandidate(f.spec, {0.5, 0.0, 0.1});
  for (std::size_t i = 0; i < 2; ++i) {
    const ScenarioOutcome& o = c.scenarios[i];
    ASSERT_EQ(o.status, RunStatus::Ok);
    ASSERT_TRUE(std::isnan(o.metrics.settling_time)) << o.metrics.settling_time;
    EXPECT_DOUBLE_EQ(o.cost, o.metrics.itae + 2.0 * 0.3) << i;
  }
}

TEST(Tuning, UnstableAndInvalidCandidatesAreFiniteBadCosts) {
  const io::TuningFile f = io::loadTuningFile(writeTuningFile("unstable", ""));
  TuningSpec spec = f.spec;
  // Sampled at 1 ms, module 2's loop with a large K_D is unstable (docs/errata.md, 10).
  for (TuningScenario& s : spec.scenarios) s.scenario.controller.sample_time = 1e-3;
  const CandidateOutcome bad = evaluateCandidate(spec, {6.0, 3.0, 10.0});
  // Task a never excites module 2 (theta2 stays exactly 0), so only task b sees it.
  EXPECT_EQ(bad.scenarios[0].status, RunStatus::Ok);
  {
    const ScenarioOutcome& s = bad.scenarios[1];
    EXPECT_EQ(s.status, RunStatus::Diverged) << s.name << ": " << s.message;
    EXPECT_NE(s.message.find("left the model's range"), std::string::npos) << s.message;
    EXPECT_LT(s.end_time, 0.3);
    EXPECT_GT(s.cost, spec.cost.diverged);
    EXPECT_LE(s.cost, 2 * spec.cost.diverged);
  }
  // An order the operators reject is a failed run, not an exception.
  spec.parameters.push_back({"lambda", 0.5, 1.5});
  const CandidateOutcome invalid = evaluateCandidate(spec, {6.0, 3.0, 1.0, -0.5});
  EXPECT_EQ(invalid.scenarios[0].status, RunStatus::Failed);
  EXPECT_EQ(invalid.scenarios[0].cost, 2 * spec.cost.diverged);
  EXPECT_TRUE(std::isfinite(invalid.cost));
}

TEST(Tuning, PsoBeatsTableTwoAndIsBitIdenticalForOneAndTwoThreads) {
  io::TuningFile f =
      io::loadTuningFile(writeTuningFile("pso", "algorithm: {name: pso, population: 8}\nbudget: {generations: 4}\nseed: 5\n"));
  const ControllerSpec table2 = paperController("OPID");
  const CandidateOutcome paper = evaluateCandidate(f.spec, {table2.modules[0].kp, table2.modules[0].ki, table2.modules[0].kd});
  f.spec.threads = 1;
  const TuningResult r1 = tune(f.spec);
  f.spec.threads = 2;
  const TuningResult r2 = tune(f.spec);
  EXPECT_LT(r1.best.cost, 0.5 * paper.cost) << "tuned " << r1.best.cost << " vs Table 2 " << paper.cost;
  EXPECT_EQ(r1.best.cost, r1.run.best_f[0]);  // the re-evaluated best is the best the optimiser saw
  EXPECT_EQ(r1.run.evaluations, 8 * 5);
  EXPECT_EQ(io::tuningBestJson(f, r1), io::tuningBestJson(f, r2));
  EXPECT_EQ(r1.run.best_x, r2.run.best_x);
}

// A `scale: log` parameter is searched on log10 of its value and reported in its own units:
// every value the tuner reports lies within [min, max], and the best cost is that of the
// reported value (the search coordinate, log10 ki in [1, 3], is never taken as a gain).
TEST(Tuning, ALogScaleParameterIsSearchedOnItsLogarithmAndReportedInItsOwnUnits) {
  const std::string path = writeTuningFile("logscale", "algorithm: {name: pso, population: 6}\nbudget: {generations: 2}\nseed: 3\n");
  std::string text = slurp(path);
  const std::string old = "  ki: [0, 120]\n";
  ASSERT_NE(text.find(old), std::string::npos);
  text.replace(text.find(old), old.size(), "  ki: {min: 10, max: 1000, scale: log}\n");
  std::ofstream(path) << text;
  const io::TuningFile f = io::loadTuningFile(path);
  ASSERT_TRUE(f.spec.parameters[1].log_scale);
  const TuningResult r = tune(f.spec);
  ASSERT_EQ(r.run.best_x.size(), 3u);
  EXPECT_GE(r.run.best_x[1], 10.0);
  EXPECT_LE(r.run.best_x[1], 1000.0);
  EXPECT_EQ(evaluateCandidate(f.spec, r.run.best_x).cost, r.best.cost);
  EXPECT_EQ(r.best.cost, r.run.best_f[0]);
}

// Islands: k independent runs of the optimiser, the best kept. Island 0 is the run without
// islands (the file's seed), the others have seeds of their own; the result is the lowest
// island's, reproducible for a seed and k whatever the thread count.
TEST(Tuning, IslandsKeepTheBestOfIndependentRunsReproducibly) {
  // PID (no fractional filter: the cheapest loop to simulate) and a small budget: the islands'
  // bookkeeping does not depend on the controller.
  io::TuningFile f = io::loadTuningFile(
      writeTuningFile("islands", "algorithm: {name: pso, population: 6}\nbudget: {generations: 2}\nseed: 5\n", "controller.preset=PID"));
  f.spec.threads = 2;
  const TuningResult one = tune(f.spec);
  ASSERT_EQ(one.islands.size(), 1u);
  f.spec.islands = 3;
  const TuningResult three = tune(f.spec);
  ASSERT_EQ(three.islands.size(), 3u);
  EXPECT_EQ(three.islands[0].seed, 5u);
  EXPECT_EQ(three.islands[0].best_cost, one.best.cost);  // island 0 is the single run, bit for bit
  EXPECT_NE(three.islands[1].seed, three.islands[2].seed);
  EXPECT_NE(three.islands[1].seed, 5u);
  double best = three.islands[0].best_cost;
  long evaluations = 0;
  for (const IslandOutcome& i : three.islands) {
    best = std::min(best, i.best_cost);
    evaluations += i.evaluations;
    EXPECT_EQ(i.evaluations, one.run.evaluations);
  }
  EXPECT_EQ(three.best.cost, best);
  EXPECT_EQ(three.islands[static_cast<std::size_t>(three.best_island)].best_cost, best);
  EXPECT_EQ(three.run.evaluations, evaluations);
  // The islands differ (their seeds do), so the best is at least as good as the single run.
  EXPECT_NE(three.islands[1].best_cost, three.islands[2].best_cost);
  EXPECT_LE(three.best.cost, one.best.cost);
  f.spec.threads = 1;
  const TuningResult again = tune(f.spec);
  EXPECT_EQ(io::tuningBestJson(f, again), io::tuningBestJson(f, three));
  EXPECT_NE(io::tuningBestJson(f, three).find("\"best_island\""), std::string::npos);
}

// history.csv without its wall_time_s column (the one timing value).
std::string historyWithoutWallTime(const TuningResult& r) {
  std::istringstream in(io::tuningHistoryCsv(r));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// tune() is tuneIsland for every island, then mergeIslands: islands run alone, in any order,
// each on one thread (as a cluster's workers run them), merge into the same result.
TEST(Tuning, IslandsRunAloneMergeIntoTheResultOfTune) {
  io::TuningFile f = io::loadTuningFile(writeTuningFile(
      "islands_alone", "algorithm: {name: pso, population: 6}\nbudget: {generations: 2}\nseed: 9\nislands: 3\n", "controller.preset=PID"));
  f.spec.threads = 2;
  const TuningResult whole = tune(f.spec);
  TuningSpec one_thread = f.spec;
  one_thread.threads = 1;
  std::vector<IslandRun> runs(3);
  for (int i = 2; i >= 0; --i) runs[static_cast<std::size_t>(i)] = tuneIsland(one_thread, i);
  for (int i = 0; i < 3; ++i) {
    const IslandRun& r = runs[static_cast<std::size_t>(i)];
    EXPECT_EQ(r.island, i);
    EXPECT_EQ(r.outcome.seed, islandSeed(9, i));
    EXPECT_EQ(r.outcome.best_cost, whole.islands[static_cast<std::size_t>(i)].best_cost);
    EXPECT_EQ(r.outcome.evaluations, r.run.evaluations);
  }
  const TuningResult merged = mergeIslands(f.spec, runs);
  EXPECT_EQ(merged.best_island, whole.best_island);
  EXPECT_EQ(merged.run.best_x, whole.run.best_x);
  EXPECT_EQ(merged.run.evaluations, whole.run.evaluations);
  EXPECT_EQ(io::tuningBestJson(f, merged), io::tuningBestJson(f, whole));
  EXPECT_EQ(historyWithoutWallTime(merged), historyWithoutWallTime(whole));
  // The best candidate is parameter values (not the search's log10 scale) either way.
  EXPECT_EQ(merged.run.best_x, runs[static_cast<std::size_t>(merged.best_island)].run.best_x);

  // Only islands 0..n-1 of this spec, in order, merge; an island outside the file's is refused.
  auto refused = [&](std::vector<IslandRun> bad, const std::string& says) {
    try {
      mergeIslands(f.spec, std::move(bad));
      ADD_FAILURE() << "merged: " << says;
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({}, "0 outcomes");
  refused({runs[1], runs[0]}, "islands[0]");
  IslandRun other = runs[1];
  other.outcome.seed += 1;
  refused({runs[0], other}, "islands[1]");
  refused({runs[0], runs[1], runs[2], runs[2]}, "4 outcomes");
  EXPECT_EQ(mergeIslands(f.spec, {runs[0], runs[1]}).islands.size(), 2u);  // after a stop: the islands that ran
  EXPECT_THROW(tuneIsland(f.spec, 3), InvalidParameter);
  EXPECT_THROW(tuneIsland(f.spec, -1), InvalidParameter);
}

TEST(Tuning, IslandsAreRefusedWhereTheyCannotApply) {
  io::TuningFile f = io::loadTuningFile(writeTuningFile("islands_bad", "algorithm: {name: nsga2, population: 8}\n"));
  f.spec.islands = 2;
  try {
    tune(f.spec);
    FAIL() << "islands with nsga2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("islands"), std::string::npos) << e.what();
  }
  f.spec.islands = 0;
  EXPECT_THROW(tune(f.spec), std::invalid_argument);
  const std::string path = writeTuningFile("islands_zero", "islands: 0\n");
  try {
    io::loadTuningFile(path);
    FAIL() << "islands: 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("islands"), std::string::npos) << e.what();
  }
}

// island_algorithms: island i runs entry i mod n, each entry read as `algorithm` over the
// file's `algorithm`. An island with its own algorithm is exactly the one-island run of that
// algorithm with that island's seed, the merged best is the lowest island, and islands run
// alone on one thread merge into what tune() gives on two.
TEST(Tuning, IslandAlgorithmsRunEachIslandItsOwnAlgorithm) {
  io::TuningFile f = io::loadTuningFile(
      writeTuningFile("island_algorithms",
                      "algorithm: {name: pso, population: 6, de: {F: 0.6}}\nbudget: {generations: 2}\nseed: 4\nislands: 3\n"
                      "island_algorithms: [{name: de}, {name: cmaes, population: 5, cmaes: {sigma0: 0.2}}]\n",
                      "controller.preset=PID, duration=0.1"));
  ASSERT_EQ(f.spec.island_algorithms.size(), 2u);
  const AlgorithmSpec& de = f.spec.island_algorithms[0];
  EXPECT_EQ(de.kind, Algorithm::De);
  EXPECT_EQ(de.population, 6);  // from `algorithm`
  EXPECT_EQ(de.de.F, 0.6);
  EXPECT_EQ(f.spec.island_algorithms[1].population, 5);
  EXPECT_EQ(f.spec.islandAlgorithm(2).kind, Algorithm::De);  // 2 mod 2: entry 0 again
  f.spec.threads = 2;
  const TuningResult r = tune(f.spec);
  ASSERT_EQ(r.islands.size(), 3u);
  const std::vector<Algorithm> expect = {Algorithm::De, Algorithm::Cmaes, Algorithm::De};
  double best = r.islands[0].best_cost;
  for (int i = 0; i < 3; ++i) {
    const IslandOutcome& o = r.islands[static_cast<std::size_t>(i)];
    EXPECT_EQ(o.algorithm, expect[static_cast<std::size_t>(i)]) << i;
    // The island alone: a file of one island running that algorithm, seeded with the island's seed.
    TuningSpec alone = f.spec;
    alone.islands = 1;
    alone.island_algorithms.clear();
    alone.algorithm = f.spec.islandAlgorithm(i);
    alone.seed = islandSeed(4, i);
    const TuningResult one = tune(alone);
    EXPECT_EQ(o.seed, alone.seed) << i;
    EXPECT_EQ(o.best_cost, one.best.cost) << i;
    EXPECT_EQ(o.evaluations, one.run.evaluations) << i;
    if (i == r.best_island) {
      EXPECT_EQ(r.run.best_x, one.run.best_x);
    }
    best = std::min(best, o.best_cost);
  }
  EXPECT_EQ(r.best.cost, best);
  EXPECT_EQ(r.islands[static_cast<std::size_t>(r.best_island)].best_cost, best);
  EXPECT_EQ(r.islands[0].evaluations, 6 * 3);  // DE: population 6 for the initial population and 2 generations
  EXPECT_EQ(r.islands[1].evaluations, 5 * 3);
  // Islands 0 and 2 run the same algorithm with other seeds: other outcomes.
  EXPECT_NE(r.islands[0].best_cost, r.islands[2].best_cost);

  // One thread per island, one island at a time (a cluster's workers), in any order: the same bytes.
  TuningSpec one_thread = f.spec;
  one_thread.threads = 1;
  std::vector<IslandRun> runs(3);
  for (int i = 2; i >= 0; --i) runs[static_cast<std::size_t>(i)] = tuneIsland(one_thread, i);
  const TuningResult merged = mergeIslands(f.spec, runs);
  const std::string json = io::tuningBestJson(f, r);
  EXPECT_EQ(io::tuningBestJson(f, merged), json);
  EXPECT_EQ(historyWithoutWallTime(merged), historyWithoutWallTime(r));
  // best.json names every island's algorithm and, at the top, the best island's.
  const auto j = nlohmann::json::parse(json);
  ASSERT_EQ(j["islands"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(j["islands"][i]["algorithm"], algorithmName(expect[i])) << i;
  EXPECT_EQ(j["algorithm"], algorithmName(expect[static_cast<std::size_t>(r.best_island)]));
  // An outcome of another algorithm than the island's is not merged.
  IslandRun other = runs[1];
  other.outcome.algorithm = Algorithm::Pso;
  try {
    mergeIslands(f.spec, {runs[0], other});
    ADD_FAILURE() << "merged an island that ran pso";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("islands[1]: ran pso (island 1 runs cmaes)"), std::string::npos) << e.what();
  }
}

// Without island_algorithms best.json has no per-island algorithm (the files of earlier runs
// are unchanged); every entry given is refused with its key and value when it cannot run.
TEST(TuningFile, IslandAlgorithmsAreCheckedEntryByEntry) {
  {
    io::TuningFile f = io::loadTuningFile(writeTuningFile(
        "ia_none", "algorithm: {name: pso, population: 6}\nbudget: {generations: 1}\nislands: 2\n", "controller.preset=PID, duration=0.1"));
    EXPECT_TRUE(f.spec.island_algorithms.empty());
    EXPECT_EQ(&f.spec.islandAlgorithm(1), &f.spec.algorithm);
    const auto j = nlohmann::json::parse(io::tuningBestJson(f, tune(f.spec)));
    ASSERT_EQ(j["islands"].size(), 2u);
    EXPECT_FALSE(j["islands"][0].contains("algorithm"));
    EXPECT_EQ(j["algorithm"], "pso");
  }
  auto error = [](const std::string& name, const std::string& extra, const std::vector<std::string>& over = {}) {
    try {
      io::loadTuningFile(writeTuningFile(name, "algorithm: {population: 6}\nislands: 3\n" + extra), over);
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto says = [](const std::string& message, const std::string& part) { EXPECT_NE(message.find(part), std::string::npos) << message; };
  says(error("ia1", "island_algorithms: [{name: pso}, {name: nsga2}]\n"), "tune.yaml: island_algorithms[1].name: nsga2: the islands keep");
  says(error("ia2", "island_algorithms: [{name: ga}]\n"), "tune.yaml:10: island_algorithms[0].name: 'ga' is not one of pso, cmaes, de");
  says(error("ia3", "island_algorithms: [{name: de, de: {variant: 11}}]\n"), "island_algorithms[0].de.variant: 11");
  says(error("ia4", "island_algorithms: [{name: cmaes, population: 4}]\n"), "island_algorithms[0].population: 4");
  says(error("ia2b", "island_algorithms: [{name: [de]}]\n"), "tune.yaml:10: island_algorithms[0].name: expected text, got a list");
  says(error("ia2c", "", {"algorithm.name=[de]"}), "--set algorithm.name: expected text, got a list");
  says(error("ia5", "island_algorithms: [{name: de, sigma0: 1}]\n"), "island_algorithms[0].sigma0: unknown key");
  says(error("ia6", "island_algorithms: de\n"), "island_algorithms: expected a non-empty list of algorithms");
  says(error("ia7", "island_algorithms: []\n"), "island_algorithms: expected a non-empty list");
  says(error("ia8", "island_algorithms: [pso]\n"), "island_algorithms[0]: expected a mapping, got 'pso'");
  says(error("ia9", "island_algorithms: [{name: pso}, {name: de}, {name: de}, {name: pso}]\n"),
       "island_algorithms: 4 entries for 3 islands");
  // (With islands > 1 `islands` itself refuses nsga2 and objectives; with one island the list does.)
  says(error("ia10", "island_algorithms: [{name: de}]\nobjectives: [cost, itae]\n", {"islands=1"}),
       "tune.yaml: island_algorithms: the islands keep the best of single-objective runs; the file has objectives");
  says(error("ia11", "island_algorithms: [{name: de}]\n", {"islands=1", "algorithm.name=nsga2", "algorithm.population=8"}),
       "tune.yaml: island_algorithms: the islands keep the best of single-objective runs; algorithm.name is nsga2");
  // --set reaches an entry by its index, and its errors name the --set.
  says(error("ia12", "island_algorithms: [{name: pso}, {name: de}]\n", {"island_algorithms[1].name=nsga2"}),
       "--set island_algorithms[1].name: nsga2");
  says(error("ia13", "island_algorithms: [{name: pso}, {name: de}]\n", {"island_algorithms[0].pso.variant=9"}),
       "--set island_algorithms[0].pso.variant: 9");
  const io::TuningFile set =
      io::loadTuningFile(writeTuningFile("ia14", "algorithm: {population: 6}\nislands: 2\nisland_algorithms: [{name: pso}, {name: de}]\n"),
                         {"island_algorithms[1].name=cmaes", "island_algorithms[0].population=7"});
  EXPECT_EQ(set.spec.island_algorithms[1].kind, Algorithm::Cmaes);
  EXPECT_EQ(set.spec.island_algorithms[1].population, 6);
  EXPECT_EQ(set.spec.island_algorithms[0].population, 7);
}

TEST(Tuning, Nsga2GivesAFrontOfCostAgainstEffort) {
  const io::TuningFile f = io::loadTuningFile(
      writeTuningFile("nsga2", "algorithm: {name: nsga2, population: 8}\nbudget: {generations: 3}\nobjectives: [cost, control_effort]\n"));
  const TuningResult r = tune(f.spec);
  ASSERT_FALSE(r.run.front_f.empty());
  ASSERT_EQ(r.front.size(), r.run.front_x.size());
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    EXPECT_EQ(r.front[i].objectives, r.run.front_f[i]);
    if (i > 0) {
      EXPECT_GT(r.run.front_f[i][0], r.run.front_f[i - 1][0]);
      EXPECT_LT(r.run.front_f[i][1], r.run.front_f[i - 1][1]);
    }
  }
  const std::string csv = io::tuningParetoCsv(f, r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "cost,control_effort,kp,ki,kd");
}

// The example of algorithms per island is the paper's OPID tuning with four islands: every
// key but the islands' is tune_opid.yaml's, and each entry takes `algorithm`'s population.
TEST(TuningFile, TheIslandAlgorithmsExampleIsThePapersOpidTuningOnFourIslands) {
  const std::string dir = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";
  const io::TuningFile f = io::loadTuningFile(dir + "tune_opid_islands.yaml");
  const io::TuningFile one = io::loadTuningFile(dir + "tune_opid.yaml");
  ASSERT_EQ(f.spec.islands, 4);
  ASSERT_EQ(f.spec.island_algorithms.size(), 4u);
  const Algorithm kinds[] = {Algorithm::Pso, Algorithm::Pso, Algorithm::Cmaes, Algorithm::De};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(f.spec.islandAlgorithm(i).kind, kinds[i]) << i;
    EXPECT_EQ(f.spec.islandAlgorithm(i).population, 30) << i;
  }
  EXPECT_EQ(f.spec.islandAlgorithm(0).pso.neighbourhood, one.spec.algorithm.pso.neighbourhood);
  EXPECT_EQ(f.spec.islandAlgorithm(1).pso.neighbourhood, 1u);  // gbest
  EXPECT_EQ(f.spec.islandAlgorithm(5).kind, Algorithm::Pso);   // i mod 4
  EXPECT_EQ(f.spec.scenarios.size(), one.spec.scenarios.size());
  ASSERT_EQ(f.spec.parameters.size(), one.spec.parameters.size());
  for (std::size_t k = 0; k < f.spec.parameters.size(); ++k) {
    EXPECT_EQ(f.spec.parameters[k].name, one.spec.parameters[k].name);
    EXPECT_EQ(f.spec.parameters[k].lower, one.spec.parameters[k].lower);
    EXPECT_EQ(f.spec.parameters[k].upper, one.spec.parameters[k].upper);
  }
  EXPECT_EQ(f.spec.budget.generations, one.spec.budget.generations);
  EXPECT_EQ(f.spec.seed, one.spec.seed);
}

TEST(TuningFile, ErrorsNameTheKey) {
  auto error = [](const std::string& name, const std::string& extra, const std::vector<std::string>& over = {}) {
    try {
      io::loadTuningFile(writeTuningFile(name, extra), over);
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("e1", "budgett: {generations: 3}\n").find("budgett: unknown key"), std::string::npos);
  EXPECT_NE(error("e2", "cost: {metric: itea}\n").find("cost.metric: 'itea'"), std::string::npos);
  EXPECT_NE(error("e3", "algorithm: {name: ga}\n").find("'ga' is not one of"), std::string::npos);
  EXPECT_NE(error("e4", "objectives: [cost, itae]\n").find("only nsga2"), std::string::npos);
  EXPECT_NE(error("e5", "algorithm: {pso: {neighbourhood: ring}}\n").find("algorithm.pso.neighbourhood"), std::string::npos);
  EXPECT_NE(error("e6", "", {"parameters.kp=[5, 1]"}).find("--set parameters.kp: bounds [5, 1]"), std::string::npos);
  EXPECT_NE(error("e7", "", {"parameters.lambda=[0.5, 2.5]"}).find("orders must stay in (0, 2)"), std::string::npos);
  EXPECT_NE(error("e8", "", {"parameters.kp_3=[0, 1]"}).find("no such module"), std::string::npos);
  EXPECT_NE(error("e8b", "", {"parameters.ki_0=[0, 1]"}).find("parameters.ki_0: no such module"), std::string::npos);
  EXPECT_NE(error("e8c", "", {"parameters.kd_99999999999=[0, 1]"}).find("no such module"), std::string::npos);
  EXPECT_NE(error("e9", "", {"parameters.kp_1=[0, 1]"}).find("overlaps parameters.kp"), std::string::npos);
  EXPECT_NE(error("e10", "", {"scenarios[0]=missing.yaml"}).find("cannot open scenario file"), std::string::npos);
  EXPECT_NE(error("e11", "", {"parameters.kd=[-1, 1]"}).find("gains must be >= 0"), std::string::npos);
  // Settings pagmo would crash on or silently narrow are named here.
  EXPECT_NE(error("e12", "algorithm: {population: 4, pso: {neighbourhood_size: 10}}\n").find("algorithm.pso.neighbourhood_size: 10"),
            std::string::npos);
  EXPECT_NE(error("e13", "algorithm: {pso: {neighbourhood_size: 1}}\n").find("algorithm.pso.neighbourhood_size: 1"), std::string::npos);
  EXPECT_NE(error("e14", "", {"algorithm.population=4294967300"}).find("algorithm.population: must be in"), std::string::npos);
  EXPECT_NE(error("e15", "algorithm: {name: de, de: {variant: 11}}\n").find("algorithm.de.variant: 11"), std::string::npos);
  EXPECT_NE(error("e16", "algorithm: {name: cmaes, cmaes: {sigma0: 0}}\n").find("algorithm.cmaes.sigma0: 0"), std::string::npos);
  EXPECT_NE(error("e17", "algorithm: {pso: {variant: 9}}\n").find("algorithm.pso.variant: 9"), std::string::npos);
  EXPECT_NE(error("e18", "", {"scenarios=[a.yaml, {file: a.yaml, weight: 2}]"}).find("the name 'a' is also scenarios[0]'s"),
            std::string::npos);
  {  // Scenarios whose controllers start from different gains cannot share one tuned set.
    const std::string file = writeTuningFile("e19", "", "");
    std::ofstream(fs::path(file).parent_path() / "c.yaml")
        << "robot: dcm-cdcr\ncontroller: {preset: FOPID}\nreference: {theta: [0.01, 0]}\nduration: 0.1\n";
    try {
      io::loadTuningFile(file, {"scenarios=[a.yaml, c.yaml]"});
      ADD_FAILURE() << "no error";
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find("scenarios[1]: its controller starts from other gains"), std::string::npos) << e.what();
    }
  }
}

TEST(CliTune, WritesResultsThatSimulateReproduces) {
  const std::string file = writeTuningFile("cli", "algorithm: {name: pso, population: 6}\nbudget: {generations: 2}\n");
  const std::string out = fs::path(file).parent_path().string() + "/out";
  const test::CliRun r = test::runCli("tune " + file + " --out " + out + " --seed 3 --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("gen    2/2"), std::string::npos) << r.err;  // a log line per generation when not a terminal
  const auto best = nlohmann::json::parse(slurp(out + "/best.json"));
  EXPECT_EQ(best["seed"], 3);
  EXPECT_EQ(best["params"].size(), 3u);
  EXPECT_EQ(best["scenarios"].size(), 2u);
  const std::string history = slurp(out + "/history.csv");
  EXPECT_EQ(history.substr(0, history.find('\n')), "generation,evaluations,best_cost,mean_cost,wall_time_s");
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 4);  // header + generations 0..2
  EXPECT_TRUE(fs::exists(out + "/run.json"));
  EXPECT_FALSE(fs::exists(out + "/pareto.csv"));
  // The tuned scenario file runs in `cdcr simulate` to the metrics best.json reports.
  const std::string sim = out + "/sim_b";
  const test::CliRun s = test::runCli("simulate " + out + "/tuned/b.yaml --out " + sim);
  ASSERT_EQ(s.code, 0) << s.err;
  const auto summary = nlohmann::json::parse(slurp(sim + "/summary.json"));
  EXPECT_EQ(summary["controller"]["gains"][0]["kp"].get<double>(), best["params"]["kp"].get<double>());
  // The same run again, with one thread: identical best.json.
  const test::CliRun again = test::runCli("tune " + file + " --out " + out + "2 --seed 3 --threads 1");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(out + "/best.json"), slurp(out + "2/best.json"));
  // And the comparison file runs in `cdcr compare`: the tuned row has the tuned cost.
  const test::CliRun c = test::runCli("compare " + out + "/tuned_compare.yaml --out " + out + "/cmp");
  ASSERT_EQ(c.code, 0) << c.err;
  const auto cmp = nlohmann::json::parse(slurp(out + "/cmp/comparison.json"));
  ASSERT_EQ(cmp["rows"].size(), 4u);
  EXPECT_EQ(cmp["rows"][3]["ITAE"].get<double>(), best["scenarios"][1]["metrics"]["ITAE"].get<double>());
}

TEST(Tuning, ParameterValuesInvertWithParameters) {
  const io::TuningFile f = io::loadTuningFile(writeTuningFile("values", ""));
  const ControllerSpec& base = f.spec.scenarios[0].scenario.controller;  // the PID preset (Table 2)
  const std::vector<double> start = parameterValues(base, f.spec.parameters);
  ASSERT_EQ(start.size(), 3u);
  EXPECT_EQ(start[0], base.modules[0].kp);
  EXPECT_EQ(start[1], base.modules[0].ki);
  EXPECT_EQ(start[2], base.modules[0].kd);
  const std::vector<double> x = {6.5, 21.0, 1.25};
  EXPECT_EQ(parameterValues(withParameters(base, f.spec.parameters, x), f.spec.parameters), x);
  std::vector<FreeParameter> per_module = {{"kd_2", 0, 10, false}};
  EXPECT_EQ(parameterValues(base, per_module), std::vector<double>{base.modules[1].kd});
}

TEST(Tuning, ParametersNearBoundsAreFlaggedOnTheSearchScale) {
  const std::vector<FreeParameter> p = {{"kp", 0, 60, false}, {"ki", 0, 120, false}, {"kd", 0.01, 100, true}};
  // kp 0.5 % of its range above 0; ki in the middle; kd 10^(2 - 0.03) on the log scale (0.5 % of 4 decades)
  const std::vector<BoundHit> hits = parametersNearBounds(p, {0.3, 60.0, std::pow(10.0, 1.98)});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[0].index, 0u);
  EXPECT_FALSE(hits[0].upper);
  EXPECT_EQ(hits[1].index, 2u);
  EXPECT_TRUE(hits[1].upper);
  // 1.2 % from the bounds is not near at the default 1 %; on a linear scale kd = 98.8 would be
  EXPECT_TRUE(parametersNearBounds(p, {0.72, 118.56, std::pow(10.0, 1.952)}).empty());
  EXPECT_EQ(parametersNearBounds({{"kd", 0.01, 100, false}}, {99.5}).size(), 1u);
}

TEST(CliTune, PrintsTheStartingCostAndFlagsParametersAtABound) {
  // kp may not exceed 0.5 N/rad (Table 2's OPID has 1.0964): the best ends at that bound.
  const std::string file = writeTuningFile("clibound", "algorithm: {name: pso, population: 6}\nbudget: {generations: 5}\n");
  std::string text = slurp(file);
  text.replace(text.find("kp: [0, 60]"), 11, "kp: [0, 0.5]");
  std::ofstream(file) << text;
  const io::TuningFile f = io::loadTuningFile(file);
  const double start = evaluateCandidate(f.spec, parameterValues(f.spec.scenarios[0].scenario.controller, f.spec.parameters)).cost;
  const std::string out = fs::path(file).parent_path().string() + "/out";
  const test::CliRun r = test::runCli("tune " + file + " --out " + out + " --seed 3 --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(fmt::format("(the files' gains: {:.6g})", start)), std::string::npos) << r.out;
  const double kp = nlohmann::json::parse(slurp(out + "/best.json"))["params"]["kp"].get<double>();
  const bool near = kp >= 0.5 - 0.005;
  EXPECT_EQ(r.out.find("(at or within 1 % of its upper bound 0.5: the bound may have chosen it)") != std::string::npos, near) << r.out;
  EXPECT_TRUE(near) << "kp = " << kp;
}

TEST(CliTune, BadInputExitsTwoAndWritesNothing) {
  const std::string file = writeTuningFile("clibad", "budget: {generations: 0}\n");
  const std::string out = fs::path(file).parent_path().string() + "/out";
  const test::CliRun r = test::runCli("tune " + file + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("tune.yaml:8: budget.generations: must be in [1, 100000000], got 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTune, InterruptWritesTheBestSoFar) {
  // 10 000 generations would take minutes: SIGINT once generation 1 is logged must stop it
  // and still write the best so far.
  const std::string file = writeTuningFile("cliint", "algorithm: {name: pso, population: 4}\nbudget: {generations: 10000}\n");
  const std::string out = fs::path(file).parent_path().string() + "/out";
  const std::string err = out + ".err";
  const int status =
      std::system(fmt::format("{} tune {} --out {} --threads 1 >/dev/null 2>{} & pid=$!; "
                              "for i in $(seq 600); do grep -q 'gen    1/' {} && break; sleep 0.1; done; kill -INT $pid; wait $pid",
                              CDCR_CLI_PATH, file, out, err, err)
                      .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(err);
  const auto best = nlohmann::json::parse(slurp(out + "/best.json"));
  EXPECT_EQ(best["stopped_by"], "interrupted");
  EXPECT_GE(best["generations"].get<int>(), 1);
  EXPECT_LT(best["generations"].get<int>(), 10000);
  EXPECT_TRUE(std::isfinite(best["cost"].get<double>()));
  EXPECT_TRUE(fs::exists(out + "/tuned/a.yaml"));
  // The reported best is the best of the history.
  std::ifstream h(out + "/history.csv");
  std::string line;
  std::getline(h, line);
  double lowest = std::numeric_limits<double>::infinity();
  while (std::getline(h, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; c < 3; ++c) std::getline(ss, cell, ',');
    lowest = std::min(lowest, std::stod(cell));
  }
  EXPECT_LE(best["cost"].get<double>(), lowest);
}

}  // namespace
}  // namespace cdcr::tuning
