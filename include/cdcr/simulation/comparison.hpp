// Controller comparison studies: several controllers on the same closed-loop scenarios, one
// row of metrics per pair. The study is a value (io::loadComparisonFile reads one from a
// file, docs/scenario-file.md, "Comparison files"); running it is simulation.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "cdcr/simulation/metrics.hpp"

namespace cdcr {

/// One run of a study: a controller's label and the closed-loop scenario it runs.
struct ComparisonCase {
  std::string controller;       ///< the row's `controller` value
  ClosedLoopScenario scenario;  ///< the scenario with that controller's settings
};

struct ComparisonStudy {
  std::string name;
  std::vector<std::string> controllers;  ///< the controllers' labels, in file order
  std::vector<ComparisonCase> cases;     ///< every controller on every scenario, controller-major
};

struct ComparisonRow {
  std::string controller, scenario;
  RunStatus status = RunStatus::Ok;  ///< Ok, Diverged or Interrupted
  ControlMetrics metrics;
  double wall_time = 0.0;    ///< [s]
  ClosedLoopScenario setup;  ///< the scenario as run
  ClosedLoopTrajectory run;
};

/// Runs every case in order. With `stop` set (a signal handler's flag), the run in progress
/// ends early (status Interrupted) and no further one starts: the rows returned are those done.
std::vector<ComparisonRow> runComparison(const ComparisonStudy& study, const std::atomic<bool>* stop = nullptr);

}  // namespace cdcr
