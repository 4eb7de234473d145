// cdcr track: run a tracking file, write DIR/timeseries.csv and DIR/summary.json (and with
// --workspace DIR/workspace.csv, a grid of the reachable tip positions for a plot).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/track_file.hpp"
#include "cli_util.hpp"
#include "signals.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct TrackOptions {
  std::string file, out;
  std::vector<std::string> sets;
  bool workspace = false;
};

int runTrack(const TrackOptions& o) {
  io::TrackFile f;
  try {
    f = io::loadTrackFile(o.file, o.sets);
    io::currentRun().inputs =
        io::resolvedTrackInputs(o.file, o.sets, f, o.workspace ? std::vector<std::string>{"--workspace"} : std::vector<std::string>{});
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  io::OutputDir out("--out", o.out);                    // checked and prepared before the run
  f.scenario.plant.integrator.stop = &stopRequested();  // SIGINT/SIGTERM: stop and write what is done
  const TrackingScenario& ts = f.scenario;
  const TrackingRun run = simulateTracking(ts);
  const Table series = trackingSeries(ts, run);
  const TrackingSummary summary = summarizeTracking(ts, series);
  std::vector<std::pair<std::string, std::string>> files = {{"timeseries.csv", io::formatCsv(series)},
                                                            {"geometry.json", io::geometryJson(ts.plant.robot)},
                                                            {"summary.json", io::trackingSummaryJson(f, run, summary)}};
  if (o.workspace && !stopRequested()) {
    const Eigen::VectorXd limits = f.ik.limits.size() ? f.ik.limits : defaultJointLimits(ts.plant.robot);
    files.emplace_back("workspace.csv",
                       io::formatCsv(io::workspaceTable(ts.plant.robot, sampleWorkspace(ts.plant.robot, limits, f.workspace_samples))));
  }
  out.commit(files);
  const IntegrationResult& ig = run.run.plant.integration;
  if (ig.status == IntegrationStatus::Interrupted) {
    std::cerr << fmt::format("cdcr: {}: stopped by {}: {} (results up to then in {})\n", ts.plant.name, stopSignalName(), ig.message,
                             o.out);
    return kFailure;
  }
  const std::vector<std::string> warnings =
      ts.mode == TrackingMode::Feedforward ? std::vector<std::string>{} : memoryWarnings(ts.controller, ts.plant.duration);
  if (ig.status != IntegrationStatus::Ok) {
    std::cerr << fmt::format("cdcr: {}: diverged: {} (results up to then in {})\n", ts.plant.name, ig.message, o.out);
    for (const std::string& w : warnings) std::cerr << fmt::format("cdcr: warning: {}\n", w);
    return kFailure;
  }
  std::cout << fmt::format(
      "{}: ok{}, {} ({} knots, IK max distance {:.3g} m), mode {}, {} samples over {} s, {:.3f} ms; "
      "tip error rms {:.4g} m, max {:.4g} m -> {}\n",
      ts.plant.name, warningCount(warnings), f.trajectory, ts.reference.times().size(), f.ik_report.max_distance, toString(ts.mode),
      run.run.plant.t.size(), ts.plant.duration, ig.stats.wall_time * 1e3, summary.tip_rms_error, summary.tip_max_error, o.out);
  for (const std::string& w : warnings) std::cout << fmt::format("  warning: {}\n", w);
  return kOk;
}

}  // namespace

Command addTrackCommand(CLI::App& app) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* sub = app.add_subcommand("track", "Track a trajectory (tracking file); write timeseries.csv and summary.json");
  sub->add_option("trajectory", o->file, "Tracking file (YAML, see docs/scenario-file.md, \"Tracking files\")")->required();
  sub->add_option("--out", o->out, "Output folder (created if missing)")->required();
  sub->add_option("--set", o->sets, "Override any key: key.path=value (repeatable), e.g. mode=feedback");
  sub->add_flag("--workspace", o->workspace, "Also write workspace.csv: a grid over the IK's joint limits (workspace.samples per module)");
  return {sub, [o] { return runTrack(*o); }};
}

}  // namespace cdcr::cli
