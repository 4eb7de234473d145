#include "cdcr/tuning/optimizer.hpp"

#include "cdcr/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <stdexcept>
#include <thread>

#include <tbb/global_control.h>

namespace cdcr::tuning {

Algorithm algorithmFromName(const std::string& name) {
  if (name == "pso") return Algorithm::Pso;
  if (name == "cmaes") return Algorithm::Cmaes;
  if (name == "de") return Algorithm::De;
  if (name == "nsga2") return Algorithm::Nsga2;
  throw InvalidParameter("algorithm.name", fmt::format("'{}' is not one of pso, cmaes, de, nsga2", name));
}

std::string algorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::Pso: return "pso";
    case Algorithm::Cmaes: return "cmaes";
    case Algorithm::De: return "de";
    case Algorithm::Nsga2: return "nsga2";
  }
  return "?";
}

bool usesBatchEvaluator(Algorithm a) { return a == Algorithm::Pso || a == Algorithm::Nsga2; }

void AlgorithmSpec::validate() const {
  const int np = population;
  auto bad = [](const std::string& key, auto v, const char* need) {
    throw InvalidParameter(fmt::format("algorithm.{}", key), fmt::format("{} (need {})", v, need));
  };
  auto in = [&](const std::string& key, double v, double lo, double hi, const char* need) {
    if (!(v >= lo && v <= hi)) bad(key, v, need);
  };
  switch (kind) {
    case Algorithm::Pso:
      if (np < 2) bad("population", np, ">= 2 for PSO");
      in("pso.omega", pso.omega, 0, 1, "0 <= omega <= 1");
      in("pso.eta1", pso.eta1, 0, 4, "0 <= eta1 <= 4");
      in("pso.eta2", pso.eta2, 0, 4, "0 <= eta2 <= 4");
      if (!(pso.max_vel > 0 && pso.max_vel <= 1)) bad("pso.max_vel", pso.max_vel, "0 < max_vel <= 1");
      if (pso.variant < 1 || pso.variant > 6) bad("pso.variant", pso.variant, "1..6");
      if (pso.neighbourhood < 1 || pso.neighbourhood > 4) bad("pso.neighbourhood", pso.neighbourhood, "1..4");
      // pagmo does not check these and crashes: lbest needs a ring radius size/2 in [1, population - 1].
      if (pso.neighbourhood == 2 && (pso.neighbourhood_size < 2 || pso.neighbourhood_size / 2 > static_cast<unsigned>(np - 1)))
        bad("pso.neighbourhood_size", pso.neighbourhood_size, "2 <= size <= 2 (population - 1) for lbest");
      if (pso.neighbourhood == 4 && (pso.neighbourhood_size < 1 || pso.neighbourhood_size > static_cast<unsigned>(np - 1)))
        bad("pso.neighbourhood_size", pso.neighbourhood_size, "1 <= size <= population - 1 for adaptive_random");
      break;
    case Algorithm::Cmaes:
      if (np < 5) bad("population", np, ">= 5 for CMA-ES");
      if (!(cmaes.sigma0 > 0 && cmaes.sigma0 <= 1)) bad("cmaes.sigma0", cmaes.sigma0, "0 < sigma0 <= 1 (a fraction of each range)");
      break;
    case Algorithm::De:
      if (np < 5) bad("population", np, ">= 5 for DE");
      in("de.F", de.F, 0, 1, "0 <= F <= 1");
      in("de.CR", de.CR, 0, 1, "0 <= CR <= 1");
      if (de.variant < 1 || de.variant > 10) bad("de.variant", de.variant, "1..10");
      break;
    case Algorithm::Nsga2:
      if (np < 8 || np % 4 != 0) bad("population", np, "a multiple of 4, >= 8, for NSGA-II");
      if (!(nsga2.cr >= 0 && nsga2.cr < 1)) bad("nsga2.cr", nsga2.cr, "0 <= cr < 1");
      if (!(nsga2.eta_c >= 1 && nsga2.eta_c < 100)) bad("nsga2.eta_c", nsga2.eta_c, "1 <= eta_c < 100");
      in("nsga2.m", nsga2.m, 0, 1, "0 <= m <= 1");
      if (!(nsga2.eta_m >= 1 && nsga2.eta_m < 100)) bad("nsga2.eta_m", nsga2.eta_m, "1 <= eta_m < 100");
      break;
  }
}

void Budget::validate() const {
  if (generations < 1) throw InvalidParameter("budget.generations", fmt::format("{} (need >= 1)", generations));
  if (evaluations < 0) throw InvalidParameter("budget.evaluations", fmt::format("{} (need >= 0; 0: no limit)", evaluations));
  if (!(wall_time >= 0) || !std::isfinite(wall_time))
    throw InvalidParameter("budget.wall_time", fmt::format("{} s (need >= 0; 0: no limit)", wall_time));
}

void Objective::validate() const {
  if (lower.empty() || lower.size() != upper.size())
    throw std::invalid_argument(fmt::format("objective: {} lower and {} upper bounds", lower.size(), upper.size()));
  for (std::size_t i = 0; i < lower.size(); ++i)
    if (!(std::isfinite(lower[i]) && std::isfinite(upper[i]) && lower[i] < upper[i]))
      throw std::invalid_argument(
          fmt::format("objective: bounds of parameter {} are [{}, {}] (need finite lower < upper)", i, lower[i], upper[i]));
  if (objectives < 1) throw std::invalid_argument(fmt::format("objective: {} objectives", objectives));
  if (!f) throw std::invalid_argument("objective: no cost function");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kHalted = std::numeric_limits<double>::max();

// State shared by the problem, the batch evaluator and the driver. Bookkeeping (counts,
// best, generation records) runs on one thread: after each batch (PSO, NSGA-II) or inside
// the sequential fitness calls (CMA-ES, DE).
struct Shared {
  const Objective* objective = nullptr;
  const OptimizeOptions* options = nullptr;
  bool batch = false;  // evaluations come through the batch evaluator
  Clock::time_point t0;
  std::atomic<bool> halted{false};  // every further candidate gets kHalted
  StopReason halted_by = StopReason::Generations;
  long evaluations = 0;       // real evaluations
  long in_generation = 0;     // candidates seen in the current generation
  double generation_sum = 0;  // their first-objective costs (real ones)
  long generation_real = 0;
  bool generation_cut = false;
  int generation = -1;  // completed generations (-1: the initial population is running)
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_u;
  std::vector<GenerationRecord> history;
  double mean_generation_time = 0;
  double last_generation_end = 0;

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  bool stopRequested() const { return options->stop && options->stop->load(std::memory_order_relaxed); }
  long population() const { return options->algorithm.population; }

  std::vector<double> map(const std::vector<double>& u) const {
    std::vector<double> x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) x[i] = objective->lower[i] + u[i] * (objective->upper[i] - objective->lower[i]);
    return x;
  }
  void halt(StopReason why) {
    if (halted.exchange(true)) return;
    halted_by = why;
  }
  // Before a generation starts: the budgets.
  void beforeGeneration() {
    if (halted) return;
    if (stopRequested()) return halt(StopReason::Interrupted);
    if (generation < 0) return;  // the initial population always runs
    const Budget& b = options->budget;
    if (b.evaluations > 0 && evaluations + population() > b.evaluations) return halt(StopReason::Evaluations);
    if (b.wall_time > 0 && elapsed() + mean_generation_time > b.wall_time) return halt(StopReason::WallTime);
  }
  // One candidate's result, in candidate order.
  void account(const std::vector<double>& u, const std::vector<double>& f) {
    ++in_generation;
    if (f[0] == kHalted) {
      generation_cut = true;
      if (!halted) halt(StopReason::Interrupted);  // only a stop request skips a candidate without a halt
    } else {
      ++evaluations;
      generation_sum += f[0];
      ++generation_real;
      if (f[0] < best) best = f[0], best_u = u;
    }
    if (in_generation == population()) endGeneration();
  }
  void endGeneration() {
    const double now = elapsed();
    if (!generation_cut) {
      ++generation;
      GenerationRecord r;
      r.generation = generation;
      r.evaluations = evaluations;
      r.best = best;
      r.mean = generation_sum / static_cast<double>(generation_real);
      r.wall_time = now;
      history.push_back(r);
      if (generation > 0) mean_generation_time = (mean_generation_time * (generation - 1) + (now - last_generation_end)) / generation;
      if (options->on_generation) {
        const Budget& b = options->budget;
        double left = std::numeric_limits<double>::quiet_NaN();
        if (generation > 0) {
          left = (b.generations - generation) * mean_generation_time;
          if (b.wall_time > 0) left = std::min(left, std::max(0.0, b.wall_time - now));
          if (b.evaluations > 0) {
            const auto generations_left = (b.evaluations - evaluations) / population();  // whole generations
            left = std::min(left, static_cast<double>(generations_left) * mean_generation_time);
          }
        }
        options->on_generation(r, left);
      }
    }
    last_generation_end = now;
    in_generation = 0;
    generation_sum = 0;
    generation_real = 0;
    generation_cut = false;
  }
};

std::vector<double> evaluate(const Shared& s, const pagmo::vector_double& u) {
  const Objective& o = *s.objective;
  if (s.halted.load(std::memory_order_relaxed) || s.stopRequested())
    return std::vector<double>(static_cast<std::size_t>(o.objectives), kHalted);
  std::vector<double> f = o.f(s.map(u));
  if (f.size() != static_cast<std::size_t>(o.objectives))
    throw std::logic_error(fmt::format("objective returned {} values, expected {}", f.size(), o.objectives));
  // Reserve DBL_MAX for skipped candidates: a real cost that large (or not a number) is
  // the largest real cost below it.
  for (double& v : f)
    if (!(v < kHalted)) v = std::nextafter(kHalted, 0.0);
  return f;
}

// The pagmo problem: the unit box, mapped affinely onto the objective's box, so that every
// algorithm's step sizes (CMA-ES's sigma0, PSO's max_vel) are fractions of each range.
struct UnitBoxProblem {
  std::shared_ptr<Shared> shared;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    Shared& s = *shared;
    if (s.batch) return evaluate(s, u);  // bookkeeping after the batch
    if (s.in_generation == 0) s.beforeGeneration();
    std::vector<double> f = evaluate(s, u);
    s.account(u, f);
    return f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const std::size_t n = shared->objective->lower.size();
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const { return static_cast<std::size_t>(shared->objective->objectives); }
  std::string get_name() const { return "cdcr objective on the unit box"; }
};

// pagmo's thread_bfe, with the budget check before and the bookkeeping after each batch.
struct AccountingBfe {
  std::shared_ptr<Shared> shared;
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    Shared& s = *shared;
    const std::size_t n = p.get_nx(), nf = p.get_nf(), count = dvs.size() / n;
    if (static_cast<long>(count) != s.population())
      throw std::logic_error(fmt::format("batch of {} candidates, expected the population of {}", count, s.population()));
    s.beforeGeneration();
    pagmo::vector_double f = pagmo::thread_bfe{}(p, dvs);
    for (std::size_t i = 0; i < count; ++i)
      s.account(pagmo::vector_double(dvs.begin() + i * n, dvs.begin() + (i + 1) * n),
                pagmo::vector_double(f.begin() + i * nf, f.begin() + (i + 1) * nf));
    return f;
  }
  std::string get_name() const { return "thread_bfe with cdcr's bookkeeping"; }
};

pagmo::algorithm makeAlgorithm(const AlgorithmSpec& a, int nobj, unsigned gens, unsigned seed, const pagmo::bfe& bfe) {
  const bool multi = nobj > 1;
  if (multi != (a.kind == Algorithm::Nsga2))
    throw InvalidParameter("algorithm.name", multi ? fmt::format("{} objectives need nsga2, not {}", nobj, algorithmName(a.kind))
                                                   : "nsga2 needs two or more objectives");
  a.validate();  // population and settings; pagmo checks only some and crashes on others
  try {
    switch (a.kind) {
      case Algorithm::Pso: {
        pagmo::pso_gen p(gens, a.pso.omega, a.pso.eta1, a.pso.eta2, a.pso.max_vel, a.pso.variant, a.pso.neighbourhood,
                         a.pso.neighbourhood_size, false, seed);
        p.set_bfe(bfe);
        return pagmo::algorithm{p};
      }
      case Algorithm::Cmaes:
        // ftol = xtol = 0: the budget, not pagmo's convergence test, ends the run.
        return pagmo::algorithm{pagmo::cmaes(gens, -1, -1, -1, -1, a.cmaes.sigma0, 0.0, 0.0, false, /*force_bounds=*/true, seed)};
      case Algorithm::De: return pagmo::algorithm{pagmo::de(gens, a.de.F, a.de.CR, a.de.variant, 0.0, 0.0, seed)};
      case Algorithm::Nsga2: {
        pagmo::nsga2 g(gens, a.nsga2.cr, a.nsga2.eta_c, a.nsga2.m, a.nsga2.eta_m, seed);
        g.set_bfe(bfe);
        return pagmo::algorithm{g};
      }
    }
  } catch (const InvalidParameter&) {
    throw;
  } catch (const std::invalid_argument& e) {  // pagmo's own checks
    throw InvalidParameter(fmt::format("algorithm ({}): {}", algorithmName(a.kind), e.what()));
  }
  throw std::logic_error("makeAlgorithm: unknown algorithm");
}

}  // namespace

OptimizeResult optimize(const Objective& objective, const OptimizeOptions& options) {
  objective.validate();
  const Budget& b = options.budget;
  b.validate();
  if (options.threads < 0) throw InvalidParameter("threads", fmt::format("{} (need >= 0; 0: every core)", options.threads));
  const int nobj = objective.objectives;
  auto shared = std::make_shared<Shared>();
  shared->objective = &objective;
  shared->options = &options;
  shared->batch = usesBatchEvaluator(options.algorithm.kind);
  const pagmo::bfe bfe{AccountingBfe{shared}};
  pagmo::algorithm algo = makeAlgorithm(options.algorithm, nobj, static_cast<unsigned>(b.generations), options.seed, bfe);

  const int threads = options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

  pagmo::problem prob{UnitBoxProblem{shared}};
  shared->t0 = Clock::now();
  const auto np = static_cast<pagmo::population::size_type>(options.algorithm.population);
  pagmo::population pop = shared->batch ? pagmo::population(prob, bfe, np, options.seed) : pagmo::population(prob, np, options.seed);
  pop = algo.evolve(pop);

  OptimizeResult out;
  out.history = shared->history;
  out.evaluations = shared->evaluations;
  out.generations = std::max(0, shared->generation);
  out.stopped_by = shared->halted ? shared->halted_by : StopReason::Generations;
  out.wall_time = shared->elapsed();
  if (shared->best_u.empty()) return out;  // interrupted before any evaluation
  if (nobj == 1) {
    out.best_x = shared->map(shared->best_u);
    out.best_f = {shared->best};
    return out;
  }
  // The non-dominated front of the final population, by the first objective.
  std::vector<pagmo::vector_double> F;
  std::vector<std::size_t> real;
  for (std::size_t i = 0; i < pop.size(); ++i)
    if (pop.get_f()[i][0] != kHalted) real.push_back(i), F.push_back(pop.get_f()[i]);
  if (F.empty()) return out;
  const auto fronts = std::get<0>(pagmo::fast_non_dominated_sorting(F));
  std::vector<std::size_t> idx(fronts.front().begin(), fronts.front().end());
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return F[a] < F[c] || (F[a] == F[c] && a < c); });
  for (std::size_t i : idx) {
    const std::vector<double> x = shared->map(pop.get_x()[real[i]]);
    if (!out.front_x.empty() && out.front_x.back() == x) continue;  // duplicates
    out.front_x.push_back(x);
    out.front_f.push_back(F[i]);
  }
  out.best_x = out.front_x.front();
  out.best_f = out.front_f.front();
  return out;
}

}  // namespace cdcr::tuning
