// Controller comparison studies (`cdcr compare`, issue 4 item 5): several controllers on
// the same closed-loop scenarios, one row of metrics per pair. File format:
// docs/scenario-file.md, "Comparison files".
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "cdcr/simulation/metrics.hpp"

namespace cdcr::io {

struct ComparisonController {
  std::string label;                   ///< the row's `controller` value
  std::vector<std::string> overrides;  ///< --set style assignments applied to every scenario
};

struct ComparisonStudy {
  std::string name;
  std::vector<std::string> scenarios;  ///< closed-loop scenario files (resolved paths)
  std::vector<ComparisonController> controllers;
};

struct ComparisonRow {
  std::string controller, scenario;
  std::string status;         ///< "ok", "diverged" or "interrupted"
  ControlMetrics metrics;
  double wall_time = 0.0;     ///< [s]
  ClosedLoopScenario setup;   ///< the scenario as run
  ClosedLoopTrajectory run;
};

/// Reads a comparison file; every scenario is loaded once with every controller's
/// overrides to check them before anything runs (errors name file, line and key). Labels
/// and scenario names become folder names (runs/<label>/<scenario>/): each must pass
/// checkPathName, and the scenarios of one controller must have different names.
ComparisonStudy loadComparisonFile(const std::string& path);

/// Runs every controller on every scenario (controller-major order). With `stop` set (a
/// signal handler's flag), the run in progress ends early (status "interrupted") and no
/// further one starts: the rows returned are those done.
std::vector<ComparisonRow> runComparison(const ComparisonStudy& study, const std::atomic<bool>* stop = nullptr);

/// The table as CSV (columns controller, scenario, status, IAE, ISE, ITAE, overshoot,
/// rise_time, settling_time, steady_state_error, peak_tension, control_effort, wall_time),
/// as Markdown, and as JSON.
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);
std::string comparisonMarkdown(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows);
std::string comparisonJson(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows);

}  // namespace cdcr::io
