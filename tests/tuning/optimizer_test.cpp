// The optimiser's wiring to pagmo2 on standard test functions with known optima: the box
// mapping, the batch evaluator, budgets, determinism across thread counts, stopping.
#include "cdcr/tuning/optimizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cdcr::tuning {
namespace {

double rosenbrock(const std::vector<double>& x) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}

double rastrigin(const std::vector<double>& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10 * std::cos(2 * M_PI * v);
  return s;
}

// Boxes that are neither symmetric nor unit, so that a wrong mapping would move the optimum.
Objective rosenbrockObjective(int n) {
  Objective o;
  o.lower.assign(n, -2.0);
  o.upper.assign(n, 3.5);
  o.f = [](const std::vector<double>& x) { return std::vector<double>{rosenbrock(x)}; };
  return o;
}

OptimizeOptions opts(Algorithm a, int np, int gens, unsigned seed = 7, int threads = 1) {
  OptimizeOptions o;
  o.algorithm.kind = a;
  o.algorithm.population = np;
  o.budget.generations = gens;
  o.seed = seed;
  o.threads = threads;
  return o;
}

TEST(Optimizer, PsoFindsTheRosenbrockMinimum) {
  const OptimizeResult r = optimize(rosenbrockObjective(2), opts(Algorithm::Pso, 30, 400));
  ASSERT_EQ(r.best_x.size(), 2u);
  EXPECT_NEAR(r.best_x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.best_x[1], 1.0, 2e-3);
  EXPECT_LT(r.best_f[0], 1e-6);
  EXPECT_DOUBLE_EQ(r.best_f[0], rosenbrock(r.best_x));  // the reported cost is the cost of the reported point
  EXPECT_EQ(r.stopped_by, StopReason::Generations);
  EXPECT_EQ(r.generations, 400);
  EXPECT_EQ(r.evaluations, 30L * 401);  // the initial swarm plus one evaluation per particle and generation
  ASSERT_EQ(r.history.size(), 401u);
  for (std::size_t g = 1; g < r.history.size(); ++g) {
    EXPECT_LE(r.history[g].best, r.history[g - 1].best);  // best so far never gets worse
    EXPECT_GE(r.history[g].mean, r.history[g].best);
  }
}

TEST(Optimizer, CmaesFindsTheRosenbrockMinimumIn4D) {
  const OptimizeResult r = optimize(rosenbrockObjective(4), opts(Algorithm::Cmaes, 12, 600));
  for (double v : r.best_x) EXPECT_NEAR(v, 1.0, 1e-4);
  EXPECT_LT(r.best_f[0], 1e-8);
}

TEST(Optimizer, DeFindsTheRastriginGlobalMinimum) {
  Objective o;
  o.lower = {-5.12, -3.0};
  o.upper = {4.0, 5.12};
  o.f = [](const std::vector<double>& x) { return std::vector<double>{rastrigin(x)}; };
  const OptimizeResult r = optimize(o, opts(Algorithm::De, 20, 300));
  EXPECT_NEAR(r.best_x[0], 0.0, 1e-4);
  EXPECT_NEAR(r.best_x[1], 0.0, 1e-4);
  EXPECT_LT(r.best_f[0], 1e-6);
}

// ZDT1: the Pareto front is f2 = 1 - sqrt(f1), f1 in [0, 1], reached at x_2.. = 0.
Objective zdt1(int n) {
  Objective o;
  o.lower.assign(n, 0.0);
  o.upper.assign(n, 1.0);
  o.objectives = 2;
  o.f = [n](const std::vector<double>& x) {
    double g = 0;
    for (int i = 1; i < n; ++i) g += x[i];
    g = 1 + 9 * g / (n - 1);
    return std::vector<double>{x[0], g * (1 - std::sqrt(x[0] / g))};
  };
  return o;
}

TEST(Optimizer, Nsga2ApproachesTheZdt1Front) {
  const OptimizeResult r = optimize(zdt1(5), opts(Algorithm::Nsga2, 40, 500));
  ASSERT_GE(r.front_f.size(), 20u);
  double lo = 1, hi = 0;
  for (std::size_t i = 0; i < r.front_f.size(); ++i) {
    const double f1 = r.front_f[i][0], f2 = r.front_f[i][1];
    EXPECT_NEAR(f2, 1 - std::sqrt(f1), 0.02) << "front point " << i;
    if (i > 0) {
      EXPECT_GE(f1, r.front_f[i - 1][0]);  // sorted by the first objective
      EXPECT_LE(f2, r.front_f[i - 1][1]);  // and non-dominated
    }
    lo = std::min(lo, f1);
    hi = std::max(hi, f1);
  }
  EXPECT_LT(lo, 0.05);  // the front is spread, not collapsed to one point
  EXPECT_GT(hi, 0.9);
}

TEST(Optimizer, BitIdenticalForOneAndTwoThreads) {
  for (Algorithm a : {Algorithm::Pso, Algorithm::Cmaes}) {
    const OptimizeResult r1 = optimize(rosenbrockObjective(3), opts(a, 16, 40, 11, 1));
    const OptimizeResult r2 = optimize(rosenbrockObjective(3), opts(a, 16, 40, 11, 2));
    EXPECT_EQ(r1.best_x, r2.best_x) << algorithmName(a);
    EXPECT_EQ(r1.best_f, r2.best_f) << algorithmName(a);
    ASSERT_EQ(r1.history.size(), r2.history.size());
    for (std::size_t g = 0; g < r1.history.size(); ++g) EXPECT_EQ(r1.history[g].mean, r2.history[g].mean);
  }
  const OptimizeResult m1 = optimize(zdt1(4), opts(Algorithm::Nsga2, 16, 30, 3, 1));
  const OptimizeResult m2 = optimize(zdt1(4), opts(Algorithm::Nsga2, 16, 30, 3, 2));
  EXPECT_EQ(m1.front_x, m2.front_x);
  // A different seed is a different run.
  const OptimizeResult other = optimize(rosenbrockObjective(3), opts(Algorithm::Pso, 16, 40, 12, 1));
  EXPECT_NE(other.best_x, optimize(rosenbrockObjective(3), opts(Algorithm::Pso, 16, 40, 11, 1)).best_x);
}

TEST(Optimizer, EvaluationBudgetEndsTheRun) {
  OptimizeOptions o = opts(Algorithm::Pso, 10, 1000);
  o.budget.evaluations = 95;
  const OptimizeResult r = optimize(rosenbrockObjective(2), o);
  EXPECT_EQ(r.stopped_by, StopReason::Evaluations);
  EXPECT_EQ(r.evaluations, 90);  // a generation starts only if it fits: 10 initial + 8 generations
  EXPECT_EQ(r.generations, 8);
  EXPECT_EQ(r.history.size(), 9u);
}

TEST(Optimizer, StopRequestKeepsTheLastCompletedGeneration) {
  std::atomic<bool> stop{false};
  OptimizeOptions o = opts(Algorithm::Pso, 10, 1000);
  o.stop = &stop;
  std::vector<double> best_at_gen3;
  o.on_generation = [&](const GenerationRecord& r, double left) {
    if (r.generation > 0) {
      EXPECT_TRUE(std::isfinite(left));
    }
    if (r.generation == 3) {
      best_at_gen3 = {r.best};
      stop = true;  // as a SIGINT handler would, mid-run
    }
  };
  const OptimizeResult r = optimize(rosenbrockObjective(2), o);
  EXPECT_EQ(r.stopped_by, StopReason::Interrupted);
  EXPECT_EQ(r.generations, 3);
  ASSERT_EQ(best_at_gen3.size(), 1u);
  EXPECT_EQ(r.best_f[0], best_at_gen3[0]);
  EXPECT_EQ(r.best_f[0], rosenbrock(r.best_x));
}

TEST(Optimizer, StopDuringTheLastGenerationIsReportedAsInterrupted) {
  for (Algorithm a : {Algorithm::Pso, Algorithm::Cmaes, Algorithm::De}) {
    std::atomic<bool> stop{false};
    std::atomic<int> calls{0};
    Objective o = rosenbrockObjective(2);
    o.f = [&](const std::vector<double>& x) {
      if (++calls == 35) stop = true;  // inside generation 3 of 3 (evaluations 31..40)
      return std::vector<double>{rosenbrock(x)};
    };
    OptimizeOptions opt = opts(a, 10, 3);
    opt.stop = &stop;
    const OptimizeResult r = optimize(o, opt);
    EXPECT_EQ(r.stopped_by, StopReason::Interrupted) << algorithmName(a);
    EXPECT_EQ(r.generations, 2) << algorithmName(a);
    EXPECT_EQ(r.evaluations, 35) << algorithmName(a);
  }
}

TEST(Optimizer, RealCostsNeverCollideWithTheSkipMarker) {
  Objective o = rosenbrockObjective(2);
  o.f = [](const std::vector<double>& x) {
    return std::vector<double>{x[0] > 0 ? std::numeric_limits<double>::max() : std::numeric_limits<double>::quiet_NaN()};
  };
  const OptimizeResult r = optimize(o, opts(Algorithm::Pso, 6, 4));
  EXPECT_EQ(r.stopped_by, StopReason::Generations);
  EXPECT_EQ(r.generations, 4);
  EXPECT_EQ(r.evaluations, 30);
  EXPECT_EQ(r.history.size(), 5u);
}

TEST(Optimizer, BadOptionsNameTheField) {
  auto message = [](const Objective& obj, const OptimizeOptions& o) {
    try {
      optimize(obj, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(zdt1(3), opts(Algorithm::Nsga2, 10, 5)).find("algorithm.population: 10"), std::string::npos);
  EXPECT_NE(message(zdt1(3), opts(Algorithm::Pso, 10, 5)).find("need nsga2"), std::string::npos);
  EXPECT_NE(message(rosenbrockObjective(2), opts(Algorithm::Pso, 10, 0)).find("budget.generations: 0"), std::string::npos);
  OptimizeOptions bad = opts(Algorithm::Pso, 10, 5);
  bad.algorithm.pso.omega = 1.5;
  EXPECT_NE(message(rosenbrockObjective(2), bad).find("algorithm.pso.omega: 1.5"), std::string::npos);
  Objective box = rosenbrockObjective(2);
  box.upper[1] = box.lower[1];
  EXPECT_NE(message(box, opts(Algorithm::Pso, 10, 5)).find("bounds of parameter 1"), std::string::npos);
  EXPECT_THROW(algorithmFromName("ga"), std::invalid_argument);
}

}  // namespace
}  // namespace cdcr::tuning
