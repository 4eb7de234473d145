// Tuning files (`cdcr tune`) and the files a tuning run writes.
// Format, keys, units and defaults: docs/tuning-file.md.
#pragma once

#include <string>
#include <vector>

#include "cdcr/tuning/tuning.hpp"

namespace cdcr::io {

struct ResolvedInputs;  // cdcr/io/provenance.hpp

struct TuningFile {
  std::string source;  ///< the file's path
  tuning::TuningSpec spec;
  std::vector<std::string> scenario_files;  ///< resolved paths, in spec.scenarios order
  std::vector<std::string> scenario_texts;  ///< their text as read by loadTuningFile (each file is read once)
  std::vector<std::string> set;             ///< the file's `set` overrides, applied to every scenario
};

/// Reads a tuning file after applying `overrides` ("key.path=value", as --set) to it; every
/// scenario is loaded (with `set`) and checked. Errors are InvalidParameters naming file,
/// line and key.
TuningFile loadTuningFile(const std::string& path, const std::vector<std::string>& overrides = {});

/// inputs/tuning.yaml of `inputs` (resolvedTuningInputs) with every default of `loaded` (the
/// file loaded with the same overrides) written out: each scenario's weight, each parameter's
/// scale, the cost, the objectives, every algorithm's settings (those of the algorithms not
/// chosen too: the loader reads them all), each island_algorithms entry whole, the budget,
/// seed, threads and set.
void writeTuningDefaults(ResolvedInputs& inputs, const TuningFile& loaded);

/// "controller.gains=[{kp: ..., ...}, ...]": a --set assignment that gives every module's
/// gains exactly (17 significant digits).
std::string gainsOverride(const ControllerSpec& controller);

/// best.json: the tuned parameters by name, the cost, every scenario's status and metrics,
/// the algorithm (with island_algorithms: the best island's), seed and budget use; with
/// islands > 1 every island's seed, algorithm (with island_algorithms), cost and evaluations. Nothing that depends on timing or thread
/// count, so that the same file and seed give the same bytes.
std::string tuningBestJson(const TuningFile& file, const tuning::TuningResult& result);
/// run.json: wall time, evaluations per second, threads, how the run stopped.
std::string tuningRunJson(const TuningFile& file, const tuning::TuningResult& result, int threads);
/// history.csv: generation,evaluations,best_cost,mean_cost,wall_time_s
std::string tuningHistoryCsv(const tuning::TuningResult& result);
/// pareto.csv (NSGA-II): the objectives by name, then the parameters by name, one row per
/// front member, sorted by the first objective.
std::string tuningParetoCsv(const TuningFile& file, const tuning::TuningResult& result);
/// A closed-loop scenario file: `scenario_file` with the tuning's `set` overrides and the
/// tuned gains written in, named `<name>_tuned`, robot file references made absolute, so
/// that `cdcr simulate` runs it from any folder.
std::string tunedScenarioYaml(const TuningFile& file, std::size_t scenario, const ControllerSpec& tuned);
/// A comparison file (`cdcr compare`) of the starting controller against the tuned one on
/// the tuning's scenarios (absolute paths).
std::string tunedComparisonYaml(const TuningFile& file, const ControllerSpec& tuned);

/// The files `cdcr tune` writes for `result` (names relative to its folder): best.json,
/// run.json (with `threads`), history.csv, pareto.csv (NSGA-II), tuned/<scenario>.yaml and
/// tuned_compare.yaml. `result` must hold a best candidate (result.run.best_x not empty).
std::vector<std::pair<std::string, std::string>> tuningFiles(const TuningFile& file, const tuning::TuningResult& result, int threads);

/// Lets campaigns (cdcr/io/campaign.hpp) take tuning files as their base (`command: tune`):
/// installs the tuning part of campaigns (io::setCampaignTuning). Call once before loading
/// such a campaign; idempotent.
void enableTuningCampaigns();

}  // namespace cdcr::io
