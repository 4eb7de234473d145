#include "cdcr/tuning/tuning.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "cdcr/splitmix.hpp"

namespace cdcr::tuning {
namespace {

const std::vector<std::string> kGainNames = {"kp", "ki", "kd", "lambda", "mu"};
const std::vector<std::string> kMetricNames = {"itae", "iae", "ise", "itse"};
const std::vector<std::string> kObjectiveNames = {
    "cost", "itae", "iae", "ise", "itse", "overshoot", "settling_time", "peak_tension", "control_effort", "steady_state_error"};

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// "kp" -> (kp, -1: every module); "kp_2" -> (kp, 1); "kp_0" or an absurd index -> (kp, -2)
std::pair<std::string, int> splitName(const std::string& name) {
  const auto us = name.rfind('_');
  if (us != std::string::npos && us + 1 < name.size() && name.find_first_not_of("0123456789", us + 1) == std::string::npos) {
    const std::string digits = name.substr(us + 1);
    const int k = digits.size() > 6 ? 0 : std::stoi(digits);
    return {name.substr(0, us), k >= 1 ? k - 1 : -2};
  }
  return {name, -1};
}

double& gainField(PidGains& g, const std::string& field) {
  if (field == "kp") return g.kp;
  if (field == "ki") return g.ki;
  if (field == "kd") return g.kd;
  if (field == "lambda") return g.lambda;
  return g.mu;
}

double metricValue(const ControlMetrics& m, const std::string& name, double duration) {
  if (name == "itae") return m.itae;
  if (name == "iae") return m.iae;
  if (name == "ise") return m.ise;
  if (name == "itse") return m.itse;
  if (name == "overshoot") return m.overshoot;
  if (name == "settling_time") return std::isnan(m.settling_time) ? duration : m.settling_time;
  if (name == "peak_tension") return m.peak_tension;
  if (name == "control_effort") return m.control_effort;
  if (name == "steady_state_error") return m.steady_state_error;
  throw std::logic_error("unknown metric " + name);
}

double divergedCost(const CostSpec& c, double end_time, double duration) {
  return c.diverged * (2.0 - std::clamp(end_time / duration, 0.0, 1.0));
}

ScenarioOutcome runScenario(const TuningSpec& spec, const TuningScenario& ts, const ControllerSpec& controller) {
  ScenarioOutcome o;
  o.name = ts.name;
  const double T = ts.scenario.plant.duration;
  try {
    ClosedLoopScenario sc = ts.scenario;
    sc.controller = controller;
    const ClosedLoopTrajectory tr = simulateClosedLoop(sc);
    o.end_time = tr.plant.integration.end_time;
    if (tr.plant.integration.status != IntegrationStatus::Ok) {
      o.status = RunStatus::Diverged;
      o.message = tr.plant.integration.message;
      o.cost = divergedCost(spec.cost, o.end_time, T);
      return o;
    }
    o.metrics = controlMetrics(sc, tr);
    const CostSpec& c = spec.cost;
    o.cost = metricValue(o.metrics, c.metric, T) + c.overshoot * o.metrics.overshoot +
             c.settling_time * metricValue(o.metrics, "settling_time", T) + c.peak_tension * o.metrics.peak_tension +
             c.control_effort * o.metrics.control_effort;
    o.status = std::isfinite(o.cost) ? RunStatus::Ok : RunStatus::Failed;
    if (!std::isfinite(o.cost)) {
      o.message = "non-finite cost";
      o.cost = divergedCost(spec.cost, 0.0, T);
    }
  } catch (const std::exception& e) {  // e.g. an order the fractional operators reject
    o.status = RunStatus::Failed;
    o.message = e.what();
    o.cost = divergedCost(spec.cost, 0.0, T);
  }
  return o;
}

}  // namespace

void TuningSpec::validate() const {
  if (scenarios.empty()) throw InvalidParameter("scenarios", "at least one closed-loop scenario is needed");
  algorithm.validate();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (scenarios[j].name == scenarios[i].name)
        throw InvalidParameter(fmt::format("scenarios[{}]", i),
                               fmt::format("the name '{}' is also scenarios[{}]'s (the tuned files are named "
                                           "by it; give one entry a larger weight instead)",
                                           scenarios[i].name, j));
    // Every output (best.json's gains, tuned/*.yaml, tuned_compare.yaml) is one set of gains:
    // the scenarios must start from the same gains for that to be what each was scored with.
    const auto& g0 = scenarios[0].scenario.controller.modules;
    const auto& gi = scenarios[i].scenario.controller.modules;
    bool same = g0.size() == gi.size();
    for (std::size_t k = 0; same && k < g0.size(); ++k)
      same = g0[k].kp == gi[k].kp && g0[k].ki == gi[k].ki && g0[k].kd == gi[k].kd && g0[k].lambda == gi[k].lambda && g0[k].mu == gi[k].mu;
    if (!same)
      throw InvalidParameter(fmt::format("scenarios[{}]", i),
                             "its controller starts from other gains than scenarios[0]'s "
                             "(use `set` to give every scenario the same controller)");
    const double w = scenarios[i].weight;
    if (!(w > 0) || !std::isfinite(w))
      throw InvalidParameter(fmt::format("scenarios[{}].weight", i), fmt::format("{} (need a finite number > 0)", w));
    if (scenarios[i].scenario.plant.robot.nq() != scenarios[0].scenario.plant.robot.nq())
      throw InvalidParameter(
          fmt::format("scenarios[{}]", i),
          fmt::format("{} modules, scenarios[0] has {}", scenarios[i].scenario.plant.robot.nq(), scenarios[0].scenario.plant.robot.nq()));
  }
  if (islands < 1 || islands > 1024) throw InvalidParameter("islands", fmt::format("must be in 1..1024, got {}", islands));
  if (islands > 1 && (algorithm.kind == Algorithm::Nsga2 || !objectives.empty()))
    throw InvalidParameter("islands", fmt::format("{}: islands keep the best of single-objective runs; a Pareto front is one "
                                                  "population's (use islands: 1 with nsga2 or objectives)",
                                                  islands));
  if (!island_algorithms.empty()) {
    if (algorithm.kind == Algorithm::Nsga2 || !objectives.empty())
      throw InvalidParameter("island_algorithms",
                             fmt::format("the islands keep the best of single-objective runs; {} (a Pareto front is "
                                         "one population's)",
                                         algorithm.kind == Algorithm::Nsga2 ? "algorithm.name is nsga2" : "the file has objectives"));
    if (static_cast<int>(island_algorithms.size()) > islands)
      throw InvalidParameter("island_algorithms", fmt::format("{} entries for {} island{}: island i runs entry i mod {}, so entries {}..{} "
                                                              "would never run",
                                                              island_algorithms.size(), islands, islands > 1 ? "s" : "",
                                                              island_algorithms.size(), islands, island_algorithms.size() - 1));
    for (std::size_t i = 0; i < island_algorithms.size(); ++i) {
      const std::string at = fmt::format("island_algorithms[{}]", i);
      if (island_algorithms[i].kind == Algorithm::Nsga2)
        throw InvalidParameter(at + ".name", "nsga2: the islands keep the best of single-objective runs (pso, cmaes or de)");
      try {
        island_algorithms[i].validate();
      } catch (const InvalidParameter& e) {  // "algorithm.<key>": this entry's key
        const std::string& key = e.key();
        if (key.rfind("algorithm", 0) != 0) throw;
        throw InvalidParameter(at + key.substr(std::string("algorithm").size()), e.problem());
      }
    }
  }
  const int nq = scenarios[0].scenario.plant.robot.nq();
  if (parameters.empty()) throw InvalidParameter("parameters", "at least one free parameter is needed");
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const FreeParameter& p = parameters[i];
    const std::string at = fmt::format("parameters.{}", p.name);
    const auto [field, module] = splitName(p.name);
    if (!contains(kGainNames, field)) throw InvalidParameter(at, "unknown parameter (kp, ki, kd, lambda, mu, or e.g. kp_1 for one module)");
    if (module >= nq || module < -1) throw InvalidParameter(at, fmt::format("no such module (the robot has modules 1..{})", nq));
    if (!(std::isfinite(p.lower) && std::isfinite(p.upper) && p.lower < p.upper))
      throw InvalidParameter(at, fmt::format("bounds [{}, {}] (need finite min < max)", p.lower, p.upper));
    if ((field == "kp" || field == "ki" || field == "kd") && p.lower < 0)
      throw InvalidParameter(at, fmt::format("min {}: gains must be >= 0", p.lower));
    if (p.log_scale && !(p.lower > 0)) throw InvalidParameter(at, fmt::format("log scale needs min > 0, got {}", p.lower));
    if ((field == "lambda" || field == "mu") && !(p.lower > 0 && p.upper < 2))
      throw InvalidParameter(at, fmt::format("bounds [{}, {}]: the orders must stay in (0, 2)", p.lower, p.upper));
    for (std::size_t j = 0; j < i; ++j) {
      const auto [f2, m2] = splitName(parameters[j].name);
      if (f2 == field && (m2 == module || m2 == -1 || module == -1))
        throw InvalidParameter(at, fmt::format("overlaps parameters.{}", parameters[j].name));
    }
  }
  if (!contains(kMetricNames, cost.metric))
    throw InvalidParameter("cost.metric", fmt::format("'{}' is not one of itae, iae, ise, itse", cost.metric));
  for (auto [name, v] : {std::pair{"overshoot", cost.overshoot},
                         {"settling_time", cost.settling_time},
                         {"peak_tension", cost.peak_tension},
                         {"control_effort", cost.control_effort}})
    if (!(v >= 0) || !std::isfinite(v))
      throw InvalidParameter(fmt::format("cost.penalties.{}", name), fmt::format("{} (need a finite number >= 0)", v));
  if (!(cost.diverged > 0) || !std::isfinite(cost.diverged))
    throw InvalidParameter("cost.diverged", fmt::format("{} (need a finite number > 0)", cost.diverged));
  for (const std::string& o : objectives)
    if (!contains(kObjectiveNames, o))
      throw InvalidParameter("objectives", fmt::format("'{}' is not one of cost, itae, iae, ise, itse, overshoot, settling_time, "
                                                       "peak_tension, control_effort, steady_state_error",
                                                       o));
  if (!objectives.empty() && algorithm.kind != Algorithm::Nsga2)
    throw InvalidParameter("objectives",
                           fmt::format("only nsga2 takes several objectives (algorithm is {})", algorithmName(algorithm.kind)));
  if (algorithm.kind == Algorithm::Nsga2 && objectives.size() == 1) throw InvalidParameter("objectives", "nsga2 needs two or more");
  if (threads < 0) throw InvalidParameter("threads", fmt::format("{} (need >= 0; 0: every core)", threads));
  budget.validate();
  for (const TuningScenario& s : scenarios) s.scenario.validate();
}

ControllerSpec withParameters(const ControllerSpec& base, const std::vector<FreeParameter>& parameters, const std::vector<double>& values) {
  ControllerSpec c = base;
  c.name = base.name + " (tuned)";
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto [field, module] = splitName(parameters[i].name);
    for (int k = 0; k < static_cast<int>(c.modules.size()); ++k)
      if (module < 0 || module == k) gainField(c.modules[static_cast<std::size_t>(k)], field) = values[i];
  }
  return c;
}

std::vector<double> parameterValues(const ControllerSpec& base, const std::vector<FreeParameter>& parameters) {
  std::vector<double> values;
  for (const FreeParameter& p : parameters) {
    const auto [field, module] = splitName(p.name);
    PidGains g = base.modules.at(static_cast<std::size_t>(module < 0 ? 0 : module));
    values.push_back(gainField(g, field));
  }
  return values;
}

std::vector<BoundHit> parametersNearBounds(const std::vector<FreeParameter>& parameters, const std::vector<double>& values,
                                           double fraction) {
  std::vector<BoundHit> hits;
  for (std::size_t i = 0; i < parameters.size() && i < values.size(); ++i) {
    const FreeParameter& p = parameters[i];
    auto scale = [&](double v) { return p.log_scale ? std::log10(v) : v; };
    const double lo = scale(p.lower), hi = scale(p.upper), v = scale(values[i]), margin = fraction * (hi - lo);
    if (v <= lo + margin)
      hits.push_back({i, false});
    else if (v >= hi - margin)
      hits.push_back({i, true});
  }
  return hits;
}

CandidateOutcome evaluateCandidate(const TuningSpec& spec, const std::vector<double>& values, bool parallel) {
  CandidateOutcome out;
  const std::size_t n = spec.scenarios.size();
  out.scenarios.resize(n);
  auto one = [&](std::size_t i) {
    out.scenarios[i] = runScenario(spec, spec.scenarios[i], withParameters(spec.scenarios[i].scenario.controller, spec.parameters, values));
  };
  if (parallel && n > 1) {
    tbb::parallel_for(std::size_t{0}, n, one);
  } else {
    for (std::size_t i = 0; i < n; ++i) one(i);
  }
  for (std::size_t i = 0; i < n; ++i) out.cost += spec.scenarios[i].weight * out.scenarios[i].cost;  // in order
  if (spec.objectives.empty()) {
    out.objectives = {out.cost};
    return out;
  }
  for (const std::string& name : spec.objectives) {
    if (name == "cost") {
      out.objectives.push_back(out.cost);
      continue;
    }
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const ScenarioOutcome& o = out.scenarios[i];
      const double T = spec.scenarios[i].scenario.plant.duration;
      s +=
          spec.scenarios[i].weight * (o.status == RunStatus::Ok ? metricValue(o.metrics, name, T) : divergedCost(spec.cost, o.end_time, T));
    }
    out.objectives.push_back(s);
  }
  return out;
}

const AlgorithmSpec& TuningSpec::islandAlgorithm(int island) const {
  if (island_algorithms.empty() || island < 0) return algorithm;
  return island_algorithms[static_cast<std::size_t>(island) % island_algorithms.size()];
}

unsigned islandSeed(unsigned seed, int island) {
  if (island <= 0) return seed;
  return static_cast<unsigned>(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(island)) >> 32);
}

namespace {

/// The spec as every island runs it: NSGA-II's default objectives filled in, checked.
TuningSpec prepared(const TuningSpec& spec_in) {
  TuningSpec spec = spec_in;
  if (spec.algorithm.kind == Algorithm::Nsga2 && spec.objectives.empty()) spec.objectives = {"cost", "control_effort"};
  spec.validate();
  // validate() checked every scenario (ControllerSpec::validate: a gain per module), so every
  // controller has the structure the parameters need.
  for ([[maybe_unused]] const TuningScenario& s : spec.scenarios)
    assert(static_cast<int>(s.scenario.controller.modules.size()) == s.scenario.plant.robot.nq());
  return spec;
}

}  // namespace

IslandRun tuneIsland(const TuningSpec& spec_in, int island, const std::function<void(const GenerationRecord&, double)>& on_generation,
                     const std::atomic<bool>* stop) {
  const TuningSpec spec = prepared(spec_in);
  if (island < 0 || island >= spec.islands)
    throw InvalidParameter("island", fmt::format("{}: the file has islands 0..{}", island, spec.islands - 1));
  const AlgorithmSpec& algorithm = spec.islandAlgorithm(island);
  const std::size_t d = spec.parameters.size();
  auto toValues = [&](const std::vector<double>& x) {
    std::vector<double> v(d);
    for (std::size_t i = 0; i < d; ++i) v[i] = spec.parameters[i].log_scale ? std::pow(10.0, x[i]) : x[i];
    return v;
  };
  Objective obj;
  for (const FreeParameter& p : spec.parameters) {
    obj.lower.push_back(p.log_scale ? std::log10(p.lower) : p.lower);
    obj.upper.push_back(p.log_scale ? std::log10(p.upper) : p.upper);
  }
  obj.objectives = spec.objectives.empty() ? 1 : static_cast<int>(spec.objectives.size());
  // Algorithms without a batch evaluator get their parallelism from the scenarios instead.
  const bool parallel_scenarios = !usesBatchEvaluator(algorithm.kind);
  obj.f = [&](const std::vector<double>& x) { return evaluateCandidate(spec, toValues(x), parallel_scenarios).objectives; };

  OptimizeOptions o;
  o.algorithm = algorithm;
  o.budget = spec.budget;
  o.threads = spec.threads;
  o.on_generation = on_generation;
  o.stop = stop;
  o.seed = islandSeed(spec.seed, island);
  IslandRun r;
  r.island = island;
  r.run = optimize(obj, o);
  r.outcome = {o.seed, algorithm.kind, r.run.best_f.empty() ? std::numeric_limits<double>::infinity() : r.run.best_f[0], r.run.evaluations};
  if (!r.run.best_x.empty()) r.run.best_x = toValues(r.run.best_x);
  for (auto& x : r.run.front_x) x = toValues(x);
  return r;
}

TuningResult mergeIslands(const TuningSpec& spec_in, std::vector<IslandRun> islands) {
  const TuningSpec spec = prepared(spec_in);
  if (islands.empty() || static_cast<int>(islands.size()) > spec.islands)
    throw InvalidParameter("islands",
                           fmt::format("{} outcomes to merge (need 1..{}, islands 0, 1, ... in order)", islands.size(), spec.islands));
  for (std::size_t i = 0; i < islands.size(); ++i) {
    const int k = static_cast<int>(i);
    if (islands[i].island != k || islands[i].outcome.seed != islandSeed(spec.seed, k))
      throw InvalidParameter(fmt::format("islands[{}]", i),
                             fmt::format("is island {} with seed {} (need island {}, seed {})", islands[i].island, islands[i].outcome.seed,
                                         i, islandSeed(spec.seed, k)));
    if (islands[i].outcome.algorithm != spec.islandAlgorithm(k).kind)
      throw InvalidParameter(fmt::format("islands[{}]", i),
                             fmt::format("ran {} (island {} runs {})", algorithmName(islands[i].outcome.algorithm), i,
                                         algorithmName(spec.islandAlgorithm(k).kind)));
  }
  TuningResult r;
  r.start_x = parameterValues(spec.scenarios.front().scenario.controller, spec.parameters);
  r.start = evaluateCandidate(spec, r.start_x);
  // The best kept: the lowest best cost, the lowest island on a tie.
  long evaluations = 0;
  double wall = 0;
  for (std::size_t i = 0; i < islands.size(); ++i) {
    evaluations += islands[i].run.evaluations;
    wall += islands[i].run.wall_time;
    r.islands.push_back(islands[i].outcome);
    if (i == 0 || islands[i].outcome.best_cost < r.islands[static_cast<std::size_t>(r.best_island)].best_cost) {
      r.best_island = static_cast<int>(i);
      r.run = std::move(islands[i].run);
    }
  }
  r.run.evaluations = evaluations;
  r.run.wall_time = wall;
  for (const FreeParameter& p : spec.parameters) r.parameter_names.push_back(p.name);
  if (r.run.best_x.empty()) return r;
  r.best = evaluateCandidate(spec, r.run.best_x);
  for (const auto& x : r.run.front_x) r.front.push_back(evaluateCandidate(spec, x));
  return r;
}

TuningResult tune(const TuningSpec& spec_in, const std::function<void(const GenerationRecord&, double)>& on_generation,
                  const std::atomic<bool>* stop) {
  const TuningSpec spec = prepared(spec_in);
  // The islands one after another (each evaluates its generations on every thread). A stop
  // request ends the island in progress and skips the rest.
  std::vector<IslandRun> islands;
  for (int i = 0; i < spec.islands; ++i) {
    if (i > 0 && stop && stop->load()) break;
    islands.push_back(tuneIsland(spec, i, on_generation, stop));
  }
  return mergeIslands(spec, std::move(islands));
}

}  // namespace cdcr::tuning
