// The seed decides a run: for every optimiser, and for controller tuning whether the seed
// comes from the spec, the tuning file or --set, the same seed gives the same run and two
// seeds give two different runs (a seed that is dropped on the way passes the first check
// and fails the second).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/tuning/optimizer.hpp"
#include "cdcr/tuning/tuning.hpp"

namespace cdcr::tuning {
namespace {

namespace fs = std::filesystem;

const Algorithm kAlgorithms[] = {Algorithm::Pso, Algorithm::Cmaes, Algorithm::De, Algorithm::Nsga2};

int populationFor(Algorithm a) { return a == Algorithm::Nsga2 ? 8 : 6; }

// Rastrigin in 3-D on an asymmetric box (one objective), or with a second objective |x|^2
// for NSGA-II.
Objective testObjective(Algorithm a) {
  Objective o;
  o.lower.assign(3, -4.0);
  o.upper.assign(3, 5.0);
  o.objectives = a == Algorithm::Nsga2 ? 2 : 1;
  o.f = [a](const std::vector<double>& x) {
    double r = 30.0, s = 0.0;
    for (double v : x) r += v * v - 10 * std::cos(2 * M_PI * v), s += (v - 1) * (v - 1);
    return a == Algorithm::Nsga2 ? std::vector<double>{r, s} : std::vector<double>{r};
  };
  return o;
}

OptimizeResult optimizeWith(Algorithm a, unsigned seed) {
  OptimizeOptions o;
  o.algorithm.kind = a;
  o.algorithm.population = populationFor(a);
  o.budget.generations = 5;
  o.seed = seed;
  o.threads = 1;
  return optimize(testObjective(a), o);
}

std::vector<double> means(const OptimizeResult& r) {
  std::vector<double> m;
  for (const GenerationRecord& g : r.history) m.push_back(g.mean);
  return m;
}

TEST(Seed, EveryOptimiserRepeatsItsRunForOneSeedAndChangesItForAnother) {
  for (Algorithm a : kAlgorithms) {
    const OptimizeResult r1 = optimizeWith(a, 21), again = optimizeWith(a, 21), r2 = optimizeWith(a, 22);
    ASSERT_FALSE(r1.best_x.empty()) << algorithmName(a);
    EXPECT_EQ(r1.best_x, again.best_x) << algorithmName(a);
    EXPECT_EQ(means(r1), means(again)) << algorithmName(a);
    EXPECT_EQ(r1.front_f, again.front_f) << algorithmName(a);
    EXPECT_NE(r1.best_x, r2.best_x) << algorithmName(a);
    // The initial populations differ already, and so does the search after them.
    ASSERT_EQ(r1.history.size(), r2.history.size());
    EXPECT_NE(r1.history.front().mean, r2.history.front().mean) << algorithmName(a);
    EXPECT_NE(r1.history.back().mean, r2.history.back().mean) << algorithmName(a);
  }
}

// A tuning spec small enough to run many times: the paper's robot holding a set-point for
// 50 ms under a PID whose K_P and K_D are free.
TuningSpec smallSpec(Algorithm a, unsigned seed) {
  TuningSpec spec;
  TuningScenario ts;
  ts.name = "hold";
  ClosedLoopScenario& s = ts.scenario;
  s.plant.robot = presets::dcmCdcr();
  s.plant.q0 = s.plant.qd0 = Eigen::Vector2d::Zero();
  s.plant.inputs.ncables = 4;
  s.plant.duration = 0.05;
  s.plant.dt_out = 1e-3;
  s.controller = paperController("PID");
  s.setpoint = Eigen::Vector2d(0.02, -0.01);
  spec.scenarios.push_back(ts);
  spec.parameters = {{"kp", 0.0, 40.0}, {"kd", 0.1, 5.0, true}};
  spec.algorithm.kind = a;
  spec.algorithm.population = populationFor(a);
  spec.budget.generations = 1;
  spec.seed = seed;
  spec.threads = 1;
  return spec;
}

TEST(Seed, TuneRepeatsItsRunForOneSeedAndChangesItForAnother) {
  for (Algorithm a : kAlgorithms) {
    const TuningResult r1 = tune(smallSpec(a, 5)), again = tune(smallSpec(a, 5)), r2 = tune(smallSpec(a, 6));
    ASSERT_FALSE(r1.run.best_x.empty()) << algorithmName(a);
    EXPECT_EQ(r1.run.best_x, again.run.best_x) << algorithmName(a);
    EXPECT_EQ(r1.best.cost, again.best.cost) << algorithmName(a);
    EXPECT_EQ(means(r1.run), means(again.run)) << algorithmName(a);
    EXPECT_NE(r1.run.best_x, r2.run.best_x) << algorithmName(a);
    EXPECT_NE(r1.run.history.front().mean, r2.run.history.front().mean) << algorithmName(a);
  }
}

// The tuning file's `seed` (and --set seed=..., what `cdcr tune --seed` passes) reaches the
// optimiser: the file's run equals the spec's run with that seed.
TEST(Seed, TheTuningFilesSeedDecidesTheRun) {
  const std::string dir = ::testing::TempDir() + fmt::format("cdcr_seed_file_{}/", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "hold.yaml") << "robot: dcm-cdcr\ncontroller: {preset: PID}\nreference: {theta: [0.02, -0.01]}\n"
                                      "duration: 0.05\noutput: {dt: 1.0e-3}\n";
  std::ofstream(dir + "tune.yaml") << "scenarios: [hold.yaml]\nparameters:\n  kp: [0, 40]\n  kd: {min: 0.1, max: 5, scale: log}\n"
                                      "algorithm: {name: pso, population: 6}\nbudget: {generations: 1}\nthreads: 1\nseed: 5\n";
  const io::TuningFile five = io::loadTuningFile(dir + "tune.yaml");
  const io::TuningFile six = io::loadTuningFile(dir + "tune.yaml", {"seed=6"});
  EXPECT_EQ(five.spec.seed, 5u);
  EXPECT_EQ(six.spec.seed, 6u);
  const TuningResult r5 = tune(five.spec), r6 = tune(six.spec);
  EXPECT_NE(r5.run.best_x, r6.run.best_x);
  EXPECT_EQ(r5.run.best_x, tune(smallSpec(Algorithm::Pso, 5)).run.best_x);
  EXPECT_EQ(r6.run.best_x, tune(smallSpec(Algorithm::Pso, 6)).run.best_x);
  // best.json records the seed it was run with.
  EXPECT_NE(io::tuningBestJson(five, r5).find("\"seed\": 5"), std::string::npos);
  EXPECT_NE(io::tuningBestJson(six, r6).find("\"seed\": 6"), std::string::npos);
}

}  // namespace
}  // namespace cdcr::tuning
