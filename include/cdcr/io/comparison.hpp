// Comparison files (`cdcr compare`) and the tables a study writes. File format:
// docs/scenario-file.md, "Comparison files"; running a study: simulation/comparison.hpp.
#pragma once

#include <string>
#include <vector>

#include "cdcr/simulation/comparison.hpp"

namespace cdcr::io {

/// Reads a comparison file into a study: every scenario loaded once with every controller's
/// overrides, so that a typo fails before anything runs (errors name file, line and key).
/// Labels and scenario names become folder names (runs/<label>/<scenario>/): each must pass
/// checkPathName, and the scenarios of one controller must have different names.
/// `overrides` ("key.path=value", as --set) are applied to the comparison file's own keys first.
ComparisonStudy loadComparisonFile(const std::string& path, const std::vector<std::string>& overrides = {});

/// The table as CSV (columns controller, scenario, status, IAE, ISE, ITAE, overshoot,
/// rise_time, settling_time, steady_state_error, peak_tension, control_effort, wall_time),
/// as Markdown, and as JSON.
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);
std::string comparisonMarkdown(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows);
std::string comparisonJson(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows);

/// The files `cdcr compare` writes (names relative to its folder): every run's
/// runs/<label>/<scenario>/{timeseries.csv, geometry.json, summary.json}, then comparison.csv,
/// comparison.md and comparison.json.
std::vector<std::pair<std::string, std::string>> comparisonFiles(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows);

}  // namespace cdcr::io
