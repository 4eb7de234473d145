// Controller tuning (the paper tunes OPID and FOPID by PSO, Sec. 4): free gains
// and orders with bounds, a cost over weighted closed-loop scenarios, and a pagmo2
// optimiser (optimizer.hpp). File format: docs/tuning-file.md.
//
// Cost of one candidate: J = sum_s w_s J_s with
//   J_s = metric_s + p_os overshoot_s + p_ts settling_s + p_pt peak_tension_s + p_ce effort_s
// (metric ITAE by default; metrics.hpp defines them; a run that never settles counts its
// duration as settling time). A run that diverges or fails costs
//   J_s = diverged * (2 - t_end / T)
// (finite, worse than any stable run for a sensible `diverged`, and worse the earlier the
// loop blew up, so the optimiser still sees a slope among unstable candidates).
// NSGA-II minimises several such sums at once, one per name in `objectives` ("cost" is J).
#pragma once

#include <string>
#include <vector>

#include "cdcr/simulation/metrics.hpp"
#include "cdcr/tuning/optimizer.hpp"

namespace cdcr::tuning {

/// One free parameter: `kp`, `ki`, `kd`, `lambda` or `mu` (the same value on every module,
/// as in Table 2) or `kp_2` etc. (module 2 only); bounds in the parameter's unit (kp N/rad,
/// ki N/(rad s), kd N s/rad, orders dimensionless).
struct FreeParameter {
  std::string name;
  double lower = 0, upper = 0;
  bool log_scale = false;  ///< search log10(value) uniformly (bounds > 0)
};

struct CostSpec {
  std::string metric = "itae";  ///< itae [rad s^2], iae [rad s], ise [rad^2 s], itse [rad^2 s^2]
  double overshoot = 0;         ///< penalty per % of overshoot
  double settling_time = 0;     ///< penalty per s of 2 % settling time
  double peak_tension = 0;      ///< penalty per N of peak cable tension
  double control_effort = 0;    ///< penalty per N^2 s of control effort
  double diverged = 1e3;        ///< cost scale of a diverged or failed run (> 0)
};

struct TuningScenario {
  std::string name;  ///< for reports
  ClosedLoopScenario scenario;
  double weight = 1.0;  ///< > 0
};

struct TuningSpec {
  std::string name = "tuning";
  std::vector<TuningScenario> scenarios;
  std::vector<FreeParameter> parameters;
  CostSpec cost;
  /// NSGA-II only: the objectives, each a weighted sum over the scenarios of "cost" (J_s
  /// above) or a metric name: itae, iae, ise, itse, overshoot, settling_time, peak_tension,
  /// control_effort, steady_state_error. Default for nsga2: {"cost", "control_effort"}.
  std::vector<std::string> objectives;
  AlgorithmSpec algorithm;
  Budget budget;
  unsigned seed = 1;
  int threads = 0;  ///< 0: every core
  /// Independent runs of the optimiser ("islands"), the best kept: island 0 runs with `seed`,
  /// island i > 0 with islandSeed(seed, i); 1..1024, single-objective algorithms only.
  int islands = 1;
  /// The islands' own algorithms: island i runs island_algorithms[i % size()] (each a
  /// complete AlgorithmSpec; the file reads every entry with `algorithm` as its defaults).
  /// Empty: every island runs `algorithm`. Single-objective algorithms only.
  std::vector<AlgorithmSpec> island_algorithms;
  /// The algorithm island `island` runs: island_algorithms[island % size()], or `algorithm`.
  const AlgorithmSpec& islandAlgorithm(int island) const;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// The seed of island i (i >= 1) of a run seeded `seed`: splitmix64 of (seed, i), 32 bits
/// (Steele, Lea and Flood 2014); island 0 keeps `seed`.
unsigned islandSeed(unsigned seed, int island);

/// One island of a run: its seed, its algorithm, its best cost and the evaluations it made.
struct IslandOutcome {
  unsigned seed = 0;
  Algorithm algorithm = Algorithm::Pso;
  double best_cost = 0;
  long evaluations = 0;
};

/// One scenario's outcome for one candidate.
struct ScenarioOutcome {
  std::string name;
  RunStatus status = RunStatus::Ok;  ///< Failed: an exception (message kept) or a non-finite cost
  std::string message;
  ControlMetrics metrics;
  double cost = 0;      ///< J_s
  double end_time = 0;  ///< [s]
};

struct CandidateOutcome {
  std::vector<ScenarioOutcome> scenarios;
  double cost = 0;                 ///< J
  std::vector<double> objectives;  ///< NSGA-II: one per objective name; else {J}
};

/// The controller of `base` with the named parameters set to `values`.
ControllerSpec withParameters(const ControllerSpec& base, const std::vector<FreeParameter>& parameters, const std::vector<double>& values);

/// The values of the named parameters in `base`, the inverse of withParameters (a name
/// shared by every module reads module 1's gain).
std::vector<double> parameterValues(const ControllerSpec& base, const std::vector<FreeParameter>& parameters);

/// A parameter whose value ended at or near a bound: parameters[index], the `upper` or lower one.
struct BoundHit {
  std::size_t index = 0;
  bool upper = false;
};

/// The parameters whose `values` lie within `fraction` of their range from a bound (on the
/// log10 scale for a log_scale parameter): the bound, not the cost, may have chosen them.
std::vector<BoundHit> parametersNearBounds(const std::vector<FreeParameter>& parameters, const std::vector<double>& values,
                                           double fraction = 0.01);

/// Simulates every scenario with the candidate's gains and scores them. Never throws for a
/// bad candidate (instability, an invalid order): those are finite, very bad costs.
/// `parallel`: run the scenarios concurrently (the sum is taken in scenario order either way).
CandidateOutcome evaluateCandidate(const TuningSpec& spec, const std::vector<double>& values, bool parallel = false);

struct TuningResult {
  OptimizeResult run;
  std::vector<std::string> parameter_names;
  CandidateOutcome best;        ///< the best candidate re-evaluated, with every scenario's metrics
  std::vector<double> start_x;  ///< the parameters' values in the scenario files (parameterValues)
  CandidateOutcome start;       ///< those values evaluated: the cost the tuning started from
  /// NSGA-II: every front member's outcome (same order as run.front_x).
  std::vector<CandidateOutcome> front;
  /// Every island (one entry for islands = 1); `run` is the best island's, with the
  /// evaluations and wall time of all of them. best_island: its index (ties: the lowest).
  std::vector<IslandOutcome> islands;
  int best_island = 0;
};

/// One island run alone: its index, its summary, and the optimiser's result with the
/// candidates (best_x, front_x) as parameter values (10^x for a log_scale parameter).
struct IslandRun {
  int island = 0;
  IslandOutcome outcome;
  OptimizeResult run;
};

/// Runs island `island` (0 <= island < spec.islands) of `spec`: the optimiser
/// spec.islandAlgorithm(island) seeded islandSeed(spec.seed, island), on spec.threads threads. `on_generation` and `stop` as in
/// OptimizeOptions. Throws InvalidParameter for a bad spec or island.
IslandRun tuneIsland(const TuningSpec& spec, int island, const std::function<void(const GenerationRecord&, double)>& on_generation = {},
                     const std::atomic<bool>* stop = nullptr);

/// The result of the islands 0, 1, ..., n-1 (n <= spec.islands; fewer after a stop): the
/// best kept (the lowest best cost, the lowest island on a tie), the evaluations and wall
/// times summed, the start and the best candidate evaluated. tune() is tuneIsland for every
/// island, then this. Throws InvalidParameter when the islands are not 0..n-1 of `spec`
/// (each with its seed and algorithm).
TuningResult mergeIslands(const TuningSpec& spec, std::vector<IslandRun> islands);

/// Runs the optimisation: every island one after another (tuneIsland), then mergeIslands.
/// `on_generation` and `stop` as in OptimizeOptions.
TuningResult tune(const TuningSpec& spec, const std::function<void(const GenerationRecord&, double)>& on_generation = {},
                  const std::atomic<bool>* stop = nullptr);

}  // namespace cdcr::tuning
