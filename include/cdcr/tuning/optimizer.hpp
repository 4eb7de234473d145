// Black-box optimisation of a (possibly multi-objective) cost over a box, on pagmo2
// (Debian's 2.18): PSO (pso_gen, the paper's method), CMA-ES, differential evolution, and
// NSGA-II for Pareto fronts. This file knows nothing about robots: tuning.hpp builds the
// controller cost on top of it, and the tests check the wiring on standard test functions.
//
// The whole run is one pagmo evolve() call of `budget.generations` generations (pagmo's
// algorithms are not equivalent when run one generation per call: pso_gen restarts its
// particles from their personal bests). Progress, budgets and stop requests work through
// the evaluations: every generation evaluates `population` candidates (one batch for PSO and
// NSGA-II), so generation g ends with evaluation (g + 1) * population; once the run is to
// stop, every further candidate gets the cost DBL_MAX without being evaluated, which no
// algorithm can mistake for progress (PSO keeps its personal bests, NSGA-II its parents),
// and pagmo's remaining generations pass in microseconds.
// Determinism: the same objective, options and seed give bit-identical results for any
// thread count (the batch evaluator writes each cost to its candidate's slot and all
// bookkeeping runs in candidate order after the batch). Wall-time budgets and interrupts
// are, by nature, not reproducible.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace cdcr::tuning {

enum class Algorithm { Pso, Cmaes, De, Nsga2 };
Algorithm algorithmFromName(const std::string& name);  ///< "pso", "cmaes", "de", "nsga2"
std::string algorithmName(Algorithm a);
/// Whether the algorithm evaluates a whole generation through pagmo's batch evaluator
/// (thread_bfe: in parallel). pagmo 2.18's cmaes and de evaluate one candidate at a time.
bool usesBatchEvaluator(Algorithm a);

/// pagmo::pso_gen's settings (defaults: pagmo's, Clerc's constriction variant 5 on an
/// lbest ring of 4 neighbours).
struct PsoOptions {
  double omega = 0.7298;            ///< constriction coefficient / inertia weight [-]
  double eta1 = 2.05;               ///< cognitive (own best) acceleration [-]
  double eta2 = 2.05;               ///< social (neighbourhood best) acceleration [-]
  double max_vel = 0.5;             ///< maximum velocity as a fraction of each box width [-]
  unsigned variant = 5;             ///< 1..6 (pagmo)
  unsigned neighbourhood = 2;       ///< 1 gbest, 2 lbest, 3 von Neumann, 4 adaptive random
  unsigned neighbourhood_size = 4;  ///< lbest in/out-degree
};
struct CmaesOptions {
  double sigma0 = 0.3;  ///< initial step size in the unit box (every parameter is scaled to [0, 1]) [-]
};
struct DeOptions {
  double F = 0.8;        ///< weight coefficient [-]
  double CR = 0.9;       ///< crossover probability [-]
  unsigned variant = 2;  ///< 1..10 (pagmo; 2: rand/1/exp)
};
struct Nsga2Options {
  double cr = 0.95;     ///< crossover probability [-]
  double eta_c = 10.0;  ///< distribution index of the SBX crossover [-]
  double m = 0.01;      ///< mutation probability [-]
  double eta_m = 50.0;  ///< distribution index of the polynomial mutation [-]
};

struct AlgorithmSpec {
  Algorithm kind = Algorithm::Pso;
  int population = 30;  ///< particles / individuals (NSGA-II: a multiple of 4, >= 8)
  PsoOptions pso;
  CmaesOptions cmaes;
  DeOptions de;
  Nsga2Options nsga2;
  /// Checks the population and the chosen algorithm's settings against pagmo's ranges
  /// (some bad settings crash pagmo instead of throwing); std::invalid_argument naming
  /// `algorithm.<key>` and the value.
  void validate() const;
};

/// The run stops at whichever limit comes first; 0 means "no limit" for evaluations and
/// wall time. Limits are checked between generations: a generation starts only if its
/// evaluations fit in the evaluation budget and it is expected (from the mean generation
/// time so far) to end within the wall time. The initial population always runs.
struct Budget {
  int generations = 50;
  long evaluations = 0;
  double wall_time = 0.0;  ///< [s]
  /// Throws std::invalid_argument naming `budget.<key>` and the value.
  void validate() const;
};

/// A cost over the box [lower, upper]: f(x) returns `objectives` values, all minimised.
/// f is called concurrently from several threads: it must be thread-safe.
struct Objective {
  std::vector<double> lower, upper;
  int objectives = 1;
  std::function<std::vector<double>(const std::vector<double>& x)> f;
  void validate() const;
};

/// One completed generation: the best (first-objective) cost evaluated so far and the mean
/// cost of this generation's candidates.
struct GenerationRecord {
  int generation = 0;    ///< 0: the initial population
  long evaluations = 0;  ///< cumulative cost evaluations
  double best = 0, mean = 0;
  double wall_time = 0;  ///< since the start [s]
};

struct OptimizeOptions {
  AlgorithmSpec algorithm;
  Budget budget;
  unsigned seed = 1;
  int threads = 0;  ///< 0: every core
  /// Called after every generation with its record and an estimate of the time left [s]
  /// (NaN when unknown).
  std::function<void(const GenerationRecord&, double time_left)> on_generation;
  /// Set to true (e.g. from a SIGINT handler) to stop: candidates not yet started get DBL_MAX,
  /// the result is the best of every evaluation made, and the generation in progress gets
  /// no history record.
  const std::atomic<bool>* stop = nullptr;
};

/// Why a run stopped: every generation ran, or a budget (evaluations, wall time) or a stop
/// request ended it first. The files say "generations", "evaluations", "wall_time",
/// "interrupted" (io/status.hpp).
enum class StopReason { Generations, Evaluations, WallTime, Interrupted };

struct OptimizeResult {
  /// Single objective: the best candidate evaluated (ties: the first evaluated).
  /// Multi-objective: the front's member with the lowest first objective.
  std::vector<double> best_x, best_f;
  std::vector<GenerationRecord> history;
  /// Multi-objective: the non-dominated individuals of the final population, sorted by the
  /// first objective.
  std::vector<std::vector<double>> front_x, front_f;
  long evaluations = 0;  ///< cost evaluations made
  int generations = 0;   ///< completed generations after the initial population
  StopReason stopped_by = StopReason::Generations;
  double wall_time = 0;  ///< [s]
};

/// Runs the algorithm; throws std::invalid_argument naming a bad option.
OptimizeResult optimize(const Objective& objective, const OptimizeOptions& options);

}  // namespace cdcr::tuning
