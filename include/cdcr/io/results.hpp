// Result files of the commands (JSON summaries).
#pragma once

#include <string>

#include "cdcr/simulation/closed_loop.hpp"
#include "cdcr/simulation/metrics.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace cdcr::io {

/// summary.json of `cdcr simulate` (open loop): status, integrator statistics, wall time,
/// final state, end-tip displacements of every module, the energy balance and per module the
/// peak angle, its time and the dominant frequency (docs/scenario-file.md).
std::string simulationSummaryJson(const Scenario& scenario, const Trajectory& trajectory, const RunSummary& summary);

/// summary.json of a closed loop (`cdcr simulate`, every run of `cdcr compare`): the above of
/// run.plant, a "controller" object (name, gains, set-point, feedforward, whether anything
/// saturated) and "metrics", controlMetrics(scenario, run): the numbers `cdcr compare` reports.
std::string simulationSummaryJson(const ClosedLoopScenario& scenario, const ClosedLoopTrajectory& run, const RunSummary& summary);

}  // namespace cdcr::io
