// cdcr tune: controller gains by PSO (or CMA-ES, DE, NSGA-II) over closed-loop scenarios.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include "cdcr/io/files.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "cli_util.hpp"
#include "signals.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct TuneOptions {
  std::string file, out;
  long seed = -1;
  int threads = -1;
  std::vector<std::string> set;
};

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 60) return fmt::format("{:.0f} s", s);
  return fmt::format("{}:{:02d} min", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
}

int runTune(const TuneOptions& o) {
  std::vector<std::string> overrides = o.set;
  if (o.seed >= 0) overrides.push_back(fmt::format("seed={}", o.seed));
  if (o.threads >= 0) overrides.push_back(fmt::format("threads={}", o.threads));
  io::TuningFile file;
  try {
    file = io::loadTuningFile(o.file, overrides);
    io::currentRun().inputs = io::resolvedTuningInputs(o.file, overrides);
    io::writeTuningDefaults(io::currentRun().inputs, file);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  io::OutputDir out("--out", o.out);  // checked and prepared before the optimisation
  const tuning::TuningSpec& spec = file.spec;
  const int threads = spec.threads > 0 ? spec.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  io::currentRun().threads = threads;
  io::currentRun().seeds = {{"seed", spec.seed}};
  const bool tty = isatty(STDERR_FILENO) == 1;
  std::string algorithms = fmt::format("{}, population {}", tuning::algorithmName(spec.algorithm.kind), spec.algorithm.population);
  if (!spec.island_algorithms.empty()) {
    std::vector<std::string> each;
    for (const tuning::AlgorithmSpec& a : spec.island_algorithms)
      each.push_back(fmt::format("{} (population {})", tuning::algorithmName(a.kind), a.population));
    algorithms = fmt::format("island algorithms {}", fmt::join(each, ", "));
  }
  std::cerr << fmt::format("cdcr tune: {} ({}, {} generations, {} scenarios, {} parameters, seed {}, {} threads{})\n", spec.name,
                           algorithms, spec.budget.generations, spec.scenarios.size(), spec.parameters.size(), spec.seed, threads,
                           spec.islands > 1 ? fmt::format(", {} islands one after another", spec.islands) : "");
  // The first SIGINT or SIGTERM (caught since the start of main: signals.hpp) asks for a
  // clean stop after the current generation; a second one ends the process as usual.
  auto progress = [&](const tuning::GenerationRecord& r, double left) {
    const double rate = r.wall_time > 0 ? r.evaluations / r.wall_time : 0.0;
    const std::string line = fmt::format("gen {:>4}/{}  best {:.6g}  mean {:.6g}  {} evals  {:.1f} evals/s  {} left", r.generation,
                                         spec.budget.generations, r.best, r.mean, r.evaluations, rate, duration(left));
    if (tty)
      std::cerr << "\r\033[K" << line << std::flush;
    else
      std::cerr << line << "\n";
  };
  const tuning::TuningResult result = tuning::tune(spec, progress, &stopRequested());
  if (tty) std::cerr << "\n";
  if (result.run.best_x.empty()) {
    std::cerr << fmt::format("cdcr tune: stopped by {} before the first generation completed; nothing written\n",
                             stopSignalName().empty() ? "a signal" : stopSignalName());
    return kFailure;
  }
  out.commit(io::tuningFiles(file, result, threads));
  if (result.run.stopped_by == tuning::StopReason::Interrupted)
    std::cerr << fmt::format("cdcr tune: stopped by {} after {} generations; the best so far is in {}\n",
                             stopSignalName().empty() ? "a signal" : stopSignalName(), result.run.generations, o.out);

  std::cout << fmt::format(
      "{}: {} after {} generations, {} evaluations in {:.1f} s ({:.1f} evaluations/s)\n", spec.name,
      result.run.stopped_by == tuning::StopReason::Generations ? "done" : "stopped by " + io::toString(result.run.stopped_by),
      result.run.generations, result.run.evaluations, result.run.wall_time, result.run.evaluations / std::max(1e-9, result.run.wall_time));
  const std::vector<tuning::BoundHit> hits = tuning::parametersNearBounds(spec.parameters, result.run.best_x);
  for (std::size_t i = 0; i < result.parameter_names.size(); ++i) {
    std::string note;
    for (const tuning::BoundHit& h : hits)
      if (h.index == i)
        note = fmt::format("  (at or within 1 % of its {} bound {:.6g}: the bound may have chosen it)", h.upper ? "upper" : "lower",
                           h.upper ? spec.parameters[i].upper : spec.parameters[i].lower);
    std::cout << fmt::format("  {:<8} = {:.6g}{}\n", result.parameter_names[i], result.run.best_x[i], note);
  }
  std::cout << fmt::format("  cost     = {:.6g} (the files' gains: {:.6g})\n", result.best.cost, result.start.cost);
  if (spec.islands > 1) {
    std::vector<std::string> costs;
    for (const tuning::IslandOutcome& i : result.islands) costs.push_back(fmt::format("{:.6g}", i.best_cost));
    const tuning::IslandOutcome& best = result.islands[static_cast<std::size_t>(result.best_island)];
    std::cout << fmt::format("  islands: the best of {} is island {} (seed {}{}); their costs {}\n", result.islands.size(),
                             result.best_island, best.seed,
                             spec.island_algorithms.empty() ? "" : ", " + tuning::algorithmName(best.algorithm), fmt::join(costs, ", "));
  }
  for (const tuning::ScenarioOutcome& s : result.best.scenarios)
    std::cout << fmt::format("  {:<22} {:<8} cost {:.6g}\n", s.name, io::toString(s.status), s.cost);
  std::cout << fmt::format("-> {}\n", o.out);
  return result.run.stopped_by == tuning::StopReason::Interrupted ? kFailure : kOk;
}

}  // namespace

Command addTuneCommand(CLI::App& app) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* sub = app.add_subcommand("tune", kTuneDescription);
  sub->add_option("file", o->file, "Tuning file (YAML, see docs/tuning-file.md)")->required();
  sub->add_option("--out", o->out,
                  "Output folder: best.json, run.json, history.csv, pareto.csv (NSGA-II), tuned/*.yaml, tuned_compare.yaml")
      ->required();
  sub->add_option("--seed", o->seed, "Seed (overrides the file's `seed`)")->check(CLI::Range(0L, 4294967295L));
  sub->add_option("--threads", o->threads, "Threads (overrides the file's `threads`; 0: every core)")->check(wholeNumberAtLeast(0));
  sub->add_option("--set", o->set, "Override a key of the tuning file: key.path=value (YAML value); repeatable");
  return {sub, [o] { return runTune(*o); }};
}

}  // namespace cdcr::cli
